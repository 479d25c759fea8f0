"""Local Sphinx extension of the xol docs: spec pages, CLI help, clause table.

* Every ``spec/*.md`` (but README.md) gets a page ``reference/spec/<name>.md``
  that includes it with MyST's ``{include}``, so each clause target
  ``(DET-1)=`` becomes an HTML anchor (``#det-1``).  Missing pages are written
  when the build starts, so a new spec file appears without an edit here.
* ``{xol-cli-help} COMMAND [SUB]`` renders the ``--help`` of an ``xol``
  subcommand at build time, from ``xol.cli.SUBCOMMANDS``; a subcommand whose
  module has not been installed yet is shown as "not available" (no warning:
  the page says so to the reader).
* ``{xol-clause-table}`` renders the clause index ``xol.clauses.load()`` as a
  table whose ids link to the clause anchors.
* ``{xol-if-module} MODULE`` renders its content only if MODULE imports, and
  otherwise a short note that the part has not landed yet.
"""

from __future__ import annotations

import contextlib
import importlib
import inspect
import io
import os
import re
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive, directives
from sphinx import addnodes
from sphinx.util import logging

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
SPEC_DIR = ROOT / "spec"
SPEC_PAGES = DOCS / "reference" / "spec"

STUB = """```{{include}} ../../../spec/{name}
```
"""


def spec_files() -> list[Path]:
    """The normative spec files, in name order (README.md is the folder's guide)."""
    return sorted(p for p in SPEC_DIR.glob("*.md") if p.name != "README.md")


def write_spec_pages(app=None) -> None:
    """Write ``reference/spec/<name>.md`` for every spec file that has no page yet."""
    SPEC_PAGES.mkdir(parents=True, exist_ok=True)
    names = set()
    for path in spec_files():
        names.add(path.name)
        page = SPEC_PAGES / path.name
        text = STUB.format(name=path.name)
        if not page.exists():
            page.write_text(text, encoding="utf-8")
    # A generated page whose spec file is gone would include a missing file.
    for page in SPEC_PAGES.glob("*.md"):
        if page.name not in names and page.read_text(encoding="utf-8") == STUB.format(name=page.name):
            page.unlink()


def _importable(name: str) -> bool:
    try:
        importlib.import_module(name)
    except Exception:
        return False
    return True


def cli_help(command: str, *sub: str) -> str | None:
    """The ``--help`` text of ``xol COMMAND [SUB]``, or None if not installed.

    A subcommand whose ``main`` parses its arguments with argparse is asked
    for ``--help``; one that takes no options is described by the docstring
    of its ``main``.
    """
    from xol.cli import SUBCOMMANDS

    target, summary = SUBCOMMANDS[command]
    module_name, func_name = target.split(":")
    try:
        module = importlib.import_module(module_name)
    except Exception:
        return None
    main = getattr(module, func_name, None)
    if main is None:
        return None
    if "argparse" not in inspect.getsource(module):
        return ""  # no parser to ask: the page describes the command in words
    out = io.StringIO()
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "88"  # argparse wraps to the terminal width
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
            try:
                main([*sub, "--help"])
            except SystemExit:
                pass
    finally:
        if old is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = old
    return out.getvalue().rstrip() or None


def _note(text: str) -> nodes.Node:
    note = nodes.note()
    note += nodes.paragraph(text=text)
    return note


class CliHelp(Directive):
    """``{xol-cli-help} COMMAND [SUB]``: the subcommand's help as a literal block."""

    required_arguments = 1
    optional_arguments = 2

    def run(self):
        command, *sub = self.arguments
        text = cli_help(command, *sub)
        if text is None:
            shown = " ".join(["xol", command, *sub])
            return [_note(f"`{shown}` is not available in this build: the module that provides it has not landed yet.")]
        if not text:
            return []
        block = nodes.literal_block(text, text)
        block["language"] = "text"
        return [block]


class IfModule(Directive):
    """``{xol-if-module} MODULE``: the content if MODULE imports, else a note."""

    required_arguments = 1
    has_content = True
    option_spec = {"missing": directives.unchanged}

    def run(self):
        name = self.arguments[0]
        if _importable(name):
            container = nodes.container()
            self.state.nested_parse(self.content, self.content_offset, container)
            return container.children
        text = self.options.get("missing") or f"{name} has not landed yet; this part will be filled in when it does."
        return [_note(text)]


class ClauseTable(Directive):
    """``{xol-clause-table}``: every clause of the index, linked to its anchor."""

    def run(self):
        from xol.clauses import load

        clauses = load()
        table = nodes.table()
        group = nodes.tgroup(cols=4)
        table += group
        for width in (12, 8, 30, 50):
            group += nodes.colspec(colwidth=width)
        head = nodes.thead()
        group += head
        row = nodes.row()
        for title in ("clause", "level", "section", "text"):
            row += nodes.entry("", nodes.paragraph(text=title))
        head += row
        body = nodes.tbody()
        group += body
        for cid, c in sorted(clauses.items(), key=lambda kv: (kv[1]["file"], _clause_key(kv[0]))):
            # A std:ref to the clause's label: an id without an anchor in the
            # site is an unresolved reference, which fails the -W build.
            ref = addnodes.pending_xref(
                "",
                nodes.inline("", cid),
                refdomain="std",
                reftype="ref",
                reftarget=cid.lower(),
                refexplicit=True,
                refwarn=True,
            )
            row = nodes.row()
            row += nodes.entry("", nodes.paragraph("", "", ref))
            row += nodes.entry("", nodes.paragraph(text=c["level"]))
            row += nodes.entry("", nodes.paragraph(text=f"{c['file']} — {c['section']}"))
            text = c["text"]
            text = text if len(text) < 160 else _shorten(text, 157) + "…"
            row += nodes.entry("", nodes.paragraph("", "", *inline_markdown(text)))
            body += row
        return [table]


_INLINE = re.compile(r"`([^`]+)`|\*\*([^*]+)\*\*|\*([^*\s][^*]*)\*")


def _shorten(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters without splitting a code span."""
    cut = text[:limit]
    if cut.count("`") % 2:  # an open code span: end before it
        cut = cut[: cut.rfind("`")]
    return cut.rstrip()


def inline_markdown(text: str) -> list[nodes.Node]:
    """The inline Markdown of a clause's text (code, strong, emphasis) as docutils nodes.

    Code spans become literals, so ``--impl`` is shown and copied as two
    hyphens (smart quotes never touch a literal); the rest is plain text.
    """
    out: list[nodes.Node] = []
    pos = 0
    for m in _INLINE.finditer(text):
        if m.start() > pos:
            out.append(nodes.Text(text[pos : m.start()]))
        code, strong, emph = m.groups()
        if code is not None:
            out.append(nodes.literal(code, code))
        elif strong is not None:
            out.append(nodes.strong(strong, strong))
        else:
            out.append(nodes.emphasis(emph, emph))
        pos = m.end()
    if pos < len(text):
        out.append(nodes.Text(text[pos:]))
    return out


def interpretations(path: Path) -> list[tuple[str, list[str]]]:
    """The ``### ID. Title`` entries of a spec file's ``## Interpretations``, with their text."""
    entries: list[tuple[str, list[str]]] = []
    inside = False
    fence = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.lstrip().startswith("```"):
            fence = not fence
        if not fence and line.startswith("## "):
            inside = line.strip() == "## Interpretations"
            continue
        if not inside:
            continue
        if not fence and line.startswith("### "):
            entries.append((line[4:].strip(), []))
        elif entries:
            entries[-1][1].append(line)
    return entries


class Interpretations(Directive):
    """``{xol-interpretations}``: every spec file's Interpretations, each linked to its entry.

    The text is the spec's own, so this page cannot drift from it; each
    title links to the heading on the spec page (a wrong link fails the build).
    """

    def run(self):
        from docutils.statemachine import StringList
        from myst_parser.slugs import github_slugify

        env = self.state.document.settings.env
        here = Path(env.doc2path(env.docname)).parent
        lines: list[str] = []
        for path in spec_files():
            entries = interpretations(path)
            if not entries:
                continue
            page = SPEC_PAGES / path.name
            rel = os.path.relpath(page, here).replace(os.sep, "/")
            lines += [f"### `spec/{path.name}`", ""]
            for title, body in entries:
                plain = re.sub(r"[`*]", "", title)
                lines += [f"**[{title}]({rel}#{github_slugify(plain)})**", ""]
                lines += [*body, ""]
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source="spec interpretations"), self.content_offset, container)
        return container.children


class PackageAPI(Directive):
    """``{xol-package-api} PACKAGE``: ``automodule`` for the package and each of its modules.

    The modules are found by walking the installed package, so a module
    added to it is documented without an edit here.  ``:first:`` lists
    modules to put first, in that order; ``:exclude:`` modules to leave out.
    A package that does not import yields a note instead (it has not landed).
    """

    required_arguments = 1
    option_spec = {"first": directives.unchanged, "exclude": directives.unchanged}

    def run(self):
        import pkgutil

        from docutils.statemachine import StringList

        name = self.arguments[0]
        try:
            package = importlib.import_module(name)
        except Exception:
            return [_note(f"{name} has not landed yet; its API will be listed here when it does.")]
        found = [name]
        for info in pkgutil.iter_modules(getattr(package, "__path__", []), prefix=name + "."):
            found.append(info.name)
        exclude = set((self.options.get("exclude") or "").split())
        first = [m for m in (self.options.get("first") or "").split() if m in found]
        order = [name] + first + sorted(m for m in found if m not in first and m != name)
        lines: list[str] = []
        for module in order:
            if module not in exclude:
                lines += ["```{eval-rst}", f".. automodule:: {module}", "```", ""]
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source=f"API of {name}"), self.content_offset, container)
        return container.children


class ModuleTable(Directive):
    """``{xol-module-table} PACKAGE ...``: each module of the packages, linked, with its one-line summary.

    With ``:flat:`` the arguments are the modules themselves, not expanded.
    """

    required_arguments = 1
    optional_arguments = 100
    option_spec = {"flat": directives.flag}

    def run(self):
        import pkgutil

        rows = []
        for name in self.arguments:
            try:
                package = importlib.import_module(name)
            except Exception:
                continue
            found = [name]
            path = getattr(package, "__path__", None)
            if path is not None and "flat" not in self.options:
                found += sorted(i.name for i in pkgutil.iter_modules(path, prefix=name + "."))
            for module in found:
                try:
                    doc = inspect.getdoc(importlib.import_module(module)) or ""
                except Exception:
                    continue
                summary = doc.strip().splitlines()[0] if doc.strip() else ""
                summary = re.sub(r":[a-z]+:`~?([^`]*)`", r"\1", summary)  # roles, as plain text
                rows.append((module, re.sub(r"``([^`]*)``", r"\1", summary)))
        table = nodes.table()
        group = nodes.tgroup(cols=2)
        table += group
        group += nodes.colspec(colwidth=30)
        group += nodes.colspec(colwidth=70)
        body = nodes.tbody()
        group += body
        for module, summary in rows:
            ref = addnodes.pending_xref(
                "",
                nodes.literal("", module),
                refdomain="py",
                reftype="mod",
                reftarget=module,
                refexplicit=True,
                refwarn=True,
            )
            row = nodes.row()
            row += nodes.entry("", nodes.paragraph("", "", ref))
            row += nodes.entry("", nodes.paragraph(text=summary))
            body += row
        return [table]


VECTOR_DIR = ROOT / "conformance" / "vectors"


def compact_json(value, indent: int = 0, width: int = 88) -> str:
    """JSON with an object's members one per line, and anything short on one line."""
    import json

    flat = json.dumps(value, ensure_ascii=False)
    if len(flat) + indent <= width or not isinstance(value, (dict, list)) or not value:
        return flat
    pad = " " * (indent + 1)
    if isinstance(value, dict):
        items = [
            f"{pad}{json.dumps(k)}: {compact_json(v, indent + 1 + len(json.dumps(k)) + 2, width)}"
            for k, v in value.items()
        ]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    items = [pad + compact_json(v, indent + 1, width) for v in value]
    return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"


def vector_files() -> dict[str, list[Path]]:
    """``{family: [vector files]}`` of the shipped suite."""
    out: dict[str, list[Path]] = {}
    if VECTOR_DIR.exists():
        for path in sorted(VECTOR_DIR.glob("*/*.json")):
            out.setdefault(path.parent.name, []).append(path)
    return out


class VectorExample(Directive):
    """``{xol-vector-example} FAMILY [VECTOR-ID]``: one vector of the suite, as JSON."""

    required_arguments = 1
    optional_arguments = 1

    def run(self):
        import json

        family = self.arguments[0]
        wanted = self.arguments[1] if len(self.arguments) > 1 else None
        for path in vector_files().get(family, []):
            for vector in json.loads(path.read_text(encoding="utf-8")).get("vectors", []):
                if wanted is None or vector.get("id") == wanted:
                    text = compact_json(vector)
                    block = nodes.literal_block(text, text)
                    block["language"] = "json"
                    caption = f"conformance/vectors/{family}/{path.name}: {vector.get('id')}"
                    return [nodes.paragraph(text=caption), block]
        raise self.error(f"no vector {wanted or '(any)'} in family {family!r}")


class VectorFamilies(Directive):
    """``{xol-vector-families}``: a table of the suite's families, files and counts."""

    def run(self):
        import json

        rows = []
        for family, paths in vector_files().items():
            operations: dict[str, int] = {}
            count = 0
            for path in paths:
                for v in json.loads(path.read_text(encoding="utf-8")).get("vectors", []):
                    count += 1
                    operations[v.get("operation", "?")] = operations.get(v.get("operation", "?"), 0) + 1
            files = ", ".join(p.name for p in paths)
            ops = ", ".join(f"{k} ({n})" for k, n in operations.items())
            rows.append((family, files, ops, str(count)))
        table = nodes.table()
        group = nodes.tgroup(cols=4)
        table += group
        for width in (20, 30, 40, 8):
            group += nodes.colspec(colwidth=width)
        head = nodes.thead()
        group += head
        row = nodes.row()
        for title in ("family", "files", "operations (vectors)", "vectors"):
            row += nodes.entry("", nodes.paragraph(text=title))
        head += row
        body = nodes.tbody()
        group += body
        for cells in rows:
            row = nodes.row()
            for i, cell in enumerate(cells):
                para = nodes.paragraph()
                para += nodes.literal(text=cell) if i == 0 else nodes.Text(cell)
                row += nodes.entry("", para)
            body += row
        return [table]


def _clause_key(cid: str):
    prefix, _, number = cid.rpartition("-")
    digits = "".join(ch for ch in number if ch.isdigit())
    return (prefix, int(digits or 0), number)


# Docstrings are written for ``help()`` as much as for the site, so a few
# plain-text habits are turned into the reST they mean here, without
# changing what the docstrings say:
#
# * clause families written ``(DET-*)``: a bare ``*`` opens emphasis in reST;
# * ``|angle|`` for an absolute value: reST reads it as a substitution;
# * numpydoc section headings (``Examples`` over a line of dashes) in *module*
#   docstrings, which numpydoc leaves alone and reST would make into real
#   sections (two modules with an ``Examples`` section on one page collide).
_FAMILY = re.compile(r"(?<![`\\])\b([A-Z][A-Z0-9]*)-\*")
_BARS = re.compile(r"(?<![`\\|])\|(\w[\w ]*?)\|(?!_)")
_LITERAL = re.compile(r"(``.*?``)")


def _plain_text_fixes(line: str) -> str:
    parts = _LITERAL.split(line)
    for k, part in enumerate(parts):
        if not part.startswith("``"):
            part = _FAMILY.sub(r"\1-\\*", part)
            part = _BARS.sub(r"\\|\1\\|", part)
            parts[k] = part
    return "".join(parts)


_BORDER = re.compile(r"^(\s*)=+( +=+)+\s*$")


def _fix_simple_tables(lines: list[str]) -> None:
    """Widen a simple table's column borders over text that runs into a gap.

    In plain text ``robot 1  ``learner_0``  yellow`` reads fine under a border
    one character too short; reST calls it "Text in column margin".  Each
    gap position that a row's text reaches is taken into the column on its
    left, as long as one space of gap remains; otherwise nothing changes.
    """
    borders = [i for i, line in enumerate(lines) if _BORDER.match(line)]
    if len(borders) < 2:
        return
    first, last = borders[0], borders[-1]
    border = lines[first]
    columns = [(m.start(), m.end()) for m in re.finditer(r"=+", border)]
    rows = [lines[i] for i in range(first + 1, last) if i not in borders]
    new = list(border)
    for (_start, end), (next_start, _) in zip(columns, columns[1:]):
        reach = end
        for row in rows:
            k = end
            while k < next_start and k < len(row) and row[k] != " ":
                k += 1
            reach = max(reach, k)
        if reach > end and reach < next_start:
            for k in range(end, reach):
                new[k] = "="
    fixed = "".join(new)
    if fixed != border:
        for i in borders:
            if lines[i] == border:
                lines[i] = fixed


#: The module autodoc is documenting (its docstring is processed before its members).
_CURRENT_MODULE: dict[str, str | None] = {"name": None}


def tidy_docstring(app, what, name, obj, options, lines):
    """``autodoc-process-docstring``: the plain-text habits above, made reST."""
    _fix_simple_tables(lines)
    for i, line in enumerate(lines):
        if "*" in line or "|" in line:
            lines[i] = _plain_text_fixes(line)
    if what == "module":
        for i in range(len(lines) - 1):
            title, under = lines[i].strip(), lines[i + 1].strip()
            if title and under and set(under) == {"-"} and len(under) >= len(title) >= 3:
                lines[i] = f".. rubric:: {title}"
                lines[i + 1] = ""
    if what == "module":
        _CURRENT_MODULE["name"] = name
        _document_constants(obj, lines)


def _attribute_entries(cls) -> dict[str, tuple[str, list[str]]]:
    """``name -> (type, description)`` from the numpydoc ``Attributes`` sections of ``cls`` and its bases."""
    from numpydoc.docscrape import ClassDoc

    found: dict[str, tuple[str, list[str]]] = {}
    for klass in reversed(cls.__mro__):
        if not (getattr(klass, "__module__", "") or "").startswith("xol") or not klass.__doc__:
            continue
        try:
            doc = ClassDoc(klass, config={"show_class_members": False})
        except Exception:
            continue
        for entry in doc["Attributes"]:
            for attr in (n.strip() for n in entry.name.split(",")):
                if attr:
                    found[attr] = (entry.type, list(entry.desc))
    return found


def _install_attribute_descriptions() -> None:
    """An attribute without a docstring takes its description from its class's ``Attributes`` section.

    A dataclass field or a class attribute is described once, in the
    ``Attributes`` section of its class's docstring (numpydoc, with its type);
    autodoc lists the attribute again as a member, and that entry would be
    empty.  Sphinx 9's autodoc reads an attribute's docstring in
    ``_get_docstring_lines``; this wraps it so that an attribute with none
    gets its class's (or a base class's) description, and so no attribute
    of the API is shown without one.  Without that function (another Sphinx)
    nothing changes and ``tests/docs`` reports the empty entries.
    """
    try:
        from sphinx.ext.autodoc._dynamic import _loader
    except ImportError:
        return
    original = getattr(_loader, "_get_docstring_lines", None)
    if original is None or getattr(original, "_xol", False):
        return

    def lines(props, **kwargs):
        found = original(props, **kwargs)
        if getattr(props, "obj_type", None) == "attribute" and not any(any(x.strip() for x in d) for d in found or []):
            parent = kwargs.get("parent")
            entry = _attribute_entries(parent).get(props.parts[-1]) if inspect.isclass(parent) else None
            if entry is not None:
                kind, desc = entry
                return [[*desc, ""] + ([f"*Type*: {kind}", ""] if kind else [])]
        return found

    lines._xol = True  # type: ignore[attr-defined]
    _loader._get_docstring_lines = lines


def skip_reexports(app, what, name, obj, skip, options):
    """``autodoc-skip-member``: a package's re-exports are documented where they are defined.

    ``xol.sim.soccer`` lists ``SoccerConfig`` in its ``__all__``, and autodoc
    would document it again as ``xol.sim.soccer.SoccerConfig``, beside
    ``xol.sim.soccer.config.SoccerConfig``; each object is documented once,
    in the module that defines it.
    """
    current = _CURRENT_MODULE["name"]
    if what != "module" or current is None:
        return None
    if inspect.isclass(obj) or inspect.isroutine(obj):
        defined = getattr(obj, "__module__", None)
        if defined and defined != current and defined.startswith("xol"):
            return True
    return None


def _document_constants(module, lines: list[str]) -> None:
    """Document the plain constants of a module's ``__all__`` that autodoc skips.

    autodoc documents module-level data only when it has a ``#:`` comment:
    a constant such as ``PRESETS`` or ``MAX_CONSECUTIVE_FAULTS`` without one
    looks imported (its value's class comes from ``builtins``) and is left
    out, so references to it would not resolve.  Each such name is added as
    a ``py:data`` entry with its value, shortened.
    """
    names = getattr(module, "__all__", None)
    if not names:
        return
    try:
        from sphinx.pycode import ModuleAnalyzer

        documented = {attr for (_, attr) in ModuleAnalyzer.for_module(module.__name__).find_attr_docs()}
    except Exception:
        documented = set()
    import sys

    prefix = module.__name__ + "."
    submodules = [m for n, m in list(sys.modules.items()) if n.startswith(prefix) and m is not None]
    extra: list[str] = []
    for name in names:
        if name in documented or not hasattr(module, name):
            continue
        value = getattr(module, name)
        if any(getattr(sub, name, None) is value for sub in submodules):
            continue  # a package's re-export, documented in its submodule
        if inspect.ismodule(value) or inspect.isclass(value) or inspect.isroutine(value):
            continue
        shown = repr(value)
        if len(shown) > 70 or "\n" in shown:
            shown = type(value).__name__ + " …"
        extra += ["", f".. py:data:: {name}", f"   :value: {shown}", ""]
    if extra:
        lines.extend(extra)


def _full_name(obj, owner, attr: str) -> str | None:
    """The documented name of ``obj``, found as ``owner.attr``."""
    if inspect.ismodule(obj):
        return obj.__name__
    module = getattr(obj, "__module__", None)
    qualname = getattr(obj, "__qualname__", None)
    if (inspect.isclass(obj) or inspect.isroutine(obj)) and module and qualname and "<" not in qualname:
        return f"{module}.{qualname}"
    if inspect.ismodule(owner):  # module-level data: documented where it is defined
        return f"{owner.__name__}.{attr}"
    if inspect.isclass(owner):
        return f"{owner.__module__}.{owner.__qualname__}.{attr}"
    return None


def _lookup(base, dotted: str):
    obj, owner = base, None
    for attr in dotted.split("."):
        if not hasattr(obj, attr):
            return None
        owner, obj = obj, getattr(obj, attr)
    return _full_name(obj, owner, dotted.rsplit(".", 1)[-1])


_MISSING = object()


def _value_in(modname: str | None, dotted: str):
    if not modname:
        return _MISSING
    try:
        obj = importlib.import_module(modname)
        for attr in dotted.split("."):
            obj = getattr(obj, attr)
    except Exception:
        return _MISSING
    return obj


def resolve_python_name(app, env, node, contnode):
    """``missing-reference``: find a Python name of xol where the code finds it.

    Docstrings refer to xol's objects as the module that uses them sees them:
    ``:class:`SpecError``` from ``xol.rules`` (imported there from
    ``xol.errors``), ``:meth:`policy``` on a learner (inherited from
    ``xol.agent.Agent``), ``xol.Agent`` (re-exported by the package).  The
    Python domain looks only for the name as written.  This handler imports
    the objects, follows the name from the current class, the current module
    and the ``xol`` package, and retries under the name at which the object
    is documented.  Anything it cannot find stays unresolved and fails the
    build.
    """
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "").lstrip("~.")
    if not target:
        return None
    modname, clsname = node.get("py:module"), node.get("py:class")
    bases = []
    try:
        if modname:
            module = importlib.import_module(modname)
            if clsname:
                cls = module
                for part in clsname.split("."):
                    cls = getattr(cls, part)
                bases.append(cls)
            bases.append(module)
    except Exception:
        pass
    for package in ("xol", "xol.sim", "xol.conformance"):
        try:
            bases.append(importlib.import_module(package))
        except Exception:
            pass
    domain = env.get_domain("py")
    for dotted in (target, target.split(".", 1)[1] if target.startswith("xol.") else None):
        if not dotted:
            continue
        for base in bases:
            try:
                full = _lookup(base, dotted)
            except Exception:
                full = None
            if full is None or full == target:
                continue
            for reftype in (node["reftype"], "obj"):
                found = domain.resolve_xref(env, node["refdoc"], app.builder, reftype, full, node, contnode)
                if found is not None:
                    return found
    # Module data imported from another module (``MAX_DATAGRAM`` in a module
    # that imports it from ``protocol``): the one documented object of that
    # name whose value is the very object the current module sees.
    value = _value_in(modname, target)
    if value is not _MISSING:
        short = target.rsplit(".", 1)[-1]
        matches = [
            name
            for name, obj in domain.objects.items()
            if name.endswith("." + short)
            and obj.objtype == "data"
            and _value_in(name.rsplit(".", 1)[0], short) is value
        ]
        if len(matches) == 1:
            return domain.resolve_xref(env, node["refdoc"], app.builder, "data", matches[0], node, contnode)
    return None


def mark_clauses(app, doctree, docname=None):
    """``doctree-resolved``: give each spec clause's paragraph the class ``xol-clause``.

    A clause is a paragraph carrying the anchor of its target (``det-1``)
    that opens with its bold id (``**DET-1**``); the class lets the theme's
    CSS (``_static/xol.css``) set clauses apart from the prose around them.
    """
    for para in doctree.findall(nodes.paragraph):
        if not para["ids"]:
            continue
        first = next((c for c in para.children if not (isinstance(c, nodes.Text) and not c.strip())), None)
        if isinstance(first, nodes.strong) and first.astext().lower() in para["ids"]:
            para["classes"].append("xol-clause")


# -- clause ids and spec paths as links ---------------------------------------

#: A clause id as the spec writes it: a prefix of capitals, a number, maybe a letter.
CLAUSE_ID = re.compile(r"(?<![\w-])([A-Z][A-Z0-9]*-\d+[a-z]?)(?![\w-])")
#: A path of a spec file, as pages write it in code: ``spec/core.md``.
SPEC_PATH = re.compile(r"^spec/([a-z_]+)\.md$")

#: Nodes whose text is not prose: code, links already, headings, raw output.
_NOT_PROSE = (
    nodes.literal,
    nodes.literal_block,
    nodes.doctest_block,
    nodes.reference,
    addnodes.pending_xref,
    nodes.title,
    nodes.raw,
    nodes.comment,
    nodes.target,
    addnodes.desc_signature,
    nodes.option_string,
    nodes.option_list,
)


def clause_ids() -> set[str]:
    """Every clause id of the spec as it is now (read from ``spec/*.md``, not the shipped index)."""
    from xol.clauses import build_index

    return set(build_index()["clauses"])


def _in_prose(node: nodes.Node) -> bool:
    parent = node.parent
    while parent is not None:
        if isinstance(parent, _NOT_PROSE):
            return False
        parent = parent.parent
    return True


def _defines(text: nodes.Text, cid: str) -> bool:
    """Whether ``text`` is the bold id that opens the clause ``cid`` itself (no link to itself)."""
    strong, para = text.parent, getattr(text.parent, "parent", None)
    return isinstance(strong, nodes.strong) and isinstance(para, nodes.paragraph) and cid.lower() in para["ids"]


def _uri(app, fromdoc: str, todoc: str, anchor: str = "") -> str:
    base = "" if todoc == fromdoc else app.builder.get_relative_uri(fromdoc, todoc)
    return base + (f"#{anchor}" if anchor else "")


def link_clauses(app, doctree, docname):
    """``doctree-resolved``: every clause id in prose links to its clause; ``spec/x.md`` to its page.

    A clause id (``DET-1``, ``REP-7a``) in a paragraph, list item or table
    cell becomes a link to the clause's anchor on its spec page, wherever
    the page is; ids inside code, headings and existing links are left as
    they are.  A code span that is exactly the path of a spec file becomes a
    link to that file's rendered page.  ``docs.check`` verifies on the built
    site that no clause id is left unlinked in prose.
    """
    if not hasattr(app.builder, "get_relative_uri"):
        return
    std = app.env.get_domain("std")
    labels = std.anonlabels  # label -> (docname, anchor); clause targets have no title
    known = app.env.xol_clause_ids
    spec_docs = {p.stem: f"reference/spec/{p.stem}" for p in spec_files()}
    for lit in list(doctree.findall(nodes.literal)):
        m = SPEC_PATH.match(lit.astext())
        if m and m.group(1) in spec_docs and _in_prose(lit) and spec_docs[m.group(1)] in app.env.all_docs:
            ref = nodes.reference(
                "", "", lit.deepcopy(), internal=True, refuri=_uri(app, docname, spec_docs[m.group(1)])
            )
            ref["classes"].append("xol-spec-path")
            lit.replace_self(ref)
    for text in list(doctree.findall(nodes.Text)):
        if not CLAUSE_ID.search(text) or not _in_prose(text):
            continue
        pieces: list[nodes.Node] = []
        pos = 0
        source = str(text)
        for m in CLAUSE_ID.finditer(source):
            cid = m.group(1)
            target = labels.get(cid.lower())
            if cid not in known or target is None or _defines(text, cid):
                continue
            if m.start() > pos:
                pieces.append(nodes.Text(source[pos : m.start()]))
            ref = nodes.reference(cid, cid, internal=True, refuri=_uri(app, docname, target[0], target[1]))
            ref["classes"].append("xol-clause-ref")
            pieces.append(ref)
            pos = m.end()
        if not pieces:
            continue
        if pos < len(source):
            pieces.append(nodes.Text(source[pos:]))
        text.parent.replace(text, pieces)


def _remember_clause_ids(app):
    app.env.xol_clause_ids = clause_ids()


# -- search: the functions people call above the modules that hold them ------


def _install_search_ranking(app):
    """Rank xol's public functions and classes above module entries in the search.

    Sphinx's search gives module objects the highest priority, so the query
    "penalty level" lists the module ``xol.penalty_level`` before the
    function ``xol.penalty_level.penalty_level`` that users call.  Here
    modules get the ordinary priority and objects exported by ``xol``'s
    ``__all__`` (the names users call) the highest.
    """
    from sphinx.domains.python import PythonDomain

    import xol

    exported = set(getattr(xol, "__all__", ()))

    class RankedPythonDomain(PythonDomain):
        def get_objects(self):
            for name, dispname, typ, docname, anchor, prio in super().get_objects():
                if typ == "module":
                    prio = 1
                elif prio == 1 and name.rsplit(".", 1)[-1] in exported and typ in ("function", "class"):
                    prio = 0
                yield name, dispname, typ, docname, anchor, prio

    app.add_domain(RankedPythonDomain, override=True)


def setup(app):
    from xol_api import write_api_pages
    from xol_figures import draw_all
    from xol_results import write_result_pages

    write_spec_pages()
    write_result_pages()
    write_api_pages()
    app.connect("builder-inited", draw_all)
    _install_search_ranking(app)
    app.connect("builder-inited", _remember_clause_ids)
    app.connect("doctree-resolved", link_clauses)
    app.connect("autodoc-process-docstring", tidy_docstring)
    _install_attribute_descriptions()
    app.connect("autodoc-skip-member", skip_reexports)
    app.connect("doctree-resolved", mark_clauses)
    app.connect("missing-reference", resolve_python_name)
    app.add_directive("xol-cli-help", CliHelp)
    app.add_directive("xol-if-module", IfModule)
    app.add_directive("xol-clause-table", ClauseTable)
    app.add_directive("xol-interpretations", Interpretations)
    app.add_directive("xol-vector-example", VectorExample)
    app.add_directive("xol-package-api", PackageAPI)
    app.add_directive("xol-module-table", ModuleTable)
    app.add_directive("xol-vector-families", VectorFamilies)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
