// The table of scenes.
#include "scene_types.hpp"

#include <algorithm>

#include "lees_edwards_scene.hpp"
#include "microrheometer_scene.hpp"
#include "periodic_packing_scene.hpp"
#include "shear_cell_scene.hpp"

namespace dem2d {

namespace {

template <class S>
std::unique_ptr<Scene> make(const RunProfile& profile) {
    return std::make_unique<S>(profile);
}

constexpr SceneType c_sceneTypes[] = {
    {"periodic_packing", "a dense packing at rest in a doubly periodic box, compressed to the pressure", "", false, false,
     false, make<PeriodicPackingScene>},
    {"lees_edwards", "homogeneous shear at imposed inertial number and normal stress (mu(I), phi(I))", "lees_edwards",
     false, false, true, make<LeesEdwardsScene>},
    {"shear_cell", "the paper's cell: rough pressure-controlled walls, boundary layers, the bulk at Y_b", "shear_cell",
     true, false, false, make<ShearCellScene>},
    {"microrheometer", "the shear cell with its central band of lines at mid-gap +- H_m (Y_m)", "shear_cell", true, true,
     false, make<MicrorheometerScene>},
};

}  // namespace

std::span<const SceneType> sceneTypes() { return c_sceneTypes; }

const SceneType* findSceneType(std::string_view name) {
    const auto it = std::find_if(std::begin(c_sceneTypes), std::end(c_sceneTypes),
                                 [&](const SceneType& t) { return t.name == name; });
    return it == std::end(c_sceneTypes) ? nullptr : &*it;
}

std::string sceneTypeNames() {
    std::string names;
    for (const SceneType& t : c_sceneTypes) names += (names.empty() ? "" : ", ") + std::string(t.name);
    return names;
}

std::string_view sceneTypeDoc() {
    static const std::string doc = [] {
        std::string d = "the scene:";
        for (const SceneType& t : c_sceneTypes) {
            d.append(d.back() == ':' ? " " : "; ").append(t.name).append(" (").append(t.description).append(")");
        }
        return d;
    }();
    return doc;
}

}  // namespace dem2d
