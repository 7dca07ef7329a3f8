"""The package is the library any user of the program uses; the studies (studies/) use it, never the
other way round (issue 41): no module of python/dem2d imports from studies/."""
from __future__ import annotations

import ast
import os

PACKAGE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "dem2d")


def imported(path: str) -> list[str]:
    names: list[str] = []
    for node in ast.walk(ast.parse(open(path, encoding="utf-8").read(), path)):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
    return names


def test_no_module_of_the_package_imports_a_study() -> None:
    offenders = {f: [n for n in imported(os.path.join(PACKAGE, f)) if n.split(".")[0] == "studies"]
                 for f in sorted(os.listdir(PACKAGE)) if f.endswith(".py")}
    assert not {f: n for f, n in offenders.items() if n}, offenders


def test_the_check_sees_an_import_of_a_study(tmp_path: "os.PathLike[str]") -> None:
    probe = os.path.join(str(tmp_path), "probe.py")
    with open(probe, "w") as f:
        f.write("from studies.paper import reread\nimport studies.decisive.decisive as d\n")
    assert imported(probe) == ["studies.paper", "studies.decisive.decisive"]
