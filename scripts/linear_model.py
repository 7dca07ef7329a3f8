"""The linearised non-local model of the micro-rheometer (PHYSICS.md section 7), for the plot and
report scripts; the C++ analysis (`dem2d analyze`) computes the same per point. Lengths in d."""
import math


def ell_of(nu, y):
    """Relaxation length ell(Y) = sqrt(nu / (1 - |Y|)) d (creeping regime |Y| < 1)."""
    return math.sqrt(nu / (1.0 - abs(y)))


def eq5(h_b, h_m, ell, ell_m):
    """The paper's Eq. 5 (H_b >> ell): gammadot_b / |gammadot_m|."""
    return 0.5 * math.exp(h_b / ell) * (math.cosh(h_m / ell_m) + ell / ell_m * math.sinh(h_m / ell_m))


def ratio_exact(h_b, h_m, ell, ell_m):
    """The exact finite-H_b form of gammadot_b / |gammadot_m| (I and dI/dz continuous at H_m)."""
    return (math.cosh(h_m / ell_m) * math.cosh(h_b / ell)
            + ell / ell_m * math.sinh(h_m / ell_m) * math.sinh(h_b / ell))


def collapsed_rate(h_m, ell, ell_m):
    """|gammadot_m| / gammadot_B with gammadot_B = gammadot_b exp(-H_b/ell): Eq. 5 without its H_b
    factor, the curve Fig. 3b's data should collapse on."""
    return 2.0 / (math.cosh(h_m / ell_m) + ell / ell_m * math.sinh(h_m / ell_m))
