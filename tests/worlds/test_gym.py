"""The training loop on Gymnasium environments (GYM-1 … GYM-13) and the toy-text checks of issue 16."""

from __future__ import annotations

import inspect
import io
import subprocess
import sys
import tracemalloc
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import xol
from xol.sim.gym import (
    DEFAULT_MAX_STEPS,
    MAX_RULES,
    PRESETS,
    StepCapWarning,
    StepMapping,
    TrainingLog,
    action_set,
    declared_observations,
    default_outcome,
    make,
    make_agent,
    normalize,
    preset,
    run_episode,
    sparse,
    train,
)
from xol.sim.gym.presets import blackjack_rule, cliff_rule, frozen_lake_rule, taxi_rule
from xol.sim.gym.spaces import check_table_size

# CliffWalking's actions and cells: 4 x 12, start 36 (row 3, column 0), goal 47.
UP, RIGHT, DOWN, LEFT = range(4)


class ScriptEnv(gymnasium.Env):
    """Plays back a script of steps ``(obs, reward, terminated, truncated)``, whatever the action."""

    def __init__(self, script, observation_space=None, action_space=None, first=0):
        self.observation_space = spaces.Discrete(10) if observation_space is None else observation_space
        self.action_space = spaces.Discrete(2) if action_space is None else action_space
        self.script, self.first, self.resets = list(script), first, []

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.resets.append(seed)
        self.i = 0
        return self.first, {}

    def step(self, action):
        obs, r, term, trunc = self.script[self.i]
        self.i += 1
        return obs, r, term, trunc, {}


class Scripted(xol.RandomAgent):
    """Takes the actions of a script and records every interface call (AG-4: through ``take``)."""

    def __init__(self, actions, script=(), **kw):
        super().__init__(actions, **kw)
        self.script, self.calls, self.seen = list(script), [], []

    def act(self, observation):
        self.seen.append(observation)
        a = self.script.pop(0) if self.script else self.actions[0]
        self.take(observation, a)
        self.calls.append(("act", observation, len(self.episode)))
        return a

    def end_episode(self, outcome, kind=None):
        self.calls.append(
            ("end", str(outcome.value if hasattr(outcome, "value") else outcome), kind, len(self.episode))
        )
        super().end_episode(outcome, kind)

    def reset_episode(self):
        self.calls.append(("reset", len(self.episode)))
        super().reset_episode()


# --- GYM-1: the spaces ------------------------------------------------------------


@pytest.mark.spec("GYM-1")
@pytest.mark.parametrize(
    "space,raw,seen",
    [
        (spaces.Discrete(5, start=2), np.int64(3), 3),
        (spaces.MultiDiscrete([3, 4]), np.array([2, 1]), (2, 1)),
        (
            spaces.Tuple((spaces.Discrete(32), spaces.Discrete(11), spaces.Discrete(2))),
            (np.int64(14), 10, 0),
            (14, 10, 0),
        ),
    ],
)
def test_discrete_spaces_reach_the_agent_as_python_ints(space, raw, seen):
    env = ScriptEnv([(raw, 1.0, True, False)], observation_space=space, first=raw)
    ag = Scripted([0, 1], seed=0)
    train(ag, env, 1, progress=False)
    assert ag.seen == [seen]
    values = ag.seen[0] if isinstance(seen, tuple) else (ag.seen[0],)
    assert all(type(v) is int for v in values)


@pytest.mark.spec("GYM-1")
def test_other_spaces_are_refused_naming_a_wrapper():
    box = ScriptEnv([], observation_space=spaces.Box(0.0, 1.0, (2,)))
    with pytest.raises(xol.ConfigError, match=r"GYM-1.*DiscretizeObservation"):
        train(xol.RandomAgent(2, seed=0), box, 1, progress=False)
    nested = ScriptEnv([], observation_space=spaces.Tuple((spaces.Discrete(2), spaces.Box(0.0, 1.0, (1,)))))
    with pytest.raises(xol.ConfigError, match=r"GYM-1.*DiscretizeObservation"):
        train(xol.RandomAgent(2, seed=0), nested, 1, progress=False)
    grid = ScriptEnv([], observation_space=spaces.MultiDiscrete([[2, 2], [2, 2]]))
    with pytest.raises(xol.ConfigError, match=r"GYM-1.*DiscretizeObservation"):
        train(xol.RandomAgent(2, seed=0), grid, 1, progress=False)
    cont = ScriptEnv([], action_space=spaces.Box(-1.0, 1.0, (1,)))
    with pytest.raises(xol.ConfigError, match="GYM-1"):
        train(xol.RandomAgent(2, seed=0), cont, 1, progress=False)
    with pytest.raises(xol.ConfigError, match="GYM-1"):  # action 2 is not in Discrete(2)
        train(xol.RandomAgent(3, seed=0), ScriptEnv([]), 1, progress=False)
    with pytest.raises(xol.ConfigError, match="GYM-1"):
        train(xol.RandomAgent(["left", "right"], seed=0), ScriptEnv([]), 1, progress=False)


@pytest.mark.spec("GYM-1", "AG-8")
def test_make_agent_fits_the_spaces():
    ag = make_agent(make("Taxi-v4"), xol.ImprovedPARP, seed=0)
    assert ag.actions == tuple(range(6)) and ag.index.capacity == 500
    shifted = ScriptEnv([], observation_space=spaces.Discrete(3, start=-1), action_space=spaces.Discrete(2, start=5))
    ag = make_agent(shifted, xol.PAPS, seed=0)
    assert ag.actions == (5, 6)
    with pytest.raises(xol.ObservationError, match="AG-8"):
        ag.act(2)  # the observations are -1, 0, 1
    assert make_agent(make("Blackjack-v1"), seed=0).index.declared is False


# --- GYM-2, GYM-3: the outcome mapping -------------------------------------------


@pytest.mark.spec("GYM-2")
@pytest.mark.parametrize(
    "bad", [1.0, "win", ("reward", "x"), ("penalty",), ("penalty", "a", "b"), ("penalty", [1]), True]
)
def test_outcome_values_outside_the_four_forms_are_refused(bad):
    env = ScriptEnv([(1, 0.0, True, False)])
    with pytest.raises(xol.SpecError, match="GYM-2"):
        train(xol.RandomAgent(2, seed=0), env, 1, outcome=lambda *a: bad, progress=False)


@pytest.mark.spec("GYM-2")
def test_the_outcome_function_is_called_once_per_step_with_the_step():
    script = [(1, 0.5, False, False), (2, -2.0, False, False), (3, 7.0, True, False)]
    calls = []

    def outcome(reward, terminated, truncated, info):
        calls.append((reward, terminated, truncated, info))
        return xol.Outcome.REWARD if terminated else None

    train(xol.RandomAgent(2, seed=0), ScriptEnv(script), 1, outcome=outcome, progress=False)
    assert calls == [(0.5, False, False, {}), (-2.0, False, False, {}), (7.0, True, False, {})]
    assert normalize(("penalty", "k")) == (xol.Outcome.PENALTY, "k") and normalize("reward") == (
        xol.Outcome.REWARD,
        None,
    )


@pytest.mark.spec("GYM-3")
@pytest.mark.parametrize(
    "step,discard,penalty",
    [
        ((1.0, True, False), "reward", "reward"),
        ((-1.0, True, False), "penalty", "penalty"),
        ((0.0, True, False), None, None),
        ((5.0, False, False), None, None),  # sparse: a reward that does not terminate is nothing
        ((-5.0, False, False), None, None),
        ((0.0, False, True), None, ("penalty", "timeout")),
        ((1.0, True, True), "reward", "reward"),
    ],
)
def test_sparse_mapping(step, discard, penalty):
    assert sparse()(*step, {}) == discard
    assert sparse("penalty")(*step, {}) == penalty


@pytest.mark.spec("GYM-3")
def test_default_is_the_preset_for_a_preset_id_else_sparse():
    assert default_outcome(make("CliffWalking-v1")) == StepMapping(cliff_rule, "discard")
    assert default_outcome(ScriptEnv([])) == sparse()
    # The goal of CliffWalking pays -1: sparse would call it a penalty, the preset a reward.
    assert sparse()(-1.0, True, False, {}) == "penalty"
    assert default_outcome(make("CliffWalking-v1"))(-1.0, True, False, {}) == "reward"
    with pytest.raises(xol.ConfigError, match="GYM-3"):
        sparse("ignore")


# --- GYM-4, GYM-5: episodes end at outcomes; the log --------------------------------


@pytest.mark.spec("GYM-4", "GYM-5", "EPI-3", "WLD-11")
def test_the_cliff_ends_the_agents_episode_and_the_environment_goes_on():
    # Right from the start falls off the cliff (-100, back to the start, not
    # terminated); then up, eleven times right, down reaches the goal (-1 each).
    env = make("CliffWalking-v1")
    ag = Scripted(range(4), [RIGHT, UP] + [RIGHT] * 11 + [DOWN], seed=0)
    log = train(ag, env, 1, seed=0, progress=False)
    ends = [c for c in ag.calls if c[0] == "end"]
    assert ends == [("end", "penalty", "cliff", 1), ("end", "reward", None, 13)]
    assert ag.seen[:2] == [36, 36]
    assert ag.calls[:4] == [("reset", 0), ("act", 36, 1), ("end", "penalty", "cliff", 1), ("act", 36, 1)]
    assert (log.outcomes, log.returns, log.steps, log.penalties) == (["reward"], [-113.0], [14], [1])


@pytest.mark.spec("GYM-4", "GYM-5", "AG-1")
def test_an_environment_episode_without_outcome_discards_the_agents():
    # Episode 1 is truncated after 2 steps, episode 2 terminates with r = 0 (a draw).
    env = ScriptEnv([(1, 0.0, False, False), (2, 0.0, False, True)])
    ag = xol.ImprovedPARP(2, seed=0, observations=10)
    log = train(ag, env, 1, progress=False)
    assert log.outcomes == ["truncated"] and ag.episode == () and ag.n.sum() == 2  # N grows at selection (IPARP-1)
    assert not ag.n_penalty.any() and not ag.weights.any()  # nothing learned from the discarded episode
    env.script = [(1, 0.0, True, False)]
    log2 = train(ag, env, 1, progress=False)
    assert log2.outcomes == ["none"] and ag.episode == ()
    timed = train(
        ag, ScriptEnv([(1, 0.0, False, False), (2, 0.0, False, True)]), 1, outcome=sparse("penalty"), progress=False
    )
    assert (
        timed.outcomes == ["penalty"] and timed.penalties == [1] and ag.n_penalty[1].sum() >= 1
    )  # the last rule, at 1


@pytest.mark.spec("GYM-5")
def test_log_success_rate_and_csv(tmp_path):
    log = TrainingLog()
    for o, r, s, p in [
        ("penalty", -1.0, 3, 1),
        ("reward", 0.1 + 0.2, 5, 2),
        ("truncated", 0.0, 9, 0),
        ("reward", 1.0, 4, 0),
        ("none", 0.0, 1, 0),
    ]:
        log.append(o, r, s, p)
    assert log.success_rate() == 2 / 5 and log.success_rate(last=2) == 1 / 2 and log.success_rate(last=50) == 2 / 5
    assert np.isnan(TrainingLog().success_rate())
    back = TrainingLog.read_csv(log.write_csv(tmp_path / "log.csv"))
    assert (back.outcomes, back.returns, back.steps, back.penalties) == (
        log.outcomes,
        log.returns,
        log.steps,
        log.penalties,
    )
    assert (tmp_path / "log.csv").read_text().splitlines()[0] == "episode,outcome,return,steps,penalties"


@pytest.mark.spec("GYM-5")
def test_plot_draws_the_moving_success_rate():
    log = TrainingLog(["penalty", "reward", "reward", "reward"], [0.0] * 4, [1] * 4, [0] * 4)
    ax = log.plot(window=2)
    (line,) = ax.get_lines()
    assert list(line.get_ydata()) == [0.0, 0.5, 1.0, 1.0] and list(line.get_xdata()) == [1, 2, 3, 4]


# --- GYM-6: seeds ---------------------------------------------------------------------


def _run(seed):
    env = make("FrozenLake-v1")  # slippery: the environment's generator matters
    ag = make_agent(env, xol.ImprovedPARP, seed=seed)
    return train(ag, env, 150, seed=seed, progress=False), ag


@pytest.mark.spec("GYM-6", "AG-7")
def test_same_seeds_same_log_and_tables():
    (a, ag_a), (b, ag_b) = _run(3), _run(3)
    assert a == b
    for name, table in ag_a._tables():
        assert np.array_equal(table, dict(ag_b._tables())[name])
    assert _run(4)[0] != a


@pytest.mark.spec("GYM-6")
def test_the_environment_is_seeded_at_its_first_reset_only():
    env = ScriptEnv([(1, 1.0, True, False)])
    train(xol.RandomAgent(2, seed=0), env, 3, seed=11, progress=False)
    assert env.resets == [11, None, None]
    with pytest.raises(xol.ConfigError, match="GYM-6"):
        train(xol.RandomAgent(2, seed=0), env, -1, progress=False)
    with pytest.raises(xol.ConfigError, match="GYM-6"):
        train(xol.RandomAgent(2, seed=0), env, 2.5, progress=False)
    assert len(train(xol.RandomAgent(2, seed=0), env, 0, progress=False)) == 0


CHILD = """
import sys, xol
from xol.sim.gym import make, make_agent, train
env = make("FrozenLake-v1")
log = train(make_agent(env, xol.ImprovedPARP, seed=3), env, 150, seed=3, progress=False)
log.write_csv(sys.argv[1])
"""


@pytest.mark.spec("GYM-6")
def test_same_log_in_another_process(tmp_path):
    subprocess.run([sys.executable, "-c", CHILD, str(tmp_path / "child.csv")], check=True, timeout=120)
    _run(3)[0].write_csv(tmp_path / "here.csv")
    assert (tmp_path / "child.csv").read_bytes() == (tmp_path / "here.csv").read_bytes()


# --- GYM-7: presets -------------------------------------------------------------------


@pytest.mark.spec("GYM-7")
def test_every_registered_toy_text_id_has_a_preset():
    toy = {k for k, v in gymnasium.registry.items() if "toy_text" in str(v.entry_point)}
    assert toy == set(PRESETS)
    for env_id in PRESETS:
        env = make(env_id)
        assert env.spec.id == env_id
        make_agent(env, seed=0)  # GYM-1: every preset's spaces are taken
        env.close()
    with pytest.raises(xol.ConfigError, match="GYM-7"):
        preset("MountainCar-v0")


@pytest.mark.spec("GYM-7")
@pytest.mark.parametrize(
    "rule,reward,terminated,expected",
    [
        (frozen_lake_rule, 1.0, True, ("reward", None)),
        (frozen_lake_rule, 0.0, True, ("penalty", "hole")),
        (frozen_lake_rule, 0.0, False, (None, None)),
        (cliff_rule, -100.0, False, ("penalty", "cliff")),
        (cliff_rule, -1.0, True, ("reward", None)),
        (cliff_rule, -1.0, False, (None, None)),
        (taxi_rule, 20.0, True, ("reward", None)),
        (taxi_rule, -10.0, False, ("penalty", "illegal")),
        (taxi_rule, -1.0, False, (None, None)),
        (blackjack_rule, 1.0, True, ("reward", None)),
        (blackjack_rule, 1.5, True, ("reward", None)),
        (blackjack_rule, -1.0, True, ("penalty", "loss")),
        (blackjack_rule, 0.0, True, (None, None)),
        (blackjack_rule, 0.0, False, (None, None)),
    ],
)
def test_preset_rules(rule, reward, terminated, expected):
    assert rule(reward, terminated) == expected


@pytest.mark.spec("GYM-7", "WLD-10")
def test_each_id_uses_its_rule():
    assert PRESETS["FrozenLake8x8-v1"].rule is frozen_lake_rule
    assert PRESETS["CliffWalkingSlippery-v1"].rule is cliff_rule
    assert PRESETS["Blackjack-v1"].rule is blackjack_rule and PRESETS["Taxi-v4"].rule is taxi_rule
    assert make("CliffWalking-v1").spec.max_episode_steps == 200  # Gymnasium registers no limit


# --- GYM-8: the progress bar -------------------------------------------------------------


@pytest.mark.spec("GYM-8")
def test_progress_bar_only_when_asked_or_on_a_terminal(monkeypatch):
    env = ScriptEnv([(1, 1.0, True, False)])
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    train(xol.RandomAgent(2, seed=0), env, 3, progress=True)
    assert "3/3" in err.getvalue()
    err.truncate(0)
    err.seek(0)
    train(xol.RandomAgent(2, seed=0), env, 3)  # a StringIO is no terminal
    train(xol.RandomAgent(2, seed=0), env, 3, progress=False)
    assert err.getvalue() == ""


# --- GYM-9: the log survives what stops the run ------------------------------------------


class Episodes(gymnasium.Env):
    """Plays episode ``k`` of ``episodes`` at its ``k``-th reset; a step that is an exception is raised."""

    def __init__(self, *episodes):
        self.observation_space, self.action_space = spaces.Discrete(10), spaces.Discrete(2)
        self.episodes, self.k = episodes, -1

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.k, self.i = self.k + 1, 0
        return 0, {}

    def step(self, action):
        item = self.episodes[self.k][self.i]
        self.i += 1
        if isinstance(item, BaseException):
            raise item
        obs, r, term, trunc = item
        return obs, r, term, trunc, {}


TWO_GOALS = ([(1, 1.0, True, False)], [(2, 0.0, False, False), (3, 1.0, True, False)])


@pytest.mark.spec("GYM-9", "AG-1")
def test_an_exception_carries_the_log_and_the_agent_is_left_between_episodes():
    err = RuntimeError("the environment broke")
    env = Episodes(*TWO_GOALS, [(1, 0.0, False, False), err])
    ag, log = Scripted([0, 1], seed=0), TrainingLog()
    with pytest.raises(RuntimeError) as info:
        train(ag, env, 5, progress=False, log=log)
    assert info.value is err  # the original exception, re-raised
    assert info.value.training_log is log and any("GYM-9" in n for n in info.value.__notes__)
    assert (log.outcomes, log.steps, log.returns) == (["reward", "reward"], [1, 2], [1.0, 1.0])  # episode 3 not logged
    # its two selections (one per step asked for, the second step raised) were discarded, not ended
    assert ag.calls[-1] == ("reset", 2) and ag.episode == ()


@pytest.mark.spec("GYM-9", "AG-1", "GYM-4")
def test_a_keyboard_interrupt_keeps_the_log_and_what_was_learned():
    # Episode 3: a penalty that does not end the environment's episode, one more step, then Ctrl-C.
    env = Episodes(*TWO_GOALS, [(1, -1.0, False, False), (2, 0.0, False, False), KeyboardInterrupt()])

    def outcome(reward, terminated, truncated, info):
        return "penalty" if reward < 0 else ("reward" if terminated else None)

    ag = xol.ImprovedPARP(2, seed=0, observations=10)
    with pytest.raises(KeyboardInterrupt) as info:
        train(ag, env, 5, outcome=outcome, progress=False)
    log = info.value.training_log
    assert log.outcomes == ["reward", "reward"] and log.penalties == [0, 0]
    assert ag.episode == ()
    assert ag.n_penalty[0].sum() == 1  # the penalty ended an agent episode before the interrupt: learned
    assert ag.n_penalty[1:].sum() == 0  # the discarded episode's rule at 1 is not judged


@pytest.mark.spec("GYM-9", "GYM-6")
def test_a_run_continued_in_its_log_is_the_run_in_one_call():
    def run(parts):
        env = make("FrozenLake-v1")  # slippery: the environment's generator runs on between calls
        ag, log = make_agent(env, xol.ImprovedPARP, seed=2), TrainingLog()
        for i, n in enumerate(parts):
            assert train(ag, env, n, seed=2 if i == 0 else None, progress=False, log=log) is log
        return log

    whole = run([60])
    assert run([25, 35]) == whole and whole.seed == 2 and len(whole) == 60


@pytest.mark.spec("GYM-9", "GAM-4")
def test_a_gamma_schedule_counts_the_logs_entries():
    seen = []

    def schedule(t, outcomes):
        seen.append((t, len(outcomes)))
        return 0.5

    env, log = ScriptEnv([(1, 1.0, True, False)]), TrainingLog()
    ag = xol.ImprovedPARP(2, seed=0, observations=10)
    train(ag, env, 2, gamma=schedule, progress=False, log=log)
    train(ag, env, 2, gamma=schedule, progress=False, log=log)
    assert seen == [(0, 0), (1, 1), (2, 2), (3, 3)]


@pytest.mark.spec("GYM-9")
def test_the_log_must_be_a_training_log_and_keeps_its_seed():
    env = ScriptEnv([(1, 1.0, True, False)])
    for bad in ([], "log.csv", {}):
        with pytest.raises(xol.ConfigError, match="GYM-9"):
            train(xol.RandomAgent(2, seed=0), env, 1, progress=False, log=bad)
    old = TrainingLog(["reward"], [1.0], [1], [0], seed=5)
    assert train(xol.RandomAgent(2, seed=0), env, 1, seed=9, progress=False, log=old).seed == 5
    assert train(xol.RandomAgent(2, seed=0), env, 1, seed=9, progress=False, log=TrainingLog()).seed == 9


@pytest.mark.spec("GYM-9", "AG-1")
def test_run_episode_discards_the_agents_episode_on_an_exception():
    ag = Scripted([0, 1], seed=0)
    with pytest.raises(ZeroDivisionError):
        run_episode(ag, Episodes([(1, 0.0, False, False), (2, 0.0, False, False), ZeroDivisionError()]))
    assert ag.calls[-1] == ("reset", 3) and ag.episode == ()  # three selections; the third step raised


# --- GYM-10: the step cap -------------------------------------------------------------


class Forever(gymnasium.Env):
    """Never ends by itself: terminates after ``length`` steps (never, if None)."""

    def __init__(self, length=None):
        self.observation_space, self.action_space = spaces.Discrete(3), spaces.Discrete(2)
        self.length = length

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.i = 0
        return 0, {}

    def step(self, action):
        self.i += 1
        return self.i % 3, 0.0, self.i == self.length, False, {}


@pytest.mark.spec("GYM-10", "GYM-4", "GYM-5")
def test_the_cap_ends_an_episode_as_a_truncation():
    calls = []

    def outcome(reward, terminated, truncated, info):
        calls.append(truncated)
        return None

    ag = Scripted([0, 1], seed=0)
    with pytest.warns(StepCapWarning, match=r"GYM-10.*max_steps=5"):
        log = train(ag, Forever(), 2, outcome=outcome, max_steps=5, progress=False)
    assert (log.outcomes, log.steps) == (["truncated", "truncated"], [5, 5])
    assert calls == [False] * 4 + [True] + [False] * 4 + [True]  # the outcome function sees the truncation
    assert ag.calls[6] == ("reset", 5) and ag.episode == ()  # the agent's episode is discarded
    with pytest.warns(StepCapWarning):
        timed = train(Scripted([0, 1], seed=0), Forever(), 2, outcome=sparse("penalty"), max_steps=3, progress=False)
    assert (timed.outcomes, timed.penalties, timed.steps) == (["penalty"] * 2, [1, 1], [3, 3])  # W-2's TimeOut


@pytest.mark.spec("GYM-10")
def test_an_episode_that_ends_at_the_cap_is_not_capped():
    with warnings.catch_warnings():
        warnings.simplefilter("error", StepCapWarning)
        log = train(xol.RandomAgent(2, seed=0), Forever(length=5), 1, max_steps=5, progress=False)
        assert log.outcomes == ["none"] and log.steps == [5]
        timed = gymnasium.wrappers.TimeLimit(Forever(), max_episode_steps=4)
        assert train(xol.RandomAgent(2, seed=0), timed, 1, max_steps=4, progress=False).outcomes == ["truncated"]
        assert train(xol.RandomAgent(2, seed=0), Forever(length=12), 1, max_steps=None, progress=False).steps == [12]
    with pytest.warns(StepCapWarning):
        assert train(xol.RandomAgent(2, seed=0), Forever(length=12), 1, max_steps=10, progress=False).steps == [10]


@pytest.mark.spec("GYM-10")
def test_the_default_cap():
    assert DEFAULT_MAX_STEPS == 100_000
    for f in (train, run_episode):
        assert inspect.signature(f).parameters["max_steps"].default == DEFAULT_MAX_STEPS
    with pytest.warns(StepCapWarning):
        log = train(xol.RandomAgent(2, seed=0), Forever(), 1, progress=False)  # never ends, yet returns
    assert log.steps == [100_000] and log.outcomes == ["truncated"]


@pytest.mark.spec("GYM-10")
@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "10", float("nan")])
def test_a_bad_cap_is_refused(bad):
    with pytest.raises(xol.ConfigError, match="GYM-10"):
        train(xol.RandomAgent(2, seed=0), Forever(), 1, max_steps=bad, progress=False)
    with pytest.raises(xol.ConfigError, match="GYM-10"):
        run_episode(xol.RandomAgent(2, seed=0), Forever(), max_steps=bad)


# --- GYM-6: seeds, GYM-12: table sizes, GYM-13: the plot --------------------------------


@pytest.mark.spec("GYM-6")
@pytest.mark.parametrize("bad", [-1, 1.5, "0", True, [0], np.float64(1.0)])
def test_a_bad_seed_is_refused_before_any_reset(bad):
    env = ScriptEnv([(1, 1.0, True, False)])
    with pytest.raises(xol.ConfigError, match="GYM-6"):
        train(xol.RandomAgent(2, seed=0), env, 1, seed=bad, progress=False)
    with pytest.raises(xol.ConfigError, match="GYM-6"):
        run_episode(xol.RandomAgent(2, seed=0), env, seed=bad)
    assert env.resets == []


@pytest.mark.spec("GYM-6")
def test_a_numpy_seed_is_its_int():
    env = ScriptEnv([(1, 1.0, True, False)])
    log = train(xol.RandomAgent(2, seed=0), env, 2, seed=np.int64(3), progress=False)
    assert env.resets == [3, None] and type(env.resets[0]) is int and log.seed == 3


@pytest.mark.spec("GYM-12")
def test_huge_discrete_spaces_are_refused_before_allocating():
    huge = ScriptEnv([], observation_space=spaces.Discrete(2**40))
    tracemalloc.start()
    try:
        with pytest.raises(xol.ConfigError, match=r"GYM-12.*observations=None"):
            make_agent(huge, xol.ImprovedPARP, seed=0)
        assert tracemalloc.get_traced_memory()[1] < 10 * 2**20  # nothing near a table was allocated
    finally:
        tracemalloc.stop()
    with pytest.raises(xol.ConfigError, match="GYM-12"):
        declared_observations(spaces.Discrete(MAX_RULES + 1))
    assert MAX_RULES == 10**7
    check_table_size(spaces.Discrete(MAX_RULES // 4), spaces.Discrete(4))  # exactly MAX_RULES rules: taken
    with pytest.raises(xol.ConfigError, match="GYM-12"):
        check_table_size(spaces.Discrete(MAX_RULES // 4 + 1), spaces.Discrete(4))
    # a lazy learner takes the huge space: rows only for the observations met
    ag = xol.ImprovedPARP(2, seed=0)
    assert train(
        ag, ScriptEnv([(2**39, 1.0, True, False)], observation_space=spaces.Discrete(2**40)), 1, progress=False
    ).outcomes == ["reward"]


@pytest.mark.spec("GYM-12", "GYM-1")
def test_a_huge_action_space_is_not_listed():
    wide = ScriptEnv([(1, 1.0, True, False)], action_space=spaces.Discrete(2**40))
    with pytest.raises(xol.ConfigError, match="GYM-12"):
        action_set(wide.action_space)
    with pytest.raises(xol.ConfigError, match="GYM-12"):
        make_agent(wide, seed=0)
    assert train(xol.RandomAgent(2, seed=0), wide, 2, progress=False).outcomes == ["reward", "reward"]
    with pytest.raises(xol.ConfigError, match="GYM-1"):
        train(xol.RandomAgent([0, 2**40], seed=0), wide, 1, progress=False)


@pytest.mark.spec("GYM-13")
def test_the_plots_labels_lie_inside_the_figure():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    log = TrainingLog(["penalty", "reward"] * 50, [0.0] * 100, [1] * 100, [0] * 100)
    ax = log.plot()
    fig = ax.figure
    FigureCanvasAgg(fig).draw()
    box = fig.bbox
    for label in (ax.xaxis.label, ax.yaxis.label):
        b = label.get_window_extent(fig.canvas.get_renderer())
        assert label.get_text() and box.x0 <= b.x0 and b.x1 <= box.x1 and box.y0 <= b.y0 and b.y1 <= box.y1, b


# --- The checks of issue 16 --------------------------------------------------------------


@pytest.mark.spec("GYM-4", "GYM-7")
def test_cliff_walking_improved_parp_succeeds_in_trials_200_to_600():
    # Issue 16: with the cliff as a penalty, >= 90 % of trials 200-600 succeed.
    # A success here is stricter: the goal reached without a fall on the way.
    env = make("CliffWalking-v1")
    for seed in (0, 1):
        log = train(make_agent(env, xol.ImprovedPARP, seed=seed), env, 600, seed=seed, progress=False)
        ok = [o == "reward" and p == 0 for o, p in zip(log.outcomes[200:600], log.penalties[200:600])]
        assert sum(ok) / len(ok) >= 0.9, (seed, sum(ok))


@pytest.mark.slow
@pytest.mark.spec("GYM-3", "GYM-7")
def test_blackjack_improved_parp_wins_more_than_random():
    # Issue 16: the win rate over the last 4,000 of 20,000 episodes, default
    # mapping (win: reward, loss: penalty, draw: nothing).  The random agent
    # wins about 0.28 (hitting and sticking at random); "clearly above" is
    # taken as at least 0.05 more, about ten standard errors of 4,000 games.
    env = make("Blackjack-v1")
    rates = {}
    for learner, episodes in ((xol.ImprovedPARP, 20_000), (xol.RandomAgent, 4_000)):  # random learns nothing
        log = train(make_agent(env, learner, seed=0), env, episodes, seed=0, progress=False)
        rates[learner.name] = log.success_rate(last=4000)
    assert 0.25 < rates["random"] < 0.32, rates
    assert rates["Improved PARP"] > rates["random"] + 0.05, rates
