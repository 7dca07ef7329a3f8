// The scenes a profile may name, each declared once: its name, what it is, which profile section holds
// its own settings, what it has (walls, a band, Lees-Edwards shear) and how it is made. The loader,
// the analysis and the stability bounds ask this table; none of them spells a scene's name.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "run_profile.hpp"

namespace dem2d {

class Scene;

struct SceneType {
    std::string_view name;
    std::string_view description;
    std::string_view settings;  // the profile section of its own settings ("" for none)
    bool walls = false;         // two rough walls (a shear cell): scene.grains is derived, not set
    bool band = false;          // the micro-rheometer's central band (shear_cell.h_m > 0)
    bool sheared = false;       // homogeneous Lees-Edwards shear at imposed I
    std::unique_ptr<Scene> (*make)(const RunProfile&) = nullptr;
};

// Every scene, in the order the documentation lists them.
std::span<const SceneType> sceneTypes();

// The scene of that name, or nullptr.
const SceneType* findSceneType(std::string_view name);

// The names, comma-separated (for messages).
std::string sceneTypeNames();

// "the scene: name (description), ..." for the profile's scene.type.
std::string_view sceneTypeDoc();

}  // namespace dem2d
