// CSV reading for the analysis: strict about shape, tolerant of NaN.
#include "profile_table.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem2d {

namespace {

std::vector<std::string> splitCells(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) {
        const auto a = cell.find_first_not_of(" \t\r");
        const auto b = cell.find_last_not_of(" \t\r");
        cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

}  // namespace

ProfileTable ProfileTable::read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

ProfileTable ProfileTable::parse(const std::string& text, const std::string& sourceName) {
    ProfileTable table;
    table.source_ = sourceName;
    std::istringstream in(text);
    std::string line;
    std::size_t lineNumber = 0;
    bool haveHeader = false;
    while (std::getline(in, line)) {
        ++lineNumber;
        if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const auto cells = splitCells(line);
        const std::string where = sourceName + ":" + std::to_string(lineNumber);
        if (!haveHeader) {
            for (const auto& name : cells) {
                if (name.empty()) throw std::runtime_error(where + ": empty column name");
                if (table.columns_.count(name)) throw std::runtime_error(where + ": column '" + name + "' twice");
                table.columns_[name];
                table.order_.push_back(name);
            }
            haveHeader = true;
            continue;
        }
        if (cells.size() != table.order_.size())
            throw std::runtime_error(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                                     std::to_string(table.order_.size()));
        for (std::size_t c = 0; c < cells.size(); ++c) {
            double value = 0;
            if (cells[c] == "nan" || cells[c] == "NaN" || cells[c] == "-nan") {
                value = std::numeric_limits<double>::quiet_NaN();
            } else {
                std::size_t used = 0;
                try {
                    value = std::stod(cells[c], &used);
                } catch (const std::exception&) {
                    used = 0;
                }
                if (used != cells[c].size() || cells[c].empty())
                    throw std::runtime_error(where + ": column '" + table.order_[c] + "': '" + cells[c] +
                                             "' is not a number");
            }
            table.columns_[table.order_[c]].push_back(value);
        }
        ++table.rows_;
    }
    if (!haveHeader) throw std::runtime_error(sourceName + ": no header line (empty table)");
    if (table.rows_ == 0) throw std::runtime_error(sourceName + ": a header but no rows");
    return table;
}

std::span<const double> ProfileTable::column(const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) {
        std::string names;
        for (const auto& n : order_) names += (names.empty() ? "" : ", ") + n;
        throw std::invalid_argument(source_ + ": no column '" + name + "' (columns: " + names + ")");
    }
    return it->second;
}

}  // namespace dem2d
