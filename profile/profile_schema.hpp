// The run profile's schema: every key a profile may set, declared once (section, key, default, valid
// range, unit, one-line doc) as a visit over the RunProfile member it fills. The loader reads and
// range-checks through it, `dem2d profile --keys` prints it, profiles/defaults.toml is generated
// from it (and a test holds the committed file to it), the profile fuzz target draws its keys and
// values from it.
//
// A visitor has  section(name)  and  operator()(member, default, FieldSpec). Units are those of
// PHYSICS.md: d, m, P_w, t0 = sqrt(m / P_w), t_c (the binary contact time); "1" is dimensionless;
// "" is a name, a path or a switch.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "field_range.hpp"
#include "scenes/run_profile.hpp"
#include "scenes/scene_types.hpp"

namespace dem2d {

struct FieldSpec {
    std::string_view key;
    std::string_view range;  // interval for a number; "" for a text or a switch
    std::string_view unit;
    std::string_view doc;
};

// The names of an enumerated setting, in the order of its values.
constexpr std::array<std::string_view, 2> enumNames(ShearDrive) { return {"velocity", "stress"}; }
constexpr std::array<std::string_view, 2> enumNames(ContactLaw) { return {"hooke", "hertz"}; }
constexpr std::array<std::string_view, 2> enumNames(LeesEdwardsControl) { return {"pressure", "volume"}; }

template <class V>
void visitSceneKeys(V& v, PackingSceneSettings& s) {
    v.section("scene");
    v(s.type, "periodic_packing", {"type", "", "", sceneTypeDoc()});
    v(s.grains, 2000, {"grains", "[1, inf)", "1", "number of free grains (periodic_packing, lees_edwards; a shear cell derives it)"});
    v(s.lx, 60.0, {"lx", "(0, inf)", "d", "box period along x (periodic_packing, lees_edwards)"});
    v(s.lz, 60.0, {"lz", "(0, inf)", "d", "box period along z, the initial height for lees_edwards"});
    v(s.diameterMin, 0.8, {"diameter_min", "(0, inf)", "d", "grain diameters are uniform in [diameter_min, diameter_max]"});
    v(s.diameterMax, 1.2, {"diameter_max", "(0, inf)", "d", "and at least diameter_min"});
    v(s.grainMass, 1.0, {"grain_mass", "(0, inf)", "m", "every grain has this mass, whatever its diameter"});
    v(s.pressure, 1.0, {"pressure", "(0, inf)", "P_w", "P_w: target pressure of compression, wall pressure, imposed normal stress"});
    v(s.initialConfiguration, "",
      {"initial_configuration", "", "",
       "a state to start from: dem2d .config, LAMMPS .data or a checkpoint .dem2d; each scene keeps and sets what "
       "the manual's \"Starting from a state\" (docs/howto/states.md) says; \"\" = generate from the seed"});
}

template <class V>
void visitPreparationKeys(V& v, PreparationSettings& s) {
    v.section("preparation");
    v(s.maxStrainRate, 0.02, {"max_strain_rate", "(0, inf)", "1/t0", "largest compression rate of the box"});
    v(s.pressureTolerance, 0.02, {"pressure_tolerance", "(0, 1)", "1", "relaxed when |P / pressure - 1| is below this ..."});
    v(s.kineticEnergyPerGrain, 1e-6, {"kinetic_energy_per_grain", "(0, inf)", "P_w d^2", "... and the kinetic energy per grain is below this"});
    v(s.maxTime, 500.0, {"max_time", "[0, inf)", "t0", "give up relaxing after this long; the run goes on with a warning"});
}

template <class V>
void visitContactKeys(V& v, ContactSettings& c) {
    v.section("contact");
    v(c.law, ContactLaw::Hooke, {"law", "", "", "hooke: F_n = kn delta - eta_n v_n; hertz: that times sqrt(R_eff delta), "
                                                "and F_t likewise (LAMMPS gran/hertz/history; docs/contact_laws.md)"});
    v(c.kn, 1e4, {"kn", "(0, inf)", "P_w (hertz: P_w d^-1/2)", "normal stiffness; the rigid limit needs kn > 1e3"});
    v(c.ktOverKn, 0.5, {"kt_over_kn", "[0, inf)", "1", "tangential / normal stiffness"});
    v(c.restitution, 0.9, {"restitution", "(0, 1]", "1", "binary-collision restitution coefficient e"});
    v(c.friction, 0.4, {"friction", "[0, inf)", "1", "Coulomb friction coefficient f (0: frictionless, no rotation)"});
    v(c.tangentialDampingRatio, 0.0, {"tangential_damping_ratio", "[0, inf)", "1", "eta_t / eta_n"});
}

template <class V>
void visitNumericsKeys(V& v, NumericsSettings& n) {
    v.section("numerics");
    v(n.stepsPerCollision, 50.0, {"n_c", "(0, inf)", "1", "time steps per binary collision: dt = t_c / n_c"});
    v(n.skin, 0.3, {"skin", "(0, inf)", "d", "Verlet-list skin"});
    v(n.kernel, "simd",
      {"kernel", "", "",
       "contact forces: simd (the fastest SIMD variant on this CPU, measured at start-up; its forces equal the "
       "reference's bit for bit), reference (the scalar oracle), or a variant name from `dem2d kernels`"});
    v(n.precision, "double",
      {"precision", "", "",
       "arithmetic of the SIMD contact law: double, mixed (geometry in double, forces in float) or float (all in "
       "float); the reference is double only. Accuracy cost: docs/history/performance.md"});
    v(n.seed, 1, {"seed", "[0, inf)", "1", "random seed: a profile and a seed determine a run"});
    v(n.parallelMinGrains, 8000,
      {"parallel_min_grains", "[0, inf)", "1",
       "with several OpenMP threads, systems smaller than this run sequentially (measured: the task graph costs more "
       "than it gains at 2000 grains)"});
}

template <class V>
void visitShearCellGeometryKeys(V& v, ShearCellSettings& s) {
    v(s.lx, 36.0, {"lx", "(0, inf)", "d", "cell period along x"});
    v(s.layerThickness, 5.0, {"layer_thickness", "(0, inf)", "d", "Delta: thickness of each boundary layer"});
    v(s.hB, 22.5, {"h_b", "(0, inf)", "d", "H_b: distance from a bulk boundary to the band edge; bulk height 2 (H_b + H_m)"});
    v(s.hM, 0.0, {"h_m", "[0, inf)", "d", "H_m: half width of the micro-rheometer band; > 0 for scene.type = \"microrheometer\""});
    v(s.lineWidth, 1.0, {"line_width", "(0, inf)", "d", "width of each line of grains that carries the band's x forces"});
    v(s.fillFraction, 0.8, {"fill_fraction", "(0.5, 0.9)", "1", "grains counted so that they fill the gap at this packing fraction"});
    v(s.insertFraction, 0.45, {"insert_fraction", "(0, 0.5]", "1", "packing fraction of the initial random insertion (the walls close in)"});
}

template <class V>
void visitShearCellDriveKeys(V& v, ShearCellSettings& s) {
    v(s.drive, ShearDrive::Velocity, {"drive", "", "", "velocity: walls at -V/2, +V/2; stress: imposed wall shear stress"});
    v(s.wallSpeed, 1.0, {"wall_speed", "[0, inf)", "d/t0", "V, velocity drive"});
    v(s.shearStress, 0.3, {"shear_stress", "(-inf, inf)", "P_w", "imposed wall shear stress, stress drive"});
    v(s.wallMass, 0.0, {"wall_mass", "[0, inf)", "m", "mass of each wall; 0 = the mass of its grains"});
    v(s.wallDamping, 0.0, {"wall_damping", "[0, inf)", "m/t0", "viscous damping of each wall's z motion"});
}

template <class V>
void visitShearCellYieldKeys(V& v, ShearCellSettings& s) {
    v(s.yieldBulk, 0.9, {"yield_bulk", "(0, inf)", "1", "target Y_b = tau / (mu_c P_b)"});
    v(s.yieldBand, 0.5, {"yield_band", "(-10, inf)", "1", "and below 10 yield_bulk: target Y_m in the band (only with h_m > 0); may be negative"});
    v(s.muC, 0.0,
      {"mu_c", "[0, inf)", "1",
       "mu(I -> 0), which defines Y (it sets P_b and tau_m); 0 = the committed calibration's for the contact settings "
       "(profiles/calibration/mu_c.toml; a cell whose settings it lacks is refused until this is set)"});
    v(s.controllerTime, 20.0,
      {"controller_time", "(0, inf)", "t0", "averaging time of the wall shear stress that sets P_b and the line force"});
    v(s.measurementControllerTime, 100.0,
      {"measurement_controller_time", "[0, inf)", "t0",
       "> 0: the controller keeps acting during the measurement with this averaging time, so that Y_b and Y_m stay on "
       "target while the wall shear stress drifts (the campaigns that used 100 held every set point within 0.008); 0: "
       "it freezes at the end of the transient and the body forces stay as they were"});
}

template <class V>
void visitShearCellKeys(V& v, ShearCellSettings& s) {
    v.section("shear_cell");
    visitShearCellGeometryKeys(v, s);
    visitShearCellDriveKeys(v, s);
    visitShearCellYieldKeys(v, s);
}

template <class V>
void visitLeesEdwardsKeys(V& v, LeesEdwardsSettings& s) {
    v.section("lees_edwards");
    v(s.inertialNumber, 0.1, {"inertial_number", "(0, inf)", "1", "imposed I = gammadot d / sqrt(P / rho); sets gammadot"});
    v(s.control, LeesEdwardsControl::Pressure,
      {"control", "", "",
       "pressure: the height servo holds sigma_zz = scene.pressure; volume: the height stays that of the starting "
       "state (fixed packing fraction; I and mu are measured, gammadot is still set by inertial_number and "
       "scene.pressure): the ensemble another code without a servo can run (tests/lammps_rheology.sh)"});
    v(s.servoResponse, 0.2,
      {"servo_response", "(0, inf)", "t_c",
       "the height servo reads sigma_zz at every step and corrects a pressure error in this many contact times "
       "(never less than 2 steps); docs/speed_accuracy.md"});
    v(s.servoMaxRate, 1.0,
      {"servo_max_rate", "(0, inf)", "1",
       "largest strain rate of the box height, in units of the imposed shear rate gammadot; summary.toml's "
       "height_servo_saturated_fraction says how often it bound"});
}

template <class V>
void visitMeasureLengthKeys(V& v, MeasureSettings& m) {
    v(m.transient, 50.0, {"transient", "[0, inf)", "t0", "time before averaging; controllers act, then freeze"});
    v(m.duration, 20.0, {"duration", "[0, inf)", "t0", "averaging time"});
    v(m.sampleInterval, 50, {"sample_interval", "[1, inf)", "1", "steps between profile samples"});
    v(m.slabWidth, 0.5, {"slab_width", "(0, inf)", "d", "thickness of the z-slabs of the profiles"});
    v(m.blocks, 10, {"blocks", "[2, inf)", "1", "block averages for the error bars"});
}

template <class V>
void visitMeasureAdaptiveKeys(V& v, MeasureSettings& m) {
    v(m.targetObservable, "",
      {"target_observable", "", "",
       "adaptive length: a per-sample observable of the scene (summary [blocking]); the run goes on after `duration`, "
       "block by block, until its blocking error is below target_relative_error of its mean, it is steady and "
       "min_strain is reached, or max_duration; \"\" = exactly `duration`"});
    v(m.targetRelativeError, 0.05, {"target_relative_error", "(0, 1]", "1", "the adaptive length's relative blocking error"});
    v(m.minStrain, 0.0, {"min_strain", "[0, inf)", "1", "strain the region that matters (box, bulk middle, band) must accumulate"});
    v(m.maxDuration, 0.0, {"max_duration", "[0, inf)", "t0", "longest averaging time of an adaptive run; must be >= duration"});
    v(m.setPointTolerance, 0.01,
      {"set_point_tolerance", "(0, inf)", "1",
       "a shear cell whose measured Y_b (or Y_m) ends further than this from its target is not steady (summary.toml's "
       "[settled] says which check failed)"});
}

template <class V>
void visitMeasureKeys(V& v, MeasureSettings& m) {
    v.section("measure");
    visitMeasureLengthKeys(v, m);
    visitMeasureAdaptiveKeys(v, m);
}

template <class V>
void visitGuardKeys(V& v, GuardLimits& g, std::int64_t& interval) {
    v.section("guards");
    v(g.maxOverlapFraction, 0.1, {"max_overlap_fraction", "(0, 1)", "1", "stop when an overlap exceeds this fraction of the pair's mean diameter"});
    v(g.maxKineticEnergyPerGrain, 1e3, {"max_kinetic_energy_per_grain", "(0, inf)", "P_w d^2", "stop when the kinetic energy per grain exceeds this"});
    v(interval, 50, {"check_interval", "[1, inf)", "1", "steps between guard checks (NaN/inf, overlap, kinetic energy)"});
}

template <class V>
void visitOutputKeys(V& v, OutputSettings& o) {
    v.section("output");
    v(o.directory, "runs/default", {"directory", "", "", "run directory (the command line's --out wins)"});
    v(o.thermoInterval, 1000, {"thermo_interval", "[1, inf)", "1", "steps between rows of timeseries.csv"});
    v(o.snapshotInterval, 0, {"snapshot_interval", "[0, inf)", "1", "steps between particle snapshots (VTK .vtp, extended XYZ); 0 = final only"});
    v(o.checkpointInterval, 200000,
      {"checkpoint_interval", "[0, inf)", "1", "steps between checkpoints; 0 = only on SIGINT/SIGTERM and at the end"});
    v(o.lammpsData, true, {"lammps_data", "", "", "also write the final state as a LAMMPS data file"});
    v(o.plots, true, {"plots", "", "", "PNG plots of the profiles (matplotlib through /usr/bin/python3)"});
}

template <class V>
void visitLimitKeys(V& v, LimitSettings& l) {
    v.section("limits");
    v(l.maxSteps, 1e10,
      {"max_steps", "[1, 1e15]", "1",
       "refuse a profile any of whose phases (preparation, transient, measurement) or all together take more steps"});
    v(l.maxMemoryGib, 0.0,
      {"max_memory_gib", "[0, inf)", "GiB",
       "refuse a profile whose estimated memory (grains, neighbour list, slab profiles, samples) exceeds this; 0 = 80 % "
       "of this machine's memory"});
    v(l.maxCoreHours, 1000.0,
      {"max_core_hours", "(0, inf)", "h",
       "refuse a profile whose cost estimate (grains x steps at a nominal 50 ns per particle-step) exceeds this"});
}

// Every key, section by section, in the order profiles/defaults.toml lists them.
template <class V>
void visitProfile(V& v, RunProfile& p) {
    visitSceneKeys(v, p.scene);
    visitPreparationKeys(v, p.preparation);
    visitContactKeys(v, p.contact);
    visitNumericsKeys(v, p.numerics);
    visitShearCellKeys(v, p.shearCell);
    visitLeesEdwardsKeys(v, p.leesEdwards);
    visitMeasureKeys(v, p.measure);
    visitGuardKeys(v, p.guards, p.guardInterval);
    visitOutputKeys(v, p.output);
    visitLimitKeys(v, p.limits);
}

// One key of the schema, as data.
struct ProfileField {
    using Value = std::variant<double, std::int64_t, std::string, bool>;
    std::string section, key;
    Value fallback;                    // the default
    std::optional<FieldRange> range;   // numbers only
    std::vector<std::string> choices;  // an enumerated text's names
    std::string unit, doc;

    std::string dotted() const { return section + "." + key; }
    std::string_view typeName() const;  // number, integer, text, boolean
    std::string defaultText() const;    // as TOML writes it
};

// Every key, in declaration order (built once; throws std::logic_error on a bad declaration).
const std::vector<ProfileField>& profileSchema();

// The key "section.key", or nullptr.
const ProfileField* findProfileField(std::string_view dotted);

// The defaults as a TOML table (section -> key -> value).
const toml::table& profileDefaults();

// The text of profiles/defaults.toml, generated from the schema (`dem2d profile --defaults`).
std::string defaultsToml();

// The schema as a table for people (`dem2d profile --keys`): key, type, default, range, unit, doc.
std::string schemaTable();
// The same as Markdown, a table per section (`dem2d profile --keys --markdown`: the manual's reference).
std::string schemaMarkdown();

// A resolved profile as TOML, in the schema's order, each number's line with its unit.
std::string formatResolvedProfile(const toml::table& resolved, std::string_view header);

}  // namespace dem2d
