// The small profiles the tests run, in one place: each named for what it is and which tests use it.
// A test that needs a variant passes overrides ("section.key=value") rather than a copy.
#pragma once

namespace dem2d::test::profiles {

// a 64-grain periodic packing, guards checked every step (extremes)
inline constexpr const char* packing64 = R"(
[scene]
grains = 64
lx = 12.0
lz = 12.0
[preparation]
max_time = 15.0
max_strain_rate = 0.1
[measure]
transient = 0.0
duration = 3.0
[guards]
check_interval = 1
)";

// a micro-rheometer run threaded on the thread team at any size (determinism matrix)
inline constexpr const char* threadedMicrorheometer = R"(
[scene]
type = "microrheometer"
[shear_cell]
lx = 12.0
layer_thickness = 3.0
h_b = 4.0
h_m = 1.5
line_width = 1.0
yield_band = 0.4
controller_time = 2.0
[numerics]
kernel = "simd"
parallel_min_grains = 0
[measure]
transient = 3.0
duration = 3.0
sample_interval = 10
blocks = 4
[output]
plots = false
checkpoint_interval = 0
)";

// a 150-grain Lees-Edwards cell threaded at any size (determinism matrix)
inline constexpr const char* threadedShearBox = R"(
[scene]
type = "lees_edwards"
grains = 150
lx = 16.0
lz = 16.0
[numerics]
kernel = "simd"
parallel_min_grains = 0
[preparation]
max_time = 4.0
max_strain_rate = 0.1
[measure]
transient = 1.0
duration = 2.0
sample_interval = 10
blocks = 4
[output]
plots = false
checkpoint_interval = 0
)";

// a small micro-rheometer with frequent thermo rows (bitwise restarts)
inline constexpr const char* restartMicrorheometer = R"(
[scene]
type = "microrheometer"
[shear_cell]
lx = 10.0
layer_thickness = 2.0
h_b = 3.0
h_m = 1.5
line_width = 1.0
yield_band = 0.3
controller_time = 2.0
[measure]
transient = 4.0
duration = 4.0
sample_interval = 10
blocks = 4
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 100
)";

// a 60-grain Lees-Edwards cell at I = 0.2 (bitwise restarts)
inline constexpr const char* restartShearBox = R"(
[scene]
type = "lees_edwards"
grains = 60
lx = 10.0
lz = 12.0
[preparation]
max_time = 4.0
max_strain_rate = 0.1
[lees_edwards]
inertial_number = 0.2
[measure]
transient = 2.0
duration = 2.0
sample_interval = 10
blocks = 4
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 100
)";

// a 150-grain periodic packing relaxed at P = 1 (the servo test starts from it)
inline constexpr const char* packing150 = R"(
[scene]
type = "periodic_packing"
grains = 150
lx = 16.0
lz = 16.0
[preparation]
max_time = 20.0
max_strain_rate = 0.1
[measure]
transient = 0.0
duration = 1.0
[output]
plots = false
checkpoint_interval = 0
)";

// the default Lees-Edwards cell at I = 0.05, 60 t0 measured (height servo)
inline constexpr const char* servoShearBox = R"(
[scene]
type = "lees_edwards"
[lees_edwards]
inertial_number = 0.05
[measure]
transient = 20.0
duration = 60.0
sample_interval = 20
blocks = 10
[output]
plots = false
checkpoint_interval = 0
)";

// a 206-grain micro-rheometer at Y_b = 0.8, Y_m = -0.3 (yield controller)
inline constexpr const char* controllerMicrorheometer = R"(
[scene]
type = "microrheometer"
[shear_cell]
lx = 12.0
layer_thickness = 2.5
h_b = 3.0
h_m = 2.0
line_width = 1.0
yield_bulk = 0.8
yield_band = -0.3
controller_time = 4.0
[measure]
transient = 60.0
duration = 60.0
sample_interval = 20
blocks = 10
slab_width = 0.5
[output]
plots = false
checkpoint_interval = 0
)";

// a small shear cell without band, slabs of 1 d (shear-cell physics)
inline constexpr const char* smallShearCell = R"(
[scene]
type = "shear_cell"
[shear_cell]
lx = 12.0
layer_thickness = 3.0
h_b = 5.0
h_m = 0.0
controller_time = 5.0
[measure]
transient = 30.0
duration = 30.0
sample_interval = 20
slab_width = 1.0
blocks = 10
[output]
plots = false
checkpoint_interval = 0
lammps_data = false
)";

// a 120-grain periodic packing (starting states)
inline constexpr const char* startPacking = R"(
[scene]
type = "periodic_packing"
grains = 120
lx = 14.0
lz = 14.0
[preparation]
max_time = 20.0
max_strain_rate = 0.1
[measure]
transient = 1.0
duration = 20.0
sample_interval = 20
blocks = 10
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 1000
)";

// a 150-grain Lees-Edwards cell at I = 0.1 (starting states)
inline constexpr const char* startShearBox = R"(
[scene]
type = "lees_edwards"
grains = 150
lx = 16.0
lz = 16.0
[preparation]
max_time = 20.0
max_strain_rate = 0.1
[lees_edwards]
inertial_number = 0.1
[measure]
transient = 5.0
duration = 40.0
sample_interval = 20
blocks = 10
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 1000
)";

// a small shear cell (starting states)
inline constexpr const char* startShearCell = R"(
[scene]
type = "shear_cell"
[shear_cell]
lx = 10.0
layer_thickness = 2.0
h_b = 3.0
controller_time = 2.0
[measure]
transient = 6.0
duration = 40.0
sample_interval = 20
blocks = 10
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 1000
)";

// a small micro-rheometer (starting states)
inline constexpr const char* startMicrorheometer = R"(
[scene]
type = "microrheometer"
[shear_cell]
lx = 10.0
layer_thickness = 2.0
h_b = 1.5
h_m = 1.5
line_width = 1.0
yield_band = 0.3
controller_time = 2.0
[measure]
transient = 6.0
duration = 40.0
sample_interval = 20
blocks = 10
[output]
plots = false
checkpoint_interval = 0
thermo_interval = 1000
)";

// a 120-grain Lees-Edwards cell on the SIMD kernel (dem2d verify)
inline constexpr const char* verifyShearBox = R"(
[scene]
type = "lees_edwards"
grains = 120
lx = 14.0
lz = 14.0
[preparation]
max_time = 10.0
max_strain_rate = 0.2
[lees_edwards]
inertial_number = 0.05
[numerics]
kernel = "simd"
[output]
plots = false
)";

// a small shear cell without band (SIMD against reference, whole trajectory)
inline constexpr const char* variantShearCell = R"(
[scene]
type = "shear_cell"
[shear_cell]
lx = 12.0
layer_thickness = 3.0
h_b = 4.0
controller_time = 2.0
[measure]
transient = 5.0
duration = 5.0
sample_interval = 20
blocks = 4
[output]
plots = false
checkpoint_interval = 0
)";

// a 120-grain periodic packing with 4 d slabs in 5 blocks (time-resolved profiles)
inline constexpr const char* timeResolvedPacking = R"(
[scene]
type = "periodic_packing"
grains = 120
lx = 16.0
lz = 16.0
[preparation]
max_time = 10.0
max_strain_rate = 0.2
[measure]
transient = 0.0
duration = 4.0
sample_interval = 20
blocks = 5
slab_width = 4.0
[output]
plots = false
checkpoint_interval = 0
)";

}  // namespace dem2d::test::profiles
