"""The examples in the soccer modules' docstrings run and give what they show."""

import doctest
import importlib

import pytest

#: module -> the clause its examples illustrate
MODULES = {
    "config": "SOC-2",
    "geometry": "SOC-11",
    "observation": "SOC-10",
    "opponent": "SOC-8",
    "outcome": "SOC-12",
    "env": "SOC-15",
    "gym_env": "SOC-16",
}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.spec(c)) for n, c in MODULES.items()])
def test_docstring_examples(name):
    module = importlib.import_module(f"xol.sim.soccer.{name}")
    failed, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert attempted > 0 and failed == 0
