"""The README stays short and quotes no stale figure (ctest docs.readme): at most 120 lines; every
relative link and image exists; the paper-status sentence's counts equal the verdict table of
docs/results/paper/README.md (which `ctest -L paper` recomputes from the data); and no other number
appears in its prose (outside code), so that a timing or a test count cannot go stale there. The only
other numbers allowed are names: 2D, Debian 12, Eq. 5 and the paper's reference.

usage: /usr/bin/python3 tests/check_readme.py SOURCE_DIR
"""
from __future__ import annotations

import os
import re
import sys

WORDS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8}
NAMES = [r"\b2D\b", r"Debian 12", r"Eq\. 5", r"EPL 109, 24002 \(2015\)", r"EPL 2015"]


def verdict_counts(root: str) -> dict[str, int]:
    text = open(os.path.join(root, "docs", "results", "paper", "README.md"), encoding="utf-8").read()
    table = text.split("<!-- verdict-table:begin -->")[1].split("<!-- verdict-table:end -->")[0]
    verdicts = re.findall(r"\*\*(reproduced|fragile|not reproduced)\*\*", table)
    return {v: verdicts.count(v) for v in ("reproduced", "fragile", "not reproduced")}


def main() -> int:
    root = os.path.abspath(sys.argv[1])
    text = open(os.path.join(root, "README.md"), encoding="utf-8").read()
    problems = []
    lines = text.splitlines()
    if len(lines) > 120:
        problems.append(f"README.md has {len(lines)} lines (at most 120: the rest belongs in the manual)")
    for target in re.findall(r"\]\(([^)#\s]+)", text):
        if "://" not in target and not os.path.exists(os.path.join(root, target)):
            problems.append(f"link to {target}, which is not in the repository")

    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    prose = re.sub(r"`[^`]*`", "", prose)
    prose = re.sub(r"\]\([^)]*\)", "]", prose)
    status = re.search(r"<!-- readme-status -->\s*\n(.*?)(?:\n\n|$)", prose, re.S)
    if not status:
        problems.append("no paper-status sentence after <!-- readme-status -->")
    else:
        sentence = " ".join(status.group(1).split())
        counts = verdict_counts(root)
        total = sum(counts.values())
        quoted = re.search(r"Of the paper's (\w+) properties, (\d+) are reproduced, (\d+) are fragile and (\d+) are not "
                           r"reproduced", sentence)
        if not quoted:
            problems.append(f"the status sentence is not of the checked form: {sentence[:120]}")
        else:
            said = (WORDS.get(quoted.group(1), -1), int(quoted.group(2)), int(quoted.group(3)), int(quoted.group(4)))
            table = (total, counts["reproduced"], counts["fragile"], counts["not reproduced"])
            if said != table:
                problems.append(f"the status sentence says {said} (all, reproduced, fragile, not), the verdict table {table}")
        prose = prose.replace(status.group(1), "")
    for name in NAMES:
        prose = re.sub(name, "", prose)
    for number in re.findall(r"(?<![\w.])\d[\d.,]*", prose):
        problems.append(f"the number {number} in the README's prose (quote figures in the manual, where a test checks them)")

    for p in problems:
        print("README:", p)
    print(f"README: {len(lines)} lines, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
