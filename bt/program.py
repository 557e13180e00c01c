"""Flat tree programs: a tree bound to a table vocabulary, written as flat arrays.

``compile_program(tree, vocabulary)`` numbers the nodes in preorder (as ``list(tree.walk())``
and ``Trace.counts`` do) and writes one entry per node into int arrays: its kind code
(``KIND_CODE``), its children (an offset into ``children`` and a count), the end of its
subtree, its resolved parameters, and for a leaf the vocabulary's table row
(``bt.vocabulary.FlatConditionSpec`` / ``FlatActionSpec``). ``bt.flat.FlatTree`` runs a
program with exactly ``bt.engine``'s semantics, compiled. A leaf whose spec lacks the table
fields is a ``NotFlatError``: trees over such vocabularies take the reference path,
``bt.bind``.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import Any

import numpy as np

from bt.nodes import KINDS, Node, resolve_threshold
from bt.vocabulary import Vocabulary, leaf_kind

__all__ = ["KIND_CODE", "KIND_NAMES", "NotFlatError", "Program", "compile_program"]

# the one table of kind codes: the two leaf kinds, then bt.nodes.KINDS in order
KIND_NAMES: tuple[str, ...] = ("condition", "action", *KINDS)
KIND_CODE: dict[str, int] = {name: code for code, name in enumerate(KIND_NAMES)}


class NotFlatError(ValueError):
    """A leaf whose vocabulary spec is not a table row (a field missing or out of range)."""


@dataclass(frozen=True, eq=False)
class Program:
    """A tree as read-only int arrays, one entry per node in preorder (``n`` nodes).

    ``param``: n of repeat/retry, ticks of timeout, the resolved success threshold of parallel,
    1 for a reset_on_tick with a run_once below it (memory to clear), else 0;
    ``failure_threshold``: parallel's resolved failure threshold, else 0. Leaves: ``slot`` is a
    condition's flag slot or an action's done slot (-1: none); an action's ``channel``
    (index into the vocabulary's channels, else -1), ``value`` and ``instant`` (0/1), and its
    applicable slots ``applicable[applicable_first[i]:][:applicable_count[i]]``.
    ``n_slots``: the least length of a flags array (1 + the largest slot read).
    """

    kind: np.ndarray  # int32[n], KIND_CODE
    first: np.ndarray  # int32[n], offset of the first child in ``children``
    n_children: np.ndarray  # int32[n]
    children: np.ndarray  # int32[n - 1], node indices
    end: np.ndarray  # int32[n], one past the last node of the subtree
    param: np.ndarray  # int32[n]
    failure_threshold: np.ndarray  # int32[n]
    slot: np.ndarray  # int32[n]
    channel: np.ndarray  # int32[n]
    value: np.ndarray  # int64[n]
    instant: np.ndarray  # int32[n]
    applicable_first: np.ndarray  # int32[n]
    applicable_count: np.ndarray  # int32[n]
    applicable: np.ndarray  # int32[...]
    n_channels: int
    n_slots: int

    @property
    def n_nodes(self) -> int:
        return len(self.kind)


_COLUMNS: dict[str, int] = {  # per-node column -> its value where a node has none
    "kind": 0, "first": 0, "n_children": 0, "end": 0, "param": 0, "failure_threshold": 0,
    "slot": -1, "channel": -1, "value": 0, "instant": 0, "applicable_first": 0,
    "applicable_count": 0}


def compile_program(tree: Node, vocabulary: Vocabulary) -> Program:
    """The flat program of ``tree`` over ``vocabulary`` (BindError on an unknown leaf,
    NotFlatError on a leaf that is not a table row)."""
    rows: list[dict[str, int]] = []
    children: list[int] = []
    applicable: list[int] = []
    channels = tuple(vocabulary.channels)

    def emit(n: Node) -> int:
        i = len(rows)
        if n.is_leaf:
            kind = leaf_kind(vocabulary, n.name)
            row = _leaf_row(n.name, kind, vocabulary, channels)
            if kind == "action":
                slots = _slots(n.name, vocabulary.actions[n.name])
                row.update(applicable_first=len(applicable), applicable_count=len(slots))
                applicable.extend(slots)
        else:
            kind, row = n.kind, _params(n)
        row["kind"] = KIND_CODE[kind]
        rows.append(row)
        kids = [emit(k) for k in n.children]
        row.update(first=len(children), n_children=len(kids), end=len(rows))
        children.extend(kids)
        if kind == "reset_on_tick":
            row["param"] = int(any(r["kind"] == KIND_CODE["run_once"] for r in rows[i + 1:]))
        return i

    emit(tree)
    columns = {name: [r.get(name, default) for r in rows] for name, default in _COLUMNS.items()}
    read = [*columns["slot"], *applicable]
    return Program(**{name: _frozen(values, np.int64 if name == "value" else np.int32)
                      for name, values in columns.items()},
                   children=_frozen(children, np.int32), applicable=_frozen(applicable, np.int32),
                   n_channels=len(channels), n_slots=max(read, default=-1) + 1)


def _params(n: Node) -> dict[str, int]:
    if n.kind == "parallel":
        count = len(n.children)
        return {"param": resolve_threshold(n.param("success"), count),
                "failure_threshold": resolve_threshold(n.param("failure"), count)}
    if n.kind in ("repeat", "retry"):
        return {"param": n.param("n")}
    if n.kind == "timeout":
        return {"param": n.param("ticks")}
    return {}


def _leaf_row(name: str, kind: str, vocabulary: Vocabulary,
              channels: tuple[str, ...]) -> dict[str, int]:
    if kind == "condition":
        spec = vocabulary.conditions[name]
        return {"slot": _int(name, "slot", _field(name, spec, "slot"), 0)}
    spec = vocabulary.actions[name]
    channel = _int(name, "channel_index", _field(name, spec, "channel_index"), 0)
    if channel >= len(channels) or channels[channel] != spec.channel:
        raise NotFlatError(f"leaf {name!r}: channel_index {channel} is not its channel "
                           f"{spec.channel!r} in the vocabulary's channels {channels}")
    return {"slot": _int(name, "done_slot", _field(name, spec, "done_slot"), -1),
            "channel": channel, "value": _int(name, "value", _field(name, spec, "value"), 0),
            "instant": int(bool(spec.instant))}


def _slots(name: str, spec: Any) -> list[int]:
    values = _field(name, spec, "applicable_slots")
    try:
        values = tuple(values)
    except TypeError:
        raise NotFlatError(f"leaf {name!r}: table field 'applicable_slots' must be a tuple of "
                           f"ints, found {values!r}") from None
    return [_int(name, "applicable_slots", v, 0) for v in values]


def _field(name: str, spec: Any, field: str) -> Any:
    try:
        return getattr(spec, field)
    except AttributeError:
        raise NotFlatError(f"leaf {name!r}: its {type(spec).__name__} has no table field "
                           f"{field!r}, so the tree has no flat program") from None


def _int(name: str, field: str, value: Any, minimum: int) -> int:
    try:
        number = operator.index(value)
    except TypeError:
        raise NotFlatError(f"leaf {name!r}: table field {field!r} must be an int, found "
                           f"{value!r}") from None
    if number < minimum:
        raise NotFlatError(f"leaf {name!r}: table field {field!r} must be >= {minimum}, "
                           f"found {number}")
    return number


def _frozen(values: list[int], dtype: type) -> np.ndarray:
    a = np.array(values, dtype=dtype)
    a.setflags(write=False)
    return a
