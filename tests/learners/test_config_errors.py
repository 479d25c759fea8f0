"""Bad configuration values are rejected at construction (AG-9, IPARP-7, QL-1, PL-4)."""

import math

import pytest

import xol


@pytest.mark.spec("AG-9")
@pytest.mark.parametrize(
    "config_cls", [xol.ProfitSharingConfig, xol.PARPConfig, xol.PAPSConfig, xol.ImprovedPARPConfig]
)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -1.0, 0.0, "1", True])
def test_reward_magnitude_rejected(config_cls, bad):
    with pytest.raises(xol.ConfigError, match="AG-9"):
        config_cls(reward=bad)


@pytest.mark.spec("AG-9")
@pytest.mark.parametrize("bad", [math.nan, -math.inf, 0.0])
def test_paps_penalty_magnitude_rejected(bad):
    with pytest.raises(xol.ConfigError, match="AG-9"):
        xol.PAPSConfig(penalty=bad)


@pytest.mark.spec("IPARP-7", "PL-4")
@pytest.mark.parametrize("bad", [-0.01, 1.01, math.nan, math.inf, "0.5", None])
def test_gamma_outside_unit_interval(bad):
    with pytest.raises(xol.SpecError, match="PL-4"):
        xol.ImprovedPARPConfig(gamma=bad)


@pytest.mark.spec("IPARP-7")
@pytest.mark.parametrize("good", [0, 0.0, 0.5, 1, 1.0])
def test_gamma_inside_unit_interval(good):
    assert xol.ImprovedPARP(2, xol.ImprovedPARPConfig(gamma=good), seed=0).gamma == float(good)


@pytest.mark.spec("QL-1", "AG-9")
@pytest.mark.parametrize(
    "field,bad",
    [
        ("alpha", 0.0),
        ("alpha", 1.5),
        ("discount", -0.1),
        ("epsilon", 2.0),
        ("reward", math.nan),
        ("penalty", math.nan),
        ("step_reward", math.inf),
        ("initial_q", "0"),
    ],
)
def test_q_learning_config(field, bad):
    with pytest.raises(xol.ConfigError):
        xol.QLearningConfig(**{field: bad})
    assert xol.QLearningConfig().reward == 1.0 and xol.QLearningConfig().penalty == -1.0


@pytest.mark.spec("AG-9", "PSL-2")
def test_ratio_competing_selection_counting_confidence():
    for kw in ({"ratio": 0.0}, {"ratio": 1.5}, {"ratio": math.nan}, {"competing": -1}, {"competing": 1.5}):
        with pytest.raises(xol.ConfigError):
            xol.ProfitSharingConfig(**kw)
    with pytest.raises(xol.ConfigError):
        xol.ImprovedPARPConfig(selection="greedy")
    with pytest.raises(xol.ConfigError, match="PL-7"):
        xol.ImprovedPARPConfig(counting="twice")
    for c in (0.0, 1.0, math.nan):
        with pytest.raises(xol.ConfigError, match="PARP-7"):
            xol.PARPConfig(confidence=c)
    with pytest.raises(xol.ConfigError):
        xol.ProfitSharingConfig(initial_weight=-1.0)
    cfg = xol.ImprovedPARPConfig().replace(gamma=0.3)
    assert cfg.gamma == 0.3
    with pytest.raises(xol.ConfigError, match="AG-9"):
        cfg.replace(gama=0.3)


@pytest.mark.spec("PARP-7")
@pytest.mark.parametrize("bad", [0.0, 1.0, -0.5, 1.5, math.nan, math.inf, -math.inf, True, "0.9", None])
def test_parp_confidence_outside_the_open_unit_interval_is_a_config_error(bad):
    with pytest.raises(xol.ConfigError, match="PARP-7") as err:
        xol.PARPConfig(confidence=bad)
    assert "confidence" in str(err.value)
    with pytest.raises(xol.ConfigError, match="PARP-7"):
        xol.PARPConfig().replace(confidence=bad)


@pytest.mark.spec("PARP-4a", "AG-9", "AG-9b")
@pytest.mark.parametrize("bad", ["wilson-upper", "Point", "wilson_lower", "", None, 0.5, ("point",)])
def test_a_parp_level_other_than_the_two_is_a_config_error(bad):
    assert xol.PARPConfig().level == "wilson-lower" and xol.PARPConfig(level="point").level == "point"
    with pytest.raises(xol.ConfigError, match=r"\[PARP-4a\]") as err:
        xol.PARPConfig(level=bad)
    assert "level" in str(err.value)
    with pytest.raises(xol.ConfigError, match=r"\[PARP-4a\]"):
        xol.PARPConfig().replace(level=bad)
    # by name, as the conformance create and make_learner give it: a field of PARP's, checked by PARP-4a
    with pytest.raises(xol.ConfigError, match=r"\[PARP-4a\]"):
        xol.make_learner("parp", ["a", "b"], seed=0, level=bad)
    # and a field of PARP's alone (AG-9b)
    with pytest.raises(xol.ConfigError, match=r"\[AG-9b\]"):
        xol.make_learner("improved_parp", ["a", "b"], seed=0, level="point")


@pytest.mark.spec("PRJ-6", "AG-9")
@pytest.mark.parametrize("config_cls", [xol.PARPConfig, xol.PAPSConfig, xol.ImprovedPARPConfig])
@pytest.mark.parametrize("bad", ["Fig2", "fig 2", "s2", "", None, 2.1, ("fig2",)])
def test_a_mark_other_than_the_three_is_a_config_error(config_cls, bad):
    assert config_cls().mark == "s2.1" and config_cls(mark="fig2-literal").mark == "fig2-literal"
    assert config_cls(mark="fig2-closed").mark == "fig2-closed"
    with pytest.raises(xol.ConfigError, match=r"\[PRJ-6\]") as err:
        config_cls(mark=bad)
    assert "mark" in str(err.value)
    with pytest.raises(xol.ConfigError, match=r"\[PRJ-6\]"):
        config_cls().replace(mark=bad)
