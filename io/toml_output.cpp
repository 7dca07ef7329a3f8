// TOML output: toml++ for strings and the other non-numbers, shortest round-trip text for floats.
#include "toml_output.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace dem2d {

namespace {

std::string formatFloat(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", v);  // shortest round trip
    if (text.find_first_of(".e") == std::string::npos) text += ".0";  // stays a float in TOML
    return text;
}

std::string formatNode(const toml::node& node) {
    if (const auto* f = node.as_floating_point()) return formatFloat(f->get());
    if (const auto* a = node.as_array()) {
        std::string out = "[";
        for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + formatNode(*a->get(k));
        return out + "]";
    }
    if (node.is_table()) throw std::logic_error("formatToml: tables nest one level only");
    std::ostringstream os;
    node.visit([&](const auto& value) { os << value; });
    return os.str();
}

std::string bareKey(std::string_view key) {
    if (key.empty() || key.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") !=
                           std::string_view::npos)
        throw std::logic_error("formatToml: key '" + std::string(key) + "' is not a bare TOML key");
    return std::string(key);
}

void formatEntries(const toml::table& table, std::string& out) {
    for (auto&& [key, node] : table)
        if (!node.is_table()) out += bareKey(key.str()) + " = " + formatNode(node) + "\n";
}

}  // namespace

std::string formatTomlValue(const toml::node& node) { return formatNode(node); }

std::string formatToml(const toml::table& table, std::string_view header) {
    std::string out;
    std::istringstream lines{std::string(header)};
    for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
    formatEntries(table, out);
    for (auto&& [key, node] : table)
        if (const auto* section = node.as_table()) {
            out += "\n[" + bareKey(key.str()) + "]\n";
            formatEntries(*section, out);
        }
    return out;
}

double significant(double v, int digits) {
    if (!std::isfinite(v)) return v;
    return std::strtod(fmt::format("{:.{}g}", v, digits).c_str(), nullptr);
}

void insertMeasured(toml::table& table, const std::string& key, double mean, double error) {
    table.insert_or_assign(key, significant(mean, 6));
    table.insert_or_assign(key + "_err", significant(error, 3));
}

}  // namespace dem2d
