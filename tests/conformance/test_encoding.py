"""The JSON encoding (VEC-8, VEC-9) and the comparison modes (VEC-5)."""

from __future__ import annotations

import pytest

from xol.conformance.compare import compare_output, first_difference
from xol.conformance.encoding import decode_atom, decode_map, decode_rule, decode_rules, encode_set
from xol.errors import ProtocolError, SpecError

TOL = {"mode": "tolerance", "abs": 1e-12, "rel": 1e-12}


@pytest.mark.spec("VEC-8")
@pytest.mark.parametrize("bad", [True, 1.5, None, [1], {"s": 1}])
def test_states_are_strings_or_integers_only(bad):
    with pytest.raises(ProtocolError):
        decode_atom(bad, "$.x")


@pytest.mark.spec("VEC-8", "RULE-1")
def test_a_rule_is_a_two_array_and_one_differs_from_string_one():
    assert decode_rule(["x", 1], "$") == ("x", 1)
    assert len(decode_rules([[1, "a"], ["1", "a"]], "$")) == 2
    with pytest.raises(SpecError) as e:
        decode_rule(["x", "a", "b"], "$.input.episode[0]")
    assert e.value.clause == "RULE-1" and "$.input.episode[0]" in str(e.value)


@pytest.mark.spec("VEC-9")
def test_sets_and_maps_refuse_repeats():
    with pytest.raises(ProtocolError, match=r"\$\.s"):
        decode_rules([["x", "a"], ["x", "a"]], "$.s")
    with pytest.raises(ProtocolError, match=r"\$\.m\[1\]\[0\]"):
        decode_map([["a", 1], ["a", 2]], "$.m", key="action")


@pytest.mark.spec("VEC-10")
def test_canonical_order_sorts_by_compact_json_text():
    # '["x"' sorts before '[1': the quote (U+0022) precedes the digit (U+0031).
    assert encode_set([("y", "a"), ("x", "b"), (1, "a")]) == [["x", "b"], ["y", "a"], [1, "a"]]


@pytest.mark.spec("VEC-5")
def test_exact_compares_numbers_by_value_and_never_bools_as_numbers():
    assert first_difference(1, 1.0, {"mode": "exact"}, "$") is None
    assert first_difference(1, True, {"mode": "exact"}, "$") is not None
    assert first_difference(False, 0, {"mode": "exact"}, "$") is not None


@pytest.mark.spec("VEC-5")
def test_tolerance_is_abs_plus_rel():
    assert first_difference([0.5], [0.5 + 5e-13], TOL, "$") is None
    assert first_difference([0.5], [0.5 + 1e-11], TOL, "$") == ("$[0]", "expected 0.5, got 0.50000000001")
    assert first_difference(0.5, float("nan"), TOL, "$") is not None


@pytest.mark.spec("VEC-5", "VEC-9", "CONF-8")
def test_sets_compare_unordered_and_report_the_field():
    want = {"rules": [["x", "a"], ["y", "a"]], "states": ["y"]}
    cmp = {"mode": "exact", "sets": ["rules", "states"]}
    assert compare_output(want, {"rules": [["y", "a"], ["x", "a"]], "states": ["y"], "extra": 1}, cmp) is None
    assert compare_output(want, {"rules": [["x", "a"]], "states": ["y"]}, cmp)[0] == "$.result.rules"
    assert compare_output(want, {"rules": [["x", "a"], ["x", "a"], ["y", "a"]], "states": ["y"]}, cmp)[0] == "$.result.rules[1]"
    assert compare_output(want, {"rules": want["rules"]}, cmp) == ("$.result.states", "missing")


@pytest.mark.spec("VEC-5", "VEC-9")
def test_maps_compare_by_key_with_tolerant_values():
    want = {"weights": [[["x", "a"], 1.25], [["y", "a"], 0.5]]}
    cmp = dict(TOL, maps=["weights"])
    assert compare_output(want, {"weights": [[["y", "a"], 0.5], [["x", "a"], 1.25 + 1e-13]]}, cmp) is None
    assert compare_output(want, {"weights": [[["y", "a"], 0.5], [["x", "a"], 1.0]]}, cmp)[0] == "$.result.weights[1][1]"
