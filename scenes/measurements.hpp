// What a run measures during its averaging window: per-sample observables by name (for block
// and blocking errors, and the adaptive stopping rule) and the slab profiles. The run session
// samples; scenes say which observables they have and summarise them.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/block_average.hpp"
#include "analysis/slab_profiles.hpp"
#include "sampled_observables.hpp"

namespace dem2d {

struct Measurements {
    // one value per sample, by name; the unit follows the last underscore (Pw = P_w, d, t0)
    std::map<std::string, std::vector<double>> series;
    std::optional<SlabProfiles> profiles;
    std::size_t blocks = 10;  // block averages for the errors
    double duration = 0;      // averaging time asked for (t0)
    double sampleTime = 0;    // time between samples (t0)

    bool profilesReady() const { return profiles && profiles->completedBlocks() >= 2; }
    // The series of that name (empty if the scene has none).
    const std::vector<double>& at(const SampledObservable& o) const { return at(std::string(o.name)); }
    const std::vector<double>& at(const std::string& name) const {
        static const std::vector<double> c_none;
        const auto it = series.find(name);
        return it == series.end() ? c_none : it->second;
    }
    void add(const SampledObservable& o, double value) { series[std::string(o.name)].push_back(value); }
    MeanError blockMean(const std::string& name) const { return blockAverage(at(name), blocks); }
    MeanError blockMean(const SampledObservable& o) const { return blockAverage(at(o), blocks); }
    // averaged time so far (t0)
    double measuredTime() const {
        return series.empty() ? 0.0 : static_cast<double>(series.begin()->second.size()) * sampleTime;
    }
};

}  // namespace dem2d
