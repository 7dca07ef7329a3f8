// The CSV table writer.
#include "csv_table.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace dem2d {

CsvTable::CsvTable(std::vector<CsvColumn> columns, std::string comment)
    : columns_(std::move(columns)), comment_(std::move(comment)) {
    if (columns_.empty()) throw std::invalid_argument("a CSV table needs at least one column");
}

std::string CsvTable::quoted(std::string_view text) {
    if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
    std::string out(1, '"');
    for (const char c : text) {
        out += c;
        if (c == '"') out += '"';
    }
    out += '"';
    return out;
}

std::string CsvTable::field(const CsvCell& cell) {
    struct Visit {
        std::string operator()(std::monostate) const { return ""; }
        std::string operator()(double v) const {
            if (std::isnan(v)) return "nan";
            if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
            return fmt::format("{}", v);  // shortest round-trip representation
        }
        std::string operator()(std::int64_t v) const { return fmt::format("{}", v); }
        std::string operator()(bool v) const { return v ? "true" : "false"; }
        std::string operator()(const std::string& v) const { return quoted(v); }
    };
    return std::visit(Visit{}, cell);
}

std::string CsvTable::rowText(const std::vector<CsvCell>& cells) {
    std::string out;
    for (std::size_t k = 0; k < cells.size(); ++k) {
        if (k > 0) out += ',';
        out += field(cells[k]);
    }
    out += '\n';
    return out;
}

void CsvTable::addRow(std::vector<CsvCell> cells) {
    if (cells.size() != columns_.size())
        throw std::invalid_argument(fmt::format("a CSV row of {} cells for {} columns", cells.size(), columns_.size()));
    body_ += rowText(cells);
    ++rows_;
}

std::string CsvTable::headerText(const std::vector<CsvColumn>& columns, const std::string& comment) {
    std::string out;
    std::size_t start = 0;
    while (!comment.empty() && start <= comment.size()) {
        const std::size_t end = comment.find('\n', start);
        out += "# ";
        out += comment.substr(start, end == std::string::npos ? std::string::npos : end - start);
        out += '\n';
        if (end == std::string::npos) break;
        start = end + 1;
    }
    for (std::size_t k = 0; k < columns.size(); ++k) {
        if (k > 0) out += ',';
        out += quoted(columns[k].header());
    }
    out += '\n';
    return out;
}

std::string CsvTable::header() const { return headerText(columns_, comment_); }

}  // namespace dem2d
