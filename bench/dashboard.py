#!/usr/bin/python3
"""Benchmark dashboard: reads every Google Benchmark JSON under bench/results/ (one file per
commit, written by bench/run_benchmarks.sh) and writes docs/benchmarks.md (latest results and
the history across commits of ns/particle-step) and docs/benchmarks.png (ns/particle-step
against N, 1 and 2 threads, for each kernel)."""
import glob
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load(path):
    with open(path) as f:
        data = json.load(f)
    context = data.get("context", {})
    rows = {}
    for b in data.get("benchmarks", []):
        if b.get("aggregate_name", "median") != "median":
            continue
        name = re.sub(r"(/real_time)?(_median)?$", "", b.get("run_name", b["name"]))
        rows[name] = b
    return context, rows


def main():
    files = sorted(glob.glob(os.path.join(ROOT, "bench", "results", "*.json")), key=os.path.getmtime)
    if not files:
        sys.exit("no benchmark results under bench/results/ (run bench/run_benchmarks.sh)")
    runs = [(os.path.basename(f), *load(f)) for f in files]
    name, context, latest = runs[-1]
    lines = ["# dem2d benchmarks", "",
             f"Latest: `{name}` (git {context.get('git_hash', '?')}, {context.get('simd_architectures', '?')}, "
             f"{context.get('num_cpus', '?')} CPUs, host {context.get('host_name', '?')}). Medians of the repetitions; "
             "timings on a shared machine are noisy: compare ratios within one run.", "",
             "| benchmark | time per iteration (us) | ns/particle-step | contacts/s | bytes/grain |",
             "| --- | ---: | ---: | ---: | ---: |"]
    for bench_name, b in sorted(latest.items()):
        def fmt(key, spec):
            return format(b[key], spec) if key in b else ""
        lines.append(f"| `{bench_name}` | {b.get('real_time', 0):.1f} | {fmt('ns_per_particle_step', '.2f')} | "
                     f"{fmt('contacts_per_s', '.3g')} | {fmt('bytes_per_grain', '.0f')} |")
    lines += ["", "## History (ns/particle-step of BM_step)", ""]
    step_names = sorted({n for _, _, rows in runs for n in rows if n.startswith("BM_step")})
    lines.append("| benchmark | " + " | ".join(r[0].replace(".json", "") for r in runs) + " |")
    lines.append("| --- |" + " ---: |" * len(runs))
    for n in step_names:
        cells = [f"{rows[n]['ns_per_particle_step']:.1f}" if n in rows and "ns_per_particle_step" in rows[n] else ""
                 for _, _, rows in runs]
        lines.append(f"| `{n}` | " + " | ".join(cells) + " |")
    os.makedirs(os.path.join(ROOT, "docs"), exist_ok=True)
    with open(os.path.join(ROOT, "docs", "benchmarks.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    series = {}
    for bench_name, b in latest.items():
        m = re.match(r"BM_step/([^/]+)/(\d+)/threads:(\d+)", bench_name)
        if m and "ns_per_particle_step" in b:
            series.setdefault((m.group(1), m.group(3)), []).append((int(m.group(2)), b["ns_per_particle_step"]))
    for (kernel, threads), points in sorted(series.items()):
        points.sort()
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-" if threads == "1" else "s--",
                label=f"{kernel}, {threads} thread{'s' if threads != '1' else ''}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("grains N")
    ax.set_ylabel("ns per particle-step")
    ax.set_title(f"dense sheared packing, full step ({name})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "benchmarks.png"), dpi=110)
    print("wrote docs/benchmarks.md and docs/benchmarks.png")


if __name__ == "__main__":
    main()
