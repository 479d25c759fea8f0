"""Why Improved PARP levels off on keepaway: one job rerun with read-only probes, measured over training time (KEEP-19).

:func:`diagnose` plays exactly the job of
:func:`~xol.sim.keepaway.experiment.run_job` (the same generators, games and
decisions, bit for bit) with a :class:`Probe` between the arm's
:class:`~xol.sim.keepaway.keepers.XolKeeper` and its Improved PARP learner.
The probe reads the learner's tables and its pure ``policy`` before each
selection and after each end of an XoL episode; it draws no random number and
writes nothing the learner reads, so the trajectory is the job's.  It returns
plain data: per *bin* of simulated time, which branch of Improved PARP's
selection made the decisions, how many rational rules there were, how the
rules are classified, how far the policy still moves; and over the whole job,
how the discretised states are visited and how well the best copy of the
hand-coded policy on them agrees with it.

:func:`table_hand` plays the other half of the aliasing question: the
hand-coded policy reduced to one action per discretised state (its most
frequent one there), so that its duration says how much a policy on the
discretisation can keep the ball.

Glossary: *bin* ``bin_hours`` of simulated time, an episode counted in the
bin where it began; *branch* the part of the selection that made a decision
(IPARP-4, SEL-2..SEL-5, KIND-4, KIND-5): ``"roulette"`` with a *candidate*
(a rational rule that is no penalty rule) at the state, PS[+] roulette over
the candidates; ``"least"`` without one, the least penalty-level vector;
``"uniform"`` without one and every action equally likely (every level
equal, as at a state never met); ``M`` actions (0 HoldBall, ``k`` PassBall(k)),
``N`` selections of a rule, ``PL_k`` its penalty level of kind ``k``.

Run from the shell (one job, a table per bin, the data as JSON; then a
table of several jobs' bins from the second hour on)::

    python -m xol.sim.keepaway.diagnose --arm improved_parp --seed 0 --hours 3 --out d0.json
    python -m xol.sim.keepaway.diagnose --arm improved_parp --seed 0 --hours 3 --gamma 0.2 --out d1.json
    python -m xol.sim.keepaway.diagnose --compare d0.json d1.json --from-hours 2
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable, Hashable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from xol.errors import ConfigError, check_positive
from xol.improved_parp import ImprovedPARP
from xol.kinds import is_penalty_rule_of_kinds
from xol.tables import IRRATIONAL, RATIONAL, UNCLASSIFIED

from .config import KeepawayConfig
from .experiment import ARMS, run_job
from .keepers import Discretisation, XolKeeper, default_discretisation
from .policies import hand_coded_for

__all__ = ["BRANCHES", "Probe", "policy_change", "diagnose", "table_hand", "bin_table", "late", "compare_table", "main"]

#: The branches of Improved PARP's selection, as the probe names them (module glossary).
BRANCHES = ("roulette", "least", "uniform")
#: The names of the rule classes (RAT-4).
_CLASS_NAMES = {RATIONAL: "rational", IRRATIONAL: "irrational", UNCLASSIFIED: "unclassified"}
#: The per-bin counters of :class:`Probe`, all 0 in a new bin.
_COUNTERS = (
    "episodes",
    "seconds",
    "decisions",
    "hold",
    *BRANCHES,
    "candidates",  # summed over the roulette decisions: candidates at the state
    "rational",  # summed over every decision: rational rules at the state
    "single",  # roulette decisions with one candidate
    "max_prob",  # summed over every decision: the largest probability of the policy there
    "outside",  # decisions whose action the branch gave probability 0: must stay 0
    "hand_agree",  # decisions whose action is the hand-coded policy's
    "reward",
    "taken",
    "out",
    "xol_rules",  # summed over the XoL episodes ended: their selections
)


def policy_change(before: np.ndarray, after: np.ndarray, visits: np.ndarray) -> float:
    """The total-variation distance between two policies, averaged over the states with weights ``visits``.

    ``before`` and ``after`` are ``(states, M)`` arrays of probabilities; the
    distance at a state is ``sum(|after - before|) / 2``, in [0, 1].  Nan if
    no state has a positive weight.

    >>> policy_change(np.array([[1.0, 0.0], [0.5, 0.5]]), np.array([[0.0, 1.0], [0.5, 0.5]]), np.array([1, 3]))
    0.25
    """
    w = np.asarray(visits, dtype=float)
    if not w.sum() > 0:
        return math.nan
    tv = np.abs(np.asarray(after, dtype=float) - np.asarray(before, dtype=float)).sum(axis=1) / 2.0
    return float((tv * w).sum() / w.sum())


class Probe:
    """An Improved PARP learner seen through read-only probes: forwards ``act`` and ``end_episode`` and counts.

    An :class:`~xol.sim.keepaway.keepers.XolKeeper` uses its learner through
    ``act`` and ``end_episode`` only; a probe put in the learner's place
    does what the learner does and records, before each selection, the
    branch that makes it (from the classes, the penalty levels and the pure
    ``policy``), and after each XoL episode its outcome and length.  It calls
    nothing that draws a random number or writes a table.

    Parameters
    ----------
    agent : ImprovedPARP
        The learner, over the observations ``0 .. n_observations - 1``.
    n_observations : int
    bin_hours : float
        The span of a bin, simulated hours.

    Attributes
    ----------
    bins : list of dict
        One per bin so far: the counters of ``_COUNTERS``, ``"states"`` (the
        observations met in the bin, a set) and, once the bin is closed,
        ``"snapshot"`` (:meth:`snapshot`).
    hand_action : int or None
        The hand-coded policy's action at the decision under way, set by the
        caller before it (None: not counted).
    visits : numpy.ndarray
        Decisions at each observation, over the whole run.
    hand_counts : numpy.ndarray
        ``(n_observations, M)``: how often the hand-coded policy chose each
        action at each observation, over the learner's decisions.
    ends : dict
        ``{(observation, action): [rewards, penalties]}`` of the XoL episodes
        that rule ended (their last selection).
    """

    def __init__(self, agent: ImprovedPARP, n_observations: int, bin_hours: float = 0.25) -> None:
        if not isinstance(agent, ImprovedPARP):
            raise ConfigError("KEEP-19", "the probe reads an Improved PARP learner", type(agent).__name__)
        self.agent = agent
        self.bin_hours = check_positive(bin_hours, "KEEP-19", "bin_hours")
        self.n_actions = agent.n_actions
        #: The learner's penalty kinds, most important first (``(None,)``: the paper's one kind, KIND-1).
        self.kinds: tuple = agent.kinds if agent.kinds is not None else (None,)
        #: The cut of each kind (GAM-1), in the order of :attr:`kinds`.
        self.gammas: tuple[float, ...] = agent.gammas if agent.kinds is not None else (agent.gamma,)
        self.bins: list[dict] = []
        self.hand_action: int | None = None
        self.visits = np.zeros(n_observations, dtype=np.int64)
        self.hand_counts = np.zeros((n_observations, self.n_actions), dtype=np.int64)
        self.ends: dict[tuple[int, int], list[int]] = {}
        self.seconds = 0.0  # simulated seconds of the episodes ended
        self._rules = 0  # selections since the last end of an XoL episode
        self._last: tuple[int, int] | None = None  # the last selection
        self._policy: np.ndarray | None = None  # the policy of the last snapshot, at every observation
        self._open()

    # --- what the keeper calls -------------------------------------------------------

    def act(self, observation: int) -> Hashable:
        """Record the branch at ``observation``, then select as the learner does (AG-3)."""
        b = self.bins[-1]
        ag, M = self.agent, self.n_actions
        dist = ag.policy(observation)  # pure: reads the tables only (AG-2)
        probs = [dist[a] for a in ag.actions]
        classes = ag.cls[observation].tolist()
        candidates = [i for i in range(M) if classes[i] == RATIONAL and not self._penalty(observation, i)]
        if candidates:
            branch = "roulette"
            b["candidates"] += len(candidates)
            b["single"] += len(candidates) == 1
        else:
            branch = "uniform" if all(p == probs[0] for p in probs) else "least"
        a = ag.act(observation)
        ai = ag.actions.index(a)
        b[branch] += 1
        b["decisions"] += 1
        b["hold"] += ai == 0
        b["rational"] += classes.count(RATIONAL)
        b["max_prob"] += max(probs)
        b["outside"] += probs[ai] == 0.0 or (branch == "roulette" and ai not in candidates)
        if self.hand_action is not None:
            b["hand_agree"] += ai == self.hand_action
            self.hand_counts[observation, self.hand_action] += 1
        b["states"].add(observation)
        self.visits[observation] += 1
        self._rules += 1
        self._last = (observation, ai)
        return a

    def end_episode(self, outcome: str, kind: Hashable | None = None) -> None:
        """End the learner's XoL episode (AG-5), then count its outcome, its length and its last rule."""
        self.agent.end_episode(outcome, kind)
        b = self.bins[-1]
        b["reward" if outcome == "reward" else str(kind)] += 1
        b["xol_rules"] += self._rules
        assert self._last is not None  # an XoL episode has a selection (EPI-2)
        self.ends.setdefault(self._last, [0, 0])[outcome != "reward"] += 1
        self._rules = 0

    # --- what the driver calls -------------------------------------------------------

    def end_keepaway(self, seconds: float) -> None:
        """Count a keepaway episode of ``seconds`` in its bin; close the bin if the next episode begins in another."""
        b = self.bins[-1]
        b["episodes"] += 1
        b["seconds"] += seconds
        self.seconds += seconds
        while int(self.seconds / 3600.0 / self.bin_hours) >= len(self.bins):
            self.close()
            self._open()

    def close(self) -> None:
        """Take the snapshot of the bin under way (its tables and policy as they stand now)."""
        self.bins[-1]["snapshot"] = self.snapshot()

    def snapshot(self) -> dict:
        """The learner's tables at the observations met so far, as plain numbers.

        ``rules[h]`` for ``h`` in ``"hold"``, ``"pass"``: how many of the
        rules at those observations are rational, irrational, unclassified,
        penalty rules (``PL_k > gamma_k`` for some kind), penalty rules
        selected once (``N = 1``: judged on one episode), and candidates;
        ``states``: the observations met; ``with_candidate``: those with a
        candidate; ``replaced``: those with more than one rational rule (a
        second becomes rational only where the first stopped being the one
        selected); ``change``: :func:`policy_change` of the policy since the
        last snapshot, weighted by the bin's decisions (nan for the first).
        """
        ag, M = self.agent, self.n_actions
        met = np.flatnonzero(self.visits > 0).tolist()
        policy = np.zeros((len(self.visits), M))
        names = ("rational", "irrational", "unclassified", "penalty", "penalty_once", "candidate")
        rules = {h: dict.fromkeys(names, 0) for h in ("hold", "pass")}
        with_candidate = replaced = 0
        for s in met:
            dist = ag.policy(s)
            policy[s] = [dist[a] for a in ag.actions]
            classes = ag.cls[s].tolist()
            selections = ag.n[s].tolist()
            here = False
            for i in range(M):
                r = rules["hold" if i == 0 else "pass"]
                r[_CLASS_NAMES[classes[i]]] += 1
                pen = self._penalty(s, i)
                r["penalty"] += pen
                r["penalty_once"] += pen and selections[i] == 1
                if classes[i] == RATIONAL and not pen:
                    r["candidate"] += 1
                    here = True
            with_candidate += here
            replaced += classes.count(RATIONAL) > 1
        change = math.nan if self._policy is None else policy_change(self._policy, policy, self._bin_visits())
        self._policy = policy
        return {
            "states": len(met),
            "with_candidate": with_candidate,
            "replaced": replaced,
            "rules": rules,
            "change": change,
        }

    # --- helpers -----------------------------------------------------------------------

    def _open(self) -> None:
        self.bins.append({**dict.fromkeys(_COUNTERS, 0), "states": set(), "_visits_at_open": self.visits.copy()})

    def _bin_visits(self) -> np.ndarray:
        return self.visits - self.bins[-1]["_visits_at_open"]

    def _penalty(self, observation: int, ai: int) -> bool:
        """Whether the rule is a penalty rule: ``PL_k > gamma_k`` for some kind (PL-3, KIND-4)."""
        ag = self.agent
        a = ag.actions[ai]
        levels = [ag.penalty_level(observation, a, k) for k in self.kinds]  # kind None: the one Np table
        return is_penalty_rule_of_kinds(levels, self.gammas)


class _Tap:
    """The keeper a diagnostic plays: tells the probe the hand-coded action, then decides as ``keeper`` does."""

    def __init__(self, keeper: XolKeeper, probe: Probe, hand: Callable) -> None:
        self.keeper, self.probe, self.hand = keeper, probe, hand

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        self.probe.hand_action = int(self.hand(state, None))  # the hand-coded policy draws nothing
        return self.keeper.decide(state, holder, now)

    def end(self, outcome: str, now: float) -> None:
        self.keeper.end(outcome, now)
        self.probe.end_keepaway(now)


def diagnose(
    arm: str = "improved_parp",
    seed: int = 0,
    hours: float = 2.0,
    *,
    gamma: Any = None,
    bin_hours: float = 0.25,
    config: KeepawayConfig | None = None,
) -> dict:
    """Rerun the job ``(arm, seed, hours)`` of an Improved PARP arm with a :class:`Probe`; its measurements (KEEP-19).

    Parameters
    ----------
    arm : str
        An arm of :data:`~xol.sim.keepaway.experiment.ARMS` whose learner is
        Improved PARP (``"improved_parp"``, ``"improved_parp_survive"``).
    seed, hours
        As :func:`~xol.sim.keepaway.experiment.run_job`.
    gamma : float or mapping, optional
        A cut set on the fresh learner before its first decision
        (``set_gamma``, GAM-1): the arm with another gamma.  None: the arm's.
    bin_hours : float
        The span of a bin, simulated hours.
    config : KeepawayConfig, optional

    Returns
    -------
    dict
        ``arm``, ``seed``, ``hours``, ``gamma``, ``mapping``; ``cycles``
        (every episode's, as the job's record); ``bins``, one dict per bin
        (its counters as shares and means, and its :meth:`Probe.snapshot`);
        ``states`` (the visits of the discretised states and the best
        agreement with the hand-coded policy of one action per state);
        ``passes`` (how the XoL episodes a pass rule
        ended came out).

    Raises
    ------
    ConfigError
        KEEP-18 for an unknown arm, KEEP-19 for an arm whose learner is not
        Improved PARP or a non-positive ``bin_hours``.
    """
    cfg = config if config is not None else KeepawayConfig()
    check_positive(bin_hours, "KEEP-19", "bin_hours")
    probes: list[Probe] = []
    mappings: list[str] = []

    def wrap(decider: Any) -> _Tap:
        if not (isinstance(decider, XolKeeper) and isinstance(decider.agent, ImprovedPARP)):
            raise ConfigError("KEEP-19", "the diagnostic reruns an Improved PARP arm", arm)
        if gamma is not None:
            decider.agent.set_gamma(gamma)
        probe = Probe(decider.agent, decider.discretise.n_observations, bin_hours)
        decider.agent = probe  # type: ignore[assignment]  # duck-typed: the keeper calls act and end_episode only
        probes.append(probe)
        mappings.append(decider.mapping)
        return _Tap(decider, probe, hand_coded_for(cfg.n_keepers, cfg.n_takers))

    record = run_job(arm, seed, hours, cfg, wrap=wrap)
    probe = probes[0]
    if probe.bins[-1]["episodes"] == 0:  # the last episode ended on a bin's edge: the bin opened after it is empty
        probe.bins.pop()
    else:
        probe.close()
    return {
        "arm": arm,
        "seed": seed,
        "hours": hours,
        "gamma": probe.agent.gamma,
        "mapping": mappings[0],
        "bin_hours": bin_hours,
        "cycles": record["cycles"],
        "cpu_seconds": record["cpu_seconds"],
        "bins": [_bin_summary(b, i, bin_hours) for i, b in enumerate(probe.bins)],
        "states": _state_summary(probe),
        "passes": _pass_summary(probe),
    }


def _share(a: float, b: float) -> float:
    return a / b if b else math.nan


def _bin_summary(b: dict, i: int, bin_hours: float) -> dict:
    """A bin's counters as shares and means; ``snapshot`` as :meth:`Probe.snapshot` made it."""
    d, xol_episodes = b["decisions"], b["reward"] + b["taken"] + b["out"]
    return {
        "from_hours": i * bin_hours,
        "episodes": b["episodes"],
        "mean_seconds": _share(b["seconds"], b["episodes"]),
        "decisions": d,
        "hold_share": _share(b["hold"], d),
        **{f"{br}_share": _share(b[br], d) for br in BRANCHES},
        "candidates_per_roulette": _share(b["candidates"], b["roulette"]),
        "single_candidate_share": _share(b["single"], b["roulette"]),
        "rational_per_decision": _share(b["rational"], d),
        "max_prob": _share(b["max_prob"], d),
        "outside": b["outside"],
        "hand_agreement": _share(b["hand_agree"], d),
        "xol": {k: b[k] for k in ("reward", "taken", "out")},
        "rules_per_xol_episode": _share(b["xol_rules"], xol_episodes),
        "states_in_bin": len(b["states"]),
        **b["snapshot"],
    }


def _state_summary(probe: Probe) -> dict:
    """The discretised states' visits, and the agreement with the hand-coded policy of its best copy on them.

    ``hand_bound``: the share of the decisions at which the hand-coded
    policy's action is its most frequent one at that observation; no policy
    of one action per observation agrees with it more often on these states.
    """
    v = probe.visits[probe.visits > 0]
    order = np.sort(v)[::-1]
    hc = probe.hand_counts
    return {
        "met": int(len(v)),
        "of": int(len(probe.visits)),
        "decisions": int(v.sum()),
        "median_visits": float(np.median(v)) if len(v) else math.nan,
        "top10_share": _share(float(order[:10].sum()), float(v.sum())),
        "top50_share": _share(float(order[:50].sum()), float(v.sum())),
        "states_under_10_visits": int((v < 10).sum()),
        "hand_bound": _share(float(hc.max(axis=1).sum()), float(hc.sum())),
        "hand_hold_share": _share(float(hc[:, 0].sum()), float(hc.sum())),
    }


def _pass_summary(probe: Probe, least: int = 20) -> dict:
    """How the XoL episodes a pass rule ended came out: the rules' success rates, for rules with ``least`` ends.

    ``rates``: how many such rules have a success rate (rewards over ends)
    in ``[0, 0.2)``, ``[0.2, 0.5)``, ``[0.5, 0.8)``, ``[0.8, 1]``;
    ``success``: rewards over ends over every pass rule.
    """
    ends = [(r, p) for (_, ai), (r, p) in probe.ends.items() if ai != 0]
    held = [(r, p) for (_, ai), (r, p) in probe.ends.items() if ai == 0]
    cuts = (0.2, 0.5, 0.8)
    rates = [0, 0, 0, 0]
    for r, p in ends:
        if r + p >= least:
            rates[sum(r / (r + p) >= c for c in cuts)] += 1
    return {
        "least_ends": least,
        "rates": dict(zip(("<0.2", "0.2-0.5", "0.5-0.8", ">=0.8"), rates)),
        "success": _share(sum(r for r, _ in ends), sum(r + p for r, p in ends)),
        "hold_ended": sum(r + p for r, p in held),
        "pass_ended": sum(r + p for r, p in ends),
    }


class _Collector:
    """Counts the hand-coded policy's actions per observation while it plays (``keeper`` a FixedKeeper "hand")."""

    def __init__(self, keeper: Any, discretise: Discretisation, n_actions: int) -> None:
        self.keeper, self.discretise = keeper, discretise
        self.counts = np.zeros((discretise.n_observations, n_actions), dtype=np.int64)

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        a = self.keeper.decide(state, holder, now)
        self.counts[self.discretise(state), a] += 1
        return a

    def end(self, outcome: str, now: float) -> None:
        self.keeper.end(outcome, now)


class _TableKeeper:
    """One action per observation (``table[obs]``, -1 for none: the hand-coded policy's own action then)."""

    def __init__(self, table: np.ndarray, hand: Callable, discretise: Discretisation) -> None:
        self.table, self.hand, self.discretise = table, hand, discretise
        self.fallbacks = 0

    def decide(self, state: Sequence[float], holder: int, now: float) -> int:
        a = int(self.table[self.discretise(state)])
        if a < 0:
            self.fallbacks += 1
            return int(self.hand(state, None))
        return a

    def end(self, outcome: str, now: float) -> None:
        """Nothing: a fixed table learns nothing."""


def table_hand(seed: int = 0, hours: float = 2.0, *, config: KeepawayConfig | None = None) -> dict:
    """The hand-coded policy reduced to one action per discretised state, and how long it keeps the ball (KEEP-19).

    The hand-coded policy plays ``hours`` on ``seed`` (the job of arm
    ``"hand"``); at each default-discretisation observation the action it
    chose most often there (ties: the lower action) makes the table; the
    table then plays ``hours`` on the same seed, an observation the hand
    play never met falling back to the hand-coded action.

    Returns
    -------
    dict
        ``hand_seconds`` and ``table_seconds``, the mean episode durations;
        ``agreement``, the share of the hand play's decisions at which the
        table's action is the hand-coded one; ``states``, the observations
        met; ``fallback_share``, the table play's decisions that fell back.
    """
    cfg = config if config is not None else KeepawayConfig()
    disc = default_discretisation(cfg.n_keepers, cfg.n_takers)
    made: list[Any] = []

    def collect(decider: Any) -> Any:
        made.append(_Collector(decider, disc, cfg.n_actions))
        return made[-1]

    first = run_job("hand", seed, hours, cfg, wrap=collect)
    counts = made[0].counts
    table = np.where(counts.sum(axis=1) > 0, counts.argmax(axis=1), -1)
    hand = hand_coded_for(cfg.n_keepers, cfg.n_takers)

    def play(decider: Any) -> Any:
        made.append(_TableKeeper(table, hand, disc))
        return made[-1]

    second = run_job("hand", seed, hours, cfg, wrap=play)
    return {
        "seed": seed,
        "hours": hours,
        "hand_seconds": float(np.mean(first["cycles"])) * cfg.cycle,
        "table_seconds": float(np.mean(second["cycles"])) * cfg.cycle,
        "agreement": float(counts.max(axis=1).sum() / counts.sum()),
        "states": int((counts.sum(axis=1) > 0).sum()),
        "fallback_share": made[1].fallbacks / second["decisions"],
        "table_hold_share": float((table == 0).sum() / (table >= 0).sum()),
    }


def _f(x: float, digits: int = 2) -> str:
    return "nan" if x != x else f"{x:.{digits}f}"


def bin_table(result: dict) -> str:
    """A Markdown table of :func:`diagnose`'s bins: one row per bin."""
    head = (
        "from h",
        "s / episode",
        "hold",
        "roulette",
        "least",
        "uniform",
        "cand.",
        "1 cand.",
        "max p",
        "hand agr.",
        "states",
        "hold rational",
        "hold irrational",
        "pass penalty",
        "change",
    )
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for b in result["bins"]:
        hold, pas = b["rules"]["hold"], b["rules"]["pass"]
        row = (
            f"{b['from_hours']:g}",
            _f(b["mean_seconds"]),
            _f(b["hold_share"]),
            _f(b["roulette_share"]),
            _f(b["least_share"]),
            _f(b["uniform_share"]),
            _f(b["candidates_per_roulette"]),
            _f(b["single_candidate_share"]),
            _f(b["max_prob"]),
            _f(b["hand_agreement"]),
            str(b["states"]),
            str(hold["rational"]),
            str(hold["irrational"]),
            str(pas["penalty"]),
            _f(b["change"], 3),
        )
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def late(result: dict, from_hours: float) -> dict:
    """The bins of :func:`diagnose` from ``from_hours`` on, pooled: what the learner does once it has levelled off.

    ``mean_seconds`` is the mean duration of their episodes; the shares and
    means per decision are weighted by the bins' decisions; ``change`` is the
    bins' mean; the counts of the snapshot are the last bin's.
    """
    bins = [b for b in result["bins"] if b["from_hours"] >= from_hours]
    if not bins:
        raise ConfigError("KEEP-19", "no bin begins at or after from_hours", from_hours)
    d = np.array([b["decisions"] for b in bins], dtype=float)
    e = np.array([b["episodes"] for b in bins], dtype=float)

    def per_decision(k: str) -> float:
        return float(np.dot([b[k] for b in bins], d) / d.sum())

    last = bins[-1]
    return {
        "arm": result["arm"],
        "mapping": result["mapping"],
        "gamma": result["gamma"],
        "seed": result["seed"],
        "from_hours": from_hours,
        "mean_seconds": float(np.dot([b["mean_seconds"] for b in bins], e) / e.sum()),
        **{k: per_decision(k) for k in ("hold_share", "roulette_share", "least_share", "uniform_share", "max_prob")},
        "hand_agreement": per_decision("hand_agreement"),
        "candidates_per_roulette": float(
            np.dot([b["candidates_per_roulette"] for b in bins], [b["roulette_share"] * b["decisions"] for b in bins])
            / sum(b["roulette_share"] * b["decisions"] for b in bins)
        ),
        "change": float(np.mean([b["change"] for b in bins])),
        "states": last["states"],
        "with_candidate": last["with_candidate"],
        "replaced": last["replaced"],
        "rules": last["rules"],
    }


def compare_table(results: Sequence[dict], from_hours: float = 2.0) -> str:
    """A Markdown table, one row per :func:`diagnose` result: its bins from ``from_hours`` on (:func:`late`)."""
    head = (
        "arm",
        "γ",
        "seed",
        "s / episode",
        "hold",
        "roulette",
        "least",
        "cand.",
        "max p",
        "hand agr.",
        "change",
        "states",
        "with cand.",
        "replaced",
        "penalty rules (once)",
    )
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        x = late(r, from_hours)
        g = x["gamma"]
        gamma = g if not isinstance(g, dict) else "/".join(sorted({f"{v:g}" for v in g.values()}))
        pen = sum(x["rules"][h]["penalty"] for h in ("hold", "pass"))
        once = sum(x["rules"][h]["penalty_once"] for h in ("hold", "pass"))
        row = (
            x["arm"],
            str(gamma),
            str(x["seed"]),
            _f(x["mean_seconds"]),
            _f(x["hold_share"]),
            _f(x["roulette_share"]),
            _f(x["least_share"]),
            _f(x["candidates_per_roulette"]),
            _f(x["max_prob"], 3),
            _f(x["hand_agreement"]),
            _f(x["change"], 3),
            str(x["states"]),
            str(x["with_candidate"]),
            str(x["replaced"]),
            f"{pen} ({once})",
        )
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """``python -m xol.sim.keepaway.diagnose``: one diagnostic job, its table printed, its data as JSON."""
    p = argparse.ArgumentParser(prog="python -m xol.sim.keepaway.diagnose", description=__doc__.splitlines()[0])
    p.add_argument("--arm", default="improved_parp", choices=[a for a in ARMS if a.startswith("improved_parp")])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--hours", type=float, default=2.0)
    p.add_argument("--gamma", type=float, help="the cut of every kind instead of the arm's (0.8)")
    p.add_argument("--bin-hours", type=float, default=0.25)
    p.add_argument("--table-hand", action="store_true", help="instead: the hand-coded policy as a table (table_hand)")
    p.add_argument("--out", type=Path, help="write the data here as JSON")
    p.add_argument("--compare", type=Path, nargs="+", help="instead: a table of these result files (compare_table)")
    p.add_argument("--from-hours", type=float, default=2.0, help="with --compare: the bins from this hour on")
    args = p.parse_args(argv)
    if args.compare:
        results = [json.loads(f.read_text(encoding="utf-8")) for f in args.compare]
        print(compare_table(results, args.from_hours))
        return 0
    if args.table_hand:
        result = table_hand(args.seed, args.hours)
        print(json.dumps(result, indent=1))
    else:
        result = diagnose(args.arm, args.seed, args.hours, gamma=args.gamma, bin_hours=args.bin_hours)
        print(bin_table(result))
        print(json.dumps({k: result[k] for k in ("states", "passes", "cpu_seconds")}, indent=1))
    if args.out is not None:
        args.out.write_text(json.dumps(result) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
