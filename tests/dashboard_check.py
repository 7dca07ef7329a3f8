"""Checks of the dashboard page for tests/dashboard_browser.sh: every panel's region of the
screenshot is drawn, and the summary row's numbers are the ones computed here, independently of
bench/dashboard.py, from the committed JSON files.
Usage: dashboard_check.py SOURCE_DIR DOM_HTML SCREENSHOT_PNG"""
import glob
import json
import os
import re
import sys

import matplotlib.image as mpimg

src, dom_path, shot_path = sys.argv[1:4]
dom = open(dom_path).read()
failures = []

# 1. every panel renders: its image region holds a drawing (not blank, not one colour)
layout = json.loads(re.search(r'<pre id="layout" hidden="">(.*?)</pre>', dom).group(1))
if len(layout) < 5:
    failures.append(f"only {len(layout)} panels on the page")
shot = mpimg.imread(shot_path)[:, :, :3]
for panel, (left, top, width, height) in layout.items():
    region = shot[int(top):int(top + height), int(left):int(left + width)]
    if region.size == 0 or height < 100:
        failures.append(f"{panel}: empty region {width}x{height}")
        continue
    ink = (region.mean(axis=2) < 0.9).mean()  # fraction of pixels that are not near white
    if not (0.01 < ink < 0.9) or region.std() < 0.05:
        failures.append(f"{panel}: looks blank (ink {ink:.3f}, std {region.std():.3f})")

# 2. the summary row against the JSON
values = {m.group(1): float(m.group(2)) for m in re.finditer(r'data-key="([^"]+)" data-value="([^"]+)"', dom)}
labels = {m.group(1): m.group(2) for m in re.finditer(r'<td>([^<]+)</td><td data-key="([^"]+)"', dom)}
by_label = {label: values.get(key) for label, key in labels.items()}


def median_rows(path):
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            rows[re.sub(r"(/real_time)?_median$", "", b["name"])] = b
    return rows


suites = []
for path in glob.glob(os.path.join(src, "bench", "results", "bench_step-*.json")):
    data = json.load(open(path))
    suites.append((data["context"]["date"], path))
latest = median_rows(sorted(suites)[-1][1])
def fastest(pattern):
    return min(b["ns_per_particle_step"] for n, b in latest.items() if re.fullmatch(pattern, n))


expected = {
    "paper's cell as the walls close in (not sheared), double, friction, 1 thread (ns/particle-step)":
        fastest(r"BM_step_cell/hooke\.coulomb\.simd-avx(2|512)/threads:1"),
    "paper's cell sheared, a campaign point's step, double, friction, 1 thread (ns/particle-step)":
        fastest(r"BM_step_campaign/hooke\.coulomb\.simd-avx(2|512)/threads:1"),
    "bytes per grain (largest)": max(b["bytes_per_grain"] for b in latest.values() if "bytes_per_grain" in b)}
lammps = json.load(open(os.path.join(src, "bench", "results", "lammps_compare.json")))
for label in by_label:
    if label.startswith("2000-grain sheared LE, SIMD 1 thread vs LAMMPS") or label == "the same against issue 23's target":
        expected[label] = lammps["speedup_simd_vs_lammps_1"]
if len(expected) != 5:
    failures.append(f"summary rows missing: found {sorted(by_label)}")
for label, value in expected.items():
    shown = by_label.get(label)
    if shown is None or abs(shown - value) > 1e-9 * abs(value):
        failures.append(f"summary '{label}': page {shown}, JSON {value}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"{len(layout)} panels drawn; summary: " + ", ".join(f"{k} = {v:.4g}" for k, v in expected.items()))
