"""The benchmark dashboard as one static page (docs/dashboard/index.html): a summary row, then
panels drawn with matplotlib and embedded as PNG (the page opens from the file system, needs no
server and no network, and prints as it shows).

Rules the page keeps: figures of two machines never share an axis without saying so (the
history panel draws only the latest run's machine and names the runs it leaves out); ratios
measured within one run are the headline; absolute times are labelled with their machine."""
from __future__ import annotations

from typing import Any

import csv
import html
import io
import os
import re

from .plotting import plt

# one colour per kernel variant, everywhere on the page
VARIANT_COLOURS = {"reference": "#444444", "simd-avx2": "#1f77b4", "simd-avx512": "#d62728",
                   "simd-sse2": "#2ca02c", "simd-avx": "#9467bd"}
STAGES = [("ns_kick_drift", "kick + drift"), ("ns_rebuild", "rebuild"), ("ns_contacts", "contact forces"),
          ("ns_walls_bodies", "walls + body forces"), ("ns_kick", "second kick"), ("ns_guards", "guards")]


def machine_of(context: Any) -> Any:
    """What makes two runs' absolute times comparable: CPU model, host and core count."""
    return (context.get("cpu_model", "unknown CPU (not recorded)"), context.get("host_name", "?"),
            context.get("num_cpus", "?"))


def machine_label(context: Any) -> Any:
    cpu, host, cpus = machine_of(context)
    return f"{cpu}, {cpus} CPUs, host {host}"


def split_kernel(kernel: Any) -> Any:
    """'hooke.coulomb.simd-avx2.mixed' -> ('coulomb', 'simd-avx2', 'mixed')."""
    parts = kernel.split(".")
    friction = parts[1] if len(parts) > 1 else "?"
    variant = parts[2] if len(parts) > 2 else "?"
    precision = parts[3] if len(parts) > 3 else "double"
    return friction, variant, precision


def finish(fig: Any, ax: Any, xlabel: Any, ylabel: Any, title: Any, log_x: Any = False, log_y: Any = True, grid: Any = True) -> Any:
    """The styling every panel shares: labels, log axes, grid, the legend outside the axes."""
    if log_x:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if grid:
        ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()


def figure_png(fig: Any) -> bytes:
    """The figure as PNG bytes; the page links each panel's figure as a file of its own beside it (a page
    with the figures inlined was over a megabyte, and its history diffs were unreadable)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=70)
    plt.close(fig)
    return buffer.getvalue()


def law_of(kernel: Any) -> Any:
    """'hertz.coulomb.simd-avx2' -> 'hertz' (the contact law, kernels/contact_law.hpp)."""
    return kernel.split(".")[0]


def scaling_series(rows: Any) -> Any:
    """{(law, friction, precision): {(variant, threads): [(N, ns/particle-step)]}} of one run."""
    series: dict[Any, Any] = {}
    for bench_name, b in rows.items():
        m = re.match(r"BM_step/([^/]+)/(\d+)/threads:(\d+)$", bench_name)
        if m and "ns_per_particle_step" in b:
            friction, variant, precision = split_kernel(m.group(1))
            series.setdefault((law_of(m.group(1)), friction, precision), {}).setdefault(
                (variant, int(m.group(3))), []).append((int(m.group(2)), b["ns_per_particle_step"]))
    return series


def scaling_panels(suites: Any) -> Any:
    """ns/particle-step against N, one panel per (law, friction, precision), variant x threads,
    each from the newest run that measured it (named under the panel)."""
    chosen: dict[Any, Any] = {}
    for name, context, rows in reversed(suites):
        for key, curves in scaling_series(rows).items():
            chosen.setdefault(key, (name, context, curves))
    panels = []
    order = lambda kv: (kv[0][0] != "hooke", kv[0][1], kv[0][2] != "double", kv[0][2])  # noqa: E731
    for (law, friction, precision), (name, context, curves) in sorted(chosen.items(), key=order):
        fig, ax = plt.subplots(figsize=(8.5, 3.6))
        for (variant, threads), points in sorted(curves.items()):
            points.sort()
            ax.plot([p[0] for p in points], [p[1] for p in points], "o-" if threads == 1 else "s--",
                    color=VARIANT_COLOURS.get(variant, "#8c564b"),
                    label=f"{variant}, {threads} thread{'s' if threads > 1 else ''}")
        finish(fig, ax, "grains N", "ns per particle-step",
               f"{law}, {friction}, {precision}: dense sheared packing, full step", log_x=True)
        panels.append((f"scaling-{law}-{friction}-{precision}", f"Scaling: {law}, {friction}, {precision}",
                       f"Run {name} ({context.get('date', '?')}), {machine_label(context)}. Medians of the repetitions.",
                       figure_png(fig)))
    return panels


def law_ratios(rows: Any) -> Any:
    """Hertz against Hooke in one run: {benchmark with the law left out: (hooke ns, hertz ns)} for
    every benchmark both laws ran with the same friction, variant, precision, size and threads."""
    out: dict[Any, Any] = {}
    for bench_name, b in rows.items():
        if not bench_name.startswith(("BM_step", "BM_pairs")) or "/hertz." not in bench_name:
            continue
        twin = rows.get(bench_name.replace("/hertz.", "/hooke."))
        value = b.get("ns_per_particle_step", b.get("real_time"))
        base = twin.get("ns_per_particle_step", twin.get("real_time")) if twin else None
        if value and base:
            out[bench_name.replace("/hertz.", "/")] = (base, value)
    return out


def laws_panel(runs: Any) -> Any:
    """The Hertz kernel's cost beside Hooke's (issue 27): the ratio per benchmark, from the newest
    run that measured both laws."""
    for name, context, rows in reversed(runs):
        ratios = law_ratios(rows)
        if ratios:
            break
    else:
        return None
    labels = sorted(ratios)
    fig, ax = plt.subplots(figsize=(8.5, 0.6 + 0.28 * len(labels)))
    values = [ratios[n][1] / ratios[n][0] for n in labels]
    ax.barh(labels, values, color=["C3" if v > 1.1 else "C0" for v in values])
    ax.axvline(1.0, color="k", lw=0.8)
    for y, (n, v) in enumerate(zip(labels, values)):
        ax.text(v, y, f" {v:.2f}  ({ratios[n][0]:.3g} -> {ratios[n][1]:.3g})", va="center", fontsize=7)
    ax.set_xlim(0, max(values) * 1.6)
    ax.tick_params(axis="y", labelsize=7)
    ax.set_xlabel("Hertz / Hooke time (same friction, variant, size, threads; ns/particle-step or us)")
    ax.set_title("The Hertz law's cost: its square root and division per contact")
    fig.tight_layout()
    return ("laws", "Contact laws: Hertz against Hooke",
            f"Run {name} ({context.get('date', '?')}), {machine_label(context)}. Medians of the repetitions; each bar "
            "is a ratio within that run (BM_step in ns/particle-step, BM_pairs in us per pass).", figure_png(fig))


def throughput_panel(extra: Any) -> Any:
    t = extra.get("throughput")
    if not t:
        return None
    cases = [k for k, v in t.items() if isinstance(v, dict) and "concurrent_over_one" in v]
    fig, ax = plt.subplots(figsize=(8.5, 3.4))
    width = 0.35
    for k, case in enumerate(cases):
        r = t[case]
        ax.bar(k - width / 2, r["concurrent_over_one"], width, color="#1f77b4",
               label="two single-thread runs at once / one run" if k == 0 else None)
        ax.bar(k + width / 2, r["two_threads_over_one"], width, color="#ff7f0e",
               label="one run on two threads / one thread" if k == 0 else None)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(range(len(cases)))
    ax.set_xticklabels(cases)
    finish(fig, ax, "", "throughput ratio (grain-steps/s)", "Two cores: concurrent runs against threads",
           log_y=False, grid=False)
    return ("throughput", "Threads and concurrent runs",
            f"bench/throughput.sh, {t.get('date', '?')}, {t.get('cpu', '?')}, {t.get('cores', '?')} cores, "
            f"git {t.get('git', '?')}; ratios within one run.", figure_png(fig))


def stages_panel(runs: Any) -> Any:
    for name, context, rows in reversed(runs):
        stages = {n.split("/", 1)[1]: b for n, b in rows.items() if n.startswith("BM_stages/")}
        if stages:
            break
    else:
        return None
    fig, ax = plt.subplots(figsize=(8.5, 3.6))
    scenes = sorted(stages)
    bottom = [0.0] * len(scenes)
    colours = plt.get_cmap("tab10")
    for k, (key, label) in enumerate(STAGES):
        values = [stages[s].get(key, 0.0) for s in scenes]
        ax.barh(scenes, values, left=bottom, color=colours(k), label=label)
        bottom = [b + v for b, v in zip(bottom, values)]
    finish(fig, ax, "ns per particle-step (1 thread)", "", "What each scene pays, stage by stage", log_y=False, grid=False)
    return ("stages", "Cost of each stage", f"Run {name}, {machine_label(context)}.", figure_png(fig))


def headline_names(rows: Any) -> Any:
    """The history's headline benchmarks: the paper's cell (as the walls close in, and sheared: a
    campaign point's step) and the dense packing at 32k and 2M,
    friction, double, one thread, for each SIMD variant present."""
    out = []
    for n in sorted(rows):
        if re.fullmatch(r"BM_step_(cell|campaign)/hooke\.coulomb\.simd-[a-z0-9]+/threads:1", n) or \
                re.fullmatch(r"BM_step/hooke\.coulomb\.simd-[a-z0-9]+/(32000|2048000)/threads:1", n):
            out.append(n)
    return out


def history_panel(suites: Any, spreads: Any) -> Any:
    """Headline benchmarks across commits, the latest run's machine only, with the spread of the
    repetitions (min-max where recorded, else +-1 standard deviation, drawn dashed)."""
    if not suites:
        return None, []
    latest_machine = machine_of(suites[-1][1])
    same = [s for s in suites if machine_of(s[1]) == latest_machine]
    left_out = [s[0] for s in suites if machine_of(s[1]) != latest_machine]
    names = headline_names(suites[-1][2])[:8]
    fig, ax = plt.subplots(figsize=(8.5, 3.8))
    for name in names:
        xs, ys, lo, hi, kinds = [], [], [], [], []
        for k, (run, context, rows) in enumerate(same):
            b = rows.get(name)
            if not b or "ns_per_particle_step" not in b:
                continue
            median = b["ns_per_particle_step"]
            low, high, kind = spreads.get((run, name), (None, None, None))
            xs.append(k)
            ys.append(median)
            lo.append(median - low if low is not None else 0)
            hi.append(high - median if high is not None else 0)
            kinds.append(kind)
        friction, variant, _ = split_kernel(name.split("/")[1])
        label = name.replace("BM_", "").replace("/threads:1", "").replace("hooke.coulomb.", "")
        container = ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o-", capsize=3, label=label,
                                color=VARIANT_COLOURS.get(variant), alpha=0.9 if "cell" in name else 0.6)
        if any(k == "stddev" for k in kinds):
            for bar in container[2]:
                bar.set_linestyle("--")
    ax.set_xticks(range(len(same)))
    ax.set_xticklabels([s[1].get("git_hash", s[0]) for s in same], rotation=30, fontsize=8)
    finish(fig, ax, "commit (in the order measured)", "ns per particle-step", "History of the headline benchmarks")
    note = (f"Runs on {machine_label(suites[-1][1])} only. Bars: min-max of the repetitions where recorded, "
            "dashed: +-1 standard deviation (older runs kept aggregates only).")
    if left_out:
        note += " Not drawn (another machine): " + ", ".join(left_out) + "."
    return ("history", "History across commits", note, figure_png(fig)), left_out


def speed_accuracy_panel(root: Any) -> Any:
    path = os.path.join(root, "docs", "results", "speed_accuracy", "errors.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["observable"] == "mu" and r["against"] == "knob"]
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(8.5, 3.8))
    markers = {"n_c": "o", "kn": "s", "precision": "^", "skin": "v", "sample_interval": "D"}
    for knob in sorted({r["knob"] for r in rows}):
        pts = [(float(r["cost_per_t0_vs_default"]), abs(float(r["relative"])))
               for r in rows if r["knob"] == knob and r["cost_per_t0_vs_default"] and r["relative"]]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], markers.get(knob, "o"), label=knob, alpha=0.8)
    finish(fig, ax, "cost per t0 of simulated time / default tier (measured)",
           "|relative error of mu|\n(vs the knob's converged value)", "Speed against accuracy (the trade-off study)",
           log_x=True)
    return ("speed-accuracy", "Speed against accuracy",
            "docs/results/speed_accuracy/errors.csv (docs/speed_accuracy.md): every knob one at a time, "
            "Lees-Edwards mu at I = 0.1 and 0.01, f = 0.4 and 0.", figure_png(fig))


def summary_rows(name: Any, context: Any, target_rows: Any, extra: Any) -> Any:
    """(key, label, value text, value number or None, note) for the summary table."""
    out = [("commit", "latest commit", context.get("git_hash", "?"), None, name),
           ("date", "measured", context.get("date", "?"), None, ""),
           ("machine", "machine", machine_label(context), None,
            f"{context.get('compiler', 'compiler not recorded')}; flags: {context.get('compile_flags', 'not recorded')}")]
    for k, (quantity, goal, value, by, met) in enumerate(target_rows):
        shown = "not measured" if value is None else f"{value:.3g}"
        out.append((f"target-{k}", quantity, shown, value, f"target {goal}: {'met' if met else 'missed'}"))
    return out


def render(root: Any, runs: Any, suites: Any, spreads: Any, target_rows: Any, extra: Any, out_dir: Any) -> Any:
    name, context, latest = suites[-1] if suites else runs[-1]
    panels = scaling_panels(suites or runs)
    history, _ = history_panel(suites, spreads)
    for p in (throughput_panel(extra), stages_panel(runs), laws_panel(runs), history, speed_accuracy_panel(root)):
        if p:
            panels.append(p)
    summary = summary_rows(name, context, target_rows, extra)
    lines = ["<!DOCTYPE html>", "<html lang=\"en\"><head><meta charset=\"utf-8\">",
             "<title>dem2d benchmark dashboard</title>",
             "<style>body{font-family:sans-serif;max-width:1150px;margin:1em auto;color:#222}"
             "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;font-size:14px}"
             "td.met{background:#e3f4e3}td.missed{background:#f8e1e1}section.panel{margin:1.2em 0;page-break-inside:avoid}"
             "section.panel img{display:block;width:850px}p.note{font-size:13px;color:#555;margin:0.2em 0}</style>",
             "</head><body>", "<h1>dem2d benchmarks</h1>",
             "<p class=\"note\">Generated by <code>bench/dashboard.py</code> from <code>bench/results/*.json</code>. "
             "Timings on a shared machine are noisy: the ratios measured within one run are the headline; absolute "
             "times hold for the machine named with them.</p>",
             "<section id=\"summary\"><h2>Summary</h2><table id=\"summary-table\"><tr><th>quantity</th><th>value</th><th></th></tr>"]
    for key, label, text, value, note in summary:
        cls = ""
        if note.endswith("met"):
            cls = " class=\"met\""
        elif note.endswith("missed"):
            cls = " class=\"missed\""
        number = "" if value is None else f" data-value=\"{value!r}\""
        lines.append(f"<tr><td>{html.escape(label)}</td><td data-key=\"{key}\"{number}{cls}>{html.escape(text)}</td>"
                     f"<td>{html.escape(note)}</td></tr>")
    lines.append("</table></section>")
    os.makedirs(out_dir, exist_ok=True)
    for key, title, note, png in panels:
        with open(os.path.join(out_dir, f"panel-{key}.png"), "wb") as f:
            f.write(png)
        lines.append(f"<section class=\"panel\" id=\"panel-{key}\"><h2>{html.escape(title)}</h2>"
                     f"<p class=\"note\">{html.escape(note)}</p><img alt=\"{html.escape(title)}\" "
                     f"src=\"panel-{key}.png\"></section>")
    # where each panel's figure lies on the page, for the browser test (no effect on reading)
    lines.append("<pre id=\"layout\" hidden></pre><script>window.addEventListener('load',function(){"
                 "var out={};document.querySelectorAll('section.panel img').forEach(function(img){"
                 "var r=img.getBoundingClientRect();out[img.parentElement.id]=[r.left,r.top+window.scrollY,r.width,r.height];});"
                 "document.getElementById('layout').textContent=JSON.stringify(out);});</script>")
    lines.append("</body></html>")
    path = os.path.join(out_dir, "index.html")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path, [p[0] for p in panels]
