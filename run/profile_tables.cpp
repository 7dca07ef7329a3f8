// Profile tables.
#include "profile_tables.hpp"

#include <fmt/format.h>

#include "io/csv_table.hpp"

namespace dem2d {

namespace {

// the unit of a profile column follows its last underscore (Pw, d, per_t0 ...), or none
CsvColumn columnOf(const std::string& name) { return {name, ""}; }

constexpr const char* c_conventions =
    "z from the cell middle; stresses Cauchy (tension positive), P = -sigma_zz, tau = sigma_xz; column units after "
    "the last underscore (Pw = P_w, d, t0); I, mu, Y, Z (contacts per grain), sliding_fraction (of contacts at the "
    "Coulomb limit) reduced";

}  // namespace

std::string profilesCsv(const SlabProfiles& profiles, double muC, double density) {
    const auto columns = profiles.columns(muC, density);
    std::vector<CsvColumn> header{{"z", "d"}};
    for (const auto& c : columns) header.push_back(columnOf(c.name)), header.push_back(columnOf(c.name + "_err"));
    CsvTable table(std::move(header), fmt::format("dem2d profiles: slab means with standard errors over {} blocks; {}",
                                                  profiles.completedBlocks(), c_conventions));
    for (std::size_t k = 0; k < profiles.slabCount(); ++k) {
        std::vector<CsvCell> row{profiles.slabCentre(k)};
        for (const auto& c : columns) row.emplace_back(c.mean[k]), row.emplace_back(c.error[k]);
        table.addRow(std::move(row));
    }
    return table.text();
}

std::string blockProfilesCsv(const SlabProfiles& profiles, double muC, double density, double measureStart,
                             double blockTime) {
    const SlabProfiles::BlockValues v = profiles.blockValues(muC, density);
    std::vector<CsvColumn> header{{"block", ""}, {"t_start", "t0"}, {"t_end", "t0"}, {"z", "d"}};
    for (const auto& name : v.names) header.push_back(columnOf(name));
    CsvTable table(std::move(header),
                   fmt::format("dem2d time-resolved profiles: each of {} blocks of {} t0 on its own (slab means over the "
                               "block's samples); {}",
                               v.blocks, blockTime, c_conventions));
    for (std::size_t b = 0; b < v.blocks; ++b)
        for (std::size_t k = 0; k < v.slabs; ++k) {
            const double start = measureStart + static_cast<double>(b) * blockTime;
            std::vector<CsvCell> row{static_cast<std::int64_t>(b), start, start + blockTime, profiles.slabCentre(k)};
            for (std::size_t c = 0; c < v.names.size(); ++c) row.emplace_back(v.value(b, k, c));
            table.addRow(std::move(row));
        }
    return table.text();
}

}  // namespace dem2d
