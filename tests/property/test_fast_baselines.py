"""The fast ``act`` of Q-learning, the random agent and PARP equals their spec forms, bit for bit (AG-3, QL-2, PARP-3).

Two agents with the same seed, one built inside :func:`xol.fast_paths.spec_paths`
(so that its ``act`` is :meth:`xol.Agent.act` over ``_distribution`` and
``_record``), are driven by the same random program; after every step their
actions, tables (bytes, so a signed zero counts), episodes and generator
states must be identical, and ``act`` must return what ``act_spec`` returns.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xol
from tests.learners.strategies_learners import state_of
from tests.property.test_fast_paths import _drive as drive
from xol.fast_paths import spec_paths

ACTS = ["a", "b", "c", "d"]
FEW = ["x", "y", 0, np.int64(0), 5]

CONFIGS = {
    xol.QLearning: [
        None,
        xol.QLearningConfig(epsilon=0.0),
        xol.QLearningConfig(epsilon=1.0),
        xol.QLearningConfig(epsilon=0.37, alpha=1.0, discount=1.0),
        xol.QLearningConfig(step_reward=-0.01, discount=0.0, initial_q=0.5),
        xol.QLearningConfig(initial_q=-0.0, step_reward=-0.0, reward=0.0, penalty=-0.0),
        xol.QLearningConfig(alpha=0.3, reward=2.5, penalty=-7.0, epsilon=0.05),
    ],
    xol.RandomAgent: [None],
    xol.PARP: [
        None,
        xol.PARPConfig(selection="rpm"),
        xol.PARPConfig(mark="fig2-closed"),
        xol.PARPConfig(known="selected"),
        xol.PARPConfig(mark="fig2-closed", known="selected", selection="rpm"),
        xol.PARPConfig(mark="fig2-literal"),
        xol.PARPConfig(mark="fig2-literal", known="selected", selection="rpm"),
    ],
}
LEARNERS = list(CONFIGS)

op = st.one_of(
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("act"), st.sampled_from(FEW)),
    st.tuples(st.just("take"), st.sampled_from(FEW), st.sampled_from(ACTS)),
    st.tuples(st.just("end"), st.sampled_from(["reward", "penalty"])),
    st.tuples(st.just("reset")),
    st.tuples(st.just("pickle")),
)


def _pair(cls, config, seed, observations=None):
    fast = cls(ACTS, config, seed=seed, observations=observations)
    with spec_paths():
        spec = cls(ACTS, config, seed=seed, observations=observations)
    assert not fast._plain and spec._plain
    return fast, spec


def _drive(fast, spec, program, states):
    return drive(fast, spec, program, states, policy_spec=False)  # the baselines' policy is their spec form


@pytest.mark.spec("AG-3", "AG-4", "QL-2", "QL-3", "QL-4", "RND-1", "PARP-3", "PARP-4", "SEL-7")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@settings(max_examples=80)
@given(data=st.data(), program=st.lists(op, min_size=20, max_size=200), seed=st.integers(0, 2**16))
def test_fast_act_and_the_spec_path_agree_after_every_step(cls, data, program, seed):
    fast, spec = _pair(cls, data.draw(st.sampled_from(CONFIGS[cls])), seed)
    _drive(fast, spec, program, FEW)


@pytest.mark.spec("AG-3", "AG-8", "QL-2", "QL-4", "RND-1", "PARP-3")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@settings(max_examples=30)
@given(
    program=st.lists(
        st.one_of(
            st.tuples(st.just("act"), st.sampled_from([0, 1, 2, np.int64(1), np.uint8(2), np.int32(0)])),
            st.tuples(st.just("take"), st.integers(0, 2), st.sampled_from(ACTS)),
            st.tuples(st.just("end"), st.sampled_from(["reward", "penalty"])),
        ),
        min_size=20,
        max_size=150,
    ),
    seed=st.integers(0, 2**16),
)
def test_fast_act_on_a_declared_count_space_with_numpy_observations(cls, program, seed):
    # Gymnasium's Discrete and the soccer env give numpy integers: the same rows as the ints.
    fast, spec = _pair(cls, None, seed, observations=3)
    _drive(fast, spec, program, [0, 1, 2])


@pytest.mark.spec("AG-3")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@settings(max_examples=40)
@given(program=st.lists(op, min_size=5, max_size=80), seed=st.integers(0, 2**16))
def test_act_returns_what_act_spec_returns(cls, program, seed):
    # act_spec is literally sample(policy(observation), rng), then take.
    a, b = cls(ACTS, seed=seed), cls(ACTS, seed=seed)
    for o in program:
        if o[0] == "act":
            assert a.act(o[1]) == b.act_spec(o[1])
        elif o[0] == "end" and a.episode:
            a.end_episode(o[1])
            b.end_episode(o[1])
        assert state_of(a) == state_of(b)


@pytest.mark.spec("AG-3", "QL-2", "PARP-3")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
@pytest.mark.parametrize("hook", ["_distribution", "_record"])
def test_a_subclass_that_overrides_a_hook_takes_the_plain_path(cls, hook):
    calls = []

    def wrapped(self, *args):
        calls.append(hook)
        return getattr(cls, hook)(self, *args)

    sub = type("Sub", (cls,), {hook: wrapped})
    ag = sub(ACTS, seed=0)
    assert ag._plain
    ag.act("x")
    assert calls == [hook]


@pytest.mark.spec("QL-4")
def test_the_fast_walk_follows_the_greedy_actions_at_epsilon_zero():
    # epsilon 0: only the actions of greatest Q have probability, shared equally (QL-4).
    ql = xol.QLearning(ACTS, xol.QLearningConfig(epsilon=0.0, alpha=1.0), seed=1)
    ql.q[ql._row("s")] = [0.0, 2.0, 2.0, 1.0]
    picks = set()
    for _ in range(200):
        ql.reset_episode()  # one rule an episode: no QL-2 update moves the row
        picks.add(ql.act("s"))
    assert picks == {"b", "c"}


@pytest.mark.spec("AG-3", "PARP-3")
def test_parp_tables_written_in_place_are_seen_after_tables_changed():
    # The walks PARP keeps within an episode are derived data: an in-place write and
    # tables_changed(), or an assignment, must reach the next act (L-8).
    fast, spec = _pair(xol.PARP, None, 5)
    # xa and ya rational, so the policy at x is "a" alone; then xa is judged a penalty rule by hand.
    program = [("take", "x", "a"), ("take", "y", "a"), ("end", "reward"), ("act", "x")]
    fast, spec = _drive(fast, spec, program, ["x", "y"])
    assert fast.policy("x")["a"] == 1.0
    for ag in (fast, spec):
        ag.penalty_rules.add(ag.rule("x", "a"))  # in place
        ag.tables_changed()
    fast, spec = _drive(fast, spec, [("act", "x")] * 20, ["x"])
    for ag in (fast, spec):
        ag.penalty_rules = set()  # assigned
    _drive(fast, spec, [("act", "x")] * 20 + [("end", "penalty"), ("act", "x")], ["x"])


@pytest.mark.spec("AG-3")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_an_agent_pickled_before_the_fast_act_existed_still_acts_the_same(cls):
    # Its state has none of the fast path's attributes: they are made again on loading.
    fast, spec = _pair(cls, None, 2)
    fast, spec = _drive(fast, spec, [("act", "x"), ("act", "y"), ("end", "penalty"), ("act", "x")], ["x"])
    state = {k: v for k, v in fast.__dict__.items() if k not in ("_plain", "_cumulative", "_policy_walks")}
    old = cls.__new__(cls)
    old.__setstate__(state)
    _drive(old, spec, [("act", "x"), ("act", "y"), ("end", "reward"), ("act", "y")] * 5, ["x", "y"])
