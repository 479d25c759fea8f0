"""γ schedules (spec/beyond.md GAM-4): worked values and refusals."""

import pytest

from xol.errors import ConfigError
from xol.gamma_schedule import constant, gamma_for_trial, linear, schedule_of, steps


@pytest.mark.spec("GAM-4")
def test_linear_moves_in_equal_steps_and_then_stays():
    s = linear(1.0, 0.5, trials=3)  # 1.0, 0.75, 0.5, then 0.5
    assert [s(t, ()) for t in range(5)] == [1.0, 0.75, 0.5, 0.5, 0.5]
    assert linear(0.2, 0.9, trials=1)(0, ()) == 0.9


@pytest.mark.spec("GAM-4")
def test_steps_take_the_largest_key_at_or_below_the_trial():
    s = steps({500: 0.5, 0: 1.0, 250: 0.8})
    assert [s(t, ()) for t in (0, 249, 250, 499, 500, 10**6)] == [1.0, 1.0, 0.8, 0.8, 0.5, 0.5]
    with pytest.raises(ConfigError, match="trial 0"):
        steps({10: 0.5})
    with pytest.raises(ConfigError):
        steps({0: 1.5})


@pytest.mark.spec("GAM-4")
def test_constant_callable_and_a_bad_value_before_the_trial():
    assert schedule_of(0.8)(7, ()) == 0.8
    assert schedule_of({"miss": 0.2})(0, ()) == {"miss": 0.2}
    last_two = schedule_of(lambda t, outs: 1.0 if list(outs[-2:]) != ["reward", "reward"] else 0.5)
    assert gamma_for_trial(last_two, 3, ["penalty", "reward", "reward"]) == 0.5
    with pytest.raises(ConfigError) as info:
        gamma_for_trial(lambda t, outs: 1.2, 0, ())
    assert info.value.clause == "GAM-4"
    with pytest.raises(ConfigError):
        constant(-0.1)


@pytest.mark.spec("GAM-4")
def test_the_gym_loop_applies_the_schedule_before_each_episode():
    from xol.gamma_schedule import linear
    from xol.sim.gym import make, make_agent, train

    env = make("FrozenLake-v1", is_slippery=False)
    agent = make_agent(env, seed=1)
    seen = []
    real = agent.set_gamma
    agent.set_gamma = lambda g: (seen.append(g), real(g))[1]
    train(agent, env, 5, seed=0, progress=False, gamma=linear(1.0, 0.6, trials=5))
    assert [round(g, 10) for g in seen] == [1.0, 0.9, 0.8, 0.7, 0.6]
    assert agent.gamma == 0.6
    with pytest.raises(ConfigError) as info:
        train(agent, env, 1, seed=0, progress=False, gamma=lambda t, outs: 2.0)
    assert info.value.clause == "GAM-4"
    from xol import QLearning

    with pytest.raises(ConfigError, match="set_gamma"):
        train(make_agent(env, QLearning, seed=0), env, 1, progress=False, gamma=0.5)
