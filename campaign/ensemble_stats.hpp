// Realizations of one condition (runs that differ only by seed): the spread of a measured value
// across them, next to the errors each run claims for itself.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "io/csv_table.hpp"

namespace dem2d {

struct EnsembleStats {
    std::size_t n = 0;                                      // realizations with a finite value
    double mean = std::numeric_limits<double>::quiet_NaN();
    double sd = std::numeric_limits<double>::quiet_NaN();   // sample standard deviation (n >= 2)
    double sem = std::numeric_limits<double>::quiet_NaN();  // sd / sqrt(n): the error that holds across realizations
    double runError = std::numeric_limits<double>::quiet_NaN();  // rms of the runs' own errors
    double spreadOverRunError() const { return sd / runError; }
};

// key's value in each table (a run's summary.toml, or its analysis.toml), and its own error:
// [blocking].key_err where present (honest for correlated samples), else key_err.
EnsembleStats ensembleStats(const std::vector<const toml::table*>& runs, const std::string& key);

// ensembles.csv is long: one row per ensemble and observable. Its columns: the ensemble's own (leading),
// then observable, realizations, mean, sd, sem, run_err, spread_over_run_err; a row from the leading
// cells and one observable's statistics.
std::vector<CsvColumn> ensembleColumns(std::vector<CsvColumn> leading);
std::vector<CsvCell> ensembleRow(std::vector<CsvCell> leading, const std::string& observable, const EnsembleStats& e);
inline constexpr const char* c_ensembleComment =
    "dem2d ensembles: runs that differ only by seed; per observable the realization mean, s.d. and standard error "
    "(s.d. / sqrt(realizations): the error that holds across realizations), the rms of the runs' own errors "
    "(blocking where present) and s.d. / that; each observable's unit follows its last underscore";

}  // namespace dem2d
