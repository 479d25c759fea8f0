"""Bad environments for the Gymnasium training loop, each run against an oracle (GYM-9, GYM-10, GYM-11).

Hypothesis draws an environment (a ``Discrete``, ``MultiDiscrete`` or
``Tuple``-of-``Discrete`` observation space and a script of episodes), and
every value it returns is drawn either well-formed or bad from a table of
its kind: observations (floats, NaN, bools, strings, ``None``, 2-D arrays,
out of range), rewards (NaN, ±inf, ``10**400``, bools, strings, arrays),
flags, infos, the shape of ``reset`` and ``step`` results (the old gym
4-tuple among them), seeds and step caps.  Some episodes never end.  The
oracle walks the same script as the loop must (GYM-4, GYM-10) and knows
where the first bad value is met, so each case has one right answer:

- a run with no bad value must return the log the oracle computes;
- a bad value must raise :class:`xol.sim.gym.EnvError` citing GYM-11
  (a bad seed or cap: a ``ConfigError`` citing GYM-6 or GYM-10), whose
  ``training_log`` holds the episodes before it, with the agent left
  between episodes.

Anything else is a *failure*, named by its signature: a foreign exception,
a *silent acceptance* (a bad value and no error), a wrong log, a missing
or extra step-cap warning, or a *hang* (the environment stepped past the
cap, or the case took longer than :data:`CASE_SECONDS`).

Run ``python -m tests.reliab.fuzz_envs [CASES]`` for the counts;
``tests/reliab/test_bad_envs.py`` runs :data:`SMALL` cases under pytest
(``XOL_FUZZ_ENVS=CASES`` for more).
"""

from __future__ import annotations

import math
import os
import signal
import sys
import time
import warnings
from collections import Counter
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import xol
from xol.sim.gym import EnvError, StepCapWarning, TrainingLog, make_agent, train

#: Cases per pytest run (``make test``); the environment variable ``XOL_FUZZ_ENVS`` overrides it.
SMALL = 300
#: The wall-clock budget of one case; a case that takes longer is a hang.
CASE_SECONDS = 20.0

LEARNERS = (xol.RandomAgent, xol.ImprovedPARP, xol.PARP, xol.PAPS, xol.ProfitSharing, xol.QLearning)


class Hang(BaseException):
    """Raised by the environment or the alarm when the loop does not stop (a BaseException: nothing catches it)."""


# --- values, tagged good or bad ------------------------------------------------------


@dataclass(frozen=True)
class Value:
    """A value the environment will return, and whether the loop must accept it."""

    raw: Any
    good: bool
    what: str = ""


def good(raw: Any) -> Value:
    return Value(raw, True)


def bad(raw: Any, what: str) -> Value:
    return Value(raw, False, what)


class Opaque:
    """An object of no numeric kind at all."""

    def __repr__(self) -> str:
        return "Opaque()"


def _discrete_bounds(space: spaces.Discrete) -> tuple[int, int]:
    return int(space.start), int(space.start) + int(space.n)


def good_discrete(space: spaces.Discrete):
    low, high = _discrete_bounds(space)
    v = st.integers(low, high - 1)
    return st.one_of(
        v,
        v.map(np.int64),
        v.map(np.int32),
        v.map(lambda x: np.array(x)),
        v.map(lambda x: np.uint16(x) if x >= 0 else np.int16(x)),
    )


def bad_discrete(space: spaces.Discrete) -> list:
    low, high = _discrete_bounds(space)
    return [
        float(low),
        low + 0.5,
        math.nan,
        math.inf,
        None,
        str(low),
        True,
        False,
        np.True_,
        np.float64(low),
        np.array([low]),
        np.array([[low]]),
        np.array(float(low)),
        low - 1,
        high,
        10**400,
        [low],
        (low,),
        complex(low),
        Opaque(),
    ]


def good_observation(space: spaces.Space):
    if isinstance(space, spaces.Discrete):
        return good_discrete(space)
    if isinstance(space, spaces.MultiDiscrete):
        entries = st.tuples(*(st.integers(int(s), int(s) + int(n) - 1) for s, n in zip(space.start, space.nvec)))
        return st.one_of(
            entries.map(lambda t: np.array(t, dtype=np.int64)),
            entries.map(lambda t: np.array(t, dtype=np.int32)),
            entries.map(list),
            entries,
            entries.map(lambda t: [np.int64(x) for x in t]),
        )
    parts = st.tuples(*(good_discrete(s) for s in space.spaces))
    return st.one_of(parts, parts.map(list), parts.map(lambda t: np.array([int(x) for x in t])))


def bad_observation(space: spaces.Space) -> list:
    if isinstance(space, spaces.Discrete):
        return bad_discrete(space)
    if isinstance(space, spaces.MultiDiscrete):
        low = [int(s) for s in space.start]
        top = [int(s) + int(n) for s, n in zip(space.start, space.nvec)]
        k = len(low)
        return [
            np.array(low, dtype=float),
            [float(x) for x in low],
            [True] + low[1:],
            np.array(low, dtype=bool),
            np.array([low]),
            low + [low[0]],
            low[:-1],
            top,
            [x - 1 for x in low],
            [None] * k,
            [math.nan] + low[1:],
            low[0],
            None,
            "ab",
            [low, [1, 2]],
            np.array(low, dtype=object),
        ]
    first = space.spaces[0]
    low, high = _discrete_bounds(first)
    rest = [int(s.start) for s in space.spaces[1:]]
    return [
        tuple([float(low)] + rest),
        tuple([True] + rest),
        tuple([high] + rest),
        tuple([None] + rest),
        tuple([low] + rest + [low]),
        tuple(rest),
        low,
        None,
        "ab",
        tuple([(low,)] + rest),
        np.array([float(low)] + rest),
        {0: low},
    ]


GOOD_REWARDS = [0, 1, -1, 0.5, -0.25, 0.0, -0.0, np.float32(0.5), np.float64(-1.0), np.int64(2), Fraction(1, 2), 1e300]
BAD_REWARDS = [
    math.nan,
    math.inf,
    -math.inf,
    np.float64("nan"),
    None,
    "1",
    True,
    np.False_,
    10**400,
    [1.0],
    np.array([1.0]),
    np.array(1.0),
    complex(1, 0),
    Opaque(),
]
BAD_FLAGS = [0, 1, None, "False", math.nan, np.array([True]), np.array(False), 1.0]
GOOD_INFOS = [{}, {"prob": 1.0}]
BAD_INFOS = [None, [], "info", 0, ()]
GOOD_SEEDS = [None, 0, 7, np.int64(3), 2**40]
BAD_SEEDS = [-1, 1.5, "0", True, [0], np.float64(1.0), Opaque()]
BAD_CAPS = [0, -1, 2.5, True, "5", math.nan]


# --- the environment -----------------------------------------------------------------


@dataclass
class Step:
    """One scripted step: its parts, and how they are packed (``"ok"`` or a bad shape)."""

    obs: Value
    reward: Value
    terminated: Value
    truncated: Value
    info: Value
    shape: str = "ok"

    @property
    def ends(self) -> bool:
        return bool(self.terminated.raw) or bool(self.truncated.raw)

    @property
    def good(self) -> bool:
        return self.shape == "ok" and all(
            v.good for v in (self.obs, self.reward, self.terminated, self.truncated, self.info)
        )

    def result(self) -> Any:
        o, r, te, tr, i = (v.raw for v in (self.obs, self.reward, self.terminated, self.truncated, self.info))
        return {
            "ok": lambda: (o, r, te, tr, i),
            "old gym": lambda: (o, r, bool(te) or bool(tr), i),
            "three": lambda: (o, r, te),
            "six": lambda: (o, r, te, tr, i, None),
            "list": lambda: [o, r, te, tr, i],
            "none": lambda: None,
            "obs alone": lambda: o,
            "dict": lambda: {"obs": o},
        }[self.shape]()


STEP_SHAPES = ["old gym", "three", "six", "list", "none", "obs alone", "dict"]
RESET_SHAPES = {
    "ok": lambda o: (o, {}),
    "obs alone": lambda o: o,
    "one": lambda o: (o,),
    "info None": lambda o: (o, None),
    "three": lambda o: (o, {}, 0),
    "list": lambda o: [o, {}],
    "none": lambda o: None,
}


@dataclass
class Episode:
    reset_obs: Value
    reset_shape: str
    steps: list
    forever: bool  # after the script, good steps that never end

    @property
    def reset_good(self) -> bool:
        return self.reset_shape == "ok" and self.reset_obs.good


class ScriptedEnv(gymnasium.Env):
    """Returns its script's values, whatever the action; raises Hang if stepped past the cap."""

    def __init__(self, observation_space, episodes, filler, cap):
        self.observation_space = observation_space
        self.action_space = spaces.Discrete(2)
        self.episodes, self.filler, self.cap = episodes, filler, cap
        self.k, self.i, self.resets, self.total = -1, 0, 0, 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.k += 1
        self.i = 0
        self.resets += 1
        ep = self.episodes[self.k]
        return RESET_SHAPES[ep.reset_shape](ep.reset_obs.raw)

    def step(self, action):
        if action not in (0, 1):
            raise Hang(f"the agent's action {action!r} is outside Discrete(2)")
        ep = self.episodes[self.k]
        self.i += 1
        self.total += 1
        if self.cap is not None and self.i > self.cap:
            raise Hang(f"stepped {self.i} times in an episode capped at {self.cap}")
        if self.i <= len(ep.steps):
            return ep.steps[self.i - 1].result()
        if not ep.forever:
            raise Hang("stepped past the end of a scripted episode")
        return (self.filler, 0.0, False, False, {})


# --- the plan and its oracle --------------------------------------------------------


@dataclass
class Case:
    space: spaces.Space
    episodes: list
    filler: Any
    seed: Value
    cap: Value
    learner: type

    def oracle(self) -> tuple[TrainingLog, str | None, str, int]:
        """The expected log, the expected clause of the error (None: no error), its kind, and capped episodes."""
        log, capped = TrainingLog(seed=None), 0
        if not self.seed.good:
            return log, "GYM-6", "seed", 0
        if not self.cap.good:
            return log, "GYM-10", "cap", 0
        log.seed = None if self.seed.raw is None else int(self.seed.raw)
        cap = self.cap.raw
        for ep in self.episodes:
            if not ep.reset_good:
                return log, "GYM-11", "reset " + (ep.reset_obs.what or ep.reset_shape), capped
            ret, n = 0.0, 0
            for step in ep.steps:
                n += 1
                if not step.good:
                    return log, "GYM-11", _bad_part(step), capped
                ret += float(step.reward.raw)
                terminated, truncated = bool(step.terminated.raw), bool(step.truncated.raw)
                if cap is not None and n >= cap and not (terminated or truncated):
                    truncated = True
                    capped += 1
                if terminated or truncated:
                    _log_end(log, step.reward.raw, terminated, ret, n)
                    break
            else:  # the script ran out: a forever episode, good non-ending steps (reward 0) up to the cap
                assert ep.forever and cap is not None and n < cap
                capped += 1
                log.append("truncated", ret, cap, 0)
        return log, None, "valid", capped


def _bad_part(step: Step) -> str:
    if step.shape != "ok":
        return "step " + step.shape
    return next(v.what for v in (step.reward, step.terminated, step.truncated, step.info, step.obs) if not v.good)


def _log_end(log: TrainingLog, reward: Any, terminated: bool, ret: float, n: int) -> None:
    # sparse(): a terminated step with reward > 0 is a reward, < 0 a penalty, else nothing (GYM-3)
    r = float(reward)
    if terminated and r > 0:
        log.append("reward", ret, n, 0)
    elif terminated and r < 0:
        log.append("penalty", ret, n, 1)
    else:
        log.append("none" if terminated else "truncated", ret, n, 0)


@st.composite
def observation_spaces(draw):
    kind = draw(st.sampled_from(["discrete", "multi", "tuple"]))
    if kind == "discrete":
        return spaces.Discrete(draw(st.integers(1, 6)), start=draw(st.integers(-3, 3)))
    if kind == "multi":
        k = draw(st.integers(1, 3))
        return spaces.MultiDiscrete(
            draw(st.lists(st.integers(1, 4), min_size=k, max_size=k)),
            start=draw(st.lists(st.integers(-2, 2), min_size=k, max_size=k)),
        )
    k = draw(st.integers(1, 3))
    return spaces.Tuple(
        tuple(spaces.Discrete(draw(st.integers(1, 4)), start=draw(st.integers(-2, 2))) for _ in range(k))
    )


@st.composite
def cases(draw):
    space = draw(observation_spaces())
    p_bad = draw(st.sampled_from([0.0, 0.02, 0.1, 0.3]))  # a share of runs with no bad value at all
    rnd = draw(st.randoms(use_true_random=True))  # uniform coins: hypothesis draws favour 0.0

    def value(good_strategy, bad_values, what, share=1.0):
        if p_bad and rnd.random() < p_bad * share:
            return bad(rnd.choice(bad_values), what)
        return good(draw(good_strategy))

    obs_good, obs_bad = good_observation(space), bad_observation(space)
    episodes = []
    for _ in range(draw(st.integers(1, 4))):
        steps = []
        forever = draw(st.booleans()) and draw(st.booleans())  # a quarter of episodes never end
        length = draw(st.integers(1, 6))
        for j in range(length):
            last = j == length - 1 and not forever
            if last:
                end = draw(st.sampled_from(["terminated", "truncated", "both"]))
                te = good(draw(st.sampled_from([True, np.True_]))) if end != "truncated" else good(False)
                tr = good(draw(st.sampled_from([True, np.True_]))) if end != "terminated" else good(np.False_)
            else:
                te, tr = good(draw(st.sampled_from([False, np.False_]))), good(False)
            if p_bad and rnd.random() < p_bad / 2:
                te = bad(rnd.choice(BAD_FLAGS), "terminated")
            if p_bad and rnd.random() < p_bad / 2:
                tr = bad(rnd.choice(BAD_FLAGS), "truncated")
            shape = "ok"
            if p_bad and rnd.random() < p_bad / 2:
                shape = rnd.choice(STEP_SHAPES)
            steps.append(
                Step(
                    value(obs_good, obs_bad, "observation"),
                    value(st.sampled_from(GOOD_REWARDS), BAD_REWARDS, "reward"),
                    te,
                    tr,
                    value(st.sampled_from(GOOD_INFOS), BAD_INFOS, "info"),
                    shape,
                )
            )
        reset_shape = "ok"
        if p_bad and rnd.random() < p_bad / 2:
            reset_shape = rnd.choice([s for s in RESET_SHAPES if s != "ok"])
        episodes.append(Episode(value(obs_good, obs_bad, "observation"), reset_shape, steps, forever))
    any_forever = any(ep.forever for ep in episodes)
    caps = st.integers(1, 8) if any_forever else st.one_of(st.none(), st.integers(1, 8))
    cap = value(caps, BAD_CAPS, "max_steps", share=0.2)  # refused before any step: rarer
    seed = value(st.sampled_from(GOOD_SEEDS), BAD_SEEDS, "seed", share=0.2)
    learner = draw(st.sampled_from(LEARNERS))
    return Case(space, episodes, draw(obs_good), seed, cap, learner)


# --- running one case --------------------------------------------------------------


@dataclass
class Tally:
    cases: Counter = field(default_factory=Counter)
    failures: Counter = field(default_factory=Counter)
    examples: dict = field(default_factory=dict)
    steps: int = 0


def _alarm(signum, frame):
    raise Hang(f"the case took more than {CASE_SECONDS} s")


def check_case(case: Case) -> tuple[str, tuple | None, int]:
    """Run one case; (its kind, None or the failure's signature, environment steps taken)."""
    expected, clause, kind, capped = case.oracle()
    cap = case.cap.raw
    env = ScriptedEnv(case.space, case.episodes, case.filler, cap if case.cap.good else None)
    agent = make_agent(env, case.learner, seed=0)
    timer = sys.platform != "win32" and _main_thread()
    if timer:
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, CASE_SECONDS)
    try:
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            try:
                log = train(agent, env, len(case.episodes), seed=case.seed.raw, max_steps=cap, progress=False)
            except Hang as exc:
                return kind, ("hang", str(exc)[:60]), env.total
            except xol.SpecError as exc:
                return kind, _check_error(case, exc, expected, clause, agent, env, seen, capped), env.total
            except Exception as exc:
                return kind, ("foreign", type(exc).__name__, " ".join(str(exc).split()[:6])[:60]), env.total
    finally:
        if timer:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
    if clause is not None:
        return kind, ("silent acceptance", kind), env.total
    if log != expected:
        return kind, ("wrong log", _first_difference(log, expected)), env.total
    if _cap_warnings(seen) != (capped > 0):
        return kind, ("step-cap warning", f"expected {capped} capped, warned {_cap_warnings(seen)}"), env.total
    if agent.episode != ():
        return kind, ("agent mid-episode", kind), env.total
    return kind, None, env.total


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _cap_warnings(seen) -> bool:
    return any(issubclass(w.category, StepCapWarning) for w in seen)


def _check_error(case, exc, expected, clause, agent, env, seen, capped) -> tuple | None:
    if clause is None:
        return ("refused a good run", type(exc).__name__, " ".join(str(exc).split()[:6])[:60])
    if exc.clause != clause:
        return ("wrong clause", f"{exc.clause} for {clause}")
    if clause == "GYM-11":
        if not isinstance(exc, EnvError):
            return ("not an EnvError", type(exc).__name__)
        text = str(exc)
        if str(case.space) not in text and "ScriptedEnv" not in text:
            return ("names neither the space nor the environment", text[:40])
        got = getattr(exc, "training_log", None)
        if got != expected:
            return ("lost the log", f"{len(got) if got is not None else None} of {len(expected)} entries")
        if agent.episode != ():
            return ("agent mid-episode", clause)
        if _cap_warnings(seen) != (capped > 0):
            return ("step-cap warning", f"expected {capped} capped before the error")
    elif env.resets:
        return ("reset before refusing", clause)
    return None


def _first_difference(log: TrainingLog, expected: TrainingLog) -> str:
    for name in ("seed", "outcomes", "returns", "steps", "penalties"):
        if getattr(log, name) != getattr(expected, name):
            return name
    return "?"


def run(tally: Tally, cases_wanted: int, *, raise_on_failure: bool = False, seed: int = 0) -> Tally:
    """Draw and check ``cases_wanted`` cases (derandomized from ``seed``); count kinds and failures."""

    @settings(
        max_examples=cases_wanted,
        deadline=None,
        database=None,
        derandomize=True,
        suppress_health_check=list(HealthCheck),
    )
    @given(cases())
    def one(case):
        kind, failure, steps = check_case(case)
        tally.cases[kind] += 1
        tally.steps += steps
        if failure is not None:
            tally.failures[failure] += 1
            tally.examples.setdefault(failure, case)
            if raise_on_failure:
                raise AssertionError(f"{failure}: {case}")

    one()
    return tally


def cases_from_environment(default: int = SMALL) -> int:
    """The case count: ``XOL_FUZZ_ENVS`` if set, else ``default``."""
    return int(os.environ.get("XOL_FUZZ_ENVS", default))


def main(argv: list[str]) -> int:
    n = int(argv[1]) if len(argv) > 1 else cases_from_environment()
    t0 = time.perf_counter()
    tally = run(Tally(), n)
    total = sum(tally.cases.values())
    print(
        f"{total} cases, {tally.steps} environment steps, in {time.perf_counter() - t0:.1f} s; "
        f"failure signatures: {len(tally.failures)}"
    )
    for kind, count in sorted(tally.cases.items(), key=lambda kv: -kv[1]):
        print(f"  {kind:28s} {count}")
    for failure, count in tally.failures.most_common():
        print(f"  FAIL {count:5d}  {failure}")
    return 1 if tally.failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
