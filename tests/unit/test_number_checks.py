"""The shared number checks of ``xol.errors`` (ERR-1): the one place a count, a unit or a magnitude is read."""

import pickle
from fractions import Fraction

import numpy as np
import pytest

from xol.errors import ConfigError, SpecError, check_positive, check_unit, check_whole, finite_positive


@pytest.mark.spec("ERR-1")
@pytest.mark.parametrize("value", [0, 7, np.int64(7), np.uint8(3)])
def test_check_whole_accepts_whole_numbers_and_returns_a_python_int(value):
    got = check_whole(value, "REP-2", "trials")
    assert got == int(value) and type(got) is int


@pytest.mark.spec("ERR-1")
@pytest.mark.parametrize("value", [True, False, 2.0, "3", None, Fraction(4, 2), -1])
def test_check_whole_refuses_what_is_not_a_whole_number_at_or_above_zero(value):
    with pytest.raises(SpecError) as info:
        check_whole(value, "REP-2", "trials")
    assert info.value.clause == "REP-2" and "trials" in str(info.value)


@pytest.mark.spec("ERR-1")
def test_check_whole_bounds_and_error_class():
    assert check_whole(5, "X-1", "n", low=5, high=5) == 5
    with pytest.raises(ConfigError, match=r"in \[1, 4\]"):
        check_whole(5, "X-1", "n", low=1, high=4, error=ConfigError)
    assert check_whole(-3, "X-1", "n", low=None) == -3
    err = pytest.raises(ConfigError, check_whole, 0, "X-1", "n", low=1, error=ConfigError).value
    assert pickle.loads(pickle.dumps(err)).clause == "X-1"


@pytest.mark.spec("ERR-1")
def test_check_unit_closed_and_open_low_end():
    assert check_unit(0, "PL-4", "gamma") == 0.0
    assert check_unit(1, "PL-4", "gamma") == 1.0
    for bad in (-1e-12, 1.0000001, float("nan"), True, "0.5"):
        with pytest.raises(ConfigError):
            check_unit(bad, "PL-4", "gamma")
    with pytest.raises(ConfigError, match=r"\(0, 1\]"):
        check_unit(0.0, "PS-3", "ratio", open_low=True)


@pytest.mark.spec("AG-9", "AG-9a", "ERR-1")
def test_finite_positive_refuses_zero_negative_huge_and_non_numbers():
    assert finite_positive(2, "AG-9", "reward") == 2.0
    for bad, clause in ((0, "AG-9"), (-1.0, "AG-9"), (1e101, "AG-9a"), (float("inf"), "AG-9"), (None, "AG-9")):
        with pytest.raises(ConfigError) as info:
            finite_positive(bad, "AG-9", "reward")
        assert info.value.clause == clause


@pytest.mark.spec("ERR-1")
def test_check_positive_strict_or_with_zero_and_no_magnitude_bound():
    assert check_positive(1e300, "SOC-2", "dt") == 1e300
    assert check_positive(np.float64(0.25), "SOC-2", "dt") == 0.25
    assert check_positive(0, "SOC-2", "friction", zero=True) == 0.0
    for bad in (0, -1, float("nan"), float("inf"), 10**400, True, "1", None):
        with pytest.raises(ConfigError) as info:
            check_positive(bad, "SOC-2", "dt")
        assert info.value.clause == "SOC-2" and "dt" in str(info.value)
    with pytest.raises(SpecError, match="non-negative"):
        check_positive(-0.5, "CONF-14", "--budget", zero=True, error=SpecError)
