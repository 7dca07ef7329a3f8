// Fuzz target: the TOML run-profile loader (merge, types, ranges, rules, warnings).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readProfile)
