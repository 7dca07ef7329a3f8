// The dem2d configuration file: box (with its Lees-Edwards image offset), every grain, the live
// contacts and the scene's carried state, in text that round-trips exactly.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"

namespace dem2d {

// What a scene carries from one run to the next beyond the grains (e.g. the shear cell's
// averaged wall shear stress), by name; values reduced.
using SceneState = std::map<std::string, double>;

struct Configuration {
    PeriodicBox box;                      // lengths, image offset and the imposed shear velocity
    ParticleStore store;                  // grains in stable-id order
    std::vector<ContactRecord> contacts;  // tangential springs of live contacts
    SceneState sceneState;
};

// Format "dem2d-configuration 2": text with shortest round-trip decimal numbers, reading it
// back gives the same bits. Version 1 files (no image offset, no scene state) are still read.
std::string formatConfiguration(const ParticleStore& store, const PeriodicBox& box,
                                const std::vector<ContactRecord>& contacts, const SceneState& sceneState = {});
void writeConfiguration(const std::string& path, const ParticleStore& store, const PeriodicBox& box,
                        const std::vector<ContactRecord>& contacts, const SceneState& sceneState = {});

// Throws std::runtime_error with the path and line on malformed input.
Configuration readConfiguration(const std::string& path);
Configuration parseConfiguration(const std::string& text, const std::string& sourceName);

}  // namespace dem2d
