"""Fails when the built manual's reference misses something the program has (ctest docs.reference-complete):
every profile key (`dem2d profile --keys`), every subcommand and each of its options (`--help`), every
exit code (`dem2d exit-codes`), every summary.toml entry, sampled series and run-directory file of runs
made here (one per scene, one that chooses its own length, one resumed), and every module of the Python
package. The
lists come from the program and from runs this script makes itself, not from docs/reference/generate.py,
so a page that generate.py forgets to fill is caught.

usage: /usr/bin/python3 docs/check_reference.py DEM2D HTML_DIR
"""
from __future__ import annotations

import html.parser
import os
import re
import subprocess
import sys
import tempfile
import tomllib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


class SectionText(html.parser.HTMLParser):
    """A page's text, whole and per <section id=...> (the innermost section a piece of text is in)."""

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str | None] = []
        self.sections: dict[str, list[str]] = {}
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "section":
            self.stack.append(dict(attrs).get("id"))

    def handle_endtag(self, tag: str) -> None:
        if tag == "section" and self.stack:
            self.stack.pop()

    def handle_data(self, data: str) -> None:
        self.text.append(data)
        for section in self.stack:
            if section:
                self.sections.setdefault(section, []).append(data)


def page(html_dir: str, name: str) -> SectionText:
    path = os.path.join(html_dir, "reference", "generated", name + ".html")
    parser = SectionText()
    parser.feed(open(path, encoding="utf-8").read())
    return parser


def missing(text: str, names: list[str]) -> list[str]:
    """The names that do not occur in text as a whole word (`mu` is not found inside `mu_err`)."""
    return [n for n in names if not re.search(r"(?<![\w.-])" + re.escape(n) + r"(?![\w])", text)]


def program(dem2d: str, *args: str) -> str:
    return subprocess.run([dem2d, *args], check=True, capture_output=True, text=True).stdout


def flatten(table: dict, prefix: str = "") -> list[str]:
    keys: list[str] = []
    for key, value in table.items():
        keys += flatten(value, prefix + key + ".") if isinstance(value, dict) else [prefix + key]
    return keys


def runs(dem2d: str, work: str) -> tuple[set[str], set[str]]:
    """summary.toml entries and file names of small runs of every scene, made here."""
    le, cell = os.path.join(ROOT, "tests", "campaigns", "le.toml"), os.path.join(ROOT, "tests", "campaigns", "cell.toml")
    quick = ["output.plots=false", "measure.duration=2.0"]
    made = {
        "packing": [os.path.join(ROOT, "profiles", "default.toml"), "scene.grains=60", "scene.lx=10.0", "scene.lz=10.0",
                    "preparation.max_time=3.0"],
        "le_adaptive": [le, "measure.target_observable=packing_fraction", "measure.max_duration=4.0"],
        "cell_frozen": [cell, "measure.transient=0.0"],
        "micro": [cell, "scene.type=microrheometer", "shear_cell.h_m=1.5", "shear_cell.yield_band=-0.3"],
        "interrupted": [le, "measure.duration=3.0", "output.checkpoint_interval=500"],
    }
    keys, files = set(), set()
    for name, (profile, *sets) in made.items():
        out = os.path.join(work, name)
        args = [dem2d, "run", profile, "--out", out, "--quiet"]
        for s in quick + sets:
            args += ["--set", s]
        made_run = subprocess.run(args, capture_output=True, text=True)
        if made_run.returncode != 0:
            raise SystemExit(f"check_reference: {' '.join(args)}: exit {made_run.returncode}\n{made_run.stderr}")
        if name == "interrupted":  # resumed from its own checkpoint: what a resumed run's summary holds
            os.remove(os.path.join(out, "summary.toml"))
            subprocess.run([dem2d, "resume", out, "--quiet"], check=True, capture_output=True)
        keys |= set(flatten(tomllib.load(open(os.path.join(out, "summary.toml"), "rb"))))
        files |= set(os.listdir(out))
    return keys, files


def main() -> int:
    dem2d, html_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    gaps: list[str] = []

    profile_page = "".join(page(html_dir, "profile").text)
    keys = [line.split()[0] for line in program(dem2d, "profile", "--keys").splitlines()[1:] if line.strip()]
    # the check itself must be able to fail: a page without a key reports it
    assert missing(profile_page.replace(keys[0], ""), keys[:1]) == keys[:1], "check_reference cannot see a missing key"
    gaps += [f"profile key {k}" for k in missing(profile_page, keys)]

    commands = page(html_dir, "commands")
    help_lines = program(dem2d, "--help").splitlines()
    start = next(i for i, line in enumerate(help_lines) if line.startswith("Subcommands:"))
    subcommands = [line.split()[0] for line in help_lines[start + 1:] if line.startswith("  ") and line.strip()]
    for command in subcommands:
        section = "".join(commands.sections.get("dem2d-" + command, []))
        if not section:
            gaps.append(f"command {command} (no section dem2d-{command})")
            continue
        options = sorted(set(re.findall(r"(?<![\w-])--[a-z][\w-]*", program(dem2d, command, "--help"))))
        gaps += [f"option {command} {o}" for o in missing(section, options)]

    exit_page = "".join(page(html_dir, "exit-codes").text)
    for line in program(dem2d, "exit-codes").splitlines():
        if line.strip() and line.split()[0] not in exit_page:
            gaps.append(f"exit code {line.split()[0]}")

    with tempfile.TemporaryDirectory() as work:
        summary_keys, run_files = runs(dem2d, work)
    gaps += [f"summary entry {k}" for k in missing("".join(page(html_dir, "summary").text), sorted(summary_keys))]
    # every series the runs sampled (their [blocking] entries) is in the sampled observables' page
    series = sorted({k[len("blocking."):-len("_reliable")] for k in summary_keys
                     if k.startswith("blocking.") and k.endswith("_reliable")})
    gaps += [f"sampled observable {s}" for s in missing("".join(page(html_dir, "observables").text), series)]
    gaps += [f"run file {f}" for f in missing("".join(page(html_dir, "files").text), sorted(run_files))]

    package = os.path.join(ROOT, "python", "dem2d")
    modules = sorted("dem2d." + f[:-3] for f in os.listdir(package) if f.endswith(".py") and not f.startswith("__"))
    gaps += [f"python module {m}" for m in missing("".join(page(html_dir, "python").text), modules)]

    for gap in gaps:
        print("missing from the built reference:", gap)
    print(f"reference: {len(keys)} profile keys, {len(subcommands)} commands, {len(summary_keys)} summary entries, "
          f"{len(run_files)} run files, {len(modules)} modules checked; {len(gaps)} missing")
    return 1 if gaps else 0


if __name__ == "__main__":
    sys.exit(main())
