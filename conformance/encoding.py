"""The JSON encoding of the core's data: states, actions, rules, sets and maps.

A *state* or *action* is a JSON string or integer (never a boolean or a
float); a *rule* is the 2-array ``[state, action]``; a *set* is an array
without duplicates, written in canonical order; a *map* keyed by rules or
actions is an array of ``[key, value]`` pairs in canonical key order.  The
canonical order sorts values by their canonical JSON text (compact, no
spaces, UTF-8), compared code point by code point.  Spec:
``spec/conformance.md`` section *Encoding* (VEC-8..VEC-10).

Decoding is strict: a value outside the encoding raises
:class:`xol.ProtocolError` naming the JSON path, so an adapter replies with
an error instead of guessing.
"""

from __future__ import annotations

import json
from collections.abc import Hashable, Iterable, Mapping
from typing import Any

from xol.errors import ConfigError, ProtocolError, SpecError

__all__ = [
    "canonical_json",
    "canonical_key",
    "encode_rule",
    "encode_set",
    "encode_map",
    "decode_atom",
    "decode_rule",
    "decode_rules",
    "decode_episode",
    "decode_atoms",
    "decode_map",
    "decode_transitions",
    "decode_config",
    "whole",
]


def canonical_json(value: Any) -> str:
    """Compact JSON text with sorted object keys: the canonical form (VEC-10)."""
    return json.dumps(value, separators=(",", ":"), sort_keys=True, ensure_ascii=False, allow_nan=False)


def canonical_key(value: Any) -> str:
    """Sort key of the canonical order: the canonical JSON text (VEC-10)."""
    return canonical_json(value)


def _atom_json(x: Hashable) -> Any:
    if isinstance(x, bool) or not isinstance(x, (str, int)):
        raise ProtocolError("VEC-8", "a state or action must be a string or an integer to be encoded", x)
    return x


def encode_rule(rule: tuple) -> list:
    """``(s, a)`` as ``[s, a]`` (VEC-8)."""
    s, a = rule
    return [_atom_json(s), _atom_json(a)]


def _encode_item(x: Any) -> Any:
    if isinstance(x, tuple):
        return [_encode_item(v) for v in x]
    return _atom_json(x)


def encode_set(items: Iterable[Any]) -> list:
    """A set of states, actions or rules as a canonically sorted array (VEC-9)."""
    return sorted((_encode_item(x) for x in set(items)), key=canonical_key)


def encode_map(mapping: Mapping[Any, Any]) -> list:
    """A map as ``[[key, value], ...]`` in canonical key order (VEC-9)."""
    pairs = [[_encode_item(k), v] for k, v in mapping.items()]
    return sorted(pairs, key=lambda kv: canonical_key(kv[0]))


def whole(value: Any) -> Any:
    """An integral float (``2.0``) as the integer it is, anything else unchanged (VEC-17).

    JSON does not tell ``2.0`` from ``2``; what is not integral is left for
    the clause that asks for a whole number to reject.
    """
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def decode_atom(value: Any, path: str) -> Hashable:
    """A state or action: a JSON string or integer, nothing else (VEC-8); ``2.0`` is ``2`` (VEC-17)."""
    value = whole(value)
    if isinstance(value, bool) or not isinstance(value, (str, int)):
        raise ProtocolError("VEC-8", f"{path}: a state or action must be a string or an integer", value)
    return value


def decode_rule(value: Any, path: str) -> tuple:
    """``[s, a]`` as the rule ``(s, a)``; anything else is rejected citing RULE-1."""
    if not isinstance(value, list) or len(value) != 2:
        raise SpecError("RULE-1", f"{path}: a rule must be the 2-array [state, action]", value)
    return (decode_atom(value[0], f"{path}[0]"), decode_atom(value[1], f"{path}[1]"))


def _array(value: Any, path: str, what: str) -> list:
    if not isinstance(value, list):
        raise ProtocolError("VEC-9", f"{path}: {what} must be a JSON array", value)
    return value


def decode_episode(value: Any, path: str) -> list:
    """An episode: an array of rules, in order (EPI-1); emptiness is the core's to reject."""
    return [decode_rule(r, f"{path}[{i}]") for i, r in enumerate(_array(value, path, "an episode"))]


def decode_rules(value: Any, path: str) -> frozenset:
    """A set of rules; a duplicate is malformed (VEC-9)."""
    rules = decode_episode(value, path)
    if len(set(rules)) != len(rules):
        raise ProtocolError("VEC-9", f"{path}: a set must not repeat an element", value)
    return frozenset(rules)


def decode_atoms(value: Any, path: str) -> list:
    """An array of states or actions, order kept."""
    return [decode_atom(x, f"{path}[{i}]") for i, x in enumerate(_array(value, path, "a list of states or actions"))]


def decode_map(value: Any, path: str, key: str = "rule") -> dict:
    """``[[key, value], ...]`` as a dict; keys are rules or actions; no key twice (VEC-9)."""
    out: dict = {}
    for i, pair in enumerate(_array(value, path, "a map")):
        if not isinstance(pair, list) or len(pair) != 2:
            raise ProtocolError("VEC-9", f"{path}[{i}]: a map entry must be the 2-array [key, value]", pair)
        k = decode_rule(pair[0], f"{path}[{i}][0]") if key == "rule" else decode_atom(pair[0], f"{path}[{i}][0]")
        if k in out:
            raise ProtocolError("VEC-9", f"{path}[{i}][0]: a map must not repeat a key", pair[0])
        out[k] = pair[1]
    return out


def decode_transitions(value: Any, path: str) -> dict:
    """``[[rule, [state, ...]], ...]`` as ``{rule: frozenset(states)}`` (PRJ-1, VEC-9)."""
    raw = decode_map(value, path, key="rule")
    return {r: frozenset(decode_atoms(states, f"{path}[{i}][1]")) for i, (r, states) in enumerate(raw.items())}


def decode_config(config: Any) -> Any:
    """A learner's ``config`` as sent, its ``kinds`` (if any) checked to be strings (VEC-18).

    ``kinds`` is ``null`` or an array of kind names; the names are strings,
    as the ``kind`` of an ``end_episode`` is, so a name of another type is
    rejected citing KIND-2 here, before the learner sees it.  The rest of
    KIND-2 (empty, repeated, ``null`` names) is the learner's to check.
    """
    kinds = config.get("kinds") if isinstance(config, dict) else None
    if isinstance(kinds, list):
        for i, name in enumerate(kinds):
            if name is not None and not isinstance(name, str):
                raise ConfigError("KIND-2", f"$.config.kinds[{i}]: a kind name must be a string", name)
    return config
