"""Every test case of dem_tests has a CTest label (its doctest suite), so that the presets' label
filters see it. Debian's doctestAddTests.cmake looks a case's suite up with an unescaped
--test-case filter, which doctest splits at commas: a name with a comma (or a semicolon, which
CMake splits) got no label, and the presets that exclude `slow` ran a slow case. A name that
needs one is refused here, naming it.

usage: /usr/bin/python3 check_labels.py CTEST BUILD_DIR
"""
import json
import subprocess
import sys

ctest, build = sys.argv[1], sys.argv[2]
listing = json.loads(subprocess.run([ctest, "--test-dir", build, "--show-only=json-v1"], check=True,
                                    capture_output=True, text=True).stdout)
unlabelled, doctest_cases = [], 0
for test in listing["tests"]:
    if not any("dem_tests" in part for part in test.get("command", [])):
        continue
    doctest_cases += 1
    labels = [p["value"] for p in test.get("properties", []) if p["name"] == "LABELS"]
    if not labels or not any(labels[0]):
        unlabelled.append(test["name"])
if doctest_cases == 0:
    sys.exit("no dem_tests case found: the test listing changed shape")
for name in unlabelled:
    print(f"no label (no comma or semicolon in a test name, please): {name!r}")
print(f"{doctest_cases - len(unlabelled)} of {doctest_cases} test cases labelled")
sys.exit(1 if unlabelled else 0)
