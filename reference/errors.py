"""The one error family of xol, rooted at :class:`SpecError`, and the checks the core shares.

Every error names the spec clause it enforces and the offending value, so a
message such as ``[EPI-2] episode must not be empty; got []`` can be looked up
in ``spec/``.  All of them are :class:`ValueError` subclasses, so code that
already catches ``ValueError`` keeps working.

Errors cross process boundaries (ERR-2): every class here pickles to an
equal error with the same message, clause and value, so a worker's error
reaches the user as the same one-line message from a process pool or Ray.
The value shown in a message is a bounded ``repr`` (:func:`show`), so a
deeply nested or huge value never makes building the message fail (ERR-3).
"""

from __future__ import annotations

import math
import numbers
import reprlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from fractions import Fraction

__all__ = [
    "SpecError",
    "ConfigError",
    "ObservationError",
    "ProtocolError",
    "check_real",
    "check_choice",
    "check_float",
    "check_magnitude",
    "check_iterable",
    "check_mapping",
    "check_whole",
    "check_unit",
    "finite_positive",
    "check_positive",
    "is_whole",
    "exact",
    "show",
    "MAX_MAGNITUDE",
    "SHOWN_CHARS",
]

#: The longest ``repr`` of a value that a message shows (ERR-3).
SHOWN_CHARS = 200

#: The largest magnitude a learner's reward, penalty or initial value may
#: have (AG-9a): small enough that sums of ~10^100 credits, products with a
#: ratio or a discount, and differences of two such values stay finite.
MAX_MAGNITUDE = 1e100

_repr = reprlib.Repr()
_repr.maxlevel = 4
_repr.maxstring = 60
_repr.maxother = 60
_repr.maxlong = 60
for _name in ("maxtuple", "maxlist", "maxarray", "maxdict", "maxset", "maxfrozenset", "maxdeque"):
    setattr(_repr, _name, 8)


def show(value: Any) -> str:
    """A bounded ``repr`` of ``value`` for a message: at most :data:`SHOWN_CHARS` characters (ERR-3).

    Nesting deeper than four levels is shown as ``...``, long containers and
    numbers are cut; a value whose ``repr`` itself raises is shown by its
    type.  It never raises and never recurses without bound.

    >>> show([[[[[[1]]]]]])
    '[[[[[...]]]]]'
    >>> len(show(10**400)) <= 200
    True
    """
    try:
        shown = _repr.repr(value)
    except Exception:  # a hostile __repr__; RecursionError is an Exception too
        try:
            shown = f"<{type(value).__qualname__} object>"
        except Exception:  # pragma: no cover - a type without a name
            shown = "<object>"
    if len(shown) > SHOWN_CHARS:
        shown = shown[: SHOWN_CHARS - 3] + "..."
    return shown


class SpecError(ValueError):
    """An input violates a clause of the spec.

    Parameters
    ----------
    clause : str
        The clause id, e.g. ``"EPI-2"``.
    message : str
        What is wrong, in words.
    value : object, optional
        The offending value; its bounded ``repr`` (:func:`show`) is put in
        the message.
    has_value : bool, keyword-only
        False for a message that shows no value.

    Attributes
    ----------
    clause : str
    value : object
        The offending value itself (after pickling: the value if it
        pickles, else its shown ``repr``).

    Notes
    -----
    ``pickle`` rebuilds an error from its ``args`` by default, and these
    errors take two or three arguments, so ``__reduce__`` says how to
    rebuild one: from the finished message, clause and value (ERR-2).
    """

    def __init__(self, clause: str, message: str, value: Any = None, *, has_value: bool = True) -> None:
        self.clause = clause
        self.value = value
        text = f"[{clause}] {message}"
        if has_value:
            text += f"; got {show(value)}"
        super().__init__(text)

    def __reduce__(self):
        extra = {k: _picklable(v) for k, v in self.__dict__.items() if k not in ("clause", "value")}
        return (_rebuild, (type(self), str(self), self.clause, _picklable(self.value)), extra or None)


def _picklable(value: Any) -> Any:
    """``value`` if it pickles, else its shown ``repr`` (an error must cross processes, ERR-2)."""
    import pickle

    try:
        pickle.dumps(value)
    except Exception:
        return show(value)
    return value


def _rebuild(cls: type[SpecError], text: str, clause: str, value: Any) -> SpecError:
    """Inverse of :meth:`SpecError.__reduce__`: the same class, message, clause and value."""
    err = cls.__new__(cls)
    ValueError.__init__(err, text)
    err.clause = clause
    err.value = value
    return err


class ConfigError(SpecError):
    """A configuration field is unknown, of the wrong type or out of range."""


class ObservationError(SpecError):
    """An observation or action lies outside the declared space."""


class ProtocolError(SpecError):
    """A conformance-protocol message or vector file is malformed."""


def _finite(value: Any) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond float range (10**400) is finite
        return True
    except (TypeError, ValueError):  # a Real that will not convert
        return False


def check_real(value: Any, clause: str, what: str, *, error: type[SpecError] = SpecError) -> numbers.Real:
    """Return ``value`` unchanged if it is a finite real number, else raise ``error`` under ``clause``.

    A ``bool`` is refused although Python counts it as a number: ``True`` as
    a weight, level or count is always a caller's mistake.  The value is not
    converted, so exact types (``Fraction``) keep comparing exactly; an
    integer too large for a float (``10**400``) is finite and returned as it
    is (callers that need a float bound it with :func:`check_magnitude`).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not _finite(value):
        raise error(clause, f"{what} must be a finite real number", value)
    return value


def check_magnitude(
    value: Any, clause: str, what: str, *, limit: float = MAX_MAGNITUDE, error: type[SpecError] = SpecError
) -> float:
    """Return ``value`` as a float if it is a finite real with ``|value| <= limit``, else raise (AG-9a).

    >>> check_magnitude(1e308, "AG-9a", "reward")
    Traceback (most recent call last):
    ...
    xol.errors.SpecError: [AG-9a] reward must be a finite real number of magnitude at most 1e+100; got 1e+308
    """
    check_real(value, clause, what, error=error)
    if not -limit <= exact(value) <= limit:
        raise error(clause, f"{what} must be a finite real number of magnitude at most {limit:g}", value)
    return float(value)


def check_iterable(
    value: Any, clause: str, what: str, *, ordered: bool = False, error: type[SpecError] = SpecError
) -> Any:
    """Return ``value`` if it is a collection (``ordered``: a sequence) and not a string, else raise (ERR-1).

    Used where a function reads a container of rules, episodes or credits:
    None, a number or a string is refused with a SpecError instead of the
    TypeError Python would raise.
    """
    from collections.abc import Iterable, Sequence

    kind = Sequence if ordered else Iterable
    if isinstance(value, (str, bytes)) or not isinstance(value, kind):
        raise error(clause, f"{what} must be a {'sequence (list or tuple)' if ordered else 'collection'}", value)
    return value


def check_mapping(value: Any, clause: str, what: str, *, error: type[SpecError] = SpecError) -> Any:
    """Return ``value`` if it is a mapping, else raise ``error`` under ``clause`` (ERR-1)."""
    from collections.abc import Mapping

    if not isinstance(value, Mapping):
        raise error(clause, f"{what} must be a mapping", value)
    return value


def exact(value: Any) -> int | float | Fraction:
    """``value`` in a form that compares exactly with any other real (PL-3, SEL-5).

    Python's ``int``, ``float`` and ``Fraction`` compare with each other
    exactly already; any other real (a numpy scalar, a user's ``Real``) is
    turned into the ``Fraction`` it equals, so ``exact(a) > exact(b)`` is the
    true order of the two numbers and never a rounding of one of them.

    >>> from fractions import Fraction
    >>> exact(Fraction(1, 3)) > exact(1 / 3)
    True
    """
    from fractions import Fraction

    if type(value) in (int, float, Fraction):
        return value
    if isinstance(value, numbers.Rational):  # int(): a numpy integer's parts are numpy integers
        return Fraction(int(value.numerator), int(value.denominator))
    return Fraction(float(value))


def check_float(value: Any, clause: str, what: str, *, error: type[SpecError] = SpecError) -> float:
    """Return ``value`` as a finite float, else raise ``error`` under ``clause`` (ERR-1).

    Like :func:`check_real`, and the value must also be representable as a
    finite float: ``10**400`` is refused here with a SpecError, where
    ``float()`` would raise OverflowError.
    """
    check_real(value, clause, what, error=error)
    try:
        v = float(value)
    except (OverflowError, ValueError, TypeError):
        v = math.inf
    if not math.isfinite(v):
        raise error(clause, f"{what} must be a finite real number within float range", value)
    return v


def is_whole(value: Any) -> bool:
    """True if ``value`` is a whole number: an ``int`` or numpy integer, never a ``bool`` (ERR-1)."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def check_whole(
    value: Any,
    clause: str,
    what: str,
    *,
    low: int | None = 0,
    high: int | None = None,
    error: type[SpecError] = SpecError,
) -> int:
    """Return ``value`` as an ``int`` if it is a whole number in ``[low, high]``, else raise ``error`` (ERR-1).

    ``bool`` is refused (``True`` is never a count) and so is a float, even
    ``2.0``: a count given as a float is a caller's mistake at this level
    (the conformance encoding, which must read JSON's ``2.0``, converts
    before it calls here).  ``low=None`` or ``high=None`` leaves that side
    open.

    >>> check_whole(3, "REP-2", "trials", low=1)
    3
    >>> check_whole(0, "REP-2", "trials", low=1)
    Traceback (most recent call last):
    ...
    xol.errors.SpecError: [REP-2] trials must be a whole number >= 1; got 0
    """
    if not is_whole(value) or (low is not None and value < low) or (high is not None and value > high):
        if low is not None and high is not None:
            bound = f" in [{low}, {high}]"
        elif low is not None:
            bound = f" >= {low}"
        elif high is not None:
            bound = f" <= {high}"
        else:
            bound = ""
        raise error(clause, f"{what} must be a whole number{bound}", value)
    return int(value)


def check_unit(
    value: Any, clause: str, what: str, *, open_low: bool = False, error: type[SpecError] = ConfigError
) -> float:
    """Return ``value`` as a float in [0, 1] (``open_low``: in (0, 1]), else raise ``error`` (ERR-1).

    >>> check_unit(0.8, "PL-4", "gamma")
    0.8
    >>> check_unit(0.0, "PS-3", "ratio", open_low=True)
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [PS-3] ratio must lie in (0, 1]; got 0.0
    """
    v = check_float(value, clause, what, error=error)
    low_ok = v > 0.0 if open_low else v >= 0.0
    if not (low_ok and v <= 1.0):
        raise error(clause, f"{what} must lie in {'(0' if open_low else '[0'}, 1]", value)
    return v


def finite_positive(value: Any, clause: str, what: str, *, error: type[SpecError] = ConfigError) -> float:
    """Return ``value`` as a float if it is finite, > 0 and at most :data:`MAX_MAGNITUDE`, else raise (AG-9, AG-9a).

    >>> finite_positive(1.0, "AG-9", "reward")
    1.0
    >>> finite_positive(0, "AG-9", "reward")
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [AG-9] reward must be positive; got 0
    """
    check_real(value, clause, what, error=error)
    v = check_magnitude(value, "AG-9a", what, error=error)
    if v <= 0:
        raise error(clause, f"{what} must be positive", value)
    return v


def check_positive(
    value: Any, clause: str, what: str, *, zero: bool = False, error: type[SpecError] = ConfigError
) -> float:
    """Return ``value`` as a float if it is a finite real > 0 (``zero``: >= 0), else raise ``error`` (ERR-1).

    Unlike :func:`finite_positive` there is no magnitude bound (AG-9a): for
    sizes, durations and rates, which no learner sums.

    >>> check_positive(0.5, "SOC-2", "dt")
    0.5
    >>> check_positive(0, "SOC-2", "friction", zero=True)
    0.0
    >>> check_positive(0, "SOC-2", "dt")
    Traceback (most recent call last):
    ...
    xol.errors.ConfigError: [SOC-2] dt must be positive; got 0
    """
    v = check_float(value, clause, what, error=error)
    if not (v >= 0.0 if zero else v > 0.0):
        raise error(clause, f"{what} must be {'non-negative' if zero else 'positive'}", value)
    return v


def check_choice(value: Any, choices: tuple, clause: str, what: str, *, error: type[SpecError] = SpecError) -> str:
    """Return ``value`` if it is one of the strings ``choices``, else raise ``error`` (ERR-4).

    The type is checked before ``in``, so a numpy array (whose ``==``
    broadcasts) is refused with a SpecError instead of numpy's ValueError.
    """
    if not isinstance(value, str) or value not in choices:
        raise error(clause, f"{what} must be one of {choices}", value)
    return value
