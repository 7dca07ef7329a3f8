// The run session: scene building, the step loop with controllers and sampling, outputs,
// checkpoints and resumption.
#include "run_session.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <fmt/format.h>
#include <unistd.h>

#include "analysis/profile_fits.hpp"
#include "atomic_file.hpp"
#include "checkpoint_file.hpp"
#include "configuration_file.hpp"
#include "core/observables.hpp"
#include "lammps_data_file.hpp"
#include "periodic_packing.hpp"
#include "profile_loader.hpp"
#include "profile_sampling.hpp"
#include "progress_meter.hpp"
#include "snapshot_files.hpp"
#include "version.hpp"

namespace dem2d {

namespace {

volatile std::sig_atomic_t g_stopSignal = 0;
extern "C" void onStopSignal(int signal) { g_stopSignal = signal; }

// 2D grain density rho = m / (pi d^2 / 4) of PHYSICS.md section 1.
double grainDensity(const RunProfile& p) { return p.scene.grainMass / (std::numbers::pi / 4); }

struct MeanError {
    double mean = std::numeric_limits<double>::quiet_NaN(), error = std::numeric_limits<double>::quiet_NaN();
};

// Mean and standard error from `blocks` consecutive block means.
MeanError blockAverage(const std::vector<double>& v, std::size_t blocks) {
    MeanError out;
    if (v.size() < blocks || blocks < 2) return out;
    const std::size_t per = v.size() / blocks;
    std::vector<double> means(blocks, 0.0);
    for (std::size_t b = 0; b < blocks; ++b) {
        for (std::size_t k = 0; k < per; ++k) means[b] += v[b * per + k];
        means[b] /= static_cast<double>(per);
    }
    double sum = 0, sum2 = 0;
    for (double m : means) sum += m, sum2 += m * m;
    const auto n = static_cast<double>(blocks);
    out.mean = sum / n;
    out.error = std::sqrt(std::max(0.0, (sum2 - n * out.mean * out.mean) / (n - 1)) / n);
    return out;
}

StepSettings stepSettingsOf(const RunProfile& p, const ContactParams& contact) {
    StepSettings step;
    step.dt = timeStep(contact, p.numerics.stepsPerCollision);
    step.skin = p.numerics.skin;
    // numerics.kernel: a backend ("reference", "simd") or a variant's name
    if (p.numerics.kernel == "reference" || p.numerics.kernel == "simd") step.backend = backendByName(p.numerics.kernel);
    else step.kernelName = p.numerics.kernel;
    step.precision = precisionByName(p.numerics.precision);
    step.guards = p.guards;
    step.guardInterval = p.guardInterval;
    step.parallelMinGrains = static_cast<std::size_t>(p.numerics.parallelMinGrains);
    return step;
}

std::uint64_t stepsFor(double duration, double dt) {
    return static_cast<std::uint64_t>(std::llround(duration / dt));
}

void writeStore(PayloadWriter& w, const ParticleStore& s) {
    w.put<std::uint64_t>(s.size());
    auto live = [&](const auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        w.putArray(std::vector<T>(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(s.size())));
    };
    for (const auto* a : {&s.x, &s.z, &s.vx, &s.vz, &s.omega, &s.fx, &s.fz, &s.torque, &s.radius, &s.invMass, &s.invInertia})
        live(*a);
    live(s.id);
    live(s.kind);
}

ParticleStore readStore(PayloadReader& r) {
    const auto n = r.get<std::uint64_t>();
    std::vector<std::vector<double>> fields(11);
    for (auto& f : fields) r.getArray(f);
    std::vector<std::uint32_t> ids;
    std::vector<GrainKind> kinds;
    r.getArray(ids);
    r.getArray(kinds);
    for (const auto& f : fields)
        if (f.size() != n) throw CheckpointError("checkpoint grain arrays disagree in length");
    if (ids.size() != n || kinds.size() != n) throw CheckpointError("checkpoint grain arrays disagree in length");
    // grains added in id order, then put in the saved order, then every field restored bit for bit
    ParticleStore s;
    std::vector<std::uint32_t> indexOfId(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (ids[k] >= n) throw CheckpointError("checkpoint grain id out of range");
        indexOfId[ids[k]] = static_cast<std::uint32_t>(k);
    }
    for (std::size_t id = 0; id < n; ++id) {
        GrainState g;
        g.radius = fields[8][indexOfId[id]] > 0 ? fields[8][indexOfId[id]] : 0.5;
        s.add(g);
    }
    s.permute(ids);
    AlignedVector<double>* targets[] = {&s.x, &s.z, &s.vx, &s.vz, &s.omega, &s.fx, &s.fz, &s.torque, &s.radius, &s.invMass, &s.invInertia};
    for (std::size_t f = 0; f < 11; ++f) std::copy(fields[f].begin(), fields[f].end(), targets[f]->begin());
    std::copy(kinds.begin(), kinds.end(), s.kind.begin());
    return s;
}

void writeWall(PayloadWriter& w, const RigidWall& wall) {
    w.putArray(wall.grainIds);
    for (double v : {wall.z, wall.vx, wall.vz, wall.mass, wall.damping, wall.appliedFx, wall.appliedFz, wall.contactFx,
                     wall.contactFz})
        w.put(v);
    w.put(wall.drive);
}

RigidWall readWall(PayloadReader& r) {
    RigidWall wall;
    r.getArray(wall.grainIds);
    for (double* v : {&wall.z, &wall.vx, &wall.vz, &wall.mass, &wall.damping, &wall.appliedFx, &wall.appliedFz,
                      &wall.contactFx, &wall.contactFz})
        *v = r.get<double>();
    wall.drive = r.get<WallDrive>();
    return wall;
}

}  // namespace

RunSession RunSession::start(const RunProfile& profile, const std::filesystem::path& directory, bool quiet) {
    RunSession session;
    session.profile_ = profile;
    session.dir_ = directory;
    session.quiet_ = quiet;
    std::filesystem::create_directories(directory);
    writeFileAtomically((directory / "profile.toml").string(), profile.resolvedToml);

    const ContactParams contact = deriveContactParams(profile.contact, profile.scene.grainMass);
    const StepSettings step = stepSettingsOf(profile, contact);
    Random random(profile.numerics.seed);
    const std::string& type = profile.scene.type;
    session.shearCell_ = type == "shear_cell";
    session.leesEdwards_ = type == "lees_edwards";

    if (session.shearCell_) {
        ShearCellScene cell = buildShearCell(profile, random);
        session.sim_ = std::make_unique<Simulation>(std::move(cell.store), cell.box, contact, step);
        session.sim_->attachWalls(cell.walls);
        session.bands_ = cell.bands;
        session.controller_ = YieldController(profile.shearCell, profile.scene.pressure);
        session.controller_.applyTo(session.bands_);
        session.sim_->setBodyForces(session.bands_);
    } else {
        PeriodicBox box{profile.scene.lx, profile.scene.lz, true};
        ParticleStore store;
        std::vector<ContactRecord> history;
        const bool generate = profile.scene.initialConfiguration.empty();
        if (generate) {
            store = insertRandomGrains(profile.scene, box, random);
        } else {
            const std::string& path = profile.scene.initialConfiguration;
            Configuration c = path.ends_with(".data") || path.ends_with(".lammps") ? readLammpsData(path)
                                                                                 : readConfiguration(path);
            box = c.box;
            box.periodicZ = true;
            store = std::move(c.store);
            history = std::move(c.contacts);
        }
        session.sim_ = std::make_unique<Simulation>(std::move(store), box, contact, step);
        if (!history.empty()) {
            session.sim_->neighborList().seedHistory(std::move(history));
            session.sim_->refreshForces();
        }
        if (generate) {
            ProgressMeter meter("prepare", 100, 1, !quiet);
            PreparationReport prep;
            try {
                prep = compressToPressure(*session.sim_, profile.scene.pressure, profile.preparation,
                                          [&](double fraction) { meter.update(static_cast<std::uint64_t>(fraction * 100)); });
            } catch (const InstabilityError& e) {
                session.preparationFailure_ = e.what();  // reported by run(), with the state at the stop
            }
            meter.finish();
            if (!session.preparationFailure_.empty()) return session;
            fmt::print("preparation: {} after {:.4g} t0 ({} steps): P = {:.4f} P_w, phi = {:.4f}, "
                       "kinetic energy per grain = {:.3g} P_w d^2\n",
                       prep.converged ? "relaxed" : "NOT relaxed (preparation.max_time reached)", prep.time,
                       prep.steps, prep.pressure, prep.packingFraction, prep.kineticEnergyPerGrain);
            writeConfiguration((directory / "packing.config").string(), session.sim_->store(), session.sim_->box(),
                               session.sim_->neighborList().history(session.sim_->store()));
        }
        if (session.leesEdwards_) {
            // imposed I = gammadot d / sqrt(P / rho); start from the affine velocity profile
            const double gammadot =
                profile.leesEdwards.inertialNumber * std::sqrt(profile.scene.pressure / grainDensity(profile));
            Simulation& sim = *session.sim_;
            sim.setShearRate(gammadot);
            for (std::size_t k = 0; k < sim.store().size(); ++k)
                sim.store().vx[k] += gammadot * (sim.store().z[k] - 0.5 * sim.box().lz);
            sim.refreshForces();
        }
    }

    const double dt = session.sim_->dt();
    session.transientEnd_ = session.sim_->steps() + stepsFor(profile.measure.transient, dt);
    session.measureEnd_ = session.transientEnd_ + stepsFor(profile.measure.duration, dt);
    session.timeseries_ =
        "step,time_t0,kinetic_energy_per_grain_Pwd2,elastic_energy_per_grain_Pwd2,pressure_Pw,packing_fraction,"
        "contacts,neighbour_rebuilds,wall_normal_stress_Pw,wall_shear_stress_Pw,gap_d,bulk_pressure_setpoint_Pw,"
        "line_force_Pw_d,box_height_d,shear_stress_box_Pw\n";
    session.timeseries_ += session.thermoRow();

    fmt::print("dem2d {} ({}): scene {}, {} grains, kernel {}, dt = {:.4g} t0 (t_c = {:.4g} t0, n_c = {}); "
               "transient to step {}, measurement to step {}\n",
               c_version, c_gitHash, type, session.sim_->store().size(), session.sim_->kernel().name, dt,
               contact.collisionTime, profile.numerics.stepsPerCollision, session.transientEnd_, session.measureEnd_);
    std::fflush(stdout);
    return session;
}

double RunSession::wallShearStress() const {
    if (!sim_->walls()) return std::numeric_limits<double>::quiet_NaN();
    const WallPair& w = *sim_->walls();
    return (w.bottom.contactFx - w.top.contactFx) / (2 * sim_->box().lx);
}

double RunSession::wallNormalStress() const {
    if (!sim_->walls()) return std::numeric_limits<double>::quiet_NaN();
    const WallPair& w = *sim_->walls();
    return (w.top.contactFz - w.bottom.contactFz) / (2 * sim_->box().lx);
}

double RunSession::zOrigin() const {
    if (sim_->walls()) return 0.5 * (sim_->walls()->bottom.z + sim_->walls()->top.z);
    return 0.5 * sim_->box().lz;
}

std::string RunSession::thermoRow() const {
    const Simulation& sim = *sim_;
    const double n = static_cast<double>(sim.store().size());
    const StressTensor s = sim.stress();
    const double gap = sim.walls() ? sim.walls()->gap() : std::numeric_limits<double>::quiet_NaN();
    const double phi = sim.walls() ? std::numeric_limits<double>::quiet_NaN() : packingFraction(sim.store(), sim.box());
    return fmt::format("{},{:.10g},{:.8g},{:.8g},{:.8g},{:.8g},{},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n",
                       sim.steps(), sim.time(), kineticEnergy(sim.store()) / n,
                       elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact()) / n,
                       sim.walls() ? wallNormalStress() : -s.zz, phi, sim.forces().contacts,
                       sim.neighborList().rebuildCount(), wallNormalStress(), wallShearStress(), gap,
                       shearCell_ ? controller_.bulkPressure() : std::numeric_limits<double>::quiet_NaN(),
                       shearCell_ ? bands_.lineForce : std::numeric_limits<double>::quiet_NaN(),
                       sim.box().periodicZ ? sim.box().lz : std::numeric_limits<double>::quiet_NaN(), s.xz);
}

void RunSession::afterStep() {
    Simulation& sim = *sim_;
    const std::uint64_t step = sim.steps();
    if (shearCell_) {
        if (step <= transientEnd_) controller_.update(wallShearStress(), sim.dt(), bands_);
        if (step == transientEnd_) controller_.freeze();
        sim.setBodyForces(bands_);
    }
    if (step > transientEnd_ && step <= measureEnd_ &&
        (step - transientEnd_) % static_cast<std::uint64_t>(profile_.measure.sampleInterval) == 0)
        sample();
    if (step % static_cast<std::uint64_t>(profile_.output.thermoInterval) == 0) timeseries_ += thermoRow();
    if (profile_.output.snapshotInterval > 0 && step % static_cast<std::uint64_t>(profile_.output.snapshotInterval) == 0) {
        const auto snapshots = dir_ / "snapshots";
        writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.vtp", step)).string(),
                            formatVtp(sim.store(), sim.time()));
        writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.xyz", step)).string(),
                            formatExtendedXyz(sim.store(), sim.box(), sim.time()));
    }
    if (profile_.output.checkpointInterval > 0 && step % static_cast<std::uint64_t>(profile_.output.checkpointInterval) == 0)
        writeCheckpoint();
}

void RunSession::sample() {
    const Simulation& sim = *sim_;
    if (!profiles_) {
        // the slab grid is laid at the first sample, around the current cell
        // walls: the gap and a margin; periodic z: whole slabs tiling the period exactly
        const double halfHeight = sim.walls() ? 0.5 * sim.walls()->gap() + 1.0 : 0.5 * sim.box().lz;
        const auto count = static_cast<std::size_t>(
            sim.walls() ? std::ceil(2 * halfHeight / profile_.measure.slabWidth)
                        : std::max(1.0, std::round(2 * halfHeight / profile_.measure.slabWidth)));
        const double width = sim.walls() ? profile_.measure.slabWidth : 2 * halfHeight / static_cast<double>(count);
        const std::uint64_t totalSamples =
            (measureEnd_ - transientEnd_) / static_cast<std::uint64_t>(profile_.measure.sampleInterval);
        const auto blocks = static_cast<std::size_t>(profile_.measure.blocks);
        const std::size_t perBlock = std::max<std::size_t>(1, totalSamples / blocks);
        profiles_.emplace(-0.5 * width * static_cast<double>(count), width, count, sim.box().lx, blocks, perBlock);
    }
    std::vector<ContactSample> contacts;
    std::vector<BodyForceSample> bodies;
    sampleContacts(sim, contacts);
    sampleBodyForces(sim, bodies);
    profiles_->addSample(sim.store(), zOrigin(), sim.box().periodicZ ? sim.box().lz : 0.0, contacts, bodies);
    if (sim.walls()) {
        sampledWallNormal_.push_back(wallNormalStress());
        sampledWallShear_.push_back(wallShearStress());
        sampledGap_.push_back(sim.walls()->gap());
    }
    const StressTensor s = sim.stress();
    sampledPressure_.push_back(-s.zz);
    sampledShear_.push_back(s.xz);
    sampledPacking_.push_back(packingFraction(sim.store(), sim.box()));
}

int RunSession::run(std::uint64_t stopAfterStep) {
    g_stopSignal = 0;
    auto previousInt = std::signal(SIGINT, onStopSignal);
    auto previousTerm = std::signal(SIGTERM, onStopSignal);
    Simulation& sim = *sim_;
    const double servoRate = profile_.leesEdwards.heightServoRate;
    const double targetPressure = profile_.scene.pressure;
    std::string status = "completed";
    int code = 0;
    const auto begin = std::chrono::steady_clock::now();
    const std::uint64_t firstStep = sim.steps();
    if (!preparationFailure_.empty()) {
        status = "stopped: " + preparationFailure_ + " (during preparation)";
        fmt::print(stderr, "dem2d: {}\n", status);
        code = 3;
    } else {
        ProgressMeter meter("run", measureEnd_, sim.dt(), !quiet_);
        if (leesEdwards_) meter.setStrainRate(sim.shearRate());
        if (shearCell_ && sim.walls())
            meter.setStrainRate(std::abs(sim.walls()->top.vx - sim.walls()->bottom.vx) / sim.walls()->gap());
        try {
            while (sim.steps() < measureEnd_) {
                if (leesEdwards_) {
                    // height servo on sigma_zz: expand when over-pressed
                    const double mismatch = -sim.stress().zz / targetPressure - 1;
                    sim.deformAffinely(1.0, 1.0 + servoRate * std::tanh(mismatch) * sim.dt());
                }
                sim.step();
                afterStep();
                meter.update(sim.steps());
                if (g_stopSignal != 0 || (stopAfterStep > 0 && sim.steps() >= stopAfterStep)) break;
            }
        } catch (const InstabilityError& e) {
            status = std::string("stopped: ") + e.what();
            fmt::print(stderr, "dem2d: {}\n", e.what());
            code = 3;
        }
    }
    stepsThisSession_ = sim.steps() - firstStep;
    sessionSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    wallSeconds_ += sessionSeconds_;
    const bool interrupted = code == 0 && sim.steps() < measureEnd_;
    
    if (interrupted) {
        const int signal = g_stopSignal;
        status = signal != 0 ? fmt::format("interrupted by signal {} at step {}", signal, sim.steps())
                             : fmt::format("paused at step {}", sim.steps());
        code = signal != 0 ? 128 + signal : 0;
        writeCheckpoint();
        fmt::print(stderr, "dem2d: {}; checkpoint written: continue with `dem2d resume {}`\n", status, dir_.string());
    } else if (code == 0 && profile_.output.checkpointInterval > 0) {
        writeCheckpoint();
    }
    std::signal(SIGINT, previousInt);
    std::signal(SIGTERM, previousTerm);
    writeOutputs(status);
    return code;
}

void RunSession::writeOutputs(const std::string& status) const {
    const Simulation& sim = *sim_;
    const bool crashed = status.starts_with("stopped");
    const std::string stem = crashed ? "crash" : "final";
    writeConfiguration((dir_ / (stem + ".config")).string(), sim.store(), sim.box(),
                       sim.neighborList().history(sim.store()));
    writeFileAtomically((dir_ / (stem + ".vtp")).string(), formatVtp(sim.store(), sim.time()));
    writeFileAtomically((dir_ / (stem + ".xyz")).string(), formatExtendedXyz(sim.store(), sim.box(), sim.time()));
    if (profile_.output.lammpsData) writeLammpsData((dir_ / (stem + ".data")).string(), sim.store(), sim.box());
    writeFileAtomically((dir_ / "timeseries.csv").string(), timeseries_);

    if (profiles_ && profiles_->completedBlocks() >= 2) {
        const auto columns = profiles_->columns(profile_.shearCell.muC, grainDensity(profile_));
        std::string csv = "# dem2d profiles: slab means with standard errors over " +
                          std::to_string(profiles_->completedBlocks()) +
                          " blocks; z from the cell middle; stresses Cauchy (tension positive), P = -sigma_zz, "
                          "tau = sigma_xz; column units after the last underscore (Pw = P_w, d, t0); "
                          "I, mu, Y reduced\nz_d";
        for (const auto& c : columns) csv += "," + c.name + "," + c.name + "_err";
        csv += "\n";
        for (std::size_t k = 0; k < profiles_->slabCount(); ++k) {
            csv += fmt::format("{:.6g}", profiles_->slabCentre(k));
            for (const auto& c : columns) csv += fmt::format(",{:.8g},{:.8g}", c.mean[k], c.error[k]);
            csv += "\n";
        }
        writeFileAtomically((dir_ / "profiles.csv").string(), csv);
    }
    writeFileAtomically((dir_ / "summary.toml").string(), summary(status));

    const double particleSteps = static_cast<double>(sim.store().size()) * static_cast<double>(stepsThisSession_);
    fmt::print("{}: step {} (t = {:.4g} t0), {:.2f} s this session ({:.1f} ns/particle-step); outputs in {}\n",
               status, sim.steps(), sim.time(), sessionSeconds_,
               particleSteps > 0 ? sessionSeconds_ * 1e9 / particleSteps : 0.0, dir_.string());

    if (profile_.output.plots && profiles_ && profiles_->completedBlocks() >= 2) {
        const std::string command = fmt::format("/usr/bin/python3 {}/scripts/plot_profiles.py '{}' > /dev/null 2>&1",
                                                DEM2D_SOURCE_DIR, dir_.string());
        if (std::system(command.c_str()) != 0)
            fmt::print(stderr, "dem2d: warning: plotting failed (needs /usr/bin/python3 with matplotlib): {}\n", command);
    }
}

std::string RunSession::summary(const std::string& status) const {
    const Simulation& sim = *sim_;
    const double particleSteps = static_cast<double>(sim.store().size()) * static_cast<double>(stepsThisSession_);
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown");
    std::string out = fmt::format(
        "# dem2d run summary: reduced units (d, m, P_w, t0); errors are standard errors over blocks\n"
        "version = \"{}\"\ngit = \"{}\"\nhost = \"{}\"\nprofile = \"{}\"\nscene = \"{}\"\nseed = {}\n"
        "status = \"{}\"\nkernel = \"{}\"\ngrains = {}\nsteps = {}\ntime_t0 = {}\ndt_t0 = {}\n"
        "wall_time_s = {:.3f}\nns_per_particle_step = {:.2f}\n",
        c_version, c_gitHash, host, profile_.source, profile_.scene.type, profile_.numerics.seed, status,
        sim.kernel().name, sim.store().size(), sim.steps(), sim.time(), sim.dt(), wallSeconds_,
        particleSteps > 0 ? sessionSeconds_ * 1e9 / particleSteps : 0.0);
    const auto blocks = static_cast<std::size_t>(profile_.measure.blocks);
    auto line = [&](const char* name, const MeanError& m) {
        out += fmt::format("{} = {:.6g}\n{}_err = {:.3g}\n", name, m.mean, name, m.error);
    };
    if (!sim.walls()) {
        line("pressure_box_Pw", blockAverage(sampledPressure_, blocks));
        line("shear_stress_box_Pw", blockAverage(sampledShear_, blocks));
    }
    if (!sim.walls()) line("packing_fraction", blockAverage(sampledPacking_, blocks));
    if (leesEdwards_) {
        const MeanError p = blockAverage(sampledPressure_, blocks);
        std::vector<double> mu(sampledShear_.size());
        for (std::size_t k = 0; k < mu.size(); ++k) mu[k] = sampledShear_[k] / sampledPressure_[k];
        line("mu", blockAverage(mu, blocks));
        out += fmt::format("shear_rate_per_t0 = {:.6g}\ninertial_number = {:.6g}\nstrain_measured = {:.6g}\n",
                           sim.shearRate(), sim.shearRate() / std::sqrt(p.mean / grainDensity(profile_)),
                           sim.shearRate() * profile_.measure.duration);
    }
    // steady state: the shear stress of the first and second half of the measurement agree within 3 sigma
    const std::vector<double>& shearSeries = shearCell_ ? sampledWallShear_ : sampledShear_;
    if (shearSeries.size() >= 2 * blocks) {
        const std::size_t half = shearSeries.size() / 2;
        const std::size_t halfBlocks = std::max<std::size_t>(2, blocks / 2);
        const auto middle = shearSeries.begin() + static_cast<std::ptrdiff_t>(half);
        const MeanError first = blockAverage(std::vector<double>(shearSeries.begin(), middle), halfBlocks);
        const MeanError second = blockAverage(std::vector<double>(middle, shearSeries.end()), halfBlocks);
        const bool steady = std::abs(first.mean - second.mean) < 3 * std::hypot(first.error, second.error);
        out += fmt::format("steady_state = {}\nshear_stress_first_half_Pw = {:.6g}\nshear_stress_second_half_Pw = {:.6g}\n",
                           steady ? "true" : "false", first.mean, second.mean);
    }
    if (shearCell_) {
        const ShearCellSettings& cell = profile_.shearCell;
        line("wall_normal_stress_Pw", blockAverage(sampledWallNormal_, blocks));
        const MeanError tau = blockAverage(sampledWallShear_, blocks);
        line("wall_shear_stress_Pw", tau);
        line("gap_d", blockAverage(sampledGap_, blocks));
        out += fmt::format("bulk_pressure_setpoint_Pw = {:.6g}\nline_force_Pw_d = {:.6g}\nyield_bulk_target = {}\n"
                           "yield_band_target = {}\nmu_c = {}\n",
                           controller_.bulkPressure(), bands_.lineForce, cell.yieldBulk,
                           cell.hasBand() ? cell.yieldBand : 0.0, cell.muC);
        if (profiles_ && profiles_->completedBlocks() >= 2) {
            const auto columns = profiles_->columns(cell.muC, grainDensity(profile_));
            auto column = [&](const std::string& name) -> const ProfileColumn& {
                for (const auto& c : columns)
                    if (c.name == name) return c;
                throw std::logic_error("no profile column " + name);
            };
            std::vector<double> z(profiles_->slabCount());
            for (std::size_t k = 0; k < z.size(); ++k) z[k] = profiles_->slabCentre(k);
            const ProfileColumn& P = column("P_Pw");
            const ProfileColumn& Y = column("Y");
            const ProfileColumn& ux = column("ux_d_per_t0");
            const ProfileColumn& gd = column("gammadot_per_t0");
            // measured Y in the bulk (outside the band, 1 d inside the bulk edges) and in the band
            const double bulkEdge = cell.hB + cell.hM - 1.0, bandEdge = cell.hM + cell.lineWidth;
            double yb = 0, yb2 = 0, ym = 0, ym2 = 0, nb = 0, nm = 0;
            for (std::size_t k = 0; k < z.size(); ++k) {
                const double a = std::abs(z[k]);
                if (!std::isfinite(Y.mean[k])) continue;
                if (a < bulkEdge && a > bandEdge) yb += Y.mean[k], yb2 += Y.error[k] * Y.error[k], ++nb;
                if (cell.hasBand() && a < cell.hM - 0.5 * cell.lineWidth) ym += Y.mean[k], ym2 += Y.error[k] * Y.error[k], ++nm;
            }
            if (nb > 0) out += fmt::format("yield_bulk_measured = {:.6g}\nyield_bulk_measured_err = {:.3g}\n", yb / nb, std::sqrt(yb2) / nb);
            if (nm > 0) out += fmt::format("yield_band_measured = {:.6g}\nyield_band_measured_err = {:.3g}\n", ym / nm, std::sqrt(ym2) / nm);
            double pb = 0, npb = 0;
            for (std::size_t k = 0; k < z.size(); ++k)
                if (std::abs(z[k]) < bulkEdge && std::abs(z[k]) > bandEdge && std::isfinite(P.mean[k])) pb += P.mean[k], ++npb;
            if (npb > 0) out += fmt::format("bulk_pressure_measured_Pw = {:.6g}\n", pb / npb);
            if (!cell.hasBand()) {
                const SinhProfileFit fit = fitSinhProfile(z, ux.mean, ux.error, -bulkEdge, bulkEdge);
                if (fit.converged)
                    out += fmt::format("ell_d = {:.6g}\nell_d_err = {:.3g}\nell_fit_chi2_per_dof = {:.3g}\n"
                                       "ell_fit_window_d = {:.4g}\n",
                                       fit.ell, fit.ellError, fit.chi2PerDof, bulkEdge);
                else
                    out += fmt::format("ell_fit = \"failed: {}\"\n", fit.message);
            }
            // gammadot_b: where Y crosses 1 coming from each wall; gammadot_m at the middle
            const double top = z.back(), bottom = z.front();
            const double gbTop = valueWhereCrossing(z, gd.mean, Y.mean, 1.0, top - 1.0, 0.0);
            const double gbBottom = valueWhereCrossing(z, gd.mean, Y.mean, 1.0, bottom + 1.0, 0.0);
            out += fmt::format("gammadot_b_top_per_t0 = {:.6g}\ngammadot_b_bottom_per_t0 = {:.6g}\n"
                               "gammadot_m_per_t0 = {:.6g}\n",
                               gbTop, gbBottom, valueAt(z, gd.mean, 0.0));
        }
    }
    return out;
}

// ---- checkpoints -------------------------------------------------------------------------

void RunSession::writeCheckpoint() const {
    const Simulation& sim = *sim_;
    PayloadWriter w;
    w.putString(profile_.resolvedToml);
    w.put<std::uint64_t>(sim.steps());
    const PeriodicBox& b = sim.box();
    for (double v : {b.lx, b.lz, b.shearOffset, b.shearVelocity, b.shearDisplacement}) w.put(v);
    w.put<std::uint8_t>(b.periodicZ ? 1 : 0);
    writeStore(w, sim.store());
    const NeighborList::State list = sim.neighborList().state();
    w.putArray(list.pairs.i);
    w.putArray(list.pairs.j);
    w.putArray(list.pairs.xi);
    w.putArray(list.pairs.colourStart);
    w.putArray(list.pairs.blockSegmentStart);
    w.putArray(list.pairs.phaseBlockStart);
    w.putArray(list.x0);
    w.putArray(list.z0);
    w.put(list.cutoff);
    w.put(list.offset0);
    w.put<std::uint64_t>(list.rebuildCount);
    w.put(sim.forces());
    w.put<std::uint8_t>(sim.walls() ? 1 : 0);
    if (sim.walls()) {
        writeWall(w, sim.walls()->bottom);
        writeWall(w, sim.walls()->top);
    }
    w.put(bands_);
    w.put(controller_);
    w.put<std::uint64_t>(transientEnd_);
    w.put<std::uint64_t>(measureEnd_);
    w.putString(timeseries_);
    for (const auto* v : {&sampledWallNormal_, &sampledWallShear_, &sampledGap_, &sampledPressure_, &sampledShear_,
                          &sampledPacking_})
        w.putArray(*v);
    w.put<std::uint8_t>(profiles_ ? 1 : 0);
    if (profiles_) {
        const SlabProfiles& p = *profiles_;
        w.put(p.slabCentre(0) - 0.5 * p.slabWidth());
        w.put(p.slabWidth());
        w.put<std::uint64_t>(p.slabCount());
        w.putArray(p.rawSums());
        w.putArray(p.rawBlocks());
        w.put<std::uint64_t>(p.rawSamplesInBlock());
        w.put<std::uint64_t>(p.completedBlocks());
    }
    w.put(wallSeconds_);
    writeCheckpointFile((dir_ / "checkpoint.dem2d").string(), w);
}

RunSession RunSession::resume(const std::filesystem::path& directory, bool quiet) {
    RunSession session;
    session.dir_ = directory;
    session.quiet_ = quiet;
    session.loadCheckpoint();
    return session;
}

void RunSession::loadCheckpoint() {
    PayloadReader r = readCheckpointFile((dir_ / "checkpoint.dem2d").string());
    const std::string resolved = r.getString();
    profile_ = loadProfileFromString(resolved, (dir_ / "checkpoint.dem2d").string());
    const auto steps = r.get<std::uint64_t>();
    PeriodicBox box;
    for (double* v : {&box.lx, &box.lz, &box.shearOffset, &box.shearVelocity, &box.shearDisplacement}) *v = r.get<double>();
    box.periodicZ = r.get<std::uint8_t>() != 0;
    ParticleStore store = readStore(r);
    NeighborList::State list;
    r.getArray(list.pairs.i);
    r.getArray(list.pairs.j);
    r.getArray(list.pairs.xi);
    r.getArray(list.pairs.colourStart);
    r.getArray(list.pairs.blockSegmentStart);
    r.getArray(list.pairs.phaseBlockStart);
    r.getArray(list.x0);
    r.getArray(list.z0);
    list.cutoff = r.get<double>();
    list.offset0 = r.get<double>();
    list.rebuildCount = r.get<std::uint64_t>();
    const auto diagnostics = r.get<ForceDiagnostics>();

    Simulation::SavedState saved;
    saved.list = std::move(list);
    saved.diagnostics = diagnostics;
    saved.steps = steps;
    if (r.get<std::uint8_t>() != 0) {
        WallPair walls;
        walls.bottom = readWall(r);
        walls.top = readWall(r);
        saved.walls = walls;
    }
    const ContactParams contact = deriveContactParams(profile_.contact, profile_.scene.grainMass);
    sim_ = std::make_unique<Simulation>(
        Simulation::restored(std::move(store), box, contact, stepSettingsOf(profile_, contact), std::move(saved)));
    shearCell_ = profile_.scene.type == "shear_cell";
    leesEdwards_ = profile_.scene.type == "lees_edwards";
    bands_ = r.get<BodyForceBands>();
    controller_ = r.get<YieldController>();
    if (shearCell_) sim_->setBodyForces(bands_);
    transientEnd_ = r.get<std::uint64_t>();
    measureEnd_ = r.get<std::uint64_t>();
    timeseries_ = r.getString();
    for (auto* v : {&sampledWallNormal_, &sampledWallShear_, &sampledGap_, &sampledPressure_, &sampledShear_,
                    &sampledPacking_})
        r.getArray(*v);
    if (r.get<std::uint8_t>() != 0) {
        const double zMin = r.get<double>(), width = r.get<double>();
        const auto count = r.get<std::uint64_t>();
        const std::uint64_t totalSamples =
            (measureEnd_ - transientEnd_) / static_cast<std::uint64_t>(profile_.measure.sampleInterval);
        const auto blocks = static_cast<std::size_t>(profile_.measure.blocks);
        profiles_.emplace(zMin, width, count, sim_->box().lx, blocks, std::max<std::size_t>(1, totalSamples / blocks));
        r.getArray(profiles_->rawSums());
        r.getArray(profiles_->rawBlocks());
        profiles_->rawSamplesInBlock() = r.get<std::uint64_t>();
        profiles_->rawBlocksDone() = r.get<std::uint64_t>();
    }
    wallSeconds_ = r.get<double>();
    if (!r.atEnd()) throw CheckpointError("checkpoint has trailing data");
    fmt::print("dem2d {} ({}): resuming {} at step {} of {}\n", c_version, c_gitHash, dir_.string(), sim_->steps(),
               measureEnd_);
}

}  // namespace dem2d
