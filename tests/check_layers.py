"""The folders are the layers: every #include "folder/..." of a library's sources names its own folder or
one below it (ARCHITECTURE.md's picture), never one above. Exits 1 naming each upward include.

usage: /usr/bin/python3 tests/check_layers.py [ROOT]
"""
import os
import re
import sys

# each layer and the layers it may include (besides itself)
BELOW = {
    "core": set(),
    "kernels": {"core"},
    "analysis": {"core"},
    "engine": {"core", "kernels"},
    "io": {"core", "kernels", "engine"},
    "scenes": {"core", "kernels", "engine", "io", "analysis"},
    "profile": {"core", "kernels", "engine", "io", "analysis", "scenes"},
    "run": {"core", "kernels", "engine", "io", "analysis", "scenes", "profile"},
    "campaign": {"core", "kernels", "engine", "io", "analysis", "scenes", "profile"},
    "drivers": {"core", "kernels", "engine", "io", "analysis", "scenes", "profile", "run", "campaign"},
}


def main() -> int:
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    problems = []
    for layer, allowed in BELOW.items():
        folder = os.path.join(root, layer)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".cpp", ".hpp")):
                continue
            for number, line in enumerate(open(os.path.join(folder, name)), start=1):
                m = re.match(r'\s*#include "([a-z_]+)/', line)
                if m and m.group(1) in BELOW and m.group(1) != layer and m.group(1) not in allowed:
                    problems.append(f"{layer}/{name}:{number}: includes {m.group(1)}/, a layer above {layer}")
    for p in problems:
        print(p)
    print(f"layers: {len(BELOW)} folders, {len(problems)} upward include(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
