// Fuzz target: the campaign loader (groups, axes, seeds, chains, overrides, every point's profile).
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readCampaign)
