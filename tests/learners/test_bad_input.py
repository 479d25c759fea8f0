"""Bad input to a learner is rejected, never answered silently (ERR-1, RULE-2, AG-4, AG-7, AG-9, PL-4)."""

import math

import numpy as np
import pytest

import xol
from tests.learners.strategies_learners import LEARNERS

NAN = float("nan")


@pytest.mark.spec("RULE-2", "AG-8")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_nan_observation_is_rejected_not_a_new_state_each_step(cls):
    # Each float("nan") is unequal to every other, so as a dict key it would be
    # a fresh state at every step: three selections at "one" state would be
    # three unrelated rules.  RULE-2 says such a value must be rejected.
    ag = cls(["a", "b"], seed=0)
    for call in (
        lambda: ag.take(float("nan"), "a"),
        lambda: ag.act(float("nan")),
        lambda: ag.policy(float("nan")),
        lambda: ag.act(np.float64("nan")),
    ):
        with pytest.raises(xol.SpecError, match="RULE-2"):
            call()
    assert ag.episode == () and ag.index.capacity == 0  # no row was made
    with pytest.raises(xol.ConfigError, match="RULE-2"):
        cls(["a", "b"], seed=0, observations=["x", NAN])


@pytest.mark.spec("RULE-2", "AG-10")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_nan_action_is_rejected(cls):
    with pytest.raises(xol.SpecError, match="RULE-2"):
        cls([NAN, "b"], seed=0)


@pytest.mark.spec("AG-7", "ERR-1")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_negative_seed_is_a_config_error(cls):
    # numpy's own ValueError is not an xol.SpecError (ERR-1)
    with pytest.raises(xol.ConfigError, match="AG-7"):
        cls(2, seed=-1)


@pytest.mark.spec("AG-9", "IPARP-7", "PL-4")
@pytest.mark.parametrize("bad", [-0.01, 1.01, math.nan, math.inf, "0.5", None, True])
def test_gamma_out_of_range_is_a_config_error_at_construction(bad):
    # AG-9: a configuration rejects an out-of-range value with a ConfigError
    # (a SpecError too); the message still cites PL-4.
    with pytest.raises(xol.ConfigError, match="PL-4"):
        xol.ImprovedPARPConfig(gamma=bad)
    with pytest.raises(xol.ConfigError, match="PL-4"):
        xol.ImprovedPARPConfig().replace(gamma=bad)


@pytest.mark.spec("AG-9", "PSL-1", "QL-1")
def test_config_numbers_bool_rejected_numpy_reals_accepted():
    with pytest.raises(xol.ConfigError):
        xol.ProfitSharingConfig(initial_weight=True)  # a bool is no weight
    assert xol.ProfitSharingConfig(initial_weight=np.float32(0.5)).initial_weight == 0.5
    cfg = xol.QLearningConfig(reward=np.float32(2.0), penalty=np.float64(-1.0))
    assert xol.QLearning(2, cfg, seed=0).config.reward == 2.0
    with pytest.raises(xol.ConfigError, match="AG-9"):
        xol.QLearningConfig(reward=np.float32("nan"))


@pytest.mark.spec("AG-4", "AG-11", "ERR-1")
@pytest.mark.parametrize("cls", LEARNERS, ids=lambda c: c.__name__)
def test_rule_of_an_unknown_action_is_an_xol_error(cls):
    ag = cls(["a", "b"], seed=0)
    ag.take("x", "a")
    with pytest.raises(xol.ObservationError, match="AG-4"):
        ag.rule("x", "z")
    with pytest.raises(xol.ObservationError, match="AG-4"):
        ag.rule("x", ["a"])
