// The sampled observables' table as text (dem2d profile --observables).
#include "sampled_observables.hpp"

#include <fmt/format.h>

namespace dem2d {

std::string sampledObservablesTable(bool markdown) {
    std::string out = markdown ? "| observable | unit | scenes | what it is |\n| --- | --- | --- | --- |\n"
                               : fmt::format("{:24} {:6} {:32} {}\n", "observable", "unit", "scenes", "what it is");
    for (const SampledObservable& o : c_sampledObservables)
        out += markdown ? fmt::format("| `{}` | {} | {} | {} |\n", o.name, o.unit, o.scenes, o.doc)
                        : fmt::format("{:24} {:6} {:32} {}\n", o.name, o.unit, o.scenes, o.doc);
    return out;
}

}  // namespace dem2d
