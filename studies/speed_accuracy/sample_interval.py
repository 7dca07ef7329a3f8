"""Does sampling less often move a measured value? Two runs of one trajectory (the same profile, seed
and state; only measure.sample_interval differs, which observes and never feeds back) compared
observable by observable: the trajectory first (their final states must be byte-identical, else the
comparison is of two flows), then every profile column slab by slab and every summary value with an
error, each difference in units of the dense run's error, and each error's ratio.

A sparser sample of one trajectory differs from the dense one only by which instants it reads: where
the samples stay closer than the observable's correlation time the two agree far inside the error
and their errors are the same; where they do not, the sparse error grows (and so does the scatter).

usage: /usr/bin/python3 -m studies.speed_accuracy.sample_interval DENSE_RUN SPARSE_RUN [--out FILE.md]
Exit status 1 if the trajectories differ or a value moved by more than --max-shift dense errors.
"""
from __future__ import annotations

import argparse
import filecmp
import math
import os
import sys
from typing import Any

import numpy as np

from dem2d.runs import read_csv_columns, read_toml

# the summary's headline values of a micro-rheometer or shear-cell run (those present are compared)
HEADLINE = ("gammadot_band_per_t0", "gammadot_m_core_per_t0", "gammadot_beside_band_per_t0", "R_edge_outer_over_inner",
            "phi_band", "phi_beside_band", "phi_middle", "Z_band", "sliding_fraction_band", "band_layering",
            "wall_normal_stress_Pw", "wall_shear_stress_Pw", "gap_d", "ell_d", "yield_bulk_measured", "yield_band_measured",
            "mu", "phi")


def profile_shifts(dense: dict[str, Any], sparse: dict[str, Any]) -> list[dict[str, Any]]:
    """Per profile column with an error column: over the slabs where both runs have a finite value and
    the dense error is positive, the largest and the rms shift in dense errors, and the median ratio
    of the errors (sparse / dense)."""
    out = []
    for name in dense:
        if name.endswith("_err") or name == "z_d" or name + "_err" not in dense or name not in sparse:
            continue
        a, b = dense[name], sparse[name]
        ea, eb = dense[name + "_err"], sparse[name + "_err"]
        ok = np.isfinite(a) & np.isfinite(b) & np.isfinite(ea) & np.isfinite(eb) & (ea > 0)
        if not ok.any():
            continue
        z = (b[ok] - a[ok]) / ea[ok]
        out.append({"column": name, "slabs": int(ok.sum()), "max_shift": float(np.max(np.abs(z))),
                    "rms_shift": float(np.sqrt(np.mean(z * z))), "error_ratio": float(np.median(eb[ok] / ea[ok]))})
    return out


def flatten(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(flatten(value, prefix + key + "."))
        else:
            out[prefix + key] = value
    return out


def summary_shifts(dense: dict[str, Any], sparse: dict[str, Any]) -> list[dict[str, Any]]:
    """The headline summary values present in both runs with an error: the shift in dense errors and
    the errors' ratio. Keys are read at the top level or in [blocking]."""
    a, b = flatten(dense), flatten(sparse)
    out = []
    for name in HEADLINE:
        key = next((k for k in (name, "blocking." + name) if k in a and k + "_err" in a and k in b), None)
        if key is None:
            continue
        va, vb, ea, eb = (float(x) for x in (a[key], b[key], a[key + "_err"], b.get(key + "_err", math.nan)))
        if not (math.isfinite(va) and math.isfinite(vb) and ea > 0):
            continue
        out.append({"value": name, "dense": va, "sparse": vb, "dense_err": ea, "sparse_err": eb,
                    "shift": (vb - va) / ea, "error_ratio": eb / ea})
    return out


def interval_of(run: str) -> Any:
    return read_toml(os.path.join(run, "profile.toml"))["measure"]["sample_interval"]


def compare(dense: str, sparse: str, max_shift: float) -> tuple[bool, str]:
    same_state = filecmp.cmp(os.path.join(dense, "final.config"), os.path.join(sparse, "final.config"), shallow=False)
    profiles = profile_shifts(read_csv_columns(os.path.join(dense, "profiles.csv")),
                              read_csv_columns(os.path.join(sparse, "profiles.csv")))
    values = summary_shifts(read_toml(os.path.join(dense, "summary.toml")), read_toml(os.path.join(sparse, "summary.toml")))
    worst = max([p["max_shift"] for p in profiles] + [abs(v["shift"]) for v in values], default=math.nan)
    lines = [f"# A sample every {interval_of(sparse)} steps against every {interval_of(dense)}, one trajectory", "",
             f"- final states byte-identical (the sampling did not feed back): **{same_state}**",
             f"- the largest shift of any profile slab or summary value: {worst:.2f} dense errors "
             f"(limit {max_shift:g})", "",
             "| profile column | slabs | max shift (errors) | rms shift | error sparse/dense (median) |",
             "| --- | ---: | ---: | ---: | ---: |"]
    lines += [f"| {p['column']} | {p['slabs']} | {p['max_shift']:.3f} | {p['rms_shift']:.3f} | {p['error_ratio']:.3f} |"
              for p in profiles]
    lines += ["", "| summary value | dense | sparse | dense error | shift (errors) | error sparse/dense |",
              "| --- | ---: | ---: | ---: | ---: | ---: |"]
    lines += [f"| {v['value']} | {v['dense']:.6g} | {v['sparse']:.6g} | {v['dense_err']:.3g} | {v['shift']:+.3f} | "
              f"{v['error_ratio']:.3f} |" for v in values]
    ok = same_state and math.isfinite(worst) and worst <= max_shift
    return ok, "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dense", help="the run with the shorter sample interval")
    parser.add_argument("sparse", help="the same run with the longer one")
    parser.add_argument("--max-shift", type=float, default=1.0, help="the largest shift allowed, in dense errors")
    parser.add_argument("--out", help="also write the report here (Markdown)")
    args = parser.parse_args(argv)
    ok, text = compare(args.dense, args.sparse, args.max_shift)
    print(text, end="")
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
