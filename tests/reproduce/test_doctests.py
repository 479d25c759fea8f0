"""The examples in the reproduce modules' docstrings run and give what they show."""

import doctest
import importlib

import pytest

#: module -> the clause its examples illustrate
MODULES = {"xol.sim.reproduce": "REP-2", "xol.sim.reproduce.experiment": "REP-8"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.spec(c)) for n, c in MODULES.items()])
def test_docstring_examples(name):
    module = importlib.import_module(name)
    failed, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert attempted > 0 and failed == 0
