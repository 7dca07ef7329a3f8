"""Small statistics the reports share."""
from __future__ import annotations

import math


def mean_se(values: list[float]) -> tuple[float, float]:
    """The mean of the finite values and its standard error sd / sqrt(n) (nan below 2 values; both
    nan without any): realizations of a condition, or blocks long against their correlation time."""
    finite = [v for v in values if math.isfinite(v)]
    n = len(finite)
    if n == 0:
        return math.nan, math.nan
    mean = sum(finite) / n
    if n < 2:
        return mean, math.nan
    return mean, math.sqrt(sum((v - mean) ** 2 for v in finite) / (n - 1) / n)
