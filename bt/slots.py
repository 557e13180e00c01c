"""SlotVocabulary: a flat vocabulary whose observation is an int8 array of flags.

For tests and benchmarks of flat programs without an env: every leaf is a row of the table
that ``bt.vocabulary.FlatConditionSpec`` and ``FlatActionSpec`` describe, and its Python
``test``/``check`` reads the observation through that same row, so ``bt.engine`` and
``bt.flat`` tick the same tree on the same arrays. ``compose`` returns what a flat program's
``out`` holds: per channel the winner's value, -1 where no leaf asked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["SlotAction", "SlotCondition", "SlotVocabulary"]


@dataclass(frozen=True)
class SlotCondition:
    name: str
    slot: int
    meaning: str = "reads flags[slot]"

    def test(self, obs: Any) -> bool:
        return bool(obs[self.slot])


@dataclass(frozen=True)
class SlotAction:
    name: str
    channel: str
    channel_index: int
    value: int
    instant: bool
    done_slot: int = -1
    applicable_slots: tuple[int, ...] = ()
    meaning: str = "done if flags[done_slot]; applicable while one of applicable_slots is set"

    def check(self, obs: Any) -> bool | None:
        if self.done_slot >= 0 and obs[self.done_slot]:
            return True
        for i in self.applicable_slots:
            if obs[i]:
                return None
        return False if self.applicable_slots else None


class SlotVocabulary:
    """``conditions``: name -> slot; ``actions``: name -> ``(channel, instant, done_slot,
    applicable_slots)`` (done_slot -1: never done; no applicable slots: always applicable).

    Channels come in order of first appearance; an action's ``value`` is its position among
    the actions of its channel. ``n_slots`` is the length its flag arrays need.
    """

    def __init__(self, conditions: Mapping[str, int],
                 actions: Mapping[str, tuple[str, bool, int, Sequence[int]]]) -> None:
        self.channels = tuple(dict.fromkeys(row[0] for row in actions.values()))
        self.conditions = {n: SlotCondition(n, slot) for n, slot in conditions.items()}
        self.actions: dict[str, SlotAction] = {}
        taken = dict.fromkeys(self.channels, 0)
        for name, (channel, instant, done, applicable) in actions.items():
            self.actions[name] = SlotAction(name, channel, self.channels.index(channel),
                                            taken[channel], instant, done, tuple(applicable))
            taken[channel] += 1
        slots = [*conditions.values(), *(s for a in self.actions.values()
                                         for s in a.applicable_slots)]
        dones = [a.done_slot for a in self.actions.values()]
        if min(slots, default=0) < 0 or min(dones, default=-1) < -1:
            raise ValueError("SlotVocabulary: slots are ints >= 0 (a done_slot of -1: none)")
        self.n_slots = max([*slots, *dones], default=-1) + 1

    def compose(self, requests: Mapping[str, SlotAction]) -> np.ndarray:
        """int64 per channel: the winning action's value, -1 where none asked."""
        out = np.full(len(self.channels), -1, dtype=np.int64)
        for spec in requests.values():
            out[spec.channel_index] = spec.value
        return out
