"""Sphinx configuration of the xol documentation site.

Build with ``make docs`` (``sphinx -W --keep-going -b html docs
docs/_build/html``): every warning fails the build, and ``nitpicky`` makes
every unresolved cross-reference a warning.  ``make docs-check`` then opens
the built site in headless Chromium (``docs/check.py``).

Choices made here, and why:

* **MyST Markdown** for the pages, so the spec files of ``spec/`` (written in
  MyST, each clause a target ``(DET-1)=``) are included verbatim and every
  clause becomes an HTML anchor (``#det-1``).
* **numpydoc** for the docstrings, which are written in the numpydoc format.
  Parameter types are cross-referenced only when they are listed in
  ``numpydoc_xref_aliases`` (``numpydoc_xref_ignore = "all"``): types such as
  "sequence of (state, action)" are prose, and the aliases below link every
  public class of xol by its short name, so a broken reference to xol's own
  API still fails the build.
* **Signatures without type hints** (``autodoc_typehints = "none"
# A method without a docstring of its own (Gymnasium's `step`, `reset`) shows
# none, rather than the base class's, which is written for another site.
autodoc_inherit_docstrings = False``): the
  numpydoc sections carry the types in words; hints such as
  ``Mapping[Rule, Collection[Hashable]]`` would add dozens of references to
  typing internals and make the pages harder to read.
* **Intersphinx offline.**  The build machine has no general internet, so
  the inventories (``objects.inv``) of numpy, networkx and gymnasium (and of
  Python, PettingZoo, pymunk and SciPy, which the docstrings also name)
  cannot be downloaded.  ``docs/_intersphinx/*.inv`` are small hand-curated
  inventories (written by ``docs/_intersphinx/make_inventories.py``; a test
  checks the committed files are what it writes) that list the objects
  these docs refer to, each at its page and anchor on the real site; the
  mapping below pairs the real base URL with the local file.  The build is
  offline and deterministic, the links go to the real sites, and a
  reference to an object not listed fails the build (nitpicky), which is
  the signal to add it.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))

import xol  # noqa: E402  (the package must be installed: make venv)

project = "xol"
author = "xol developers"
copyright = "xol developers"  # noqa: A001
version = release = xol.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "numpydoc",
    "sphinx.ext.intersphinx",
    "sphinx.ext.viewcode",
    "sphinx_copybutton",
    "xol_docs",  # docs/_ext/xol_docs.py: spec pages, CLI help, availability notes
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = [
    "_build",
    "_intersphinx",
    "_ext",
    "Thumbs.db",
    ".DS_Store",
    "README.md",
    "**/README.md",
    # included by reproduction/index.md, written by _ext/xol_results.py
    "reproduction/runs.md",
    "reproduction/headline.md",
    "reproduction/studies.md",
]
nitpicky = True
suppress_warnings = [
    # spec/conformance.md shows a learner vector abridged with "..." in a json
    # fence; Pygments cannot lex it and falls back to plain text, which is
    # right for an abridged example.  Nothing else is suppressed.
    "misc.highlighting_failure",
]

# -- MyST ---------------------------------------------------------------------
myst_enable_extensions = ["colon_fence", "deflist", "fieldlist", "attrs_inline"]
# Headings get anchors (`#interpretations`) so the spec's own in-page links
# (`[Interpretations](#interpretations)`) resolve after inclusion.
myst_heading_anchors = 4

# -- autodoc and numpydoc -------------------------------------------------------
autodoc_typehints = "none"
# A method without a docstring of its own (Gymnasium's `step`, `reset`) shows
# none, rather than the base class's, which is written for another site.
autodoc_inherit_docstrings = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": True}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True
numpydoc_xref_param_type = True
numpydoc_xref_ignore = "all"


def _public_aliases() -> dict[str, str]:
    """Short name -> documented full name, for every public class of xol.

    Built from the packages' ``__all__`` so that a new learner or world class
    is linked as soon as it is documented.  Only classes: functions are not
    used as parameter types.
    """
    import importlib
    import inspect

    aliases: dict[str, str] = {}
    for package in ("xol", "xol.sim.soccer", "xol.sim.worlds", "xol.conformance"):
        try:
            mod = importlib.import_module(package)
        except Exception:  # a module that has not landed yet
            continue
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if inspect.isclass(obj) and obj.__module__.startswith("xol"):
                aliases.setdefault(name, f"{obj.__module__}.{obj.__qualname__}")
    return aliases


numpydoc_xref_aliases = {
    **_public_aliases(),
    "Generator": "numpy.random.Generator",
    "numpy.random.Generator": "numpy.random.Generator",
    "np.random.Generator": "numpy.random.Generator",
    "ndarray": "numpy.ndarray",
    "DiGraph": "networkx.DiGraph",
    "networkx.DiGraph": "networkx.DiGraph",
    "nx.DiGraph": "networkx.DiGraph",
    "gymnasium.Env": "gymnasium.Env",
    "frozenset": ":class:`python:frozenset`",
    "set": ":class:`python:set`",
    "Path": "pathlib.Path",
    "pathlib.Path": "pathlib.Path",
}

# -- intersphinx (offline; see the module docstring) ---------------------------
intersphinx_mapping = {
    "python": ("https://docs.python.org/3/", str(DOCS / "_intersphinx" / "python.inv")),
    "numpy": ("https://numpy.org/doc/stable/", str(DOCS / "_intersphinx" / "numpy.inv")),
    "networkx": ("https://networkx.org/documentation/stable/", str(DOCS / "_intersphinx" / "networkx.inv")),
    "gymnasium": ("https://gymnasium.farama.org/", str(DOCS / "_intersphinx" / "gymnasium.inv")),
    "pettingzoo": ("https://pettingzoo.farama.org/", str(DOCS / "_intersphinx" / "pettingzoo.inv")),
    "pymunk": ("https://www.pymunk.org/en/latest/", str(DOCS / "_intersphinx" / "pymunk.inv")),
    "scipy": ("https://docs.scipy.org/doc/scipy/", str(DOCS / "_intersphinx" / "scipy.inv")),
}
intersphinx_disabled_reftypes = ["std:doc"]
intersphinx_timeout = 1

# References that cannot resolve, each with its reason.  Keep this list short:
# it is never used to hide a broken reference to xol's own API.
nitpick_ignore = [
    # Named in a docstring of xol.conformance.adapter but not a documented
    # object: `reference_core` is not in the `__all__` of
    # xol.conformance.operations.
    ("py:func", "reference_core"),
]
nitpick_ignore_regex: list[tuple[str, str]] = []

# -- sphinx-copybutton ---------------------------------------------------------
# The copy button copies what can be pasted: in a ``>>>`` session only the
# input lines, without their prompts (the outputs are left out); in a shell
# block the commands without a ``$ `` prompt.  Every block has a button.
copybutton_prompt_text = r">>> |\.\.\. |\$ "
copybutton_prompt_is_regexp = True
copybutton_only_copy_prompt_lines = True
copybutton_remove_prompts = True
copybutton_exclude = ".linenos, .gp, .go"

# -- HTML -----------------------------------------------------------------------
html_theme = "furo"
html_title = f"xol {release}"
html_static_path = ["_static"]
html_css_files = ["xol.css"]
html_extra_path: list[str] = []
html_last_updated_fmt = None


def _source_repository() -> str:
    """The public repository of the source, from pyproject's ``[project.urls] Source``, if it names one."""
    import tomllib

    project_meta = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8")).get("project", {})
    url = project_meta.get("urls", {}).get("Source", "")
    return url.rstrip("/") + "/" if url else ""


# A source link on every page: with a public repository named in pyproject,
# furo's "view source" and "edit" buttons point at the page there; without
# one, every page links its own Markdown source, copied into the site.
SOURCE_REPOSITORY = _source_repository()
html_copy_source = True
html_show_sourcelink = True
html_theme_options = {
    "source_repository": SOURCE_REPOSITORY,
    "source_branch": "main",
    "source_directory": "docs/",
    "navigation_with_keys": True,
    "top_of_page_buttons": ["view"],
}
pygments_style = "sphinx"
pygments_dark_style = "monokai"

# Keep builds reproducible: no build timestamps in the output.
os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
