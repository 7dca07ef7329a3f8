// The non-local model's linear predictions for the micro-rheometer (PHYSICS.md section 7):
// shear-rate profiles in the band and the bulk, gammadot_m / gammadot_b by the paper's Eq. 5
// (H_b >> ell) and by the exact finite-H_b form, and the discontinuity ratio R.
//
// Geometry: z from the cell middle; the band is |z| < H_m, the creeping bulk
// H_m < |z| < H_m + H_b; the bulk boundaries (where Y crosses 1) are at |z| = H_m + H_b.
// Lengths in d. Linear regime (I -> 0, uniform pressure): I'' = I / ell^2 in each zone,
// ell = ell(|Y|) (band: ell_m = ell(|Y_m|), bulk: ell = ell(Y_b)).
#pragma once

#include <string_view>

namespace dem2d {

// Which quantity the zones' solutions join continuously (with its z-derivative) at |z| = H_m:
//   GradientExpansion: I (so |gammadot| at uniform P), the paper's Eq. 5 and R = 1;
//   Fluidity: the fluidity g = |gammadot| / mu = |gammadot| / (|Y| mu_c) (Kamrin & Koval 2012),
//             so |gammadot| jumps by Y_b / |Y_m| across the band edge.
enum class JoinCondition { GradientExpansion, Fluidity };
std::string_view joinConditionName(JoinCondition join);

struct MicroRheometerGeometry {
    double hM = 0;       // band half width H_m (d)
    double hB = 0;       // distance from the band edge to a bulk boundary H_b (d)
    double ellBand = 0;  // ell_m = ell(|Y_m|) (d)
    double ellBulk = 0;  // ell = ell(Y_b) (d)
    double yieldBand = 0;  // Y_m (signed; only |Y_m| and its sign enter)
    double yieldBulk = 0;  // Y_b
};

// |gammadot_b| / |gammadot_m| by the paper's Eq. 5 (asymptotic in H_b / ell):
// 1/2 exp(H_b/ell) [cosh(H_m/ell_m) + (ell/ell_m) sinh(H_m/ell_m)].
double shearRateRatioEq5(const MicroRheometerGeometry& g);

// The same ratio from the exact linear solution at finite H_b:
// cosh(H_m/ell_m) cosh(H_b/ell) + (ell/ell_m) sinh(H_m/ell_m) sinh(H_b/ell),
// times Y_b / |Y_m| for the fluidity join.
double shearRateRatioExact(const MicroRheometerGeometry& g, JoinCondition join = JoinCondition::GradientExpansion);

// Discontinuity ratio R = |gammadot|(H_m+) / |gammadot|(H_m-), outer (bulk) side over inner
// (band) side: 1 for the gradient expansion, Y_b / |Y_m| for the fluidity theory. (The paper
// quotes the reciprocal convention, Y_m / Y_b.)
double discontinuityRatio(const MicroRheometerGeometry& g, JoinCondition join);

// The linear shear-rate profile for a given |gammadot_m| at the band centre, signed: the band
// shears along sign(Y_m), the bulk along sign(Y_b). |z| beyond H_m + H_b is outside the model.
double linearShearRate(const MicroRheometerGeometry& g, JoinCondition join, double gammadotMiddle, double z);

// d|gammadot|/dz of the same profile (for checking the join).
double linearShearRateSlope(const MicroRheometerGeometry& g, JoinCondition join, double gammadotMiddle, double z);

}  // namespace dem2d
