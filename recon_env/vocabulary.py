"""The recon vocabulary: the one source of truth for behaviour-tree leaf names.

Actions are behaviour-level commands on three independent channels (manoeuvre, sensor,
comms), so a Parallel node can fly and report at once. Conditions are predicates over the
observation's ``flags`` field. The bt package binds leaf names to this object by duck typing
(see docs/vocabulary.md for the contract); an unknown name is an error at tree-load time.

Action leaf semantics (implemented by bt, documented here): ``check(obs)`` returns True when
the action's goal is already achieved (leaf SUCCESS, no request), False when it cannot apply
now (leaf FAILURE, no request), None to proceed: the leaf requests its channel and returns
SUCCESS for instant actions (sensor, comms) or RUNNING for manoeuvres. Within one tick the
first leaf to request a channel wins it; channels nobody requested take their defaults
(``hold_course``, ``sensor_wide``, ``comms_silent``).

Every leaf is a row of one table, from which its ``test``/``check`` is built: a condition's
``slot`` in ``flags``; an action's ``channel_index``, ``value``, ``done_slot`` and
``applicable_slots``. bt reads the same rows to compile trees into flat programs
(``bt.vocabulary.FlatActionSpec`` states their meaning).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

CHANNELS = ("manoeuvre", "sensor", "comms")

MANOEUVRES: dict[str, str] = {
    "hold_course": "keep the current heading and altitude at cruise speed (default)",
    "follow_route": "fly to the next waypoint of the route; done when the route is complete",
    "goto_search_area": "fly to the centre of the search area; done once inside it",
    "search_area": "fly a lawnmower pattern over the search area; done once the target is detected",
    "orbit_target": "orbit the detected target inside classification range; done when classified",
    "evade_threat": "turn away from the most threatening aircraft or site at full speed",
    "avoid_threat_zone": "skirt the nearest ground threat's tracking ring toward the last goal",
    "return_to_base": "fly home; done when at base",
    "climb": "climb at the maximum rate while ticked (up to the ceiling)",
    "descend": "descend at the maximum rate while ticked (down to the floor)",
}
SENSOR_MODES: dict[str, str] = {
    "sensor_wide": "wide-area mode: detects the target in range; classifies at a quarter rate "
                   "(default)",
    "sensor_narrow": "narrow identification mode: classifies at full rate, detects nothing",
}
COMMS_MODES: dict[str, str] = {
    "comms_silent": "no transmission (default)",
    "report_target": "transmit the classified target's report to base (needs comms range)",
}
FLAGS: dict[str, str] = {
    "target_detected": "the target has been detected",
    "target_classified": "the target has been classified",
    "target_reported": "the classified target has been reported to base",
    "route_complete": "every route waypoint has been passed",
    "in_search_area": "the aircraft is inside the search area",
    "at_base": "the aircraft is within the home base radius",
    "in_comms_range": "home base is within comms range",
    "threat_detected": "some threat has at least detected the aircraft (level >= 1)",
    "threat_tracked": "some threat tracks the aircraft (level >= 2)",
    "threat_engaged": "some threat engages the aircraft (level 3)",
    "airborne_threat_near": "an enemy aircraft is within 1.25 times its radar range",
    "near_threat_zone": "within 1.25 times a ground threat's tracking radius",
    "fuel_low": "fuel has fallen below the bingo estimate for the flight home (latched: stays "
                "true once set)",
}
FLAG_INDEX = {name: i for i, name in enumerate(FLAGS)}
MANOEUVRE_INDEX = {name: i for i, name in enumerate(MANOEUVRES)}


class InvalidActionError(ValueError):
    """An action outside the env's action space."""


def behaviour_command(action: Any, who: str) -> tuple[int, int, int]:
    """A behaviour action (manoeuvre, sensor, comms) as three ints, or InvalidActionError naming
    ``who`` (the env, or the agent of a team env): the one check Recon-v0 and the team env
    share."""
    try:
        a = np.asarray(action)
        ok = a.shape == (3,) and a.dtype.kind in "iu"
        if ok:
            m, s, c = a.tolist()
            ok = 0 <= m < len(MANOEUVRES) and 0 <= s < len(SENSOR_MODES) and \
                0 <= c < len(COMMS_MODES)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise InvalidActionError(
            f"{who}: behaviour action must be 3 integers (manoeuvre 0-{len(MANOEUVRES) - 1}, "
            f"sensor 0-{len(SENSOR_MODES) - 1}, comms 0-{len(COMMS_MODES) - 1}), got {action!r}")
    return m, s, c


@dataclass(frozen=True)
class ConditionSpec:
    """A condition: true when ``obs["flags"][slot]`` is set (``test`` is built from ``slot``)."""

    name: str
    meaning: str
    slot: int
    test: Callable[[Mapping[str, Any]], bool] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "test", _flag_test(self.slot))


@dataclass(frozen=True)
class ActionSpec:
    """An action on channel ``channel`` (``CHANNELS[channel_index]``) that sets it to
    ``value``. ``check`` is built from the slots: done (True) while ``flags[done_slot]`` is set
    (-1: never), else not applicable (False) unless one of ``applicable_slots`` is set (empty:
    always applicable), else None (proceed). bt's flat programs read the same fields."""

    name: str
    meaning: str
    channel: str
    channel_index: int
    value: int
    instant: bool
    done_slot: int = -1
    applicable_slots: tuple[int, ...] = ()
    check: Callable[[Mapping[str, Any]], bool | None] = field(init=False, repr=False,
                                                              compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "check", _slot_check(self.done_slot, self.applicable_slots))


def _flag_test(index: int) -> Callable[[Mapping[str, Any]], bool]:
    def test(obs: Mapping[str, Any]) -> bool:
        return bool(obs["flags"][index])

    return test


def _proceed(obs: Mapping[str, Any]) -> bool | None:
    return None


def _slot_check(done: int, applicable: tuple[int, ...]) -> Callable[[Mapping[str, Any]],
                                                                    bool | None]:
    """The check of a row (every tick calls it: a row without slots never reads the flags)."""
    if done < 0 and not applicable:
        return _proceed

    def check(obs: Mapping[str, Any]) -> bool | None:
        flags = obs["flags"]
        if done >= 0 and flags[done]:
            return True
        if not applicable:
            return None
        for i in applicable:
            if flags[i]:
                return None
        return False

    return check


# action -> (done when this flag is set, applicable only while one of these is set); others
# always proceed
_ACTION_FLAGS: dict[str, tuple[str | None, tuple[str, ...]]] = {
    "follow_route": ("route_complete", ()),
    "goto_search_area": ("in_search_area", ()),
    "search_area": ("target_detected", ()),
    "orbit_target": ("target_classified", ("target_detected",)),
    "evade_threat": (None, ("threat_detected", "airborne_threat_near")),
    "avoid_threat_zone": (None, ("near_threat_zone",)),
    "return_to_base": ("at_base", ()),
    "report_target": ("target_reported", ("target_classified",)),
}


def _action_slots(name: str, index: Mapping[str, int],
                  table: Mapping[str, tuple[str | None, tuple[str, ...]]]
                  ) -> tuple[int, tuple[int, ...]]:
    """``(done_slot, applicable_slots)`` of an action, from its row of ``table``."""
    done, applicable = table.get(name, (None, ()))
    return (-1 if done is None else index[done]), tuple(index[f] for f in applicable)


class Vocabulary:
    """Every condition and action name of Recon-v0, with meanings and the leaf contract."""

    channels = CHANNELS

    def __init__(self) -> None:
        self.conditions: dict[str, ConditionSpec] = {
            name: ConditionSpec(name, meaning, FLAG_INDEX[name]) for name, meaning in FLAGS.items()}
        self.actions: dict[str, ActionSpec] = {}
        modes = (MANOEUVRES, SENSOR_MODES, COMMS_MODES)
        for ch, (channel, table) in enumerate(zip(CHANNELS, modes, strict=True)):
            for value, (name, meaning) in enumerate(table.items()):
                self.actions[name] = ActionSpec(
                    name, meaning, channel, ch, value, channel != "manoeuvre",
                    *_action_slots(name, FLAG_INDEX, _ACTION_FLAGS))
        self._default = np.zeros(len(CHANNELS), dtype=np.int64)

    def default_action(self) -> np.ndarray:
        """The action of a tick that requests nothing: hold_course, sensor_wide, comms_silent."""
        return self._default.copy()

    def compose(self, requests: Mapping[str, ActionSpec]) -> np.ndarray:
        """The env action for the channel requests won this tick (missing ones default)."""
        action = self._default.copy()
        for i, channel in enumerate(CHANNELS):
            spec = requests.get(channel)
            if spec is not None:
                action[i] = spec.value
        return action

    def describe(self) -> str:
        """Every name with its one-line meaning, as Markdown-friendly text."""
        lines = ["conditions:"]
        lines += [f"  {c.name}: {c.meaning}" for c in self.conditions.values()]
        for channel in CHANNELS:
            lines.append(f"actions ({channel}):")
            lines += [f"  {a.name}: {a.meaning}" for a in self.actions.values()
                      if a.channel == channel]
        return "\n".join(lines)


def vocabulary() -> Vocabulary:
    """The recon vocabulary, readable without building an env."""
    return Vocabulary()


RED_MODES: dict[str, str] = {
    "patrol": "fly the patrol route (default)",
    "intercept": "turn toward the nearest blue aircraft this fighter detects",
    "return_to_station": "fly back to the first point of the patrol route; done when there",
    "hold_course": "keep the current heading",
}
RED_FLAGS: dict[str, str] = {
    "blue_detected": "some blue aircraft is inside this fighter's radar (level >= 1)",
    "blue_in_weapon_range": "some blue aircraft is inside this fighter's weapon range (level 3)",
    "on_station": "within 5 km of the first point of the patrol route",
}
RED_FLAG_INDEX = {name: i for i, name in enumerate(RED_FLAGS)}


_RED_ACTION_FLAGS: dict[str, tuple[str | None, tuple[str, ...]]] = {
    "intercept": (None, ("blue_detected",)),
    "return_to_station": ("on_station", ()),
}


class RedVocabulary:
    """The vocabulary of a controllable enemy fighter (one ``manoeuvre`` channel, action is
    the index of a red mode)."""

    channels = ("manoeuvre",)

    def __init__(self) -> None:
        self.conditions: dict[str, ConditionSpec] = {
            name: ConditionSpec(name, meaning, RED_FLAG_INDEX[name])
            for name, meaning in RED_FLAGS.items()}
        self.actions: dict[str, ActionSpec] = {
            name: ActionSpec(name, meaning, "manoeuvre", 0, value, False,
                             *_action_slots(name, RED_FLAG_INDEX, _RED_ACTION_FLAGS))
            for value, (name, meaning) in enumerate(RED_MODES.items())}

    def default_action(self) -> int:
        return 0

    def compose(self, requests: Mapping[str, ActionSpec]) -> int:
        spec = requests.get("manoeuvre")
        return 0 if spec is None else spec.value

    def describe(self) -> str:
        lines = ["conditions:"]
        lines += [f"  {c.name}: {c.meaning}" for c in self.conditions.values()]
        lines.append("actions (manoeuvre):")
        lines += [f"  {a.name}: {a.meaning}" for a in self.actions.values()]
        return "\n".join(lines)


def red_vocabulary() -> RedVocabulary:
    """The vocabulary of controllable enemy fighters in the parallel env."""
    return RedVocabulary()
