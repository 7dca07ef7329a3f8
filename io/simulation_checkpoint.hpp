// The engine's exact state as named checkpoint fields: grain store (in its order), box, pair
// list with springs and reference positions, force diagnostics, walls and the step count.
#pragma once

#include "checkpoint_file.hpp"
#include "configuration_file.hpp"
#include "engine/simulation.hpp"

namespace dem2d {

void writeSimulationFields(FieldWriter& w, const Simulation& sim);

// Rebuilds the simulation exactly as saved: it continues bitwise as the original would have.
Simulation readSimulationFields(FieldReader& r, const ContactParams& contact, const StepSettings& settings);

// The saved grains, box and live contacts as a configuration (grains in id order), for starting
// a scene from a checkpoint.
Configuration readConfigurationFields(FieldReader& r);

}  // namespace dem2d
