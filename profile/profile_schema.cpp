// The schema as data: collected once from the declarations, then printed as profiles/defaults.toml,
// as a table of keys, and as the default TOML table the loader starts from.
#include "profile_schema.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "io/toml_output.hpp"

namespace dem2d {

namespace {

// Collects each declared key as a ProfileField, checking the declaration.
struct SchemaCollector {
    std::vector<ProfileField> fields;
    std::string current;

    void section(std::string_view name) { current = name; }

    template <class T>
    void operator()(T&, std::type_identity_t<T> fallback, const FieldSpec& spec) {
        ProfileField f;
        f.section = current;
        f.key = spec.key;
        f.unit = spec.unit;
        f.doc = spec.doc;
        if constexpr (std::is_same_v<T, bool>) {
            f.fallback = fallback;
        } else if constexpr (std::is_same_v<T, std::string>) {
            f.fallback = fallback;
        } else if constexpr (std::is_enum_v<T>) {
            for (std::string_view name : enumNames(T{})) f.choices.emplace_back(name);
            f.fallback = f.choices.at(static_cast<std::size_t>(fallback));
        } else if constexpr (std::is_floating_point_v<T>) {
            f.fallback = static_cast<double>(fallback);
        } else {
            f.fallback = static_cast<std::int64_t>(fallback);
        }
        constexpr bool number = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
        if (number != !spec.range.empty())
            throw std::logic_error("profile schema: " + f.dotted() + (number ? " needs a range" : " is not a number but has a range"));
        if (number) {
            f.range = parseFieldRange(spec.range);
            const double d = std::is_floating_point_v<T> ? std::get<double>(f.fallback)
                                                         : static_cast<double>(std::get<std::int64_t>(f.fallback));
            if (!f.range->contains(d)) throw std::logic_error("profile schema: the default of " + f.dotted() + " is outside " + f.range->text);
        }
        if (spec.doc.empty() || spec.key.empty()) throw std::logic_error("profile schema: a key without a name or a doc in [" + current + "]");
        fields.push_back(std::move(f));
    }
};

std::vector<ProfileField> collect() {
    SchemaCollector c;
    RunProfile scratch;
    visitProfile(c, scratch);
    for (std::size_t i = 0; i < c.fields.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (c.fields[i].dotted() == c.fields[j].dotted())
                throw std::logic_error("profile schema: " + c.fields[i].dotted() + " declared twice");
    return c.fields;
}

toml::table buildDefaults() {
    toml::table t;
    for (const ProfileField& f : profileSchema()) {
        if (!t.contains(f.section)) t.insert(f.section, toml::table{});
        toml::table& s = *t[f.section].as_table();
        std::visit([&](const auto& v) { s.insert(f.key, v); }, f.fallback);
    }
    return t;
}

// Greedy word wrap of text into lines of at most width characters.
std::vector<std::string> wrapped(std::string_view text, std::size_t width) {
    std::vector<std::string> lines(1);
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find(' ', start);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view word = text.substr(start, end - start);
        if (!lines.back().empty() && lines.back().size() + 1 + word.size() > width) lines.emplace_back();
        if (!lines.back().empty()) lines.back() += ' ';
        lines.back() += word;
        start = end + 1;
    }
    return lines;
}

std::string describedUnit(const ProfileField& f) {
    if (f.unit.empty() || f.unit == "1") return "";
    return " (" + f.unit + ")";
}

constexpr std::size_t c_commentColumn = 30, c_lineWidth = 118;

// "key = value" padded to the comment column, then the range, the doc and the unit, wrapped.
std::string defaultsLine(const ProfileField& f) {
    std::string head = f.key + " = " + f.defaultText();
    head += std::string(head.size() < c_commentColumn ? c_commentColumn - head.size() : 1, ' ');
    std::string comment = (f.range ? f.range->text + " " : "") + f.doc + describedUnit(f);
    if (!f.choices.empty()) comment += " (one of: " + fmt::format("{}", fmt::join(f.choices, ", ")) + ")";
    std::string out;
    const auto lines = wrapped(comment, c_lineWidth - c_commentColumn - 2);
    for (std::size_t k = 0; k < lines.size(); ++k)
        out += (k == 0 ? head : std::string(c_commentColumn, ' ')) + "# " + lines[k] + "\n";
    return out;
}

}  // namespace

std::string_view ProfileField::typeName() const {
    switch (fallback.index()) {
        case 0: return "number";
        case 1: return "integer";
        case 2: return "text";
        default: return "boolean";
    }
}

std::string ProfileField::defaultText() const {
    if (const auto* s = std::get_if<std::string>(&fallback)) {
        if (s->find_first_of("\"\\") != std::string::npos) throw std::logic_error("profile schema: a default that needs escapes");
        return "\"" + *s + "\"";
    }
    toml::table one;
    std::visit([&](const auto& v) { one.insert("v", v); }, fallback);
    return formatTomlValue(*one.get("v"));
}

const std::vector<ProfileField>& profileSchema() {
    static const std::vector<ProfileField> fields = collect();
    return fields;
}

const ProfileField* findProfileField(std::string_view dotted) {
    const auto& fields = profileSchema();
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const ProfileField& f) { return f.dotted() == dotted; });
    return it == fields.end() ? nullptr : &*it;
}

const toml::table& profileDefaults() {
    static const toml::table defaults = buildDefaults();
    return defaults;
}

std::string defaultsToml() {
    std::string out =
        "# dem2d run-profile defaults: every key a profile may set, its default, its valid range, its unit.\n"
        "# GENERATED from the schema in profile/profile_schema.hpp by `dem2d profile --defaults`; the test\n"
        "# suite holds this file to it. A profile overrides any subset.\n"
        "# Quantities are reduced by the mean diameter d, the grain mass m and the wall (or target)\n"
        "# pressure P_w; time unit t0 = sqrt(m / P_w); t_c is the binary contact time.\n"
        "# Each number's comment starts with its valid range in interval notation (\"[\" closed, \"(\" open,\n"
        "# inf unbounded): the loader refuses a value outside it, and any number that is not finite\n"
        "# (inf, nan). Rules between keys (e.g. diameter_max >= diameter_min) are stated and checked too.\n";
    std::string section;
    for (const ProfileField& f : profileSchema()) {
        if (f.section != section) out += "\n[" + (section = f.section) + "]\n";
        out += defaultsLine(f);
    }
    return out;
}

std::string schemaTable() {
    std::string out = fmt::format("{:<44} {:<8} {:<18} {:<12} {:<8} {}\n", "key", "type", "default", "range", "unit", "doc");
    for (const ProfileField& f : profileSchema()) {
        std::string doc = f.doc;
        if (!f.choices.empty()) doc += " (one of: " + fmt::format("{}", fmt::join(f.choices, ", ")) + ")";
        out += fmt::format("{:<44} {:<8} {:<18} {:<12} {:<8} {}\n", f.dotted(), f.typeName(), f.defaultText(),
                           f.range ? f.range->text : "-", f.unit.empty() ? "-" : f.unit, doc);
    }
    return out;
}

std::string schemaMarkdown() {
    auto cell = [](std::string text) {  // a table cell: pipes escaped
        std::string out;
        for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
        return out;
    };
    std::string out, section;
    for (const ProfileField& f : profileSchema()) {
        if (f.section != section) {
            section = f.section;
            out += fmt::format("\n## [{}]\n\n| key | type | default | range | unit | what it does |\n| --- | --- | --- | --- | --- | --- |\n",
                               section);
        }
        std::string doc = f.doc;
        if (!f.choices.empty()) doc += " (one of: " + fmt::format("{}", fmt::join(f.choices, ", ")) + ")";
        out += fmt::format("| `{}` | {} | `{}` | {} | {} | {} |\n", f.dotted(), f.typeName(), cell(f.defaultText()),
                           f.range ? cell(f.range->text) : "-", f.unit.empty() ? "-" : cell(std::string(f.unit)), cell(doc));
    }
    return out;
}

std::string formatResolvedProfile(const toml::table& resolved, std::string_view header) {
    std::string out = formatToml(toml::table{}, header);
    std::string section;
    for (const ProfileField& f : profileSchema()) {
        const toml::node* node = resolved.at_path(f.dotted()).node();
        if (!node) throw std::logic_error("formatResolvedProfile: " + f.dotted() + " missing");
        if (f.section != section) out += "\n[" + (section = f.section) + "]\n";
        out += f.key + " = " + formatTomlValue(*node);
        if (!f.unit.empty() && f.unit != "1") out += "  # " + f.unit;
        out += "\n";
    }
    return out;
}

}  // namespace dem2d
