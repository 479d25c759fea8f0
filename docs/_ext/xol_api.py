"""The API reference: one page per module, grouped, written when the site is built.

:data:`GROUPS` names the groups (the core, the learners, the worlds, …) and
the modules or packages each holds; a package stands for itself and every
module below it, found by walking the installed package, so a module added
to a package gets its page without an edit here.  :func:`write_api_pages`
writes

* ``docs/reference/api/<module>.md`` for every module: a heading with the
  module's name, and ``automodule`` of it;
* ``docs/reference/api/<group>.md`` for every group: its introduction, a
  table of its modules with their one-line summaries, and the toctree of
  their pages.

Every module of ``xol``, ``xol.sim`` and ``xol.conformance`` must be in a
group (:func:`ungrouped` lists the ones that are not; a docs test fails on
any).  The generated files are not committed (``.gitignore``).
"""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
API = DOCS / "reference" / "api"

#: group page -> (title, introduction, modules).  Order is reading order; ``pkg.*`` stands for
#: every module below ``pkg`` not listed before it, in name order.
GROUPS: dict[str, tuple[str, str, list[str]]] = {
    "core": (
        "The core: `xol`",
        "The notions of `spec/core.md`, one module each: rules and episodes, detours, rationality, "
        "PRJ and PRJ[episode] (with §2.1's state mark, or Fig. 2's as a documented variant), the penalty "
        "level and γ, selection, Profit Sharing, and the errors. "
        "The names most people call are re-exported by `xol` itself (`xol.prj`, `xol.penalty_level`, …).",
        [
            "xol.rules",
            "xol.detours",
            "xol.rationality",
            "xol.prj",
            "xol.prj_episode",
            "xol.marks",
            "xol.known",
            "xol.penalty_level",
            "xol.selection",
            "xol.profit_sharing",
            "xol.errors",
            "xol.clauses",
            "xol.spec_forms",
        ],
    ),
    "learners": (
        "Learners",
        "The agent interface, the observation index, tables and credit the learners are built from, the "
        "seven learners of `spec/learners.md`, each importable from `xol` (for instance `xol.ImprovedPARP`), "
        "and the registry that names them.",
        [
            "xol.agent",
            "xol.state_index",
            "xol.tables",
            "xol.credit",
            "xol.profit_sharing_agent",
            "xol.rpm",
            "xol.parp",
            "xol.paps",
            "xol.improved_parp",
            "xol.q_learning",
            "xol.random_agent",
            "xol.registry",
            "xol.fast_paths",
            "xol.persist",
            "xol.agent_file",
        ],
    ),
    "beyond": (
        "Beyond the paper",
        "Extensions the paper names as future work and does not define (`spec/beyond.md`): penalty kinds "
        "kept apart with an order of importance, and γ schedules for a cut that changes while learning.",
        ["xol.kinds", "xol.gamma_schedule"],
    ),
    "worlds": (
        "Worlds and training: `xol.sim`",
        "Seeded MDPs and POMDPs as plain data, graphs and Gymnasium environments (`spec/worlds.md`), "
        "and Gymnasium's own environments.",
        ["xol.sim", "xol.sim.worlds", "xol.sim.toy_text", "xol.sim.gym", "xol.sim.gym.*"],
    ),
    "soccer": (
        "The soccer simulator: `xol.sim.soccer`",
        "The pymunk simulator of the paper's pass task (`spec/soccer.md`), one concept per module.",
        [
            "xol.sim.soccer",
            "xol.sim.soccer.config",
            "xol.sim.soccer.geometry",
            "xol.sim.soccer.physics",
            "xol.sim.soccer.noise",
            "xol.sim.soccer.opponent",
            "xol.sim.soccer.observation",
            "xol.sim.soccer.outcome",
            "xol.sim.soccer.env",
            "xol.sim.soccer.gym_env",
            "xol.sim.soccer.policies",
            "xol.sim.soccer.trial",
            "xol.sim.soccer.render",
            "xol.sim.soccer.cli",
            "xol.sim.soccer.*",
        ],
    ),
    "keepaway": (
        "Keepaway: `xol.sim.keepaway` on `xol.sim.field`",
        "3 vs 2 keepaway on pymunk without a RoboCup server (`spec/keepaway.md`): the field of round players "
        "that the soccer pass task plays on too, the referee, the state variables, the fixed policies, the envs, "
        "Sarsa, the XoL learners on a discretised state and the experiment (`xol keepaway`).",
        ["xol.sim.field", "xol.sim.field.*", "xol.sim.keepaway", "xol.sim.keepaway.*"],
    ),
    "vision": (
        "Camera in the loop: `xol.sim.vision`",
        "The simulated camera of the paper's §5 (`spec/vision.md`): images of the field, the colour "
        "thresholds of Table 2, blob segmentation, marker poses, and an environment seen through the camera.",
        ["xol.sim.vision", "xol.sim.vision.*"],
    ),
    "experiments": (
        "Experiments: `xol compare` and `xol reproduce`",
        "`xol.sim.compare` sets PARP against Improved PARP on generated worlds (`xol compare`); "
        "`xol.sim.coincide` measures §3.3's claim that Improved PARP at γ = 0 coincides with PARP "
        "(`xol coincide`, WLD-14); `xol.sim.parp_readings` measures the readings of PARP's penalty "
        "level and state mark that interpretation L-3 chose between; `xol.sim.which_learner` measures "
        "every learner on every toy-text task (the page *Which learner when*); `xol.sim.reproduce` reruns the "
        "paper's soccer experiments (`spec/reproduce.md`, `xol reproduce`).",
        [
            "xol.sim.compare",
            "xol.sim.coincide",
            "xol.sim.parp_readings",
            "xol.sim.which_learner",
            "xol.sim.reproduce",
            "xol.sim.reproduce.experiment",
            "xol.sim.reproduce.jobs",
            "xol.sim.reproduce.store",
            "xol.sim.reproduce.executors",
            "xol.sim.reproduce.run",
            "xol.sim.reproduce.analysis",
            "xol.sim.reproduce.figures",
            "xol.sim.reproduce.report",
            "xol.sim.reproduce.diagnose",
            "xol.sim.reproduce.watch",
            "xol.sim.reproduce.study",
            "xol.sim.reproduce.study_run",
            "xol.sim.reproduce.study_report",
            "xol.sim.reproduce.beyond_claims",
            "xol.sim.reproduce.camera",
            "xol.sim.reproduce.cli",
            "xol.sim.reproduce.*",
        ],
    ),
    "conformance": (
        "The conformance suite: `xol.conformance`",
        "Vectors, the JSON-lines protocol, the reference adapter and the runner of `xol conform` "
        "(`spec/conformance.md`).",
        [
            "xol.conformance",
            "xol.conformance.encoding",
            "xol.conformance.vectors",
            "xol.conformance.operations",
            "xol.conformance.protocol",
            "xol.conformance.adapter",
            "xol.conformance.runner",
            "xol.conformance.report",
            "xol.conformance.compare",
            "xol.conformance.*",
        ],
    ),
    "cli": ("Command line and demo", "The `xol` dispatcher and `make demo`.", ["xol.cli", "xol.demo"]),
}

#: Packages whose every module must be in a group.
ROOTS = ("xol", "xol.sim", "xol.conformance")

#: Extra content for a module's page, after its heading (MyST).
EXTRA = {
    "xol.rules": """```{eval-rst}
.. automodule:: xol.rules
   :exclude-members: Rule, Episode

.. py:data:: Rule

   A rule is the pair ``(state, action)`` of two hashable values (RULE-1,
   RULE-2): ``tuple[Hashable, Hashable]``.

.. py:data:: Episode

   An episode is the sequence of rules in the order they were selected
   (EPI-1): ``Sequence[Rule]``.
```
""",
    "xol.spec_forms": """```{eval-rst}
.. automodule:: xol.spec_forms
   :no-members:
```

The spec forms are the functions named `*_spec` in the modules of the core
(`xol.detours.detour_free_path_spec`, `xol.prj.prj_spec`, …);
`xol.spec_forms` gathers them under the names of their efficient twins,
so that `xol.spec_forms.prj` is `xol.prj.prj_spec`.
""",
}

#: Not modules of the API: data folders that happen to be importable.
SKIP = (".example", ".vectors.", ".examples")


def _walk(name: str) -> list[str]:
    try:
        module = importlib.import_module(name)
    except Exception:  # a module that has not landed (or lacks its extra) gets no page
        return []
    found = [name]
    for info in pkgutil.walk_packages(getattr(module, "__path__", []), prefix=name + "."):
        if any(s in info.name for s in SKIP) or info.name.rsplit(".", 1)[-1].startswith("_"):
            continue
        try:
            importlib.import_module(info.name)
        except Exception:
            continue
        found.append(info.name)
    return found


def modules_of(group: str) -> list[str]:
    """The modules of a group, ``pkg.*`` expanded, in the group's order, each once; missing ones left out."""
    out: list[str] = []
    for entry in GROUPS[group][2]:
        if entry.endswith(".*"):
            expanded = _walk(entry[:-2])[1:]
        else:
            expanded = [entry] if _importable(entry) else []
        for name in expanded:
            if name not in out:
                out.append(name)
    return out


def _importable(name: str) -> bool:
    try:
        importlib.import_module(name)
    except Exception:  # not landed yet, or its extra is missing
        return False
    return True


def ungrouped() -> list[str]:
    """Modules of :data:`ROOTS` that no group lists."""
    grouped = {m for g in GROUPS for m in modules_of(g)}
    every = {m for root in ROOTS for m in _walk(root)}
    return sorted(every - grouped - {"xol"})  # ``xol`` itself is the API index's module


def summary(name: str) -> str:
    """The first line of a module's docstring."""
    import inspect

    doc = inspect.getdoc(importlib.import_module(name)) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def module_page(name: str) -> str:
    body = EXTRA.get(name, f"```{{eval-rst}}\n.. automodule:: {name}\n```\n")
    return f"# `{name}`\n\n{body}"


def group_page(group: str) -> str:
    title, intro, _ = GROUPS[group]
    mods = modules_of(group)
    lines = [
        f"# {title}",
        "",
        intro,
        "",
        f"```{{xol-module-table}} {' '.join(mods)}",
        ":flat:",
        "```",
        "",
        "```{toctree}",
        ":hidden:",
        "",
        *mods,
        "```",
        "",
    ]
    return "\n".join(lines)


def _write(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def write_api_pages(app=None) -> None:
    """Write every module page and group page; remove module pages of modules that are gone."""
    API.mkdir(parents=True, exist_ok=True)
    wanted = set()
    for group in GROUPS:
        _write(API / f"{group}.md", group_page(group))
        wanted.add(f"{group}.md")
        for name in modules_of(group):
            _write(API / f"{name}.md", module_page(name))
            wanted.add(f"{name}.md")
    for page in API.glob("xol*.md"):
        if page.name not in wanted:
            page.unlink()
