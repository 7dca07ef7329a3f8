// A run's samples: the slab profiles and the scene's observables every sample_interval steps, and
// the rows of timeseries.csv.
#include "run_state.hpp"

#include "io/csv_table.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <fmt/format.h>
#include <unistd.h>

#include "analysis/blocking_analysis.hpp"
#include "analysis/stationarity.hpp"
#include "core/observables.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/lammps_data_file.hpp"
#include "io/simulation_checkpoint.hpp"
#include "io/snapshot_files.hpp"
#include "io/toml_output.hpp"
#include "profile/profile_loader.hpp"
#include "profile_sampling.hpp"
#include "profile_tables.hpp"
#include "io/python_plots.hpp"
#include "progress_meter.hpp"
#include "version.hpp"

namespace dem2d {

namespace {

constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();


// the height the profiles are measured from: the cell's middle
double zOrigin(const Simulation& sim) {
    if (sim.walls()) return 0.5 * (sim.walls()->bottom.z + sim.walls()->top.z);
    return 0.5 * sim.box().lz;
}

}  // namespace

std::string thermoHeader() {
    return CsvTable::headerText({{"step", ""},
                                 {"time", "t0"},
                                 {"kinetic_energy_per_grain", "Pwd2"},
                                 {"elastic_energy_per_grain", "Pwd2"},
                                 {"pressure", "Pw"},
                                 {"packing_fraction", ""},
                                 {"contacts", ""},
                                 {"neighbour_rebuilds", ""},
                                 {"wall_normal_stress", "Pw"},
                                 {"wall_shear_stress", "Pw"},
                                 {"gap", "d"},
                                 {"bulk_pressure_setpoint", "Pw"},
                                 {"line_force", "Pw_d"},
                                 {"box_height", "d"},
                                 {"shear_stress_box", "Pw"}});
}

std::string thermoRow(const RunState& run) {
    const Simulation& sim = *run.sim;
    const SceneReadings scene = run.scene->readings(sim);
    const double n = static_cast<double>(sim.store().size());
    const StressTensor s = sim.stress();
    const std::optional<WallPair>& walls = sim.walls();
    const double lx = sim.box().lx;
    const double wallNormal = walls ? walls->normalStress(lx) : c_nan;
    // pressure: the wall normal stress of a cell, -sigma_zz of a periodic box. Cells appended one by one
    // (an initializer list of variants trips GCC 12's -Wmaybe-uninitialized)
    std::vector<CsvCell> row;
    row.reserve(15);
    row.emplace_back(static_cast<std::int64_t>(sim.steps()));
    for (const double v : {sim.time(), kineticEnergy(sim.store()) / n,
                           elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact()) / n,
                           walls ? wallNormal : -s.zz, walls ? c_nan : packingFraction(sim.store(), sim.box())})
        row.emplace_back(v);
    row.emplace_back(static_cast<std::int64_t>(sim.forces().contacts));
    row.emplace_back(static_cast<std::int64_t>(sim.neighborList().rebuildCount()));
    for (const double v : {wallNormal, walls ? walls->shearStress(lx) : c_nan, walls ? walls->gap() : c_nan,
                           scene.bulkPressureSetpoint, scene.lineForce, sim.box().periodicZ ? sim.box().lz : c_nan,
                           s.xz})
        row.emplace_back(v);
    return CsvTable::rowText(row);
}

void takeSample(RunState& run, SampleBuffers& buffers) {
    Simulation& sim = *run.sim;
    // a sample of a state that blew up between two guard checks would be garbage: the guard's verdict now
    const ParticleStore& store = sim.store();
    for (std::size_t k = 0; k < store.size(); ++k)
        if (!std::isfinite(store.x[k]) || !std::isfinite(store.z[k]) || !std::isfinite(store.vx[k]) ||
            !std::isfinite(store.vz[k]))
            throw InstabilityError(sim.steps(), "position", fmt::format("step {}: grain {} is no longer finite",
                                                                        sim.steps(), store.id[k]));
    Measurements& m = run.measured;
    if (!m.profiles) {
        // the slab grid is laid at the first sample, around the current cell
        // walls: the gap and a margin; periodic z: whole slabs tiling the period exactly
        const double halfHeight = sim.walls() ? 0.5 * sim.walls()->gap() + 1.0 : 0.5 * sim.box().lz;
        const auto count = static_cast<std::size_t>(
            sim.walls() ? std::ceil(2 * halfHeight / run.profile.measure.slabWidth)
                        : std::max(1.0, std::round(2 * halfHeight / run.profile.measure.slabWidth)));
        const double width = sim.walls() ? run.profile.measure.slabWidth : 2 * halfHeight / static_cast<double>(count);
        const std::uint64_t totalSamples =
            (run.measureEnd - run.transientEnd) / static_cast<std::uint64_t>(run.profile.measure.sampleInterval);
        const std::size_t perBlock = std::max<std::size_t>(1, totalSamples / m.blocks);
        m.profiles.emplace(-0.5 * width * static_cast<double>(count), width, count, sim.box().lx, m.blocks, perBlock);
    }
    const OverlapStatistics overlaps = sampleContacts(sim, buffers.contacts);
    sampleBodyForces(sim, buffers.bodies);
    m.profiles->addSample(sim.store(), zOrigin(sim), sim.box().periodicZ ? sim.box().lz : 0.0, buffers.contacts, buffers.bodies);
    run.scene->sample(sim, m);
    // every scene: the overlaps now (mean over contacts) and the largest at any step since the last sample
    m.add(sampled::c_overlapMean, overlaps.mean);
    m.add(sampled::c_overlapMax, sim.overlapPeak().fraction);
    sim.resetOverlapPeak();
}

}  // namespace dem2d
