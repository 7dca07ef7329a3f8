// Fuzz target: the resume path -- a checkpoint payload restored whole (profile, scene, simulation,
// measurements, all validated), then two steps.
#include "fuzz_readers.hpp"

DEM2D_FUZZ_TARGET(resumeCheckpointPayload)
