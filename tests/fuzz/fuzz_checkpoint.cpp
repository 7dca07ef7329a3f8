// Fuzz target: a checkpoint's payload (named fields, then grains, box and contacts).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readCheckpointPayload)
