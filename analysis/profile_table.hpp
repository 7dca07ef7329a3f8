// Columns of numbers read from a CSV file (dem2d's profiles.csv or any table with a header):
// '#' lines are comments, the first other line names the columns, "nan" reads as NaN.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

namespace dem2d {

class ProfileTable {
public:
    ProfileTable() = default;  // empty: no columns
    // Throws std::runtime_error naming the file and line for a missing file, an empty
    // table, a row of the wrong width or a cell that is not a number.
    static ProfileTable read(const std::string& path);
    static ProfileTable parse(const std::string& text, const std::string& sourceName);

    bool has(const std::string& column) const { return columns_.count(column) != 0; }
    // Throws std::invalid_argument listing the columns when there is no such column.
    std::span<const double> column(const std::string& name) const;
    std::size_t rows() const { return rows_; }

private:
    std::map<std::string, std::vector<double>> columns_;
    std::vector<std::string> order_;
    std::string source_;
    std::size_t rows_ = 0;
};

}  // namespace dem2d
