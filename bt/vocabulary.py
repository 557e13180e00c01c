"""The vocabulary contract, as bt sees it (duck typing; bt imports no env).

An environment publishes a vocabulary: named conditions, named actions on channels, and a
``compose`` that turns the winning action of each channel into the env's action. Leaves of a
tree are bound to it by name; an unknown name is a ``BindError`` at bind time, never a silent
no-op.

A vocabulary may also publish its leaves as a *table* (``FlatConditionSpec``,
``FlatActionSpec``): every leaf then reads an int8 array of flags through a few slot numbers,
so ``bt.program`` can compile a tree over it into flat arrays that ``bt.flat`` runs compiled.
Its ``test``/``check`` must mean exactly what the table says.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from bt.nodes import Node

__all__ = ["ActionSpec", "BindError", "ConditionSpec", "FlatActionSpec", "FlatConditionSpec",
           "Vocabulary", "check_names", "leaf_kind"]


class ConditionSpec(Protocol):
    """A condition leaf: SUCCESS if ``test(obs)`` else FAILURE."""

    name: str
    meaning: str

    def test(self, obs: Any) -> bool: ...


class ActionSpec(Protocol):
    """An action leaf. ``check(obs)``: True -> SUCCESS, False -> FAILURE (no request), None ->
    request ``channel`` (first request of a tick wins) and return SUCCESS if ``instant`` else
    RUNNING."""

    name: str
    meaning: str
    channel: str
    instant: bool

    def check(self, obs: Any) -> bool | None: ...


class FlatConditionSpec(ConditionSpec, Protocol):
    """A condition in table form: SUCCESS if ``flags[slot]`` else FAILURE."""

    slot: int


class FlatActionSpec(ActionSpec, Protocol):
    """An action in table form, on an int8 array ``flags``: SUCCESS (no request) if
    ``done_slot >= 0`` and ``flags[done_slot]``; else FAILURE (no request) if
    ``applicable_slots`` is not empty and none of them is set; else it requests channel
    ``channel_index`` (``vocabulary.channels[channel_index] == channel``), which takes ``value``
    (an int >= 0) if this leaf wins it, and returns SUCCESS if ``instant`` else RUNNING."""

    channel_index: int
    value: int
    done_slot: int  # -1: never done
    applicable_slots: tuple[int, ...]  # empty: always applicable


class Vocabulary(Protocol):
    """What an env publishes for trees to bind to."""

    conditions: Mapping[str, ConditionSpec]
    actions: Mapping[str, ActionSpec]
    channels: tuple[str, ...]

    def compose(self, requests: Mapping[str, ActionSpec]) -> Any: ...


class BindError(ValueError):
    """A leaf name that the vocabulary does not know (or knows twice)."""


def leaf_kind(vocabulary: Vocabulary, name: str) -> str:
    """``"condition"`` or ``"action"``; BindError (listing the known names) otherwise."""
    is_cond = name in vocabulary.conditions
    is_act = name in vocabulary.actions
    if is_cond and is_act:
        raise BindError(f"leaf {name!r} is both a condition and an action in the vocabulary")
    if is_cond:
        return "condition"
    if is_act:
        return "action"
    raise BindError(f"unknown leaf {name!r}; known conditions: "
                    f"{', '.join(sorted(vocabulary.conditions))}; known actions: "
                    f"{', '.join(sorted(vocabulary.actions))}")


def check_names(tree: Node, vocabulary: Vocabulary, source: str = "<tree>") -> None:
    """Raise BindError naming source, line and column of the first leaf the vocabulary lacks."""
    for n in tree.walk():
        if n.is_leaf:
            try:
                leaf_kind(vocabulary, n.name)
            except BindError as e:
                where = f"{source}:{n.pos[0]}:{n.pos[1]}: " if n.pos else f"{source}: "
                raise BindError(where + str(e)) from None
