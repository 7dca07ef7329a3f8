"""The one place the package sets up matplotlib: a file backend (no display needed), one resolution,
and a helper that saves and closes a figure."""
from __future__ import annotations

import os
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110  # every figure the package writes


def save(fig: Any, path: str) -> str:
    """Writes a figure (creating its directory) and closes it; returns the path."""
    directory = os.path.dirname(path)
    if directory:
        os.makedirs(directory, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


__all__ = ["DPI", "plt", "save"]
