// The dem2d configuration file: box, every grain and the live contacts, in text that round-trips exactly.
#pragma once

#include <string>
#include <vector>

#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"

namespace dem2d {

struct Configuration {
    PeriodicBox box;
    ParticleStore store;                 // grains in stable-id order
    std::vector<ContactRecord> contacts;  // tangential springs of live contacts
};

// Text with shortest round-trip decimal numbers: reading it back gives the same bits.
std::string formatConfiguration(const ParticleStore& store, const PeriodicBox& box,
                                const std::vector<ContactRecord>& contacts);
void writeConfiguration(const std::string& path, const ParticleStore& store, const PeriodicBox& box,
                        const std::vector<ContactRecord>& contacts);

// Throws std::runtime_error with the path and line on malformed input.
Configuration readConfiguration(const std::string& path);
Configuration parseConfiguration(const std::string& text, const std::string& sourceName);

}  // namespace dem2d
