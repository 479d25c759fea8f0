"""The examples in the vision modules' docstrings run and give what they show."""

import doctest
import importlib

import pytest

#: module -> the clause its examples illustrate
MODULES = {
    "__init__": "VIS-8",
    "colours": "VIS-3",
    "markers": "VIS-8",
    "measure": "VIS-9",
    "protocol": "UDP-1",
    "camera_loop": "VIS-12",
}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.spec(c)) for n, c in MODULES.items()])
def test_docstring_examples(name):
    module = importlib.import_module("xol.sim.vision" if name == "__init__" else f"xol.sim.vision.{name}")
    failed, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert attempted > 0 and failed == 0
