"""What the configurations of the tasks on a field share: overrides by name, an unknown name refused (KEEP-2, SOC-2).

Each task has one frozen dataclass of its constants (``KeepawayConfig``,
``SoccerConfig``) that checks its values under its own clause; its
``make_config`` is :func:`configure` of it.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

from xol.errors import ConfigError

__all__ = ["configure"]

C = TypeVar("C")


def configure(cls: type[C], config: C | None, overrides: dict[str, Any], clause: str) -> C:
    """``cls(**overrides)``, or ``config`` with ``overrides`` applied; a key that is not a field is refused.

    Parameters
    ----------
    cls : type
        The task's frozen configuration dataclass.
    config : cls or None
        The base; the defaults if None.
    overrides : dict
        Field names and values.
    clause : str
        The task's clause for its configuration, cited by the error.

    Raises
    ------
    ConfigError
        ``clause`` for a key that is not an argument of ``cls``, or any value check of ``cls``.

    Examples
    --------
    >>> from xol.sim.field import FieldConfig
    >>> configure(FieldConfig, None, {"iterations": 4}, "KEEP-2").iterations
    4
    >>> configure(FieldConfig, None, {"iteration": 4}, "KEEP-2")
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [KEEP-2] unknown config key; got 'iteration'
    """
    names = {f.name for f in dataclasses.fields(cls) if f.init}  # type: ignore[arg-type]
    for key in overrides:
        if key not in names:
            raise ConfigError(clause, "unknown config key", key)
    if config is None:
        return cls(**overrides)
    return dataclasses.replace(config, **overrides)  # type: ignore[type-var]
