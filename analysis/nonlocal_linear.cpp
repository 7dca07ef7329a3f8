// Linear solutions of I'' = I / ell^2 in the band and the bulk, joined at the band edges.
#include "nonlocal_linear.hpp"

#include <cmath>
#include <stdexcept>

namespace dem2d {

namespace {

void check(const MicroRheometerGeometry& g) {
    if (!(g.ellBand > 0) || !(g.ellBulk > 0) || !std::isfinite(g.ellBand) || !std::isfinite(g.ellBulk))
        throw std::invalid_argument("micro-rheometer model: ell_m and ell must be positive and finite");
    if (!(g.hM >= 0) || !(g.hB >= 0) || !std::isfinite(g.hM) || !std::isfinite(g.hB))
        throw std::invalid_argument("micro-rheometer model: H_m and H_b must be non-negative and finite");
}

// The factor between |gammadot| and the joined quantity in a zone of yield parameter y.
double joinFactor(JoinCondition join, double y) {
    if (join == JoinCondition::GradientExpansion) return 1.0;
    if (y == 0) throw std::invalid_argument("fluidity join: Y = 0 in a zone (the fluidity |gammadot|/|Y| is undefined)");
    return std::abs(y);
}

double signOf(double y) { return y < 0 ? -1.0 : 1.0; }

struct Magnitude {
    double value, slope;  // |gammadot| and d|gammadot|/d|z|
};

Magnitude magnitudeAt(const MicroRheometerGeometry& g, JoinCondition join, double gammadotMiddle, double z) {
    check(g);
    const double a = std::abs(z);
    if (a > g.hM + g.hB * (1 + 1e-12))
        throw std::invalid_argument("micro-rheometer model: |z| beyond H_m + H_b, outside the creeping zones");
    const double G = std::abs(gammadotMiddle);
    if (a <= g.hM) return {G * std::cosh(a / g.ellBand), G * std::sinh(a / g.ellBand) / g.ellBand};
    const double cBand = joinFactor(join, g.yieldBand), cBulk = joinFactor(join, g.yieldBulk);
    const double q0 = G * std::cosh(g.hM / g.ellBand) / cBand;                   // joined quantity at H_m
    const double q1 = G * std::sinh(g.hM / g.ellBand) / (g.ellBand * cBand);      // and its slope
    const double s = (a - g.hM) / g.ellBulk;
    return {cBulk * (q0 * std::cosh(s) + q1 * g.ellBulk * std::sinh(s)),
            cBulk * (q0 * std::sinh(s) / g.ellBulk + q1 * std::cosh(s))};
}

}  // namespace

std::string_view joinConditionName(JoinCondition join) {
    return join == JoinCondition::GradientExpansion ? "gradient_expansion" : "fluidity";
}

double shearRateRatioEq5(const MicroRheometerGeometry& g) {
    check(g);
    return 0.5 * std::exp(g.hB / g.ellBulk) *
           (std::cosh(g.hM / g.ellBand) + g.ellBulk / g.ellBand * std::sinh(g.hM / g.ellBand));
}

double shearRateRatioExact(const MicroRheometerGeometry& g, JoinCondition join) {
    return magnitudeAt(g, join, 1.0, g.hM + g.hB).value;
}

double discontinuityRatio(const MicroRheometerGeometry& g, JoinCondition join) {
    check(g);
    return joinFactor(join, g.yieldBulk) / joinFactor(join, g.yieldBand);
}

double linearShearRate(const MicroRheometerGeometry& g, JoinCondition join, double gammadotMiddle, double z) {
    const double sign = std::abs(z) < g.hM ? signOf(g.yieldBand) : signOf(g.yieldBulk);
    return sign * magnitudeAt(g, join, gammadotMiddle, z).value;
}

double linearShearRateSlope(const MicroRheometerGeometry& g, JoinCondition join, double gammadotMiddle, double z) {
    return (z < 0 ? -1.0 : 1.0) * magnitudeAt(g, join, gammadotMiddle, z).slope;
}

}  // namespace dem2d
