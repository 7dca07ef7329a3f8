// Fuzz target: the dem2d configuration reader (.config: box, grains, contact springs, extras).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readConfiguration)
