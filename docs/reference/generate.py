"""The manual's reference, generated from the program itself (never hand-copied): every profile key
(`dem2d profile --keys --markdown`, from the schema), every command and option (`--help`), the exit
codes (`dem2d exit-codes`), every summary.toml entry and every run-directory file (from tiny runs of
each scene, made here), and the Python package's modules (autodoc). Written to
docs/reference/generated/ (not committed) before Sphinx builds the manual.

usage: /usr/bin/python3 docs/reference/generate.py DEM2D [OUT_DIR]
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import tomllib
from typing import Any

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# The files of a run directory, described once here (the manual's table; a file a run writes that is
# not described here fails the generation, so the table cannot fall behind the program)
RUN_FILES = {
    "profile.toml": "the resolved profile: every key with its value (the run's own copy)",
    "packing.config": "the packing after compression and relaxation (periodic scenes that generate one)",
    "final.config": "the last state: box with its image offset, grains, live contacts, what the scene carries on; "
                    "`scene.initial_configuration` reads it back",
    "crash.config": "the state where an instability guard stopped the run (exit 3)",
    "timeseries.csv": "energies, wall stresses, gap, controller set points, box height and stress (units in the header)",
    "profiles.csv": "slab profiles with block errors: phi, number density, u_x, fluctuations, stresses, P, tau, "
                    "body forces, gammadot, I, mu, Y, Z, sliding fraction",
    "profiles_blocks.csv": "the same quantities per averaging block (the time-resolved profiles)",
    "profiles.png": "the profiles plotted (output.plots)",
    "timeseries.png": "the time series plotted (output.plots)",
    "final.vtp": "particle snapshot for ParaView (VTK PolyData)", "final.xyz": "particle snapshot for OVITO and ASE (extended XYZ)",
    "crash.vtp": "the crashed state for ParaView", "crash.xyz": "the crashed state for OVITO and ASE",
    "final.data": "LAMMPS data file (2D, atom_style sphere; our z is LAMMPS' y); `scene.initial_configuration` reads it",
    "crash.data": "the crashed state as a LAMMPS data file",
    "checkpoint.dem2d": "the exact state for `dem2d resume` (named fields, version and checksum checked)",
    "summary.toml": "every measured value of the run, with errors (the table below)",
    "progress.toml": "step, end step, speed and pid of a running run, for `dem2d sweep`'s progress view and `--status`",
    "snapshots": "snapshot_NNNNNNNNNN.vtp and .xyz every `output.snapshot_interval` steps",
}

TINY = {  # one tiny run per scene: its summary's entries and its directory's files
    "periodic_packing": (["profiles/default.toml"], ["scene.grains=60", "scene.lx=10.0", "scene.lz=10.0",
                                                    "preparation.max_time=3.0", "measure.duration=2.0"]),
    "lees_edwards": (["tests/campaigns/le.toml"], ["measure.duration=2.0"]),
    "shear_cell": (["tests/campaigns/cell.toml"], ["measure.duration=2.0"]),
    "microrheometer": (["tests/campaigns/cell.toml"], ["scene.type=microrheometer", "shear_cell.h_m=1.5",
                                                      "shear_cell.yield_band=0.3", "measure.duration=2.0"]),
    # too short a shear cell for the fit of ell: `ell_fit` says why it failed
    "shear_cell (no fit)": (["tests/campaigns/cell.toml"], ["measure.duration=2.0", "measure.transient=0.0"]),
    # a run that chooses its own length writes [adaptive]
    "lees_edwards (adaptive)": (["tests/campaigns/le.toml"], ["measure.duration=2.0", "measure.target_observable=mu",
                                                              "measure.max_duration=4.0"]),
}


def run(command: list[str], **kw: Any) -> str:
    return subprocess.run(command, check=True, capture_output=True, text=True, **kw).stdout


def flatten(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(flatten(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


def unit_of(key: str) -> str:
    """summary.toml's convention: the unit follows the last underscore (Pw = P_w, d, t0, per_t0 = 1/t0)."""
    for suffix, unit in (("_per_t0", "1/t0"), ("_Pw_d", "P_w d"), ("_Pw", "P_w"), ("_t0", "t0"), ("_d", "d"), ("_s", "s")):
        base = key[:-4] if key.endswith("_err") else key
        if base.endswith(suffix):
            return unit
    return ""


def tiny_runs(dem2d: str, work: str) -> tuple[dict[str, dict[str, Any]], dict[str, set[str]]]:
    summaries: dict[str, dict[str, Any]] = {}
    files: dict[str, set[str]] = {}
    for scene, (profile, sets) in TINY.items():
        out = os.path.join(work, "".join(c if c.isalnum() else "_" for c in scene))
        args = [dem2d, "run", os.path.join(ROOT, profile[0]), "--out", out, "--quiet", "--set", "output.plots=false"]
        for s in sets + ["output.checkpoint_interval=100000"]:
            args += ["--set", s]
        run(args)
        summaries[scene] = flatten(tomllib.load(open(os.path.join(out, "summary.toml"), "rb")))
        files[scene] = set(os.listdir(out))
    return summaries, files


def summary_page(summaries: dict[str, dict[str, Any]]) -> str:
    keys: dict[str, dict[str, Any]] = {}
    for scene, summary in summaries.items():
        for key, value in summary.items():
            entry = keys.setdefault(key, {"scenes": [], "example": value})
            entry["scenes"].append(scene)
    lines = ["# summary.toml", "",
             "Every entry a run's `summary.toml` holds, from a tiny run of each scene made while this page was "
             "generated: where it is (its section), the scenes that write it, its unit (the name's last "
             "underscore: `Pw` = P_w, `d`, `t0`, `per_t0` = 1/t0) and an example of its type. A `name_err` is the "
             "standard error of `name` over the blocks; `[blocking]` holds every per-sample series' blocking "
             "estimate, `[trend]` its trend across the blocks.", ""]
    sections: dict[str, list[str]] = {}
    for key in sorted(keys):
        section = key.rsplit(".", 1)[0] if "." in key else ""
        sections.setdefault(section, []).append(key)
    for section in sorted(sections, key=lambda s: (s != "", s)):
        lines += [f"## {'[' + section + ']' if section else 'top level'}", "", "| entry | scenes | unit | type |", "| --- | --- | --- | --- |"]
        for key in sections[section]:
            e = keys[key]
            kind = type(e["example"]).__name__
            scenes = "all" if len(e["scenes"]) == len(TINY) else ", ".join(e["scenes"])
            lines.append(f"| `{key}` | {scenes} | {unit_of(key.rsplit('.', 1)[-1]) or '-'} | {kind} |")
        lines.append("")
    return "\n".join(lines)


def files_page(files: dict[str, set[str]]) -> str:
    seen = set().union(*files.values())
    undescribed = sorted(f for f in seen if f not in RUN_FILES)
    if undescribed:
        raise SystemExit(f"generate.py: run files without a description in RUN_FILES: {', '.join(undescribed)}")
    lines = ["# Output files", "", "What a run directory holds (each written atomically: a temporary name, then a rename). "
             "Files marked * were in every tiny run of the four scenes made for this page.", "",
             "| file | what it holds |", "| --- | --- |"]
    for name, what in RUN_FILES.items():
        mark = " *" if all(name in f for f in files.values()) else ""
        lines.append(f"| `{name}`{mark} | {what} |")
    lines += ["", "`dem2d analyze` writes `calibration.toml`, `mu_phi_points.csv`, `ell_points.csv`, `mu_phi_model.csv`, "
              "`ell_model.csv`, `ensembles.csv` into its `--out` and `analysis.toml`, `model_profiles.csv` beside each "
              "shear cell; `dem2d sweep` writes `plan.toml`, `campaign.csv`, `ensembles.csv` and, per point, "
              "`point.toml`, `run.log` and `.dem2d-point.toml` (its mark); `dem2d verify` writes `verify.toml`.", ""]
    return "\n".join(lines)


def subcommands(dem2d: str) -> list[str]:
    """The subcommands as `dem2d --help` lists them (the lines after "Subcommands:")."""
    lines = run([dem2d, "--help"]).splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Subcommands:"))
    return [line.split()[0] for line in lines[start + 1:] if line.startswith("  ") and line.strip()]


def commands_page(dem2d: str) -> str:
    lines = ["# Commands and options", "", "Each command's `--help`, as the program prints it.", "",
             "```text", run([dem2d, "--help"]).replace(dem2d, "dem2d").rstrip(), "```", ""]
    for command in subcommands(dem2d):
        lines += [f"## dem2d {command}", "", "```text", run([dem2d, command, "--help"]).replace(dem2d, "dem2d").rstrip(), "```", ""]
    return "\n".join(lines)


def exit_codes_page(dem2d: str) -> str:
    rows = [line.split(None, 1) for line in run([dem2d, "exit-codes"]).splitlines() if line.strip()]
    lines = ["# Exit codes", "", "As `dem2d exit-codes` prints them. A failure says its code and why on stderr.", "",
             "```text", run([dem2d, "exit-codes"]).rstrip(), "```", ""]
    return "\n".join(lines) if rows else ""


def python_page() -> str:
    package = os.path.join(ROOT, "python", "dem2d")
    modules = sorted(f[:-3] for f in os.listdir(package) if f.endswith(".py") and f != "__init__.py" and f != "__main__.py")
    lines = ["# The Python package `dem2d`", "", "`python/dem2d` (Debian's numpy, scipy and matplotlib): `PYTHONPATH=python` "
             "from the repository root, or installed with the program by `cmake --install`.", ""]
    for m in modules:
        lines += [f"## dem2d.{m}", "", "```{eval-rst}", f".. automodule:: dem2d.{m}", "   :members:", "```", ""]
    return "\n".join(lines)


def verdicts_page() -> str:
    """The paper reproduction's one-line verdicts: the table the results page opens with
    (docs/results/paper/README.md, which `ctest -L paper` recomputes), its links made plain."""
    import re
    text = open(os.path.join(ROOT, "docs", "results", "paper", "README.md")).read()
    table = text.split("<!-- verdict-table:begin -->")[1].split("<!-- verdict-table:end -->")[0].strip()
    return re.sub(r"\[(\d)\]\(property-\d\.md\)", r"\1", table) + "\n"


def tiers_page() -> str:
    lines = ["| tier | numerics | its budget against `reference` |", "| --- | --- | --- |"]
    for name in ("fast", "default", "reference"):
        t = tomllib.load(open(os.path.join(ROOT, "profiles", "tiers", f"{name}.toml"), "rb"))
        numerics = ", ".join(f"{section}.{k} = {v}" for section in ("numerics", "contact") for k, v in t.get(section, {}).items())
        budget = ", ".join(f"{k} {v}" for k, v in t.get("budget", {}).items()) or "(the reference itself)"
        lines.append(f"| `{name}` | {numerics} | {budget} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    dem2d = os.path.abspath(sys.argv[1])
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "docs", "reference", "generated")
    os.makedirs(out, exist_ok=True)
    with tempfile.TemporaryDirectory() as work:
        summaries, files = tiny_runs(dem2d, work)
    pages = {
        "profile.md": "# Profile keys\n\nEvery key a profile may set, from the schema (`dem2d profile --keys --markdown`): its "
                      "type, default, valid range, unit and what it does. A profile sets any subset; `dem2d profile FILE` "
                      "prints it resolved.\n" + run([dem2d, "profile", "--keys", "--markdown"]),
        "observables.md": "# Sampled observables\n\nEvery per-sample observable, from the program's registry "
                          "(`dem2d profile --observables --markdown`): its series name is the key of its mean in "
                          "`summary.toml`, of its blocking estimate in `[blocking]` and what `measure.target_observable` "
                          "may name.\n\n" + run([dem2d, "profile", "--observables", "--markdown"]),
        "summary.md": summary_page(summaries),
        "files.md": files_page(files),
        "commands.md": commands_page(dem2d),
        "exit-codes.md": exit_codes_page(dem2d),
        "python.md": python_page(),
        "verdicts.inc.md": verdicts_page(),
        "tiers.inc.md": tiers_page(),
    }
    for name, text in pages.items():
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    # what was documented, for the completeness test
    with open(os.path.join(out, "documented.json"), "w") as f:
        json.dump({"summary_keys": sorted(set().union(*[s.keys() for s in summaries.values()]))}, f)
    print(f"reference: {len(pages)} pages in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
