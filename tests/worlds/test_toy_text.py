"""The toy-text adapter's outcome mapping (WLD-10, WLD-11)."""

import pytest

import xol
from xol.sim.toy_text import make_env, map_outcome, run_episode


@pytest.mark.spec("WLD-10")
@pytest.mark.parametrize(
    "env_id,reward,terminated,truncated,expected",
    [
        ("FrozenLake-v1", 1.0, True, False, ("reward", None)),
        ("FrozenLake-v1", 0.0, True, False, ("penalty", "hole")),
        ("FrozenLake-v1", 0.0, False, False, (None, None)),
        ("FrozenLake-v1", 0.0, False, True, (None, None)),
        ("CliffWalking-v1", -1.0, False, False, (None, None)),
        ("CliffWalking-v1", -100.0, False, False, ("penalty", "cliff")),
        ("CliffWalking-v1", -1.0, True, False, ("reward", None)),
        ("Taxi-v4", -1.0, False, False, (None, None)),
        ("Taxi-v4", -10.0, False, False, ("penalty", "illegal")),
        ("Taxi-v4", 20.0, True, False, ("reward", None)),
        ("Taxi-v4", -1.0, False, True, (None, None)),
    ],
)
def test_mapping(env_id, reward, terminated, truncated, expected):
    step = map_outcome(env_id, reward, terminated, truncated)
    assert (step.outcome, step.kind) == expected
    if truncated and expected == (None, None):
        timed = map_outcome(env_id, reward, terminated, truncated, timeout_penalty=True)
        assert (timed.outcome, timed.kind) == ("penalty", "timeout")


@pytest.mark.spec("WLD-10")
def test_unknown_environment():
    with pytest.raises(xol.ConfigError, match="WLD-10"):
        map_outcome("MountainCar-v0", 0.0, False, False)
    with pytest.raises(xol.ConfigError, match="WLD-10"):
        make_env("MountainCar-v0")


@pytest.mark.spec("WLD-11", "WLD-10")
def test_cliff_ends_the_agents_episode_not_the_environments():
    env = make_env("CliffWalking-v1", max_steps=30)
    ag = xol.ImprovedPARP(4, seed=0, observations=48)
    kinds = []
    for i in range(20):
        kinds += run_episode(env, "CliffWalking-v1", ag, seed=i)["penalties"]
        assert ag.episode == ()  # every environment episode leaves no agent episode open
    assert "cliff" in kinds and int(ag.n_penalty.sum()) >= kinds.count("cliff")
    env.close()


@pytest.mark.spec("WLD-10")
def test_learners_solve_deterministic_frozen_lake():
    env = make_env("FrozenLake-v1", max_steps=100, is_slippery=False)
    ag = xol.ProfitSharing(4, seed=0, observations=16)
    results = [run_episode(env, "FrozenLake-v1", ag, seed=i) for i in range(200)]
    assert sum(r["success"] for r in results[-50:]) >= 45
    env.close()


# --- The wall trap of non-slippery FrozenLake: under known="selected" only (L-9) ----
#
# 4x4 map SFFF/FHFH/FFFH/HFFG, actions 0 left, 1 down, 2 right, 3 up.  From the
# start 0, left and up bump into the wall (0 -> 0); right leads to 1, down to 4;
# 1.down and 4.right fall into the hole 5.
LEFT, DOWN, RIGHT, UP = range(4)


def _two_holes(agent):
    """0.left, 0.right, 1.down -> hole; then 0.down, 4.right -> hole."""
    for s, a in [(0, LEFT), (0, RIGHT), (1, DOWN)]:
        agent.take(s, a)
    agent.end_episode("penalty", kind="hole")
    for s, a in [(0, DOWN), (4, RIGHT)]:
        agent.take(s, a)
    agent.end_episode("penalty", kind="hole")


def _bump(agent, steps=100):
    for _ in range(steps):
        assert agent.act(0) in (LEFT, UP)


@pytest.mark.spec("KNOW-1", "PEN-4", "PRJE-3", "SEL-5", "PAPS-1", "IPARP-2", "PARP-1")
@pytest.mark.parametrize("learner", [xol.ImprovedPARP, xol.PAPS, xol.PARP])
def test_an_untried_way_out_keeps_its_state_safe_so_the_wall_trap_does_not_form(learner):
    # By default every action at a met state is known (KNOW-1).  1 and 4 each
    # have three untried actions, which are neither penalty rules nor
    # irrational (PEN-4): neither is a penalty state, so only the rules that
    # fell into the hole are judged, and nothing at 0 is.
    ag = learner(4, seed=0, observations=16)
    _two_holes(ag)
    assert ag.policy(0) == {LEFT: 0.25, DOWN: 0.25, RIGHT: 0.25, UP: 0.25}  # no candidate, every level 0
    assert ag.policy(1)[DOWN] == 0.0 and ag.policy(4)[RIGHT] == 0.0  # the two holes' rules are avoided
    assert ag.policy(1)[LEFT] == ag.policy(1)[RIGHT] == ag.policy(1)[UP] == pytest.approx(1 / 3)


@pytest.mark.spec("KNOW-3", "PRJE-3", "PEN-2", "SEL-5", "PL-1", "PL-6", "WLD-10")
def test_frozen_lake_wall_trap_under_the_selected_reading_and_either_timeout_mapping():
    # known="selected": 1 and 4 each know one rule, which fell into the hole, so
    # each is a penalty state (PEN-2 over known rules, PRJE-3) and both ways out
    # of 0 are judged: PL(0.right) = PL(0.down) = 1/1.  0.left leads back to 0
    # only, and 0 is no penalty state while 0.left itself is not a penalty rule
    # (least fixpoint), so it is never judged by a hole; 0.up was never
    # selected (PL 0, PL-1).
    ag = xol.ImprovedPARP(4, xol.ImprovedPARPConfig(known="selected"), seed=0, observations=16)
    _two_holes(ag)
    levels = lambda: [ag.penalty_level(0, a) for a in range(4)]  # noqa: E731
    assert levels() == [0.0, 1.0, 1.0, 0.0]
    assert ag.policy(0) == {LEFT: 0.5, DOWN: 0.0, RIGHT: 0.0, UP: 0.5}  # SEL-5: least PL, compared exactly
    # Default mapping: the timeout is discarded, nothing is learned, the exits'
    # PL stays 1 because they are never selected again: the wall for good.
    _bump(ag)
    ag.reset_episode()
    assert levels()[1:3] == [1.0, 1.0] and ag.policy(0) == {LEFT: 0.5, DOWN: 0.0, RIGHT: 0.0, UP: 0.5}
    # timeout_penalty=True: each timeout judges the wall rule it ended on (and,
    # once every rule at 0 is a penalty rule, every wall rule of the episode),
    # with Np growing by its selections there (PL-6).  But 0.left was also
    # selected in the first, unjudged, episode, and 0.up in the discarded one,
    # so their PL = Np / N stays below 1, while the exits sit at exactly 1: the
    # least level is still a wall, however many timeouts follow.
    for _ in range(6):
        _bump(ag)
        ag.end_episode("penalty", kind="timeout")
        lv = levels()
        assert lv[1:3] == [1.0, 1.0] and max(lv[LEFT], lv[UP]) < 1.0
        assert ag.policy(0)[DOWN] == ag.policy(0)[RIGHT] == 0.0


@pytest.mark.spec("WLD-10", "PAPS-4", "KNOW-3")
def test_frozen_lake_timeouts_as_penalties_free_paps_from_the_wall():
    # known="selected".  PAPS marks for good and, once every rule at 0 is
    # marked, takes the least PS[-]: a timeout gives its last wall rule the
    # whole penalty (credit 1), while the exits got only ratio**k from holes k
    # steps later.
    ag = xol.PAPS(4, xol.PAPSConfig(known="selected"), seed=0, observations=16)
    _two_holes(ag)
    assert ag.policy(0) == {LEFT: 0.5, DOWN: 0.0, RIGHT: 0.0, UP: 0.5}
    for _ in range(4):
        if ag.policy(0)[LEFT] + ag.policy(0)[UP] < 1.0:
            break
        _bump(ag, 20)
        ag.end_episode("penalty", kind="timeout")
    assert ag.policy(0)[DOWN] + ag.policy(0)[RIGHT] == 1.0


@pytest.mark.spec("WLD-10", "GYM-7")
@pytest.mark.parametrize(
    "env_id,reward,terminated,expected",
    [
        ("FrozenLake8x8-v1", 0.0, True, ("penalty", "hole")),
        ("CliffWalkingSlippery-v1", -100.0, False, ("penalty", "cliff")),
        ("Blackjack-v1", -1.0, True, ("penalty", "loss")),
        ("Blackjack-v1", 1.0, True, ("reward", None)),
        ("Blackjack-v1", 0.0, True, (None, None)),
    ],
)
def test_the_other_toy_text_ids_are_mapped_by_their_presets(env_id, reward, terminated, expected):
    # Issue 16: these ids were refused with WLD-10 before the presets.
    step = map_outcome(env_id, reward, terminated, False)
    assert (step.outcome, step.kind) == expected
    env = make_env(env_id, max_steps=50)
    result = run_episode(env, env_id, xol.ImprovedPARP(env.action_space.n, seed=0), seed=0)
    assert result["steps"] >= 1
    env.close()
