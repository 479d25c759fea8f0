"""The one error family of xol, rooted at :class:`SpecError`.

Every error names the spec clause it enforces and the offending value, so a
message such as ``[EPI-2] episode must not be empty; got []`` can be looked up
in ``spec/``.  All of them are :class:`ValueError` subclasses, so code that
already catches ``ValueError`` keeps working.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

__all__ = ["SpecError", "ConfigError", "ObservationError", "ProtocolError", "check_real"]


class SpecError(ValueError):
    """An input violates a clause of the spec.

    Parameters
    ----------
    clause : str
        The clause id, e.g. ``"EPI-2"``.
    message : str
        What is wrong, in words.
    value : object, optional
        The offending value; its ``repr`` is put in the message.

    Attributes
    ----------
    clause : str
    value : object
    """

    def __init__(self, clause: str, message: str, value: Any = None, *, has_value: bool = True) -> None:
        self.clause = clause
        self.value = value
        text = f"[{clause}] {message}"
        if has_value:
            shown = repr(value)
            if len(shown) > 200:
                shown = shown[:197] + "..."
            text += f"; got {shown}"
        super().__init__(text)


class ConfigError(SpecError):
    """A configuration field is unknown, of the wrong type or out of range."""


class ObservationError(SpecError):
    """An observation or action lies outside the declared space."""


class ProtocolError(SpecError):
    """A conformance-protocol message or vector file is malformed."""


def check_real(value: Any, clause: str, what: str, *, error: type[SpecError] = SpecError) -> numbers.Real:
    """Return ``value`` unchanged if it is a finite real number, else raise ``error`` under ``clause``.

    A ``bool`` is refused although Python counts it as a number: ``True`` as
    a weight, level or count is always a caller's mistake.  The value is not
    converted, so exact types (``Fraction``) keep comparing exactly.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise error(clause, f"{what} must be a finite real number", value)
    return value
