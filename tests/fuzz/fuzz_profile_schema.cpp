// Fuzz target: the profile loader against the schema's promise (declared ranges enforced, accepted
// values kept exactly), with keys and values drawn from the schema.
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(readProfileBySchema)
