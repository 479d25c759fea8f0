"""The experiment of the paper's §4 as plain data: job configurations, jobs, presets and departures.

A *job* is one learning run, ``(method, gamma, seed, config)``; an
*experiment* is the set of jobs of a sweep.  Everything that can change a
job's result is a field of :class:`JobConfig`, and its :meth:`JobConfig.digest`
names it (REP-3).  Spec: ``spec/reproduce.md`` (REP-*); paper §4.1
("Setting of the experiment"), §4.2, §5.4.

Glossary: ``gamma`` the cutting parameter of Improved PARP (paper §3.3),
``block`` a run of consecutive trials whose rates make one plotted point
(the paper plots every 100 trials), ``dp`` the decision period in physics
steps (the paper senses every 3 ms, i.e. ``dp = 1``).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from xol import LEARNERS, PAPER_GAMMA, check_gamma
from xol.agent import stated_fields
from xol.errors import ConfigError, SpecError, check_whole
from xol.marks import check_mark, record_name

__all__ = [
    "METHODS",
    "digest_fields",
    "takes_gamma",
    "sweep_gamma",
    "learner_config",
    "learner_configs",
    "PAPER_GAMMAS",
    "JobConfig",
    "Job",
    "Experiment",
    "PRESETS",
    "preset",
    "MARKED_METHODS",
    "REPRODUCTION_MARK",
    "marked",
    "marks_of",
    "CAMERA",
    "camera_sweep",
    "departures",
    "JOB_FORMAT",
    "LEGACY_DEFAULTS",
    "unstated",
    "TIMEOUTS",
    "learner_options",
    "schedule_from_spec",
]

#: Version tag of a job's result file; part of every digest (REP-3).
JOB_FORMAT = "xol.reproduce.job/1"

#: The learner defaults changed after results were published (REP-3b), oldest first: ``(method, field,
#: old default)``, each field neutral (REP-3a) at its old default, so the digests made before the change
#: left it out.  A job of another method (or one whose run states the field) keeps its result across the
#: change; a job of ``method`` under the default runs again.
LEGACY_DEFAULTS: tuple[tuple[str, str, Any], ...] = (
    # L-3: the paper's task decided for the Wilson lower bound (spec/learners.md PARP-4, PARP-4b)
    ("parp", "level", "point"),
)


class _Methods(Mapping):
    """Method -> stream code of every learner of :data:`xol.registry.LEARNERS` that has one, in code order.

    Read from the registry at each use, so a learner registered later is a
    method of the sweep too (REG-1).
    """

    def _table(self) -> dict[str, int]:
        coded = [(e.code, e.key) for e in LEARNERS.values() if e.code is not None]
        return {key: code for code, key in sorted(coded)}

    def __getitem__(self, key: str) -> int:
        return self._table()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())

    def __repr__(self) -> str:
        return repr(self._table())


#: The methods of the sweep, in the order of tables and plots, with the fixed
#: code of each (:attr:`xol.LearnerEntry.code`) that keys the learners' random
#: streams (REP-4): ``improved_parp`` 1, ``paps`` 2, ``parp`` 3, ``q_learning`` 4, ``random`` 5.
METHODS: Mapping[str, int] = _Methods()


def takes_gamma(method: str) -> bool:
    """Whether ``method`` takes the cutting parameter gamma: decided by its learner's configuration (REG-1)."""
    return LEARNERS[method].takes_gamma


def unstated(legacy: tuple, overrides: tuple) -> tuple:
    """The entries of ``legacy`` (:data:`LEGACY_DEFAULTS`) whose field ``overrides`` do not state (REP-3b).

    These are the changed defaults a configuration takes: under an old
    digest its learner took their old values.

    >>> unstated((("parp", "level", "point"),), (("parp", "level", "point"),))
    ()
    """
    stated = {(m, k) for m, k, _ in overrides}
    return tuple((m, k, old) for m, k, old in legacy if (m, k) not in stated)


def learner_configs(overrides: tuple = (), legacy: tuple = ()) -> dict:
    """The configuration of every method's learner, as plain data (part of the digest, REP-3).

    The sweep uses the learners' defaults and nothing else (REP-12): no
    parameter is chosen per claim.  ``overrides`` are a study variant's
    ``(method, key, value)`` triples (:attr:`JobConfig.learner`, STU-2).
    ``legacy`` are entries of :data:`LEGACY_DEFAULTS`: each field takes its
    old default where ``overrides`` do not state it, and is left out while
    it holds it, as the digests before the change had it (REP-3b).
    """
    reverted = unstated(legacy, overrides)
    out = {}
    for m in METHODS:
        fields = digest_fields(learner_config(m, None, overrides + reverted))
        for lm, key, old in legacy:
            if lm == m and fields.get(key) == old:
                del fields[key]
        out[m] = {k: repr(record_name(v) if k == "mark" else v) for k, v in fields.items()}
    return out


def digest_fields(config: Any) -> dict:
    """The fields of a configuration that enter the digest, as plain data: :func:`xol.agent.stated_fields` (REP-3a).

    A field marked neutral is left out while it holds its default.
    """
    values = dataclasses.asdict(config)
    return {name: values[name] for name in stated_fields(config)}


def learner_config(method: str, gamma: float | None, overrides: tuple = ()):
    """The frozen config of ``method``'s learner: its defaults, with ``gamma`` for a method that takes one.

    ``overrides`` are ``(method, key, value)`` triples (:attr:`JobConfig.learner`); those of
    ``method`` replace its defaults.
    """
    Config = LEARNERS[method].config
    changes = learner_options(method, overrides)
    if gamma is not None:
        changes["gamma"] = gamma
    return Config(**changes)


def learner_options(method: str, overrides: tuple) -> dict:
    """The options of ``method`` among ``overrides`` (``(method, key, value)`` triples), as keyword arguments."""
    return {key: value for m, key, value in overrides if m == method}


#: What a job may do with a trial that ends in TimeOut (STU-3): tell the learners a penalty, the
#: paper's setting (§4.1), or tell them nothing (the episode is discarded, AG-1).
TIMEOUTS = ("penalty", "discard")


#: The paper's gamma sweep: every 0.1 from 0.5 up to 1.0 (§4.2).
PAPER_GAMMAS = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0)

#: The paper's number of seeds ("100 experiments with different random seeds", §4.1).
PAPER_SEEDS = 100

#: Bytes one PARP learner may hold before its job is stopped and reported (REP-9).
DEFAULT_PARP_MEMORY_LIMIT = 2 * 1024**3


def _whole(value: Any, name: str, low: int = 1) -> int:
    return check_whole(value, "REP-2", name, low=low, error=ConfigError)


@dataclass(frozen=True)
class JobConfig:
    """Everything besides (method, gamma, seed) that a job's result depends on (REP-3).

    Attributes
    ----------
    trials : int
        Trials per job (a trial ends at a reward or a penalty, REP-5).
    block : int
        Trials per plotted point; the paper's is 100 (REP-6).  ``trials``
        must be a multiple of it.
    soccer : tuple of (str, value)
        Overrides of :class:`xol.sim.soccer.SoccerConfig` (e.g.
        ``(("decision_period", 10),)``); empty is the paper's setting.
    camera : bool
        Observations through the simulated camera of :mod:`xol.sim.vision`
        instead of the true state (REP-14).
    parp_memory_limit : int
        Bytes a PARP learner may hold; beyond it the job stops and reports
        the memory measured (REP-9).
    learner : tuple of (method, key, value)
        Options of the learners that replace their defaults (STU-2), e.g.
        ``(("improved_parp", "counting", "once"),)``; empty is the learners'
        defaults (REP-12).  Never ``gamma``, which is the arm's.
    timeouts : {"penalty", "discard"}
        What the learners are told at a TimeOut (STU-3): a penalty (the
        paper's setting) or nothing (the episode is discarded).
    gamma_schedule : tuple
        A γ that changes while learning (beyond the paper, spec/beyond.md
        GAM-4, BEX-2): ``("linear", start, end, trials)`` or ``("steps",
        (t0, g0), (t1, g1), ...)`` with ``t0 = 0``; before each trial the
        learners of a method that takes γ are given the schedule's value
        (:meth:`xol.ImprovedPARP.set_gamma`).  Empty: the arm's γ throughout.
    diagnostics : bool
        Also record, in the last block of trials, which branch of Improved
        PARP's and PAPS's selection decided (REP-17b's branches) and, at the
        end, the share of known rules judged penalty rules (STU-5).  It does
        not change the outcomes.

    The last four were added after the job format was fixed: at their
    defaults they are left out of the digest and of the job files (REP-3a).

    Raises
    ------
    ConfigError
        REP-2 for a count that is not a positive whole number, a ``trials``
        that is not a multiple of ``block``, or a soccer override the
        simulator rejects (then the simulator's clause, SOC-2).
    """

    trials: int = 1000
    block: int = 100
    soccer: tuple = ()
    camera: bool = False
    parp_memory_limit: int = DEFAULT_PARP_MEMORY_LIMIT
    learner: tuple = field(default=(), metadata={"neutral": True})
    timeouts: str = field(default="penalty", metadata={"neutral": True})
    diagnostics: bool = field(default=False, metadata={"neutral": True})
    gamma_schedule: tuple = field(default=(), metadata={"neutral": True})

    def __post_init__(self) -> None:
        _whole(self.trials, "trials")
        _whole(self.block, "block")
        _whole(self.parp_memory_limit, "parp_memory_limit")
        if self.trials % self.block:
            raise ConfigError("REP-2", "trials must be a whole number of blocks", (self.trials, self.block))
        if not isinstance(self.camera, bool):
            raise ConfigError("REP-2", "camera must be True or False", self.camera)
        soccer = self.soccer.items() if isinstance(self.soccer, dict) else self.soccer
        try:
            pairs = tuple(sorted((str(k), v) for k, v in soccer))
        except (TypeError, ValueError):
            raise ConfigError("REP-2", "soccer must be (key, value) pairs", self.soccer) from None
        object.__setattr__(self, "soccer", pairs)
        self.soccer_config()  # the simulator validates its own keys (SOC-2)
        object.__setattr__(self, "learner", _learner_overrides(self.learner))
        if not isinstance(self.timeouts, str) or self.timeouts not in TIMEOUTS:
            raise ConfigError("STU-3", f"timeouts must be one of {TIMEOUTS}", self.timeouts)
        if not isinstance(self.diagnostics, bool):
            raise ConfigError("STU-5", "diagnostics must be True or False", self.diagnostics)
        object.__setattr__(self, "gamma_schedule", _schedule_spec(self.gamma_schedule))

    @property
    def blocks(self) -> int:
        """Blocks per job."""
        return self.trials // self.block

    def soccer_config(self):
        """The resolved :class:`~xol.sim.soccer.SoccerConfig` of the job."""
        from xol.sim.soccer import make_config

        return make_config(**dict(self.soccer))

    def replace(self, **changes: Any) -> JobConfig:
        """A copy with the given fields changed, validated as on construction."""
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict:
        """Plain-data form, as stored in every result file; a neutral field at its default is left out (REP-3a)."""
        out = {
            "trials": self.trials,
            "block": self.block,
            "soccer": {k: v for k, v in self.soccer},
            "camera": self.camera,
            "parp_memory_limit": self.parp_memory_limit,
        }
        if self.learner:
            out["learner"] = [[m, k, list(v) if isinstance(v, tuple) else v] for m, k, v in self.learner]
        if self.timeouts != "penalty":
            out["timeouts"] = self.timeouts
        if self.diagnostics:
            out["diagnostics"] = True
        if self.gamma_schedule:
            out["gamma_schedule"] = [list(x) if isinstance(x, tuple) else x for x in self.gamma_schedule]
        return out

    def schedule(self):
        """The γ schedule of :attr:`gamma_schedule` (:mod:`xol.gamma_schedule`), or None without one."""
        return schedule_from_spec(self.gamma_schedule) if self.gamma_schedule else None

    @classmethod
    def from_dict(cls, data: dict) -> JobConfig:
        """Inverse of :meth:`as_dict` (tuples given as lists are turned back into tuples)."""
        soccer = tuple((k, tuple(v) if isinstance(v, list) else v) for k, v in data.get("soccer", {}).items())
        return cls(
            trials=data["trials"],
            block=data["block"],
            soccer=soccer,
            camera=data.get("camera", False),
            parp_memory_limit=data.get("parp_memory_limit", DEFAULT_PARP_MEMORY_LIMIT),
            learner=tuple(data.get("learner", ())),
            timeouts=data.get("timeouts", "penalty"),
            diagnostics=data.get("diagnostics", False),
            gamma_schedule=tuple(tuple(x) if isinstance(x, list) else x for x in data.get("gamma_schedule", ())),
        )

    def digest(self) -> str:
        """SHA-256 (hex, 16 digits) of the resolved configuration (REP-3).

        It covers the job format, every field of the resolved soccer
        configuration (not only the overrides, so a change of a simulator
        default changes it), the learners' default configurations and the
        fields above; a field added later with a neutral default is left
        out while it holds it (REP-3a, :func:`digest_fields`).
        """
        return _digest(self, tuple(METHODS.items()), (), _types(self))

    def legacy_digests(self, method: str | None = None) -> tuple[str, ...]:
        """The digests this configuration had before each change of :data:`LEGACY_DEFAULTS` (REP-3b).

        The ``i``-th is the digest before the ``i``-th change (and every later one).  With ``method``,
        only those under which ``method``'s learner was configured as it is now: no change since of
        one of its defaults that this configuration does not state.  Without, all of them (a folder's
        record, whose jobs are then checked one by one).
        """
        out = []
        for i in range(len(LEGACY_DEFAULTS)):
            since = LEGACY_DEFAULTS[i:]
            if method is not None and any(m == method for m, _, _ in unstated(since, self.learner)):
                continue
            out.append(_digest(self, tuple(METHODS.items()), since, _types(self)))
        return tuple(out)

    def accepts(self, digest: Any, method: str | None = None) -> bool:
        """Whether ``digest`` names this configuration: its digest, or a legacy one (REP-3, REP-3b).

        With ``method``, a job result's digest: a legacy digest counts only if ``method``'s learner
        is configured as it was then (:meth:`legacy_digests`).
        """
        return digest == self.digest() or digest in self.legacy_digests(method)

    def _payload(self, legacy: tuple = ()) -> dict:
        return {
            "format": JOB_FORMAT,
            # the learner options enter through the learners' resolved configurations, not as given
            "job": {
                **{k: v for k, v in self.as_dict().items() if k != "learner"},
                "soccer": _plain(digest_fields(self.soccer_config())),
            },
            "learners": learner_configs(self.learner, legacy),
        }


def schedule_from_spec(spec: tuple):
    """The schedule a ``JobConfig.gamma_schedule`` names (BEX-2): :func:`xol.gamma_schedule.linear` or ``steps``.

    >>> schedule_from_spec(("linear", 1.0, 0.5, 3))(1)
    0.75
    >>> schedule_from_spec(("steps", (0, 1.0), (500, 0.5)))(600)
    0.5
    """
    from xol.gamma_schedule import linear, steps

    kind, *args = spec
    if kind == "linear" and len(args) == 3:
        return linear(*args)
    if kind == "steps" and args and all(isinstance(a, tuple) and len(a) == 2 for a in args):
        return steps(dict(args))
    raise ConfigError("BEX-2", "a gamma schedule is ('linear', start, end, trials) or ('steps', (t, gamma), ...)", spec)


def _schedule_spec(value: Any) -> tuple:
    """``value`` as a checked schedule spec (a tuple; lists become tuples), or () for none."""
    if value in ((), None, []):
        return ()
    if not isinstance(value, (tuple, list)) or not value:
        raise ConfigError("BEX-2", "a gamma schedule is a tuple", value)
    spec = tuple(tuple(x) if isinstance(x, list) else x for x in value)
    try:
        schedule_from_spec(spec)
    except SpecError as exc:  # before ValueError: the errors of xol are ValueErrors too
        if exc.clause == "BEX-2":
            raise
        raise ConfigError("BEX-2", f"the schedule is refused ({exc.clause})", value) from exc
    except (TypeError, ValueError):
        raise ConfigError("BEX-2", "a gamma schedule's values are numbers", value) from None
    return spec


def _learner_overrides(value: Any) -> tuple:
    """``value`` as sorted ``(method, key, value)`` triples, each checked by building the learner's config (STU-2)."""
    if isinstance(value, Mapping):
        value = [(m, k, v) for m, options in value.items() for k, v in dict(options).items()]
    try:
        triples = [tuple(t) for t in value]
    except TypeError:
        raise ConfigError("STU-2", "learner options are (method, key, value) triples", value) from None
    out = []
    for t in triples:
        if len(t) != 3 or not isinstance(t[0], str) or not isinstance(t[1], str):
            raise ConfigError("STU-2", "a learner option is a (method, key, value) triple", t)
        method, key, v = t
        if method not in LEARNERS:
            raise ConfigError("STU-2", f"unknown method; choose from {sorted(LEARNERS)}", method)
        if key == "gamma":
            raise ConfigError("STU-2", "gamma is the arm's, not a learner option", t)
        names = {f.name for f in dataclasses.fields(LEARNERS[method].config)}
        if key not in names:
            raise ConfigError("STU-2", f"{method} has no option {key!r}; it has {sorted(names)}", key)
        v = tuple(v) if isinstance(v, list) else v
        try:
            hash(v)
        except TypeError:
            raise ConfigError("STU-2", "a learner option's value is a number, a string, a bool or a tuple", t) from None
        out.append((method, key, v))
    out.sort(key=lambda t: (t[0], t[1]))
    if len({(m, k) for m, k, _ in out}) != len(out):
        raise ConfigError("STU-2", "a learner option is given twice", value)
    for method in {m for m, _, _ in out}:
        learner_config(method, None, tuple(out))  # the learner's config checks the values (AG-9)
    return tuple(out)


def _types(cfg: JobConfig) -> tuple:
    """The types of the options' values: part of the cache key, since ``1 == 1.0`` hashes alike but digests not."""
    return tuple(type(v).__name__ for *_, v in cfg.learner) + tuple(type(v).__name__ for _, v in cfg.soccer)


@functools.lru_cache(maxsize=256)
def _digest(cfg: JobConfig, methods: tuple, legacy: tuple, types: tuple) -> str:  # methods: a learner registered later
    text = json.dumps(cfg._payload(legacy), sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, float):
        return float.hex(obj)  # exact, so two configs equal iff digests equal
    return obj


def sweep_gamma(gamma: Any) -> float:
    """``gamma`` as a sweep holds it, rounded to 6 digits, after the core's one check (:func:`xol.check_gamma`).

    Raises
    ------
    ConfigError
        REP-2 (a sweep is checked before any job runs), caused by the core's
        PL-4 for a gamma that is not a real number in [0, 1].
    """
    try:
        return round(check_gamma(gamma), 6)
    except SpecError as exc:
        raise ConfigError("REP-2", "gamma must be a number in [0, 1] (PL-4)", gamma) from exc


@dataclass(frozen=True)
class Job:
    """One learning run: two learners of ``method`` for ``config.trials`` trials with one seed (REP-1).

    Attributes
    ----------
    method : str
        A key of :data:`METHODS`.
    gamma : float or None
        The cut, for a method that takes one (:func:`takes_gamma`); None for every other method.
    seed : int
        The experiment's seed (paper §4.1: one experiment per seed).
    config : JobConfig
    """

    method: str
    gamma: float | None
    seed: int
    config: JobConfig = field(default_factory=JobConfig)

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ConfigError("REP-2", f"unknown method; choose from {sorted(METHODS)}", self.method)
        if takes_gamma(self.method):
            if self.gamma is None:
                raise ConfigError("REP-2", f"{self.method} needs a gamma", None)
            object.__setattr__(self, "gamma", sweep_gamma(self.gamma))
        elif self.gamma is not None:
            raise ConfigError("REP-2", f"{self.method} takes no gamma", self.gamma)
        _whole(self.seed, "seed", low=0)

    @property
    def name(self) -> str:
        """File stem of the job's result, e.g. ``improved_parp-g0.8-s0007`` (REP-10)."""
        g = "" if self.gamma is None else f"-g{self.gamma:g}"
        return f"{self.method}{g}-s{self.seed:04d}"

    @property
    def label(self) -> str:
        """The method as tables and plots name it, e.g. ``Improved PARP γ=0.8``."""
        return method_label(self.method, self.gamma)


def method_label(method: str, gamma: float | None) -> str:
    """Display name of a (method, gamma) pair: the learner's :attr:`~xol.LearnerEntry.name`, with its gamma."""
    name = LEARNERS[method].name
    return name if gamma is None else f"{name} γ={gamma_text(gamma)}"


def gamma_text(gamma: float) -> str:
    """A gamma as the paper writes it: ``0.8``, ``1.0``."""
    g = f"{gamma:g}"
    return g if "." in g else g + ".0"


@dataclass(frozen=True)
class Experiment:
    """A sweep: every (method, gamma) of ``methods`` x ``gammas`` for every seed (REP-2).

    Attributes
    ----------
    name : str
        The preset's name, or ``"custom"``.
    methods : tuple of str
    gammas : tuple of float
        The gammas of the methods that take one (:func:`takes_gamma`).
    seeds : tuple of int
    job : JobConfig
    """

    name: str
    methods: tuple
    gammas: tuple
    seeds: tuple
    job: JobConfig

    def __post_init__(self) -> None:
        methods = tuple(self.methods)
        if not methods:
            raise ConfigError("REP-2", "at least one method is needed", methods)
        for m in methods:
            if m not in METHODS:
                raise ConfigError("REP-2", f"unknown method; choose from {sorted(METHODS)}", m)
        if len(set(methods)) != len(methods):
            raise ConfigError("REP-2", "a method is listed twice", methods)
        gammas = tuple(sweep_gamma(g) for g in self.gammas)
        needs = [LEARNERS[m].name for m in methods if takes_gamma(m)]
        if needs and not gammas:
            raise ConfigError("REP-2", f"{' and '.join(needs)} needs at least one gamma", gammas)
        if len(set(gammas)) != len(gammas):
            raise ConfigError("REP-2", "a gamma is listed twice", gammas)
        seeds = tuple(_whole(s, "seed", low=0) for s in self.seeds)
        if not seeds:
            raise ConfigError("REP-2", "at least one seed is needed", seeds)
        if len(set(seeds)) != len(seeds):
            raise ConfigError("REP-2", "a seed is listed twice", seeds)
        if not isinstance(self.job, JobConfig):
            raise ConfigError("REP-2", "job must be a JobConfig", self.job)
        order = sorted(methods, key=METHODS.__getitem__)  # every method is known (checked above)
        object.__setattr__(self, "methods", tuple(order))
        object.__setattr__(self, "gammas", tuple(sorted(gammas)))
        object.__setattr__(self, "seeds", seeds)

    def arms(self) -> list[tuple[str, float | None]]:
        """The (method, gamma) pairs of the sweep, in table order."""
        out: list[tuple[str, float | None]] = []
        for m in self.methods:
            out += [(m, g) for g in self.gammas] if takes_gamma(m) else [(m, None)]
        return out

    def jobs(self) -> list[Job]:
        """Every job of the sweep, seed-major so a partial run covers every arm (REP-2)."""
        return [Job(m, g, s, self.job) for s in self.seeds for m, g in self.arms()]

    def as_dict(self) -> dict:
        """Plain-data form, as written to ``experiment.json``, with the job configuration's digest."""
        return {
            "name": self.name,
            "methods": list(self.methods),
            "gammas": list(self.gammas),
            "seeds": list(self.seeds),
            "job": self.job.as_dict(),
            "digest": self.job.digest(),
        }

    @classmethod
    def from_dict(cls, data: dict) -> Experiment:
        """Inverse of :meth:`as_dict` (the ``digest`` entry is ignored); validated as on construction."""
        return cls(
            data["name"],
            tuple(data["methods"]),
            tuple(data["gammas"]),
            tuple(data["seeds"]),
            JobConfig.from_dict(data["job"]),
        )

    def replace(self, **changes: Any) -> Experiment:
        """A copy with the given fields changed, validated as on construction."""
        return dataclasses.replace(self, **changes)


ALL_METHODS = tuple(METHODS)

#: The methods that judge penalty rules with PRJ or PRJ[episode], and so take a state mark (PRJ-6).
MARKED_METHODS = ("improved_parp", "paps", "parp")

#: The state mark the reproduction gives PARP, PAPS and Improved PARP (REP-20, interpretation RI-15): Fig. 2
#: as written, the text of the paper's PRJ and the one reading under which its picture appears (PAPS stuck,
#: Improved PARP learning).  The learners' own default, for training on other tasks, stays §2.1's ``"s2.1"``
#: (I-3: under Fig. 2 as written every one of them fails CliffWalking and FrozenLake).  ``--mark`` changes it.
REPRODUCTION_MARK = "fig2-literal"


def marked(mark: str = REPRODUCTION_MARK) -> tuple:
    """The learner options that give every method of :data:`MARKED_METHODS` the state mark ``mark`` (REP-20).

    ``"s2.1"``, the learners' default, gives none, so that a sweep under it keeps the digest of the sweeps
    made before the mark was an option (REP-3a).

    >>> marked("s2.1"), marked()[0]
    ((), ('improved_parp', 'mark', 'fig2-literal'))
    """
    mark = check_mark(mark, error=ConfigError)
    return () if mark == "s2.1" else tuple((m, "mark", mark) for m in MARKED_METHODS)


def marks_of(job: JobConfig, methods: tuple = MARKED_METHODS) -> dict[str, str]:
    """The state mark a job gives each of ``methods`` that takes one: ``"s2.1"`` unless its options say (REP-20).

    >>> marks_of(JobConfig(trials=20, block=10, learner=marked()), ("paps", "q_learning"))
    {'paps': 'fig2-literal'}
    """
    options = {(m, k): v for m, k, v in job.learner}
    return {m: check_mark(options.get((m, "mark"), "s2.1")) for m in methods if m in MARKED_METHODS}


#: The presets (REP-7).  ``full`` is the paper's setting; the others depart
#: from it as :func:`departures` lists.  The trial count of ``full`` is an
#: interpretation (RI-4): the paper's figures do not state their span.  Every
#: preset gives the marked methods :data:`REPRODUCTION_MARK` (REP-20) but
#: ``full-s2.1``, the full protocol under §2.1's mark, the sweep committed in
#: ``sim/reproduce/example/full/``.
PRESETS: dict[str, Experiment] = {
    "full": Experiment(
        "full", ALL_METHODS, PAPER_GAMMAS, tuple(range(PAPER_SEEDS)), JobConfig(trials=1000, learner=marked())
    ),
    "full-s2.1": Experiment("full-s2.1", ALL_METHODS, PAPER_GAMMAS, tuple(range(PAPER_SEEDS)), JobConfig(trials=1000)),
    "quick": Experiment(
        "quick",
        ("improved_parp", "paps", "q_learning", "random"),
        (0.5, 0.8, 1.0),
        tuple(range(4)),
        JobConfig(trials=400, soccer=(("decision_period", 10),), learner=marked()),
    ),
    "test": Experiment(
        "test",
        ("improved_parp", "paps", "q_learning", "random"),
        (0.8,),
        tuple(range(2)),
        JobConfig(trials=20, block=10, soccer=(("decision_period", 25),), learner=marked()),
    ),
}


#: The §5.4 rerun through the camera (REP-14): Improved PARP at the paper's gamma, Q-learning and random, 4 seeds.
CAMERA: dict[str, tuple] = {
    "methods": ("improved_parp", "q_learning", "random"),
    "gammas": (PAPER_GAMMA,),
    "seeds": tuple(range(4)),
}


def camera_sweep(exp: Experiment) -> Experiment:
    """``exp`` as the §5.4 rerun: the methods, gamma and seeds of :data:`CAMERA`, observing through the camera (REP-14).

    What ``xol reproduce --camera`` runs, on the preset it is given (``quick`` by default).
    """
    return exp.replace(**CAMERA, job=exp.job.replace(camera=True))


def preset(name: str) -> Experiment:
    """The preset called ``name`` (REP-7).

    Raises
    ------
    ConfigError
        REP-7 for an unknown name.
    """
    try:
        return PRESETS[name]
    except KeyError:
        raise ConfigError("REP-7", f"unknown preset; choose from {sorted(PRESETS)}", name) from None


def departures(exp: Experiment) -> list[str]:
    """Every way ``exp`` departs from the paper's §4 setting, in words (REP-8).

    The paper's setting is :data:`PRESETS` ``["full"]``: the methods of §4
    and §5.4 (plus PARP, §4.2), gamma every 0.1 from 0.5 to 1.0, 100 seeds,
    the simulator at its defaults (decision every 3 ms), plotted every 100
    trials, true-state observations.  The trial count of ``full`` is itself an
    interpretation and is listed too.

    >>> departures(PRESETS["full"])[0].startswith("trials per seed: 1000")
    True
    """
    paper = PRESETS["full"]
    out = [
        f"trials per seed: {exp.job.trials} (the paper does not state its figures' span; "
        f"`full` uses {paper.job.trials}, see RI-4)"
    ]
    if exp.job.trials != paper.job.trials:
        out[0] = (
            f"trials per seed: {exp.job.trials} instead of `full`'s {paper.job.trials} "
            "(the paper does not state its figures' span, RI-4)"
        )
    missing = [m for m in paper.methods if m not in exp.methods]
    if missing:
        out.append("methods left out: " + ", ".join(missing))
    if any(takes_gamma(m) for m in exp.methods) and exp.gammas != paper.gammas:
        out.append(f"gammas {', '.join(map(gamma_text, exp.gammas))} instead of 0.5, 0.6, ..., 1.0")
    if len(exp.seeds) != PAPER_SEEDS:
        out.append(f"{len(exp.seeds)} seeds instead of {PAPER_SEEDS}")
    if exp.job.block != 100:
        out.append(f"one plotted point per {exp.job.block} trials instead of 100")
    other = {m: k for m, k in marks_of(exp.job, exp.methods).items() if k != REPRODUCTION_MARK}
    if other:
        out.append(
            "state mark "
            + ", ".join(f"{k} for {m}" for m, k in other.items())
            + f" instead of Fig. 2 as written, {REPRODUCTION_MARK!r} (REP-20, RI-15)"
        )
    cfg = exp.job.soccer_config()
    for key, value in exp.job.soccer:
        if key == "decision_period":
            if value != 1:
                out.append(
                    f"a decision every {value} physics steps ({value * cfg.dt * 1000:g} ms) "
                    f"instead of every step (3 ms)"
                )
        else:
            out.append(f"soccer setting {key} = {value!r} instead of the default")
    if exp.job.camera:
        out.append(
            "observations through the simulated camera and colour-threshold vision (§5; "
            "xol.sim.vision.make_camera_env at its defaults) instead of the true state"
        )
    return out
