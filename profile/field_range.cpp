// Intervals as the schema writes them: "(0, inf)", "[1, inf)", "(0, 1]", "(-inf, inf)".
#include "field_range.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem2d {

namespace {

std::string_view trimmed(std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
}

double bound(std::string_view text, std::string_view interval) {
    const std::string t(trimmed(text));
    if (t == "inf" || t == "+inf") return std::numeric_limits<double>::infinity();
    if (t == "-inf") return -std::numeric_limits<double>::infinity();
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(t, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (t.empty() || used != t.size()) throw std::invalid_argument("bad bound '" + t + "' in the range " + std::string(interval));
    return v;
}

}  // namespace

FieldRange parseFieldRange(std::string_view text) {
    const std::string_view s = trimmed(text);
    const auto comma = s.find(',');
    if (s.size() < 5 || comma == std::string_view::npos || (s.front() != '[' && s.front() != '(') ||
        (s.back() != ']' && s.back() != ')'))
        throw std::invalid_argument("bad range '" + std::string(text) + "': expected an interval like (0, 1]");
    FieldRange r;
    r.loClosed = s.front() == '[';
    r.hiClosed = s.back() == ']';
    r.lo = bound(s.substr(1, comma - 1), s);
    r.hi = bound(s.substr(comma + 1, s.size() - comma - 2), s);
    r.text = std::string(s);
    if (!(r.lo < r.hi) || (std::isinf(r.lo) && r.loClosed) || (std::isinf(r.hi) && r.hiClosed))
        throw std::invalid_argument("bad range " + r.text + ": empty, or closed at infinity");
    return r;
}

}  // namespace dem2d
