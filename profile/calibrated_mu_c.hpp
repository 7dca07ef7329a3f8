// The committed calibration's mu_c (profiles/calibration/mu_c.toml, built into the program): what a shear
// cell's Y means when its profile does not set shear_cell.mu_c.
#pragma once

#include <optional>
#include <string>

#include "scenes/run_profile.hpp"

namespace dem2d {

struct CalibratedMuC {
    double muC = 0, error = 0;
    std::string source;
    std::string differences;  // the calibration's settings that differ from the profile's ("" when none)
};

// The entry of the profile's contact law, friction and grain diameters (what mu_c depends on most);
// nullopt when there is none. Where the entry's stiffness, restitution or tangential settings differ
// from the profile's (a tier's k_n, say), `differences` says which, for a warning.
std::optional<CalibratedMuC> calibratedMuC(const RunProfile& profile);

// The table's text as built in (profiles/calibration/mu_c.toml).
const char* calibrationTableText();

}  // namespace dem2d
