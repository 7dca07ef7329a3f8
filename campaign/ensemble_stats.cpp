// Ensemble statistics.
#include "ensemble_stats.hpp"

#include <algorithm>
#include <cmath>

namespace dem2d {

EnsembleStats ensembleStats(const std::vector<const toml::table*>& runs, const std::string& key) {
    EnsembleStats out;
    double sum = 0, sum2 = 0, err2 = 0, nErr = 0;
    for (const toml::table* t : runs) {
        const auto v = (*t)[key].value<double>();
        if (!v || !std::isfinite(*v)) continue;
        ++out.n, sum += *v, sum2 += *v * *v;
        auto e = (*t)["blocking"][key + "_err"].value<double>();
        if (!e) e = (*t)[key + "_err"].value<double>();
        if (e && std::isfinite(*e)) err2 += *e * *e, nErr += 1;
    }
    const double n = static_cast<double>(out.n);
    if (out.n == 0) return out;
    out.mean = sum / n;
    if (out.n >= 2) {
        out.sd = std::sqrt(std::max(0.0, (sum2 - n * out.mean * out.mean) / (n - 1)));
        out.sem = out.sd / std::sqrt(n);
    }
    if (nErr > 0) out.runError = std::sqrt(err2 / nErr);
    return out;
}

std::vector<CsvColumn> ensembleColumns(std::vector<CsvColumn> leading) {
    for (const char* name : {"observable", "realizations", "mean", "sd", "sem", "run_err", "spread_over_run_err"})
        leading.push_back({name, ""});
    return leading;
}

std::vector<CsvCell> ensembleRow(std::vector<CsvCell> leading, const std::string& observable, const EnsembleStats& e) {
    leading.insert(leading.end(), {observable, static_cast<std::int64_t>(e.n), e.mean, e.sd, e.sem, e.runError,
                                   e.spreadOverRunError()});
    return leading;
}

}  // namespace dem2d
