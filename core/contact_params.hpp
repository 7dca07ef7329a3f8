// Parameters of the contact laws (linear Hooke, or Hertz-Mindlin as LAMMPS's gran/hertz/history)
// with Coulomb friction, and the derived damping ratio, collision time and time step (PHYSICS.md
// section 3; the Hertz convention in docs/contact_laws.md).
#pragma once

namespace dem2d {

// Hooke:  F_n = k_n delta - eta_n v_n, F_t = -k_t xi - eta_t v_t.
// Hertz:  both multiplied by sqrt(R_eff delta), R_eff = R_i R_j / (R_i + R_j) (LAMMPS's
//         gran/hertz/history; in 2D the disks are given the sphere-like factor, as LAMMPS does).
enum class ContactLaw { Hooke, Hertz };

// What a user sets (profile section [contact]); all values reduced by d, m, P_w.
struct ContactSettings {
    ContactLaw law = ContactLaw::Hooke;
    double kn = 0;                      // normal stiffness (reduced: P_w for Hooke, P_w / d^(1/2) for Hertz)
    double ktOverKn = 0;                // k_t / k_n
    double restitution = 0;             // binary-collision restitution coefficient e, in (0, 1]
    double friction = 0;                // Coulomb coefficient f >= 0
    double tangentialDampingRatio = 0;  // eta_t / eta_n (0: no tangential dashpot)
};

// Exact solution of a binary head-on collision under the clamped law
// F_n = max(0, k delta + eta d(delta)/dt): unit k and m_eff, unit approach speed.
struct ClampedCollision {
    double restitution;   // outgoing / incoming normal speed
    double forceTime;     // time at which the force vanishes (units of 1/omega0)
    double overlapTime;   // time during which the grains overlap (units of 1/omega0)
};
ClampedCollision clampedCollision(double zeta);

// Damping ratio zeta that makes the clamped collision's restitution equal e.
// The textbook zeta = -ln e / sqrt(pi^2 + ln^2 e) assumes an unclamped force and
// over-estimates e (0.902 for e = 0.9, 0.25 for e = 0.1), so zeta is solved for.
double dampingRatioForRestitution(double restitution);

// Everything the kernels need, derived once from ContactSettings.
struct ContactParams {
    ContactLaw law = ContactLaw::Hooke;
    double kn = 0, kt = 0;
    // The stiffness of the law at the unit force P_w d (reduced, P_w): k_n for Hooke; for Hertz the
    // slope dF_n/d(delta) = 1.5 k_n sqrt(R delta_1) of an equal-disk pair (R_eff = d/4) at the
    // overlap delta_1 where F_n = 1. Everything timed by the law (t_c, the damping ratio, the critical
    // step, the servo's stiffness scale) is that of a Hooke law of this stiffness.
    double stiffnessScale = 0;
    double invKt = 0;                   // 1 / kt (0 without a tangential spring): the law multiplies
    double friction = 0;
    double zeta = 0;                    // damping ratio
    double dampingPrefactor = 0;        // eta_n = dampingPrefactor * sqrt(m_eff) = 2 zeta sqrt(k_n m_eff)
    double tangentialDampingRatio = 0;  // eta_t / eta_n
    double collisionTime = 0;           // overlap duration of a free-free binary collision (reduced, t0)
    double dampedHalfPeriod = 0;        // pi / omega_d, PHYSICS.md's t_c formula (unclamped limit)
    double criticalTimeStep = 0;        // velocity-Verlet stability limit of the stiffest free pair (Hertz:
                                        // at c_hertzBoundOverlap delta_1)
};

// grainMass: mass of a free grain (reduced, m). Throws std::invalid_argument on
// values outside the law's domain.
ContactParams deriveContactParams(const ContactSettings& settings, double grainMass);

// Hertz's critical step is that of its stiffness at this many times the unit-force overlap delta_1.
inline constexpr double c_hertzBoundOverlap = 8;

// ContactParams::stiffnessScale of these settings (k_n for Hooke, Hertz's slope at the unit force).
double stiffnessScale(const ContactSettings& settings);

// Time step dt = collisionTime / n_c.
double timeStep(const ContactParams& params, double collisionsSteps);

// Smallest n_c accepted: dt must stay below half the critical step, the margin
// covering a grain loaded by several contacts at once.
double minimumStepsPerCollision(const ContactParams& params);

}  // namespace dem2d
