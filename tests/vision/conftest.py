"""Shared fixtures of the vision tests: one default camera and a few fixed scenes."""

import math

import numpy as np
import pytest

from xol.sim.soccer import Poses, SoccerConfig
from xol.sim.vision import Camera, Vision, camera_config


@pytest.fixture(scope="session")
def config():
    return SoccerConfig()


@pytest.fixture(scope="session")
def camera(config):
    return Camera(config, camera_config("none"))


@pytest.fixture(scope="session")
def vision(camera):
    return Vision(camera)


@pytest.fixture
def start(config):
    """The configured initial poses (SOC-3)."""
    return Poses(config.learner_0_start, config.learner_1_start, config.opponent_start, config.ball_start)


@pytest.fixture
def scene():
    """Three robots well apart, headings in three quadrants, the ball in the open."""
    return Poses((-0.8, 0.4, 0.3), (0.5, -0.2, 2.5), (0.1, 0.7, -math.pi / 2), (0.9, 0.6))


@pytest.fixture
def rng():
    return np.random.default_rng(0)
