"""The package says it carries type hints (PEP 561): ``py.typed`` is shipped beside ``xol/__init__.py``."""

from importlib.resources import files


def test_py_typed_marker_is_installed_with_the_package():
    assert files("xol").joinpath("py.typed").is_file()
