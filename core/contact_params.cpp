// Contact-law parameter derivation: the clamped-collision solution, damping, time-step bounds.
#include "contact_params.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dem2d {

ClampedCollision clampedCollision(double zeta) {
    // overlap delta(t) for delta(0) = 0, delta'(0) = 1, k = m_eff = 1
    double tf, delta, rate;  // force-zero time, overlap and d(delta)/dt there
    if (zeta < 1 - 1e-9) {
        const double wd = std::sqrt(1 - zeta * zeta);
        // force k delta + 2 zeta delta' vanishes where tan(wd t) = -2 zeta wd / (1 - 2 zeta^2)
        const double phase = std::numbers::pi - std::atan2(2 * zeta * wd, 1 - 2 * zeta * zeta);
        tf = phase / wd;
        const double decay = std::exp(-zeta * tf);
        delta = decay * std::sin(phase) / wd;
        rate = decay * (std::cos(phase) - zeta / wd * std::sin(phase));
    } else {
        const double z = std::max(zeta, 1 + 1e-9);  // critical damping as a limit
        const double s = std::sqrt(z * z - 1);
        const double r1 = -z + s, r2 = -z - s;
        tf = std::log((1 + 2 * z * r2) / (1 + 2 * z * r1)) / (r1 - r2);
        delta = (std::exp(r1 * tf) - std::exp(r2 * tf)) / (r1 - r2);
        rate = (r1 * std::exp(r1 * tf) - r2 * std::exp(r2 * tf)) / (r1 - r2);
    }
    // after tf the clamped force is zero: the grains part at constant speed
    return {-rate, tf, tf + delta / -rate};
}

double dampingRatioForRestitution(double restitution) {
    if (!(restitution > 0 && restitution <= 1)) throw std::invalid_argument("restitution must be in (0, 1]");
    if (restitution == 1) return 0;
    // restitution decreases monotonically with zeta; bracket then bisect
    double lo = 0, hi = 1;
    while (clampedCollision(hi).restitution > restitution) {
        lo = hi;
        hi *= 2;
        if (hi > 1e6) throw std::invalid_argument("restitution too small for the linear dashpot");
    }
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (clampedCollision(mid).restitution > restitution ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The Hertz law linearised at the unit force (reduced: P_w d = 1) of an equal-disk pair of diameter 1:
// the overlap delta_1 where k_n sqrt(R delta_1) delta_1 = 1, and the factor sqrt(R delta_1) there.
struct HertzScale {
    double overlap, factor;
};
HertzScale hertzAtUnitForce(double kn) {
    const double rEff = 0.25;
    const double overlap = std::cbrt(1 / (kn * kn * rEff));  // (1 / (k_n sqrt(R)))^(2/3)
    return {overlap, std::sqrt(rEff * overlap)};
}

double stiffnessScale(const ContactSettings& s) {
    return s.law == ContactLaw::Hertz ? 1.5 * s.kn * hertzAtUnitForce(s.kn).factor : s.kn;
}

ContactParams deriveContactParams(const ContactSettings& s, double grainMass) {
    if (!(s.kn > 0)) throw std::invalid_argument("k_n must be positive");
    if (!(s.ktOverKn >= 0)) throw std::invalid_argument("k_t / k_n must be non-negative");
    if (!(s.friction >= 0)) throw std::invalid_argument("friction coefficient must be non-negative");
    if (!(s.tangentialDampingRatio >= 0)) throw std::invalid_argument("eta_t / eta_n must be non-negative");
    if (!(grainMass > 0)) throw std::invalid_argument("grain mass must be positive");

    ContactParams p;
    p.law = s.law;
    p.kn = s.kn;
    p.kt = s.ktOverKn * s.kn;
    p.invKt = p.kt > 0 ? 1 / p.kt : 0;
    p.friction = s.friction;
    p.zeta = dampingRatioForRestitution(s.restitution);
    p.tangentialDampingRatio = s.tangentialDampingRatio;
    // Hertz: the law's stiffness and its dashpot are k_n and eta_n times sqrt(R delta); at the unit
    // force that factor is hertz.factor, and the slope of the force 1.5 times the secant
    const HertzScale hertz = hertzAtUnitForce(s.kn);
    p.stiffnessScale = stiffnessScale(s);
    // eta_n = dampingPrefactor sqrt(m_eff) gives the damping ratio zeta to a law of stiffness
    // stiffnessScale; Hertz multiplies it by sqrt(R delta) again, so it is divided out here
    p.dampingPrefactor = 2 * p.zeta * std::sqrt(p.stiffnessScale) / (s.law == ContactLaw::Hertz ? hertz.factor : 1.0);

    // free-free pair of equal masses
    const double mEff = grainMass / 2;
    const double omega0 = std::sqrt(p.stiffnessScale / mEff);
    p.collisionTime = clampedCollision(p.zeta).overlapTime / omega0;
    p.dampedHalfPeriod = p.zeta < 1 ? std::numbers::pi / (omega0 * std::sqrt(1 - p.zeta * p.zeta))
                                    : std::numeric_limits<double>::infinity();

    // central-difference limit for a damped oscillator, (2/omega)(sqrt(1+zeta^2) - zeta),
    // for the normal mode and, with friction, the tangential mode (whose effective
    // mass includes rotation: 1/m_t = 2/m + 2 R^2/I = 6/m for equal uniform disks)
    // (sqrt(1+z^2) - z) written as 1/(sqrt(1+z^2) + z): no cancellation at strong damping
    auto centralDifferenceLimit = [](double omega, double z) { return 2 / omega / (std::sqrt(1 + z * z) + z); };
    double critical = centralDifferenceLimit(omega0, p.zeta);
    if (s.friction > 0 && p.kt > 0) {
        const double ktScale = s.law == ContactLaw::Hertz ? 1.5 * p.kt * hertz.factor : p.kt;  // as k_n's
        const double omegaT = std::sqrt(ktScale * 6 / grainMass);
        const double zetaT = p.zeta * s.tangentialDampingRatio * (p.kn / p.kt) * (omegaT / omega0);
        critical = std::min(critical, centralDifferenceLimit(omegaT, zetaT));
    }
    // Hertz stiffens as it is pressed (dF/d(delta) ~ sqrt(delta)): the bound is taken where a contact
    // overlaps c_hertzBoundOverlap times delta_1, sqrt of that stiffer. The stability map's Hertz slice
    // (docs/results/stability) found runs between the unit-force bound and this one stopped by guards.
    if (s.law == ContactLaw::Hertz) critical /= std::pow(c_hertzBoundOverlap, 0.25);
    p.criticalTimeStep = critical;
    return p;
}

double timeStep(const ContactParams& params, double stepsPerCollision) {
    return params.collisionTime / stepsPerCollision;
}

double minimumStepsPerCollision(const ContactParams& params) {
    // a double: extreme damping makes the critical step tiny and the count beyond any int
    return std::ceil(params.collisionTime / (0.5 * params.criticalTimeStep));
}

}  // namespace dem2d
