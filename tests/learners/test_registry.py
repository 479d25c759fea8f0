"""The learner registry: one table, read by every tool that builds a learner (REG-1)."""

import dataclasses

import numpy as np
import pytest

import xol
from xol.errors import ConfigError
from xol.registry import LearnerEntry, register, registered, unregister


@dataclasses.dataclass(frozen=True)
class ToyConfig(xol.RandomConfig):
    """A configuration with a cut, so that the toy takes gamma."""

    gamma: float = 0.5


class Toy(xol.RandomAgent):
    """A random agent under another name: the learner a test registers."""

    Config = ToyConfig


TOY = LearnerEntry("toy", Toy, "Toy", code=99)


@pytest.mark.spec("REG-1")
def test_one_entry_per_learner():
    assert list(xol.LEARNERS) == ["profit_sharing", "rpm", "parp", "paps", "improved_parp", "q_learning", "random"]
    assert [e.cls.__name__ for e in xol.LEARNERS.values()] == [
        "ProfitSharing",
        "RPM",
        "PARP",
        "PAPS",
        "ImprovedPARP",
        "QLearning",
        "RandomAgent",
    ]
    assert {k for k, e in xol.LEARNERS.items() if e.takes_gamma} == {"improved_parp"}
    for entry in xol.LEARNERS.values():
        assert entry.config is entry.cls.Config
    # the reproduction's stream codes, as REP-4 fixes them
    assert {k: e.code for k, e in xol.LEARNERS.items() if e.code} == {
        "improved_parp": 1,
        "paps": 2,
        "parp": 3,
        "q_learning": 4,
        "random": 5,
    }
    assert xol.PAPER_GAMMA == xol.ImprovedPARPConfig().gamma == 0.8


@pytest.mark.spec("REG-1")
def test_make_learner_builds_the_class_with_its_config():
    agent = xol.make_learner("improved_parp", 3, seed=7, observations=5, gamma=0.6)
    same = xol.ImprovedPARP(3, xol.ImprovedPARPConfig(gamma=0.6), seed=7, observations=5)
    assert type(agent) is xol.ImprovedPARP and agent.config == same.config
    assert [agent.act(0) for _ in range(20)] == [same.act(0) for _ in range(20)]
    assert xol.make_learner("random", ["a", "b"], seed=None).config == xol.RandomConfig()


@pytest.mark.spec("REG-1")
def test_unknown_or_taken_is_rejected():
    with pytest.raises(ConfigError) as e:
        xol.make_learner("sarsa", 3, seed=0)
    assert e.value.clause == "REG-1"
    for clash in (
        LearnerEntry("parp", Toy, "Toy"),
        LearnerEntry("toy", Toy, "PARP"),
        LearnerEntry("toy", Toy, "Toy", code=1),
        LearnerEntry("toy", xol.RandomAgent, "Toy"),
    ):
        with pytest.raises(ConfigError) as e:
            register(clash)
        assert e.value.clause == "REG-1"
    with pytest.raises(ConfigError):
        unregister("toy")
    with pytest.raises(ConfigError):
        LearnerEntry("Toy", Toy, "Toy")
    with pytest.raises(TypeError):
        xol.LEARNERS["toy"] = TOY  # read-only: register() is the way in
    assert "toy" not in xol.LEARNERS


@pytest.mark.spec("REG-1")
def test_a_registered_learner_is_available_everywhere(tmp_path):
    """Registering a toy learner makes it a learner of compare, reproduce, the adapter and the benchmarks."""
    from bench.bench_learners import decisions_per_second
    from xol.conformance.adapter import ReferenceAdapter
    from xol.sim import compare
    from xol.sim.reproduce import Job, run_job
    from xol.sim.reproduce.cli import build_parser, experiment_from_args
    from xol.sim.reproduce.experiment import METHODS, learner_configs, method_label

    with registered(TOY):
        assert xol.LEARNERS["toy"] is TOY and TOY.takes_gamma
        # xol compare
        assert compare._check_arguments(["Toy"], [0.5], compare.PRESETS["quick"]) is None
        assert compare.agent_names(["Toy"], [0.0, 0.8]) == [("Toy γ=0", "Toy", 0.0), ("Toy γ=0.8", "Toy", 0.8)]
        rows, _ = compare.learning_task(("MDP", 10, 0, 4, 20, compare.agent_names(["Toy"], [0.3])))
        assert rows[0]["agent"] == "Toy γ=0.3"
        # xol reproduce --methods
        args = build_parser().parse_args(["--preset", "test", "--methods", "toy", "random", "--gammas", "0.3"])
        exp = experiment_from_args(args)
        assert exp.arms() == [("random", None), ("toy", 0.3)] and METHODS["toy"] == 99
        assert "toy" in learner_configs() and method_label("toy", 0.3) == "Toy γ=0.3"
        result = run_job(Job("toy", 0.3, 0, exp.job.replace(trials=2, block=1)))
        assert result["status"] == "complete" and result["learner_config"]["gamma"] == "0.3"
        # the conformance adapter
        adapter = ReferenceAdapter()
        assert adapter.handle(
            {"cmd": "create", "seq": 1, "agent": "a", "learner": "Toy", "actions": [0, 1], "config": {"gamma": 0.2}}
        ) == {"seq": 1, "result": {}}
        assert adapter.handle({"cmd": "policy", "seq": 2, "agent": "a", "observation": 0}) == {
            "seq": 2,
            "result": {"distribution": [0.5, 0.5]},
        }
        # the benchmarks
        world = compare.sparse_world(10, 0)
        rate, trials = decisions_per_second("Toy", world, 50)
        assert rate > 0 and trials >= 1
    assert "toy" not in xol.LEARNERS and "toy" not in METHODS
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--methods", "toy"])


@pytest.mark.spec("REG-1")
def test_the_vision_host_takes_its_learners_from_the_registry():
    from xol.sim.vision.learners import make_learner

    agent = make_learner("improved_parp", None, [3, 0], 9000)
    assert agent.config.gamma == xol.PAPER_GAMMA and agent.n_actions == 7
    assert isinstance(make_learner("q_learning", 0.5, np.random.default_rng(0), 9000), xol.QLearning)
    with pytest.raises(ConfigError) as e:
        make_learner("sarsa", None, 0, 9000)
    assert e.value.clause == "VIS-12"


@pytest.mark.spec("AG-9b")
def test_make_learner_and_make_agent_refuse_a_field_the_learner_does_not_have():
    import gymnasium

    from xol.sim.gym import make_agent

    with pytest.raises(ConfigError) as e:
        xol.make_learner("paps", 2, seed=0, gamma=0.5)  # PAPS has no cut
    assert e.value.clause == "AG-9b" and "'gamma'" in str(e.value)
    with pytest.raises(ConfigError) as e:
        make_agent(gymnasium.make("FrozenLake-v1"), xol.PAPS, gamma=0.5)
    assert e.value.clause == "AG-9b"
    assert xol.make_learner("improved_parp", 2, seed=0, gamma=0.5).config.gamma == 0.5  # a field it has
