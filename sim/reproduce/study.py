"""Studies: the paper's claims judged under variants of the simulator and of the readings (STU-1 … STU-7).

A *variant* changes one setting from the study's baseline sweep, or a few
together (a *combination*), and never the code: simulator settings
(:class:`~xol.sim.soccer.SoccerConfig` fields), learner options
(``JobConfig.learner``: the readings the spec records as interpretations,
such as I-5's ``counting``), and what a TimeOut tells the learners
(``JobConfig.timeouts``).  Each variant is an ordinary sweep
(:class:`~xol.sim.reproduce.experiment.Experiment`) in its own folder
``OUT/<variant>/``, so it resumes, reports and reruns like any other
(REP-10, REP-11); ``OUT/study.json`` records the study.  The claims C1–C6
are judged in every variant by REP-15's criteria, unchanged
(:func:`~xol.sim.reproduce.analysis.evaluate_claims`).

A variant that changes only learner options leaves the other methods' jobs
as they are (a job is a pure function of its method, seed and
configuration, REP-1), so it runs only the methods it changes and takes the
others from the baseline's folder (STU-4); the report says which.

Glossary: ``base`` the baseline sweep, ``arm`` a (method, gamma) pair.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from xol.errors import ConfigError

from .analysis import CLAIMED_METHODS
from .experiment import TIMEOUTS, Experiment, Job, JobConfig, learner_config

__all__ = [
    "Variant",
    "Study",
    "STUDIES",
    "study",
    "variant_experiment",
    "borrowed_methods",
    "STUDY_FORMAT",
]

#: What a study's rows are judged on (:attr:`Study.claims`).
CLAIM_SETS = ("paper", "kinds", "schedules", "levels")

#: Version tag of ``study.json``.
STUDY_FORMAT = "xol.reproduce.study/1"

_NAME_CHARS = set("abcdefghijklmnopqrstuvwxyz0123456789-+.")


@dataclass(frozen=True)
class Variant:
    """One row of a study: what it changes from the baseline (STU-1, STU-2).

    Attributes
    ----------
    name : str
        Folder name and row name: lower-case letters, digits, ``-``, ``+``
        and ``.``.  ``default`` is the baseline and changes nothing.
    label : str
        The change in words, for the report.
    soccer : tuple of (key, value)
        Simulator settings (:func:`xol.sim.soccer.make_config` keys).
    learner : tuple of (method, key, value)
        Learner options (``JobConfig.learner``).
    timeouts : {"penalty", "discard"}
        What a TimeOut tells the learners (``JobConfig.timeouts``, STU-3).
    gamma_schedule : tuple
        A γ that changes while learning (``JobConfig.gamma_schedule``, BEX-2).
    gammas : tuple, optional
        The γ arms this variant runs instead of the baseline's (a schedule's
        start, say); None: the baseline's.
    parameter : str
        The setting varied, for the plot of success against it (empty for a
        combination or a reading without a scale).
    value : float, optional
        The varied setting's value in this variant (the baseline's is
        :attr:`Study.defaults` ``[parameter]``).
    """

    name: str
    label: str
    soccer: tuple = ()
    learner: tuple = ()
    timeouts: str = "penalty"
    gamma_schedule: tuple = ()
    gammas: tuple | None = None
    parameter: str = ""
    value: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or not set(self.name) <= _NAME_CHARS:
            raise ConfigError("STU-1", "a variant's name is lower-case letters, digits, '-', '+' and '.'", self.name)
        if self.timeouts not in TIMEOUTS:
            raise ConfigError("STU-3", f"timeouts must be one of {TIMEOUTS}", self.timeouts)
        object.__setattr__(self, "soccer", tuple(sorted((str(k), v) for k, v in dict(self.soccer).items())))
        object.__setattr__(self, "learner", tuple(tuple(t) for t in self.learner))

    @property
    def changes_nothing(self) -> bool:
        """True for the baseline: no setting, option or TimeOut handling changed."""
        return (
            not self.soccer
            and not self.learner
            and self.timeouts == "penalty"
            and not self.gamma_schedule
            and self.gammas is None
        )

    def job(self, base: JobConfig) -> JobConfig:
        """The baseline's job configuration with this variant's changes (STU-2), validated."""
        soccer = {**dict(base.soccer), **dict(self.soccer)}
        learner = {(m, k): v for m, k, v in base.learner}
        learner.update({(m, k): v for m, k, v in self.learner})
        return base.replace(
            soccer=tuple(soccer.items()),
            learner=tuple((m, k, v) for (m, k), v in learner.items()),
            timeouts=self.timeouts,
            gamma_schedule=self.gamma_schedule or base.gamma_schedule,
        )

    def as_dict(self) -> dict:
        """Plain-data form, as written to ``study.json``."""
        return {
            "name": self.name,
            "label": self.label,
            "soccer": {k: list(v) if isinstance(v, tuple) else v for k, v in self.soccer},
            "learner": [[m, k, list(v) if isinstance(v, tuple) else v] for m, k, v in self.learner],
            "timeouts": self.timeouts,
            "gamma_schedule": [list(x) if isinstance(x, tuple) else x for x in self.gamma_schedule],
            "gammas": None if self.gammas is None else list(self.gammas),
            "parameter": self.parameter,
            "value": self.value,
        }


@dataclass(frozen=True)
class Study:
    """A baseline sweep and the variants judged against the paper's claims (STU-1).

    Attributes
    ----------
    name : str
    base : Experiment
        The baseline sweep: its methods, gammas, seeds and job configuration
        are every variant's, except what the variant changes.
    variants : tuple of Variant
        The rows; the first is the baseline (``default``, no change).
    purpose : str
        Why the study exists and how its seeds were chosen, for the report.
    claims : {"paper", "kinds", "schedules", "levels"}
        What each row is judged on: the paper's C1–C6 in the row itself
        (REP-15, the default), or the beyond-the-paper questions of
        spec/beyond.md, each row against the baseline (BEX-3, BEX-4).
    """

    name: str
    base: Experiment
    variants: tuple
    purpose: str = ""
    claims: str = "paper"
    #: The baseline's value of each varied setting, for the plots (``{parameter: value}``).
    defaults: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        variants = tuple(self.variants)
        if not variants or not variants[0].changes_nothing or variants[0].name != "default":
            raise ConfigError("STU-1", "a study's first variant is the baseline 'default', which changes nothing", None)
        names = [v.name for v in variants]
        if len(set(names)) != len(names):
            raise ConfigError("STU-1", "two variants have the same name", names)
        for v in variants[1:]:
            if v.changes_nothing:
                raise ConfigError("STU-1", "only the baseline may change nothing", v.name)
            variant_experiment(self, v)  # every variant is a valid sweep, checked before any job runs
        if self.claims not in CLAIM_SETS:
            raise ConfigError("STU-1", f"claims must be one of {CLAIM_SETS}", self.claims)
        object.__setattr__(self, "variants", variants)

    def variant(self, name: str) -> Variant:
        """The variant called ``name``.

        Raises
        ------
        ConfigError
            STU-6 for an unknown name.
        """
        for v in self.variants:
            if v.name == name:
                return v
        raise ConfigError("STU-6", f"study {self.name!r} has no variant of that name; it has {self.names()}", name)

    def names(self) -> list[str]:
        """The variants' names, in row order."""
        return [v.name for v in self.variants]

    def replace(self, **changes: Any) -> Study:
        """A copy with the given fields changed, validated as on construction."""
        return dataclasses.replace(self, **changes)

    def with_seeds(self, n: int) -> Study:
        """The study with seeds ``0 .. n-1`` (STU-6); finished jobs of the other seeds stay valid."""
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise ConfigError("STU-6", "--seeds must be at least 1", n)
        return self.replace(base=self.base.replace(seeds=tuple(range(n))))

    def as_dict(self) -> dict:
        """Plain-data form, as written to ``OUT/study.json``."""
        return {
            "format": STUDY_FORMAT,
            "name": self.name,
            "purpose": self.purpose,
            "claims": self.claims,
            "base": self.base.as_dict(),
            "variants": [v.as_dict() for v in self.variants],
            "defaults": self.defaults,
        }


def borrowed_methods(st: Study, v: Variant) -> tuple:
    """The baseline's methods whose jobs ``v`` leaves as they are, taken from the baseline's folder (STU-4).

    Only a variant that changes learner options and nothing else borrows:
    a method whose configuration those options leave equal to the
    baseline's.  Every other variant runs every method.
    """
    if v.changes_nothing or v.soccer or v.timeouts != st.base.job.timeouts or v.gamma_schedule or v.gammas:
        return ()
    job = v.job(st.base.job)
    return tuple(
        m
        for m in st.base.methods
        if learner_config(m, None, job.learner) == learner_config(m, None, st.base.job.learner)
    )


def variant_experiment(st: Study, v: Variant, *, borrowed: bool = True) -> Experiment:
    """The sweep of variant ``v``: the baseline with ``v``'s changes (STU-2).

    With ``borrowed`` (the default) the methods ``v`` borrows from the
    baseline are left out (:func:`borrowed_methods`): it is what runs in
    ``OUT/<variant>/``.  Without, every method of the baseline: what its
    claims are judged on.
    """
    job = v.job(st.base.job)
    methods = st.base.methods
    if borrowed:
        methods = tuple(m for m in methods if m not in borrowed_methods(st, v))
    gammas = st.base.gammas if v.gammas is None else v.gammas
    return st.base.replace(name=f"{st.name}/{v.name}", methods=methods, gammas=gammas, job=job)


def study_jobs(st: Study, variants: list[Variant] | None = None) -> list[tuple[Variant, Job]]:
    """Every job of the study's variants, seed-major, so a partial study covers every row (STU-6)."""
    chosen = list(st.variants) if variants is None else variants
    per = [(v, variant_experiment(st, v)) for v in chosen]
    out = []
    for seed in st.base.seeds:
        for v, exp in per:
            out += [(v, Job(m, g, seed, exp.job)) for m, g in exp.arms()]
    return out


# --- the studies ------------------------------------------------------------------------

_PAPER_SIDE = CLAIMED_METHODS  # the claims' methods: PARP is left out of the studies


def _sim(name: str, label: str, parameter: str = "", value: float | None = None, **soccer: Any) -> Variant:
    """A variant of simulator settings; one setting alone is also the parameter plotted, at its value."""
    if not soccer:
        soccer = {parameter: value}
    return Variant(name, label, soccer=tuple(soccer.items()), parameter=parameter, value=value)


def _sensitivity(mark: str = "s2.1") -> Study:
    """The sensitivity study of the paper's claims (spec/reproduce.md STU-7, RI-14), under the state mark ``mark``.

    ``sensitivity`` is the study under §2.1's mark, run and committed before the reproduction took Fig. 2 as
    written (RI-17); ``sensitivity-fig2-literal`` is the same study under the reproduction's mark (REP-20).
    """
    from .experiment import marked

    name = "sensitivity" if mark == "s2.1" else f"sensitivity-{mark}"
    base = Experiment(
        name,
        _PAPER_SIDE,
        (0.5, 0.8, 1.0),
        tuple(range(20)),
        JobConfig(trials=500, block=50, diagnostics=True, learner=marked(mark)),
    )
    deg = math.pi / 180.0
    variants = (
        Variant("default", "the simulator and readings at their defaults"),
        _sim("opponent-slow", "opponent top speed 0.15 m/s (default 0.3)", "opponent_speed", 0.15),
        _sim("opponent-fast", "opponent top speed 0.5 m/s, the learners' (default 0.3)", "opponent_speed", 0.5),
        _sim("reaction-slow", "opponent gain 1 /s: it closes in slowly (default 5)", "opponent_gain", 1.0),
        _sim("reaction-fast", "opponent gain 20 /s: it reacts at once (default 5)", "opponent_gain", 20.0),
        _sim("timeout-6s", "TimeOut after 6 s (the paper's 12 s)", "timeout", 6.0),
        _sim("timeout-24s", "TimeOut after 24 s (the paper's 12 s)", "timeout", 24.0),
        _sim(
            "noise-none",
            "no movement, turn or kick noise (the paper's 0.1 mm/s and 0.01°)",
            "noise_x",
            0.0,
            move_noise=0.0,
            angle_noise=0.0,
        ),
        _sim(
            "noise-x100",
            "noise 100 times the paper's: 10 mm/s and 1°",
            "noise_x",
            100.0,
            move_noise=1e-2,
            angle_noise=1.0 * deg,
        ),
        _sim(
            "layout-far",
            "learners 1.8 m apart instead of 1.2 m, the ball in front of learner_0",
            learner_0_start=(-0.9, -0.3, 0.0),
            ball_start=(-0.7855, -0.3),
            learner_1_start=(0.9, 0.0, math.pi),
        ),
        _sim(
            "layout-blocking",
            "the opponent starts on the passing line, at (0, -0.15)",
            opponent_start=(0.0, -0.15, -math.pi / 2),
        ),
        _sim(
            "decision-30ms",
            "a decision every 10 physics steps, 30 ms (the paper's 3 ms)",
            "decision_ms",
            30.0,
            decision_period=10,
        ),
        _sim(
            "bins-coarse",
            "observation bins coarser than Fig. 5's reading: no distance rings, 2,500 observations (SOC-10a)",
            observation_bins="coarse",
        ),
        _sim(
            "bins-fine",
            "observation bins finer than Fig. 5's reading: twice the angular resolution, 110,160 observations",
            observation_bins="fine",
        ),
        Variant("timeouts-discarded", "a TimeOut is told to no learner (the paper: a penalty)", timeouts="discard"),
        Variant(
            "counting-once",
            "Improved PARP grows Np once per judging episode (PL-7; the default, per selection, is I-5's)",
            learner=(("improved_parp", "counting", "once"),),
        ),
        Variant(
            "mark-fig2",
            "Improved PARP and PAPS mark penalty states by Fig. 2's second clause alone (PRJ-7; this study's "
            f"default is {'§2.1' if mark == 's2.1' else 'Fig. 2 as written'}, I-3)",
            learner=(("improved_parp", "mark", "fig2-closed"), ("paps", "mark", "fig2-closed")),
        ),
        Variant(
            "known-selected",
            "Improved PARP and PAPS know only the rules selected at a state (KNOW-3; the default, every action, L-9)",
            learner=(("improved_parp", "known", "selected"), ("paps", "known", "selected")),
        ),
        Variant(
            "q-discount-0.999",
            "Q-learning discounts 0.999 per decision, a long horizon (the default 0.9; C4's baseline, RI-16)",
            learner=(("q_learning", "discount", 0.999),),
        ),
        _sim(
            "opponent-fast+reaction-fast",
            "opponent top speed 0.5 m/s and gain 20 /s",
            opponent_speed=0.5,
            opponent_gain=20.0,
        ),
        _sim(
            "opponent-fast+timeout-6s",
            "opponent top speed 0.5 m/s and TimeOut after 6 s",
            opponent_speed=0.5,
            timeout=6.0,
        ),
    )
    return Study(
        name,
        base,
        variants,
        purpose=(
            "Which conditions make the paper's claims hold (issue: the sensitivity study). One setting changed at a "
            "time from the baseline, plus two combinations that make the opponent harder. 20 seeds per arm, 500 "
            "trials in blocks of 50 (RI-14 says why)."
        ),
        defaults={
            "opponent_speed": 0.3,
            "opponent_gain": 5.0,
            "timeout": 12.0,
            "noise_x": 1.0,
            "decision_ms": 3.0,
        },
    )


def _tiny() -> Study:
    """Two variants, two seeds, a few trials: what the tests run end to end (STU-7)."""
    base = Experiment(
        "tiny",
        _PAPER_SIDE,
        (0.8,),
        (0, 1),
        JobConfig(trials=20, block=10, soccer=(("decision_period", 25),), diagnostics=True),
    )
    return Study(
        "tiny",
        base,
        (
            Variant("default", "the test preset's settings"),
            _sim("opponent-fast", "opponent top speed 0.5 m/s", "opponent_speed", 0.5),
            Variant(
                "counting-once",
                "Improved PARP counts Np once per episode",
                learner=(("improved_parp", "counting", "once"),),
            ),
        ),
        purpose="a tiny study for the tests",
        defaults={"opponent_speed": 0.3},
    )


#: The orders of importance the ``kinds`` study tries (BEX-3): the miss first (the paper's complaint: the
#: miss rate does not improve because TimeOut, more frequent, dominates), and the short pass first.
KIND_ORDERS = {
    "kinds-miss-first": ("intercept", "short_pass", "timeout"),
    "kinds-short-first": ("short_pass", "intercept", "timeout"),
}


def _beyond_base(name: str, gammas: tuple) -> Experiment:
    """The baseline of a beyond-the-paper study: the full protocol's Improved PARP jobs, seeds 0–19 (BEX-1)."""
    return Experiment(name, ("improved_parp",), gammas, tuple(range(20)), JobConfig(trials=1000))


def _kinds() -> Study:
    """Penalty kinds kept apart against merged, at the paper's γ and the full run's best (BEX-3)."""
    rows = [Variant("default", "one kind: the three penalties merged, the paper's learner (§4.1)")]
    for name, order in KIND_ORDERS.items():
        rows.append(
            Variant(
                name,
                "kinds apart, in order of importance " + " > ".join(order),
                learner=(("improved_parp", "kinds", order),),
            )
        )
    return Study(
        "kinds",
        _beyond_base("kinds", (0.5, 0.8)),
        tuple(rows),
        purpose=(
            "Beyond the paper (spec/beyond.md §4): do the three penalties kept apart as kinds, with an order of "
            "importance, lower the miss and short-pass rates while the success rate holds? γ = 0.8 is the "
            "paper's; 0.5 is the best of the full run's sweep. The baseline's jobs are the full run's."
        ),
        claims="kinds",
    )


#: The γ schedules the ``schedules`` study tries (BEX-4): γ large while learning to reach the goal, then
#: small to avoid penalties (§4.2), over the first half of the 1000 trials.
SCHEDULES = {
    "linear-1.0-0.5": ("linear", 1.0, 0.5, 500),
    "step-1.0-0.5": ("steps", (0, 1.0), (500, 0.5)),
}


def _schedules() -> Study:
    """γ schedules against the constant γ of the sweep (BEX-4)."""
    rows = [Variant("default", "γ constant: 0.5, 0.8 and 1.0, the full run's arms")]
    labels = {
        "linear-1.0-0.5": "γ falls linearly from 1.0 to 0.5 over trials 1–500, then stays at 0.5",
        "step-1.0-0.5": "γ is 1.0 for trials 1–500, then 0.5",
    }
    for name, spec in SCHEDULES.items():
        rows.append(Variant(name, labels[name], gamma_schedule=spec, gammas=(spec[1] if spec[0] == "linear" else 1.0,)))
    return Study(
        "schedules",
        _beyond_base("schedules", (0.5, 0.8, 1.0)),
        tuple(rows),
        purpose=(
            "Beyond the paper (spec/beyond.md §4): does a γ that starts large and falls learn faster than a "
            "constant γ, and end as well? The baseline's jobs are the full run's."
        ),
        claims="schedules",
    )


#: The studies by name (STU-7, BEX-1): ``sensitivity`` (the paper's claims under the simulator's and the
#: readings' variants), ``kinds`` and ``schedules`` (beyond the paper), and ``tiny`` (for the tests).
def _marks() -> Study:
    """The paper's full protocol under each reading of PRJ's state mark (PRJ-6, interpretation I-3, RI-15).

    The baseline is the ``full-s2.1`` preset exactly (§2.1's mark), so its
    folder's jobs are the committed full run's; the row ``mark-fig2-literal``
    is the ``full`` preset's job (REP-20): Improved PARP, PAPS and PARP under
    Fig. 2 as written, borrowing Q-learning and the random walk, which take
    no mark (STU-4).
    """
    from .experiment import PRESETS, marked

    return Study(
        "marks",
        PRESETS["full-s2.1"],
        (
            Variant("default", "§2.1's mark (PEN-2, PRJE-3): the full protocol as committed in full/"),
            Variant(
                "mark-fig2-literal",
                "Improved PARP, PAPS and PARP mark a state by Fig. 2 as written: no unmarked rational rule there "
                "(PRJ-8, PRJE-8)",
                learner=marked("fig2-literal"),
            ),
        ),
        purpose=(
            "The paper's full protocol (100 seeds, every γ, 1000 trials) under both readings of PRJ's state mark "
            "(issue: the paper's results under the paper's own Fig. 2). The baseline is the committed full run."
        ),
    )


def _parp_level(mark: str = "fig2-literal") -> Study:
    """PARP's penalty level on the paper's task: the point estimate against the Wilson lower bound (STU-8, L-3).

    The baseline is the full protocol's PARP arm, seeds 0–19, under the
    state mark ``mark``: under the reproduction's (Fig. 2 as written) the
    ``full`` preset's job, whose files are the ``marks`` study's row
    ``mark-fig2-literal``'s; under ``"s2.1"`` the ``full-s2.1`` preset's,
    whose files were the committed ``full/`` run's (same digests).  The
    baseline states ``level="point"``, PARP's default when the study ran, so
    that its results keep their digests now that the default is the row's
    (REP-3b); the row gives PARP ``level="wilson-lower"`` (PARP-4b).
    """
    from .experiment import PRESETS

    name = "parp-level" if mark == "fig2-literal" else f"parp-level-{mark}"
    full = PRESETS["full" if mark == "fig2-literal" else f"full-{mark}"].job
    base = full.replace(learner=(*full.learner, ("parp", "level", "point")))
    return Study(
        name,
        Experiment(name, ("parp",), (), tuple(range(20)), base),
        (
            Variant("default", "PARP's level the point estimate k/n (L-3 reading (b), the default until this study)"),
            Variant(
                "wilson-lower",
                "PARP's level the Wilson score interval's lower bound at 95 % (L-3 reading (c), PARP-4b)",
                learner=(("parp", "level", "wilson-lower"),),
            ),
        ),
        purpose=(
            "Does behaviour on the paper's own task decide between PARP's two surviving readings of "
            "\u201cestimated by interval estimation\u201d (§2.2; interpretation L-3)? If it does not, the text does."
        ),
        claims="levels",
    )


#: The studies by name (STU-7): each a function that builds its :class:`Study`.
STUDIES: dict[str, Any] = {
    "sensitivity": _sensitivity,
    "sensitivity-fig2-literal": lambda: _sensitivity("fig2-literal"),
    "kinds": _kinds,
    "schedules": _schedules,
    "marks": _marks,
    "parp-level": _parp_level,
    "parp-level-s2.1": lambda: _parp_level("s2.1"),
    "tiny": _tiny,
}


def study(name: str) -> Study:
    """The study called ``name`` (STU-7).

    Raises
    ------
    ConfigError
        STU-7 for an unknown name.
    """
    try:
        return STUDIES[name]()
    except KeyError:
        raise ConfigError("STU-7", f"unknown study; choose from {sorted(STUDIES)}", name) from None


def read_study(out: Path | str) -> dict | None:
    """``OUT/study.json`` as plain data, or None; a corrupt file raises ConfigError (STU-6)."""
    path = Path(out) / "study.json"
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ConfigError("STU-6", f"{path} is not a study record ({type(exc).__name__})", str(path)) from None
    if not isinstance(data, dict) or data.get("format") != STUDY_FORMAT or not isinstance(data.get("name"), str):
        raise ConfigError("STU-6", f"{path} is not a study record", str(path))
    return data
