"""Runs every command of the manual's Getting started and How-to pages, so that the manual cannot drift
from the program (ctest docs.tutorials). Each fenced `sh` block is run line by line in a scratch copy of
the repository's profiles, tests, docs and python (`dem2d` is the built program); each `python` block
with /usr/bin/python3 and PYTHONPATH=python. The HTML comment just above a block says how:
  <!-- tutorial: skip (why) -->            not run (the reason is printed)
  <!-- tutorial: --set a=b --set c=d -->  appended to each `dem2d run`, `verify`, `profile` and `sweep CAMPAIGN`
  <!-- tutorial: -->                       run as written
  <!-- tutorial: exit=1 -->                 each command must exit with this code (a refusal shown on purpose)
The repository's trees are linked, not copied: a command that writes into them (rather than into
its own runs/) fails the test, so that a tutorial never changes a committed file. A block without such a comment is an error (every command must be accounted for). A command whose
program is not installed (parallel, sbatch) is reported as skipped.

usage: /usr/bin/python3 docs/run_tutorials.py DEM2D WORK_DIR
"""
from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PAGES = ["getting-started.md"] + [os.path.join("howto", p) for p in sorted(os.listdir(os.path.join(ROOT, "docs", "howto")))
                                  if p.endswith(".md") and p != "index.md"]
BLOCK = re.compile(r"(?:<!-- tutorial:(?P<how>[^>]*)-->\s*\n)?```(?P<lang>sh|python)\n(?P<body>.*?)```", re.S)


def blocks(page: str) -> list[tuple[str | None, str, str]]:
    text = open(os.path.join(ROOT, "docs", page)).read()
    return [(m.group("how"), m.group("lang"), m.group("body")) for m in BLOCK.finditer(text)]


def with_sets(line: str, sets: list[str]) -> str:
    """The annotation's --set appended to the commands that take them."""
    command = line.split("#")[0].rstrip()  # as written (globs and all), but for the comment
    words = shlex.split(command)
    if not words or words[0] != "dem2d" or len(words) < 2:
        return command
    takes = words[1] in ("run", "verify", "profile") or (words[1] == "sweep" and "--status" not in words)
    return command + "".join(" " + shlex.quote(s) for s in (sets if takes else []))


LINKED = ("profiles", "tests", "docs", "python")


def tree_state() -> dict[str, tuple[int, int]]:
    """Size and modification time of every file of the linked trees (a tutorial must change none)."""
    state = {}
    for name in LINKED:
        for folder, dirs, files in os.walk(os.path.join(ROOT, name)):
            dirs[:] = [d for d in dirs if d not in ("_build", "generated", "__pycache__")]
            for f in files:
                path = os.path.join(folder, f)
                s = os.stat(path)
                state[os.path.relpath(path, ROOT)] = (s.st_size, s.st_mtime_ns)
    return state


def main() -> int:
    dem2d, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "bin"))
    for name in LINKED:
        os.symlink(os.path.join(ROOT, name), os.path.join(work, name))
    os.symlink(dem2d, os.path.join(work, "bin", "dem2d"))
    env = dict(os.environ, PATH=os.path.join(work, "bin") + os.pathsep + os.environ["PATH"],
               PYTHONPATH=os.path.join(ROOT, "python"), OMP_WAIT_POLICY="passive")
    failures, ran = [], 0
    before = tree_state()
    for page in PAGES:
        for k, (how, lang, body) in enumerate(blocks(page)):
            where = f"{page} block {k + 1}"
            if how is None:
                failures.append(f"{where}: no <!-- tutorial: ... --> comment says how it runs")
                continue
            how = how.strip()
            if how.startswith("skip"):
                print(f"{where}: skipped {how[4:].strip()}")
                continue
            if lang == "python":
                result = subprocess.run(["/usr/bin/python3", "-c", body], cwd=work, env=env, capture_output=True, text=True)
                ran += 1
                if result.returncode != 0:
                    failures.append(f"{where} (python): exit {result.returncode}\n{result.stderr[-2000:]}")
                continue
            words = shlex.split(how)
            expected = int(next((w[5:] for w in words if w.startswith("exit=")), "0"))
            sets = [w for w in words if not w.startswith("exit=")]
            for line in body.splitlines():
                command = with_sets(line, sets).strip()
                if not command:
                    continue
                # the program: the first word that is not an environment assignment (PYTHONPATH=python ...)
                program = next(w for w in shlex.split(command) if not re.fullmatch(r"[A-Za-z_]\w*=.*", w))
                if shutil.which(program, path=env["PATH"]) is None:
                    print(f"{where}: skipped `{command}` ({program} is not installed)")
                    continue
                result = subprocess.run(command, shell=True, cwd=work, env=env, capture_output=True, text=True, timeout=600)
                ran += 1
                if result.returncode != expected:
                    failures.append(f"{where}: `{command}`: exit {result.returncode}, expected {expected}\n{result.stdout[-1500:]}{result.stderr[-1500:]}")
    after = tree_state()
    changed = sorted(p for p in set(before) | set(after) if before.get(p) != after.get(p))
    if changed:
        failures.append("the tutorials wrote into the repository: " + ", ".join(changed[:10]))
    for f in failures:
        print("FAILED:", f)
    print(f"tutorials: {ran} commands and snippets of {len(PAGES)} pages run, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
