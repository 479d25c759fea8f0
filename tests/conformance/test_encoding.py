"""The JSON encoding (VEC-8, VEC-9, VEC-17), the values of the inputs (VEC-18) and the comparison modes (VEC-5)."""

from __future__ import annotations

import pytest

import xol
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
    assert (
        compare_output(want, {"rules": [["x", "a"], ["x", "a"], ["y", "a"]], "states": ["y"]}, cmp)[0]
        == "$.result.rules[1]"
    )
    assert compare_output(want, {"rules": want["rules"]}, cmp) == ("$.result.states", "missing")


@pytest.mark.spec("VEC-5", "VEC-9")
def test_maps_compare_by_key_with_tolerant_values():
    want = {"weights": [[["x", "a"], 1.25], [["y", "a"], 0.5]]}
    cmp = dict(TOL, maps=["weights"])
    assert compare_output(want, {"weights": [[["y", "a"], 0.5], [["x", "a"], 1.25 + 1e-13]]}, cmp) is None
    assert compare_output(want, {"weights": [[["y", "a"], 0.5], [["x", "a"], 1.0]]}, cmp)[0] == "$.result.weights[1][1]"


@pytest.mark.spec("VEC-17")
def test_an_integral_float_is_the_integer_and_a_fraction_is_rejected():
    from xol.conformance.operations import evaluate

    assert decode_atom(2.0, "$") == 2 and type(decode_atom(2.0, "$")) is int
    assert decode_rule([1.0, "a"], "$") == (1, "a")
    with pytest.raises(xol.SpecError) as caught:
        decode_atom(1.5, "$")
    assert caught.value.clause == "VEC-8"
    # PL = 1/4 whether the counts are written 1 and 4 or 1.0 and 4.0; 1.5 is no count (PL-2).
    assert evaluate("penalty_level", "penalty_level", {"n_penalty": 1.0, "n_selected": 4.0, "gamma": 0.2}) == {
        "level": 0.25,
        "penalty_rule": True,
    }
    with pytest.raises(xol.SpecError) as caught:
        evaluate("penalty_level", "penalty_level", {"n_penalty": 1.5, "n_selected": 4, "gamma": 0.2})
    assert caught.value.clause == "PL-2"
    assert evaluate("ps_credits", "satisfies_rationality", {"credits": [0.25, 0.5, 1.0], "n_competing": 1.0}) == {
        "rational": True
    }


@pytest.mark.spec("VEC-18")
def test_the_stated_input_values_are_accepted_and_others_rejected():
    from xol.conformance.operations import evaluate

    ep = [["x", "a"], ["y", "a"], ["x", "a"], ["z", "b"]]
    judged = [["x", "a"], ["z", "b"]]
    # counting: "selections" (the default when absent) adds each judged rule's selections, "once" adds 1;
    # np holds the judged rules only, so no zero entry for the unjudged ya.
    for counting, xa in (("selections", 2), ("once", 1), (None, 2)):
        x = {"episode": ep, "judged": judged} | ({"counting": counting} if counting else {})
        out = evaluate("penalty_level", "episode_counts", x)
        assert out["np"] == [[["x", "a"], xa], [["z", "b"], 1]]
        assert out["n"] == [[["x", "a"], 2], [["y", "a"], 1], [["z", "b"], 1]]
    with pytest.raises(xol.SpecError) as caught:
        evaluate("penalty_level", "episode_counts", {"episode": ep, "judged": judged, "counting": "twice"})
    assert caught.value.clause == "PL-7"
    with pytest.raises(xol.SpecError) as caught:
        evaluate("penalty_level", "episode_counts", {"episode": ep, "judged": [["w", "a"]]})
    assert caught.value.clause == "PL-6"
    # mode: "ps" (roulette over candidates' weights) and "rpm" (uniform over candidates).
    x = {
        "actions": ["a", "b", "c"],
        "rational": ["a", "b"],
        "penalty": [],
        "weights": [["a", 3.0], ["b", 1.0], ["c", 0.0]],
        "levels": [["c", 0.0]],
    }
    assert evaluate("selection", "policy", {**x, "mode": "ps"})["distribution"] == [0.75, 0.25, 0.0]
    assert evaluate("selection", "policy", x)["distribution"] == [0.75, 0.25, 0.0]
    assert evaluate("selection", "policy", {**x, "mode": "rpm"})["distribution"] == [0.5, 0.5, 0.0]
    # credits in episode order: the last is f_0; reversed, the same numbers are not rational for L = 1.
    assert evaluate("ps_credits", "satisfies_rationality", {"credits": [0.25, 0.5, 1.0], "n_competing": 1}) == {
        "rational": True
    }
    assert evaluate("ps_credits", "satisfies_rationality", {"credits": [1.0, 0.5, 0.25], "n_competing": 1}) == {
        "rational": False
    }
