"""The tier budgets: seed means, differences against the reference tier and the largest bound."""
from __future__ import annotations

import math
from typing import Any

from studies.speed_accuracy.tier_budgets import budgets, rows_of, seed_mean


def point(nc: float, kn: float, f: float, inertial: float, mu: float, phi: float, err: float = 0.001) -> dict[str, Any]:
    return {"family": "le", "n_c": nc, "kn": kn, "f": f, "I": inertial, "seed": 1,
            "mu": mu, "mu_err": err, "phi": phi, "phi_err": err / 10}


def test_seed_mean_combines_own_errors_and_the_spread() -> None:
    mean, own, spread, n = seed_mean([point(20, 1e4, 0.4, 0.1, 0.30, 0.8), point(20, 1e4, 0.4, 0.1, 0.32, 0.8)], "mu")
    assert n == 2
    assert math.isclose(mean, 0.31)
    assert math.isclose(own, math.sqrt(2) * 0.001 / 2)  # sqrt(sum e^2) / n
    assert math.isclose(spread, 0.01)  # s.d. 0.0141 over sqrt(2)


def test_the_budget_is_the_largest_bound_over_the_settings() -> None:
    points = [point(200, 1e5, f, i, 0.30, 0.80) for f in (0.4, 0.0) for i in (0.1, 0.01)]
    points += [point(20, 1e4, f, i, 0.30, 0.80) for f in (0.4, 0.0) for i in (0.1, 0.01)]
    points[-1]["mu"] = 0.31  # fast tier, f = 0, I = 0.01: 0.01 off
    rows = rows_of(points)
    assert {r["tier"] for r in rows} == {"fast"}  # no default-tier points, no default rows
    b = budgets(rows)["fast"]
    s = math.hypot(0.001, 0.001)
    assert math.isclose(b["mu"], 0.01 + 2 * s)
    assert math.isclose(b["packing_fraction"], 2 * math.hypot(1e-4, 1e-4))
