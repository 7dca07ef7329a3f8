"""The rheology models (PHYSICS.md section 7), written once for the package: the local law mu(I) and
phi(I), the relaxation length ell(Y) of the gradient expansion, the micro-rheometer's linear
predictions (the paper's Eq. 5, its exact finite-H_b form, the collapsed form of Fig. 3b) and the
discontinuity ratio R of the gradient expansion and of the fluidity theory. Lengths in d; the same
formulas as analysis/nonlocal_linear.cpp and analysis/rheology_fits.cpp (tested equal on the committed
runs: python/tests/test_models.py)."""
from __future__ import annotations

import math


def mu_of_i(inertial: float, mu_c: float, mu_2: float, i_0: float) -> float:
    """mu(I) = mu_c + (mu_2 - mu_c) / (1 + I_0 / I)."""
    return mu_c + (mu_2 - mu_c) / (1.0 + i_0 / inertial)


def phi_of_i(inertial: float, phi_c: float, a: float) -> float:
    """phi(I) = phi_c - a I (the slow regime)."""
    return phi_c - a * inertial


def ell_of(nu: float, y: float) -> float:
    """Relaxation length ell(Y) = sqrt(nu / (1 - |Y|)) d (creeping regime |Y| < 1)."""
    return math.sqrt(nu / (1.0 - abs(y)))


def eq5(h_b: float, h_m: float, ell: float, ell_m: float) -> float:
    """The paper's Eq. 5 (H_b >> ell): gammadot_b / |gammadot_m|."""
    return 0.5 * math.exp(h_b / ell) * (math.cosh(h_m / ell_m) + ell / ell_m * math.sinh(h_m / ell_m))


def ratio_exact(h_b: float, h_m: float, ell: float, ell_m: float, y_b: float = 1.0, y_m: float = 1.0,
                fluidity: bool = False) -> float:
    """gammadot_b / |gammadot_m| from the exact linear solution at finite H_b (I and dI/dz continuous at
    H_m); with fluidity=True the fluidity's join, which multiplies it by Y_b / |Y_m|."""
    ratio = math.cosh(h_m / ell_m) * math.cosh(h_b / ell) + ell / ell_m * math.sinh(h_m / ell_m) * math.sinh(h_b / ell)
    return ratio * (y_b / abs(y_m) if fluidity else 1.0)


def collapsed_rate(h_m: float, ell: float, ell_m: float) -> float:
    """|gammadot_m| / gammadot_B with gammadot_B = gammadot_b exp(-H_b/ell): Eq. 5 without its H_b
    factor, the curve Fig. 3b's data should collapse on."""
    return 2.0 / (math.cosh(h_m / ell_m) + ell / ell_m * math.sinh(h_m / ell_m))


def r_gradient_expansion() -> float:
    """R = |gammadot|(H_m+) / |gammadot|(H_m-) (outer over inner) of the gradient expansion: 1."""
    return 1.0


def r_fluidity(y_b: float, y_m: float) -> float:
    """R (outer over inner) of the fluidity theory (Kamrin & Koval): Y_b / |Y_m|. The paper quotes the
    reciprocal, inner over outer."""
    return y_b / abs(y_m)
