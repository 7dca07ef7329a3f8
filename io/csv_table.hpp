// The one writer of every CSV table dem2d writes: columns declared once with their units, one
// number format (the shortest text that reads back to the same double), RFC 4180 quoting.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace dem2d {

// A column: its name and its unit (reduced: Pw, d, t0, per_t0, ...; "" for a pure number). The header
// is name_unit, so the unit follows the last underscore as everywhere in dem2d's outputs.
struct CsvColumn {
    std::string name;
    std::string unit;
    std::string header() const { return unit.empty() ? name : name + "_" + unit; }
};

// One cell: nothing (an empty field), a number, an integer, a flag or a text.
using CsvCell = std::variant<std::monostate, double, std::int64_t, bool, std::string>;

class CsvTable {
public:
    // comment: lines written first, each behind "# " (numpy, pandas and dem2d's readers skip them)
    explicit CsvTable(std::vector<CsvColumn> columns, std::string comment = "");
    // A row of exactly one cell per column (std::invalid_argument otherwise).
    void addRow(std::vector<CsvCell> cells);
    std::size_t columnCount() const { return columns_.size(); }
    std::size_t rowCount() const { return rows_; }
    std::string text() const { return header() + body_; }

    // The text of one field: numbers in the shortest form that reads back exactly (nan, inf and
    // -inf for the non-finite ones), texts quoted when they hold a comma, a quote, CR or LF.
    static std::string field(const CsvCell& cell);
    static std::string quoted(std::string_view text);
    // For a table written as it grows (a run's time series): its header line (and comment lines), and
    // one row's line, in the same format as text()'s.
    static std::string headerText(const std::vector<CsvColumn>& columns, const std::string& comment = "");
    static std::string rowText(const std::vector<CsvCell>& cells);

private:
    std::string header() const;
    std::vector<CsvColumn> columns_;
    std::string comment_;
    std::string body_;
    std::size_t rows_ = 0;
};

}  // namespace dem2d
