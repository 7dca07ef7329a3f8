# The dem2d manual (Sphinx + MyST, Debian's python3-sphinx, python3-myst-parser and python3-sphinx-rtd-theme).
# Built by scripts/build_manual.sh (the reference pages are generated first) with warnings as errors.
import os
import sys

sys.path.insert(0, os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "python")))

project = "dem2d"
author = "the dem2d developers"
extensions = ["myst_parser", "sphinx.ext.autodoc"]
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown"}
root_doc = "index"
# the manual's pages only: results, history, the dashboard and the build are other pages of the repository
exclude_patterns = ["_build", "results", "history", "dashboard", "benchmarks.md", "speed_accuracy.md",
                    "README.md", "reference/generate.py",
                    "reference/generated/*.inc.md"]  # the .inc pages are included by others, not pages of their own
html_theme = "sphinx_rtd_theme"
html_title = "dem2d manual"
autodoc_member_order = "bysource"
autodoc_mock_imports = []


def _verbatim_docstrings(app, what, name, obj, options, lines):
    """The package's docstrings are plain text, not reStructuredText: shown as they are written."""
    if lines:
        text = ["::", ""] + ["   " + line for line in lines] + [""]
        lines[:] = text


def setup(app):
    app.connect("autodoc-process-docstring", _verbatim_docstrings)
