// Key ranges from the defaults' comments: "key = value  # (lo, hi] what it is".
#include "key_ranges.hpp"

#include <cmath>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "profile_loader.hpp"

namespace dem2d {

namespace {

double bound(const std::string& text) {
    if (text == "inf" || text == "+inf") return std::numeric_limits<double>::infinity();
    if (text == "-inf") return -std::numeric_limits<double>::infinity();
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("bad range bound '" + text + "'");
    return v;
}

}  // namespace

std::map<std::string, KeyRange> parseKeyRanges(std::string_view defaultsText) {
    static const std::regex sectionLine(R"(^\[(\w+)\]\s*(#.*)?$)");
    static const std::regex keyLine(R"(^(\w+)\s*=[^#]*#\s*([\[(])\s*([-+\w.]+)\s*,\s*([-+\w.]+)\s*([\])]))");
    std::map<std::string, KeyRange> ranges;
    std::istringstream in{std::string(defaultsText)};
    std::string line, section;
    std::smatch m;
    while (std::getline(in, line)) {
        if (std::regex_match(line, m, sectionLine)) {
            section = m[1];
        } else if (!section.empty() && std::regex_search(line, m, keyLine)) {
            KeyRange r;
            r.loClosed = m[2] == "[";
            r.hiClosed = m[5] == "]";
            r.lo = bound(m[3]);
            r.hi = bound(m[4]);
            r.text = m[2].str() + m[3].str() + ", " + m[4].str() + m[5].str();
            if (!(r.lo < r.hi) || (std::isinf(r.lo) && r.loClosed) || (std::isinf(r.hi) && r.hiClosed))
                throw std::invalid_argument("bad range " + r.text + " for " + section + "." + m[1].str());
            ranges[section + "." + m[1].str()] = r;
        }
    }
    return ranges;
}

const std::map<std::string, KeyRange>& profileKeyRanges() {
    static const std::map<std::string, KeyRange> ranges = parseKeyRanges(defaultProfileText());
    return ranges;
}

}  // namespace dem2d
