// Fuzz target: the CSV table reader of dem2d analyze (profiles.csv and other tables).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readTable)
