"""Every public callable of the API has a docstring of its own (issue 17).

The API reference documents each module's public names (its ``__all__``,
or the public names it defines); a class, a function, and a method or
property that a public class defines, must say what it is.  Attributes and
constants are checked on the built site (``test_docs.py``), where a missing
description shows as an empty entry.
"""

from __future__ import annotations

import importlib
import inspect

from .ext import load_ext


def _api():
    return load_ext("xol_api")


def _public(module) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        names = [
            n
            for n, v in vars(module).items()
            if not n.startswith("_") and getattr(v, "__module__", None) == module.__name__
        ]
    return list(names)


def undocumented() -> list[str]:
    """The public callables of the API's modules without a docstring of their own."""
    api = _api()
    missing = []
    for group in api.GROUPS:
        for name in api.modules_of(group):
            module = importlib.import_module(name)
            for attr in _public(module):
                obj = getattr(module, attr, None)
                if obj is None or getattr(obj, "__module__", name) != name:
                    continue  # a re-export: checked where it is defined
                if (inspect.isclass(obj) or inspect.isfunction(obj)) and not (obj.__doc__ or "").strip():
                    missing.append(f"{name}.{attr}")
                if not inspect.isclass(obj):
                    continue
                for member, value in vars(obj).items():
                    if member.startswith("_"):
                        continue
                    if isinstance(value, (staticmethod, classmethod)):
                        value = value.__func__
                    func = value.fget if isinstance(value, property) else value
                    if (inspect.isfunction(func) or isinstance(value, property)) and not (func.__doc__ or "").strip():
                        missing.append(f"{name}.{attr}.{member}")
    return missing


def test_every_public_callable_has_a_docstring():
    missing = undocumented()
    assert not missing, f"{len(missing)} public callables without a docstring: {missing}"


def test_the_check_finds_a_missing_docstring(monkeypatch):
    """The check is not vacuous: a public function without a docstring is reported."""
    detours = importlib.import_module("xol.detours")  # the module (``xol.detours`` is also the function)

    def no_doc():
        pass

    no_doc.__module__ = "xol.detours"
    monkeypatch.setattr(detours, "__all__", [*detours.__all__, "no_doc"], raising=True)
    monkeypatch.setattr(detours, "no_doc", no_doc, raising=False)
    assert "xol.detours.no_doc" in undocumented()
