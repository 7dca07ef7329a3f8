"""Benchmark dashboard: reads every Google Benchmark JSON under bench/results/ (one file per
commit, written by bench/run_benchmarks.sh) and writes docs/dashboard/index.html (the page:
summary, scaling, threads, stages, history, speed-accuracy; bench/dashboard_page.py),
docs/benchmarks.md (the tables) and docs/benchmarks.png (ns/particle-step against N).

bench_laws-<commit>.json (bench/run_benchmarks.sh --laws: Hooke and Hertz side by side) feeds the
contact-law panel only.

Usage: python -m dem2d.dashboard [--results DIR] [--out DIR] [--check]   (defaults: bench/results, docs)
A file that is not valid JSON, or not a dem2d benchmark run, is refused with its name (exit 2).
--check writes nothing: it exits 1 when the newest suite run of a headline benchmark is slower than
the previous run that has it beyond both runs' spreads of repetitions (its fastest repetition slower
than the previous one's slowest), and says which."""
from __future__ import annotations

from typing import Any

import argparse
import glob
import json
import os
import re
import sys

from . import dashboard_page

from .plotting import plt

ROOT = os.getcwd()  # the repository root: the defaults are its directories


class ResultsError(Exception):
    pass


def load(path: Any, spreads: Any = None) -> Any:
    """(context, {benchmark: median row}); spreads[(file, benchmark)] = (low, high, kind) with kind
    'min-max' where the run recorded them, else 'stddev'."""
    try:
        with open(path) as f:
            data = json.load(f)
    except json.JSONDecodeError as e:
        raise ResultsError(f"{path}: not valid JSON (line {e.lineno}: {e.msg})")
    if not isinstance(data, dict) or not isinstance(data.get("context"), dict) or \
            not isinstance(data.get("benchmarks"), list):
        raise ResultsError(f"{path}: not a Google Benchmark result (needs 'context' and 'benchmarks')")
    context = data["context"]
    if "dem2d_version" not in context or "date" not in context:
        raise ResultsError(f"{path}: not a dem2d benchmark run (its context has no dem2d_version or date)")
    rows: dict[str, Any] = {}
    stats: dict[str, Any] = {}
    for b in data["benchmarks"]:
        if not isinstance(b, dict) or "name" not in b:
            raise ResultsError(f"{path}: a benchmark entry without a name")
        if not str(b.get("run_name", b["name"])).startswith("BM_"):
            raise ResultsError(f"{path}: benchmark '{b['name']}' is not one of dem2d's (BM_...)")
        name = re.sub(r"(/real_time)?(_median|_mean|_stddev|_cv|_min|_max)?$", "", b.get("run_name", b["name"]))
        aggregate = b.get("aggregate_name", "median")
        if "ns_per_particle_step" in b:
            stats.setdefault(name, {})[aggregate] = b["ns_per_particle_step"]
        if aggregate == "median":
            rows[name] = b
    if spreads is not None:
        base = os.path.basename(path)
        for name, st in stats.items():
            if "min" in st and "max" in st:
                spreads[(base, name)] = (st["min"], st["max"], "min-max")
            elif "median" in st and "stddev" in st:
                spreads[(base, name)] = (st["median"] - st["stddev"], st["median"] + st["stddev"], "stddev")
    return context, rows


def suite_runs(runs: Any) -> Any:
    """The full suite's runs (bench_step-<commit>.json, bench/run_benchmarks.sh), in order: the ones
    the summary, targets and history read. A subset (bench_stages-*, bench_laws-*: one question,
    a few benchmarks) feeds only its own panel."""
    return [r for r in runs if r[0].startswith("bench_step-") and any(n.startswith("BM_step") for n in r[2])]


def ns(rows: Any, name: Any) -> Any:
    b = rows.get(name)
    return b.get("ns_per_particle_step") if b else None


def best(rows: Any, pattern: Any) -> Any:
    """Lowest ns/particle-step among benchmarks matching the regex, and its name."""
    found = [(b["ns_per_particle_step"], n) for n, b in rows.items()
             if re.fullmatch(pattern, n) and "ns_per_particle_step" in b]
    return min(found) if found else (None, None)


def side_by_side(results: Any) -> Any:
    """lammps_compare.json and throughput.json of the results directory, where they exist."""
    out = {}
    for name in ("lammps_compare", "throughput"):
        path = os.path.join(results, name + ".json")
        if os.path.exists(path):
            with open(path) as f:
                out[name] = json.load(f)
    return out


def targets(rows: Any, extra: Any) -> Any:
    """The issue-10 targets against the latest run: (quantity, target, reached, by, met)."""
    out = []
    double_simd = r"hooke\.coulomb\.simd-avx(2|512)"
    cell, cell_name = best(rows, rf"BM_step_cell/{double_simd}/threads:1")
    out.append(("paper's cell as the walls close in (not sheared), double, friction, 1 thread (ns/particle-step)",
                "<= 15", cell, cell_name, cell is not None and cell <= 15))
    # issue 23's target is for the step the campaigns pay: the sheared steady state
    point, point_name = best(rows, rf"BM_step_campaign/{double_simd}/threads:1")
    out.append(("paper's cell sheared, a campaign point's step, double, friction, 1 thread (ns/particle-step)",
                "<= 10", point, point_name, point is not None and point <= 10))
    lammps = extra.get("lammps_compare")
    if lammps:
        ratio = lammps["speedup_simd_vs_lammps_1"]
        out.append((f"2000-grain sheared LE, SIMD 1 thread vs LAMMPS 1 rank ({lammps['date']}, {lammps['cpu']})",
                    ">= 3x", ratio, "bench/lammps_compare.sh", ratio >= 3))
        out.append(("the same against issue 23's target", ">= 4x", ratio, "bench/lammps_compare.sh", ratio >= 4))
    k32, k32_name = best(rows, rf"BM_step/{double_simd}/32000/threads:1")
    out.append(("32k, double, friction, 1 thread (ns/particle-step)", "<= 20", k32, k32_name, k32 is not None and k32 <= 20))
    for arch in ("avx2", "avx512"):
        small = ns(rows, f"BM_step/hooke.coulomb.simd-{arch}/32000/threads:1")
        large = ns(rows, f"BM_step/hooke.coulomb.simd-{arch}/2048000/threads:1")
        if small and large:
            out.append((f"2M / 32k ns per particle-step, {arch.upper()} kernel", "<= 1.3x", large / small,
                        f"simd-{arch}", large / small <= 1.3))
    # issue 23's two-thread targets, from this run's own rows (one binary, one run; the suite's waiting
    # policy is the environment's: bench/run_benchmarks.sh is run with OMP_WAIT_POLICY=passive)
    for label, one_name, goal in (("32k sheared grains", "BM_step/hooke.coulomb.simd-avx2/32000/threads:{}", 1.8),
                                  ("paper's cell sheared (a campaign point)", "BM_step_campaign/hooke.coulomb.simd-avx2/threads:{}", 1.4)):
        one, two = ns(rows, one_name.format(1)), ns(rows, one_name.format(2))
        if one and two:
            out.append((f"one run on 2 threads / 1 thread, {label}, this run", f">= {goal}x", one / two,
                        one_name.format("1|2"), one / two >= goal))
    sizes = [b["bytes_per_grain"] for b in rows.values() if "bytes_per_grain" in b]
    if sizes:
        out.append(("bytes per grain (largest)", "<= 250", max(sizes), "", max(sizes) <= 250))
    throughput = extra.get("throughput")
    if throughput:
        for case in ("paper's cell (2000 grains)", "32k sheared grains"):
            r = throughput.get(case)
            if r:
                out.append((f"two concurrent single-thread runs / one, {case} ({throughput['date']})", ">= 1.8x",
                            r["concurrent_over_one"], "bench/throughput.sh", r["concurrent_over_one"] >= 1.8))
                out.append((f"one run on 2 threads / 1 thread, {case} ({throughput['date']}, issue 10)", ">= 1.7x (32k)", r["two_threads_over_one"],
                            "bench/throughput.sh", r["two_threads_over_one"] >= 1.7))
    return out


STAGES = [("ns_kick_drift", "kick + drift"), ("ns_rebuild", "rebuild"), ("ns_contacts", "contact forces"),
          ("ns_walls_bodies", "walls + body forces"), ("ns_kick", "second kick"), ("ns_guards", "guards")]


def stage_table(runs: Any) -> Any:
    """What each scene pays per stage (BM_stages of the newest run that has them)."""
    for name, context, rows in reversed(runs):
        stages = {n: b for n, b in rows.items() if n.startswith("BM_stages/")}
        if stages:
            break
    else:
        return []
    out = ["", f"## What each scene pays, by stage ({name}, 1 thread, ns/particle-step)", "",
           "A stage a scene does not use costs nothing: no walls or bands, no body-force pass; no shear, "
           "no image arithmetic; f = 0, no tangential history or spin update.", "",
           "| scene | " + " | ".join(label for _, label in STAGES) + " | total | bytes/grain |",
           "| --- |" + " ---: |" * (len(STAGES) + 2)]
    for n, b in sorted(stages.items()):
        cells = [f"{b[k]:.2f}" if k in b else "" for k, _ in STAGES]
        out.append(f"| `{n.split('/', 1)[1]}` | " + " | ".join(cells) +
                   f" | {b.get('ns_per_particle_step', 0):.2f} | {b.get('bytes_per_grain', 0):.0f} |")
    return out


def law_table(runs: Any) -> Any:
    """Hertz against Hooke (issue 27), from the newest run that measured both laws."""
    for name, _, rows in reversed(runs):
        ratios = dashboard_page.law_ratios(rows)
        if ratios:
            break
    else:
        return []
    out = ["", f"## Hertz against Hooke ({name}, one run, medians)", "",
           "| benchmark (law left out) | Hooke | Hertz | Hertz / Hooke |", "| --- | ---: | ---: | ---: |"]
    for n, (hooke, hertz) in sorted(ratios.items()):
        unit = "ns/particle-step" if n.startswith("BM_step") else "us"
        out.append(f"| `{n}` | {hooke:.3g} {unit} | {hertz:.3g} {unit} | {hertz / hooke:.3f} |")
    return out


# the benchmarks a regression of which fails --check: the step of the double SIMD kernels, one thread
HEADLINE = (r"BM_step/h(ooke|ertz)\.(coulomb|frictionless)\.simd-avx(2|512)/\d+/threads:1"
            r"|BM_step_campaign/hooke\.coulomb\.simd-avx(2|512)/threads:1")


def regressions(runs: Any, spreads: Any) -> tuple[list[str], list[str]]:
    """(findings, compared): each headline benchmark of the newest suite run against the previous run
    that has it; a finding where the newest fastest repetition is slower than the previous slowest."""
    suites = suite_runs(runs)
    if len(suites) < 2:
        return [], []
    newest_file, _, newest = suites[-1]
    findings, compared = [], []
    for name in sorted(n for n in newest if re.fullmatch(HEADLINE, n)):
        earlier = [(f, rows) for f, _, rows in suites[:-1] if ns(rows, name) is not None]
        if not earlier or ns(newest, name) is None:
            continue
        previous_file, previous = earlier[-1]
        now_low, _, _ = spreads.get((newest_file, name), (ns(newest, name),) * 3)
        _, before_high, _ = spreads.get((previous_file, name), (ns(previous, name),) * 3)
        line = (f"{name}: {ns(newest, name):.2f} ns/particle-step in {newest_file} against "
                f"{ns(previous, name):.2f} in {previous_file}")
        compared.append(line)
        if now_low > before_high:
            findings.append(f"{line}: slower beyond the spreads ({now_low:.2f} > {before_high:.2f})")
    return findings, compared


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="dem2d benchmark dashboard")
    parser.add_argument("--results", default=os.path.join(ROOT, "bench", "results"))
    parser.add_argument("--out", default=os.path.join(ROOT, "docs"))
    parser.add_argument("--check", action="store_true", help="exit 1 on a regression of a headline benchmark")
    args = parser.parse_args(argv)
    # Google Benchmark runs: bench_step-<commit>.json (the suite), bench_stages-<commit>.json (stages only)
    files = glob.glob(os.path.join(args.results, "bench_*.json"))
    if not files:
        print(f"dashboard: no benchmark results under {args.results} (run bench/run_benchmarks.sh)", file=sys.stderr)
        sys.exit(2)
    # in the order they were measured (the run's own date: a fresh clone's file times are all alike)
    spreads: dict[Any, Any] = {}
    try:
        runs = sorted(((os.path.basename(f), *load(f, spreads)) for f in files), key=lambda r: str(r[1].get("date", "")))
    except ResultsError as e:
        print(f"dashboard: refused: {e}", file=sys.stderr)
        sys.exit(2)
    if args.check:
        findings, compared = regressions(runs, spreads)
        for line in compared:
            print("dashboard --check:", line)
        for line in findings:
            print("dashboard --check: REGRESSION", line, file=sys.stderr)
        if not compared:
            print("dashboard --check: fewer than two suite runs share a headline benchmark: nothing compared")
        sys.exit(1 if findings else 0)
    suites = suite_runs(runs)
    name, context, latest = suites[-1] if suites else runs[-1]
    lines = ["# dem2d benchmarks", "",
             f"Latest: `{name}` (git {context.get('git_hash', '?')}, {context.get('simd_architectures', '?')}, "
             f"{context.get('num_cpus', '?')} CPUs, host {context.get('host_name', '?')}). Medians of the repetitions; "
             "timings on a shared machine are noisy: compare ratios within one run.", "",
             "| benchmark | time per iteration (us) | ns/particle-step | contacts/s | bytes/grain |",
             "| --- | ---: | ---: | ---: | ---: |"]
    for bench_name, b in sorted(latest.items()):
        def fmt(key: Any, spec: Any) -> Any:
            return format(b[key], spec) if key in b else ""
        lines.append(f"| `{bench_name}` | {b.get('real_time', 0):.1f} | {fmt('ns_per_particle_step', '.2f')} | "
                     f"{fmt('contacts_per_s', '.3g')} | {fmt('bytes_per_grain', '.0f')} |")
    extra = side_by_side(args.results)
    block = ["## Targets (issue 10) against this run", "",
             "| quantity | target | reached | by | met |", "| --- | --- | ---: | --- | --- |"]
    for quantity, goal, value, by, met in targets(latest, extra):
        shown = "not measured" if value is None else f"{value:.3g}"
        block.append(f"| {quantity} | {goal} | {shown} | `{by or ''}` | {'yes' if met else 'no'} |")
    lammps = extra.get("lammps_compare")
    if lammps:
        block += ["", f"### Side by side with LAMMPS ({lammps['date']}, {lammps['cpu']}, git {lammps['git']})", "",
                  f"{lammps['state']}; {lammps['steps']} steps, {lammps['repetitions']} alternating repetitions, "
                  f"medians; LAMMPS {lammps['lammps']}.", "",
                  "| code | ns/particle-step | LAMMPS 1 rank / code |", "| --- | ---: | ---: |"]
        base = lammps["median"]["LAMMPS 1 rank"]
        for code, value in lammps["median"].items():
            block.append(f"| {code} | {value:.1f} | {base / value:.2f} |")
    block += stage_table(runs)
    block += law_table(runs)
    block += ["", "Where the time goes and why targets are missed (perf profile): "
              "`docs/history/performance.md`.", "", "## All benchmarks", ""]
    lines[4:4] = block
    lines += ["", "## History (ns/particle-step of BM_step)", ""]
    step_names = sorted({n for _, _, rows in suites for n in rows if n.startswith("BM_step")})
    lines.append("| benchmark | " + " | ".join(r[0].replace(".json", "") for r in suites) + " |")
    lines.append("| --- |" + " ---: |" * len(suites))
    for n in step_names:
        cells = [f"{rows[n]['ns_per_particle_step']:.1f}" if n in rows and "ns_per_particle_step" in rows[n] else ""
                 for _, _, rows in suites]
        lines.append(f"| `{n}` | " + " | ".join(cells) + " |")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "benchmarks.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    # the summary figure: Hooke in double precision only (the reference and each SIMD width, both
    # frictions, 1 and 2 threads); Hertz and the reduced precisions have their own dashboard panels
    fig, ax = plt.subplots(figsize=(9, 4.5))
    series: dict[Any, Any] = {}
    for bench_name, b in latest.items():
        m = re.match(r"BM_step/(hooke\.[a-z]+\.(reference|simd-avx(2|512)))/(\d+)/threads:(\d+)", bench_name)
        if m and "ns_per_particle_step" in b:
            series.setdefault((m.group(1), m.group(5)), []).append((int(m.group(4)), b["ns_per_particle_step"]))
    for (kernel, threads), points in sorted(series.items()):
        points.sort()
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-" if threads == "1" else "s--",
                label=f"{kernel}, {threads} thread{'s' if threads != '1' else ''}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("grains N")
    ax.set_ylabel("ns per particle-step")
    ax.set_title(f"dense sheared packing, full step, Hooke, double ({name})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "benchmarks.png"), dpi=110)
    page, panels = dashboard_page.render(ROOT, runs, suites, spreads, targets(latest, extra), extra,
                                         os.path.join(args.out, "dashboard"))
    print(f"wrote {page} ({len(panels)} panels), {args.out}/benchmarks.md and {args.out}/benchmarks.png")


if __name__ == "__main__":
    main()
