// `dem2d analyze RUN_DIR...`: the rheology analysis of finished runs. Lees-Edwards runs give
// mu(I) and phi(I); shear cells without a band give ell(Y_b), hence chi(kappa), nu and the
// near-yield exponent; micro-rheometer runs are compared with the linear predictions (Eq. 5,
// the exact finite-H_b form, R for the gradient expansion and the fluidity theory); every
// shear cell is compared with the full non-local solver run on its measured Y(z) and P(z).
// Writes the calibration (TOML + CSV + PNG) to the output directory and each shear cell's
// model curves and numbers (analysis.toml, model_profiles.csv, analysis.png) next to its data.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dem2d {

struct AnalyzeOptions {
    std::vector<std::string> runDirectories;
    std::string outDirectory;      // empty: <parent of the first run>/analysis
    std::string calibrationFile;   // a calibration.toml written by an earlier analyze (optional)
    // explicit calibration values override fitted or loaded ones
    std::optional<double> muC, mu2, i0, nu;
    // The non-local model's condition at the two ends of the free-grain region:
    //   "local":    I = I_local(Y) there (mu(I) = |Y| mu_c): the walls drive the flow, no parameter;
    //   "measured": I = the DEM's I in the end slabs;
    //   "no-flux":  dI/dz = 0 (then thin flowing layers may not sustain any flow).
    std::string wallBoundary = "local";
    bool plots = true;
    bool quiet = false;
    // runs whose summary says steady_state = false are left out of every fit and comparison, and
    // named; with this they are used, and named as used (calibration.toml, the report)
    bool includeUnsteady = false;
};

// Returns the exit code: 0 when every run was read and analysed (a model that cannot be
// evaluated for lack of calibration is reported, not an error), 1 otherwise.
int analyzeRuns(const AnalyzeOptions& options);

}  // namespace dem2d
