"""Sphinx configuration of the stabnoise documentation (``python3 -m sphinx -W -b html docs docs/_build/html``)."""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
sys.path.insert(0, str(HERE.parent / "src"))  # the source tree's package, also without an install

import stabnoise  # noqa: E402

project = "stabnoise"
author = "The stabnoise developers"
copyright = "the stabnoise developers, MIT licence"
release = version = stabnoise.__version__

extensions = [
    "myst_parser",  # the pages are Markdown
    "numpydoc",  # the docstrings are numpydoc-style
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",  # `-b doctest` runs the guide's examples and the docstrings' Examples
    "sphinx.ext.mathjax",
    "gallery",  # docs/_ext/gallery.py: every noise kind and mode with its spectrum, drawn at build time
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "_generated/autosummary/*.md", "README.md"]
templates_path = ["_templates"]

# MyST: `{doctest}` and other directives as fences, $...$ math, and anchors for headings so that
# pages link to each other's sections (`page.md#section`).
myst_enable_extensions = ["colon_fence", "dollarmath", "deflist"]
myst_heading_anchors = 3

# The API pages: one page per public name, generated from the docstrings.
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"  # numpydoc's Parameters sections give the types
numpydoc_show_class_members = False  # autosummary lists the members
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# Doctests: every example starts from a fresh namespace with numpy and stabnoise, in a scratch folder
# (examples write files); outputs compare with whitespace normalized and `...` allowed.
doctest_global_setup = """
import os, tempfile
import numpy as np
import stabnoise
_doctest_folder = tempfile.TemporaryDirectory()
os.chdir(_doctest_folder.name)
"""
doctest_global_cleanup = """
os.chdir(os.path.dirname(_doctest_folder.name))
_doctest_folder.cleanup()
"""
import doctest  # noqa: E402

doctest_default_flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | doctest.DONT_ACCEPT_TRUE_FOR_1

html_theme = "alabaster"
html_title = f"stabnoise {version}"
html_static_path = []
html_theme_options = {"description": "Stabilized procedural noise (Yoon & Lee 2007)", "fixed_sidebar": True}
