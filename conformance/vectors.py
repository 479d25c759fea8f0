"""Vector files: load them, check them against their schemas, write them.

A vector file is one family's vectors in one JSON envelope
(``schemas/vector-file.json``); each vector is checked against its family's
schema one by one, so a malformed vector is reported alone, with the file,
its id and the JSON path of the fault, and the others still run (CONF-9).
Spec: ``spec/conformance.md`` section *Vectors* (VEC-*).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cache, lru_cache
from pathlib import Path

from xol import clauses as _clauses

__all__ = [
    "VECTOR_DIR",
    "SCHEMA_DIR",
    "Problem",
    "Suite",
    "load_suite",
    "dump",
    "schema_for_family",
    "validator",
    "is_optional",
    "family_order",
]

HERE = Path(__file__).resolve().parent
#: The directory of the shipped vector files, ``vectors/`` next to this module (the default of :func:`load_suite`).
VECTOR_DIR = HERE / "vectors"
#: The directory of the JSON schemas that vector files and vectors are checked against.
SCHEMA_DIR = HERE / "schemas"
SUPPORTED_MAJOR = "1"


@dataclass(frozen=True)
class Problem:
    """A malformed file, vector or reply: where it is and what is wrong.

    Attributes
    ----------
    file : str
        The vector file, relative to the vector directory.
    vector_id : str or None
        The vector's id, if one could be read.
    path : str
        The JSON path of the fault, e.g. ``$.vectors[3].input.episode``.
    message : str
    """

    file: str
    vector_id: str | None
    path: str
    message: str

    def __str__(self) -> str:
        return f"{self.file}: {self.vector_id or '-'}: {self.path}: {self.message}"


@dataclass
class Suite:
    """The loaded vectors, in family order, and the problems found loading them."""

    #: The well-formed vectors as ``(file, vector)``, ``file`` relative to the vector directory, in family order.
    vectors: list[tuple[str, dict]] = field(default_factory=list)  # (file, vector)
    #: One :class:`Problem` for each malformed file or vector found while loading (CONF-9).
    problems: list[Problem] = field(default_factory=list)
    #: The optional families (VEC-19): family -> the ``optional`` mark of its files, ``{"spec": FILE}``.
    optional: dict[str, dict] = field(default_factory=dict)

    def select(self, families) -> Suite:
        """The vectors, problems and marks of ``families`` only."""
        keep = set(families)
        return Suite(
            [fv for fv in self.vectors if fv[1]["family"] in keep],
            [p for p in self.problems if p.file.split("/")[0] in keep],
            {f: mark for f, mark in self.optional.items() if f in keep},
        )

    def families(self) -> list[str]:
        """The families that have at least one vector or problem, in report order."""
        names = {v["family"] for _, v in self.vectors} | {p.file.split("/")[0] for p in self.problems}
        return family_order(names)


def family_order(names) -> list[str]:
    """Core families first, in the order of the issue, then the rest sorted."""
    from .operations import CORE_FAMILIES

    names = set(names)
    return [f for f in CORE_FAMILIES if f in names] + sorted(names - set(CORE_FAMILIES))


@lru_cache(maxsize=1)
def _registry():
    from referencing import Registry, Resource

    resources = []
    for path in sorted(SCHEMA_DIR.glob("*.json")):
        schema = json.loads(path.read_text(encoding="utf-8"))
        resources.append((schema["$id"], Resource.from_contents(schema)))
    return Registry().with_resources(resources)


def _needs_jsonschema() -> None:
    """Raise a one-line error naming the extra if jsonschema (and its referencing) is not installed (CLI-1)."""
    import importlib.util

    if importlib.util.find_spec("jsonschema") is None or importlib.util.find_spec("referencing") is None:
        raise ModuleNotFoundError(
            "xol conform checks vectors against their JSON schemas and needs jsonschema: pip install 'xol[conformance]'"
        )


@cache
def validator(schema_id: str):
    """A Draft 2020-12 validator for the schema with ``$id`` ``schema_id``."""
    _needs_jsonschema()
    from jsonschema import Draft202012Validator

    schema = _registry().contents(schema_id)
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema, registry=_registry())


def schema_for_family(family: str) -> str:
    """The ``$id`` of the schema of ``family``'s vectors (learner families share one)."""
    if family.startswith("learner_"):
        return "urn:xol:conformance:family:learner"
    return f"urn:xol:conformance:family:{family}"


def _json_path(prefix: str, error) -> str:
    tail = error.json_path[1:]  # drop the leading "$"
    return prefix + tail


def _first_error(v, instance, prefix: str):
    """The deepest, then first, schema error: the one that names the fault best."""
    errors = sorted(v.iter_errors(instance), key=lambda e: (-len(e.absolute_path), list(map(str, e.absolute_path))))
    if not errors:
        return None
    e = errors[0]
    # oneOf/anyOf errors hide the useful part in their context.
    while e.context:
        e = sorted(e.context, key=lambda c: -len(c.absolute_path))[0]
    return _json_path(prefix, e), e.message


def dump(content: dict) -> str:
    """The canonical text of a vector file: one-space indent, UTF-8, final newline (VEC-11)."""
    return json.dumps(content, indent=1, ensure_ascii=False, allow_nan=False) + "\n"


def load_suite(directory: Path | str = VECTOR_DIR, families: list[str] | None = None) -> Suite:
    """Load and check every ``**/*.json`` vector file under ``directory``.

    Parameters
    ----------
    directory : path
        The vector directory (the shipped one by default).
    families : list of str, optional
        Keep only these families.

    Returns
    -------
    Suite
        The well-formed vectors, and a :class:`Problem` for each malformed
        file or vector (unparseable JSON, schema violations, a vector whose
        family differs from its file's, a repeated id, an unsupported format
        version).  Loading never raises for bad content.
    """
    directory = Path(directory)
    suite = Suite()
    seen: dict[str | None, str] = {}
    marks: dict[str, tuple[str, dict | None]] = {}  # family -> (first file, its optional mark)
    for path in sorted(directory.rglob("*.json")):
        rel = path.relative_to(directory).as_posix()
        try:
            content = json.loads(path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            suite.problems.append(Problem(rel, None, "$", f"not valid JSON: {exc}"))
            continue
        fault = _first_error(validator("urn:xol:conformance:vector-file"), content, "$")
        if fault:
            suite.problems.append(Problem(rel, None, *fault))
            continue
        family = content["family"]
        if families is not None and family not in families:
            continue
        if content["format_version"].split(".")[0] != SUPPORTED_MAJOR:
            suite.problems.append(
                Problem(rel, None, "$.format_version", f"unsupported format version {content['format_version']!r}")
            )
            continue
        mark = content.get("optional")
        first, known = marks.setdefault(family, (rel, mark))
        if known != mark:
            suite.problems.append(
                Problem(
                    rel,
                    None,
                    "$.optional",
                    f"the files of family {family!r} disagree on whether it is optional: {first} has "
                    f"{'no optional mark' if known is None else known}, this file "
                    f"{'none' if mark is None else mark} (VEC-19)",
                )
            )
            continue
        if mark is not None:
            suite.optional[family] = mark
        for i, vector in enumerate(content["vectors"]):
            prefix = f"$.vectors[{i}]"
            vid = vector.get("id") if isinstance(vector.get("id"), str) else None
            try:
                v = validator(schema_for_family(family))
            except Exception:  # noqa: BLE001 - no schema for this family
                suite.problems.append(Problem(rel, vid, "$.family", f"unknown family {family!r}"))
                break
            fault = _first_error(v, vector, prefix)
            if fault:
                suite.problems.append(Problem(rel, vid, *fault))
                continue
            if vector["family"] != family:
                suite.problems.append(
                    Problem(rel, vid, f"{prefix}.family", f"vector of family {vector['family']!r} in a {family!r} file")
                )
                continue
            if vid in seen:
                suite.problems.append(Problem(rel, vid, f"{prefix}.id", f"id already used in {seen[vid]}"))
                continue
            seen[vid] = rel
            suite.vectors.append((rel, vector))
    order = {f: k for k, f in enumerate(family_order({v["family"] for _, v in suite.vectors}))}
    suite.vectors.sort(key=lambda fv: order[fv[1]["family"]])  # stable: file order within a family
    return suite


@lru_cache(maxsize=1)
def _levels() -> dict[str, str]:
    return {cid: c["level"] for cid, c in _clauses.load().items()}


def is_optional(vector: dict) -> bool:
    """A vector citing a MAY clause tests an optional variant (VEC-7).

    This is not whether its family is optional (VEC-19): that is
    :attr:`Suite.optional`.
    """
    levels = _levels()
    return any(levels.get(c) == "MAY" for c in vector["clauses"])
