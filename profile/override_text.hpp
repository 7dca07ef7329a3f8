// A TOML value as the text of a "section.key=value" override (what --set takes).
#pragma once

#include <sstream>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace dem2d {

inline std::string overrideText(const toml::node& node) {
    if (const auto* f = node.as_floating_point()) {
        std::string text = fmt::format("{}", f->get());  // shortest round trip
        if (text.find_first_of(".en") == std::string::npos) text += ".0";
        return text;
    }
    std::ostringstream os;
    node.visit([&](const auto& v) { os << v; });
    return os.str();
}

}  // namespace dem2d
