"""A vocabulary made of plain functions: conditions ``obs -> bool``, actions as env actions.

The shortest way to give trees an env of your own (``[fitness] kind = "gym"`` builds one from
a module's ``conditions`` and ``actions``)::

    vocabulary = bt.FunctionVocabulary(
        conditions={"pole_right": lambda obs: obs[2] > 0},
        actions={"push_left": 0, "push_right": 1})

All actions share one channel, ``"action"``: ``compose`` returns the env action of the first
action leaf a tick reaches, else ``default`` (the first action's when not given). Actions are
instant by default (SUCCESS when ticked), so with one env step per tick the tree is read from
the root again every step; ``instant=False`` makes them RUNNING instead.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from bt.nodes import KINDS

__all__ = ["FunctionVocabulary"]

CHANNEL = "action"


@dataclass(frozen=True)
class _Condition:
    name: str
    test: Callable[[Any], bool]
    meaning: str


@dataclass(frozen=True)
class _Action:
    name: str
    value: Any
    instant: bool
    meaning: str
    channel: str = CHANNEL

    def check(self, obs: Any) -> None:
        return None  # always applicable: request the channel


def _meaning(function: Callable[..., Any]) -> str:
    doc = (function.__doc__ or "").strip()
    return doc.splitlines()[0] if doc else ""


class FunctionVocabulary:
    """``conditions``: name -> ``test(obs) -> bool``; ``actions``: name -> the env action."""

    channels = (CHANNEL,)

    def __init__(self, conditions: Mapping[str, Callable[[Any], bool]],
                 actions: Mapping[str, Any], default: Any = None, instant: bool = True) -> None:
        if not actions:
            raise ValueError("a FunctionVocabulary needs at least one action")
        for name in [*conditions, *actions]:
            if not name.isidentifier() or name in KINDS:
                raise ValueError(f"leaf name {name!r} must be an identifier and not a node kind")
        if both := set(conditions) & set(actions):
            raise ValueError(f"names both a condition and an action: {sorted(both)}")
        for name, test in conditions.items():
            if not callable(test):
                raise TypeError(f"condition {name!r} must be a function of the observation, "
                                f"got {test!r}")
        self.conditions = {n: _Condition(n, t, _meaning(t)) for n, t in conditions.items()}
        self.actions = {n: _Action(n, v, instant, f"env action {v!r}")
                        for n, v in actions.items()}
        self.default = next(iter(actions.values())) if default is None else default

    def compose(self, requests: Mapping[str, Any]) -> Any:
        """The env action of the winning action leaf, else ``default``."""
        spec = requests.get(CHANNEL)
        return self.default if spec is None else spec.value
