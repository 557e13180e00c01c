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
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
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
    "avoid_threat_zone": "skirt the nearest ground threat's tracking ring toward the current goal",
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
    name: str
    meaning: str
    test: Callable[[Mapping[str, Any]], bool]


@dataclass(frozen=True)
class ActionSpec:
    name: str
    meaning: str
    channel: str
    value: int
    instant: bool
    check: Callable[[Mapping[str, Any]], bool | None]


def _flag_test(index: int) -> Callable[[Mapping[str, Any]], bool]:
    def test(obs: Mapping[str, Any]) -> bool:
        return bool(obs["flags"][index])

    return test


def _proceed(obs: Mapping[str, Any]) -> bool | None:
    return None


def _done_when(flag: str, unless: str | None = None) -> Callable[[Mapping[str, Any]], bool | None]:
    """Done (True) when ``flag`` is set; not applicable (False) while ``unless`` is clear."""
    i = FLAG_INDEX[flag]
    j = FLAG_INDEX[unless] if unless else None

    def check(obs: Mapping[str, Any]) -> bool | None:
        flags = obs["flags"]
        if flags[i]:
            return True
        if j is not None and not flags[j]:
            return False
        return None

    return check


def _applicable_when(*flags: str) -> Callable[[Mapping[str, Any]], bool | None]:
    idx = [FLAG_INDEX[f] for f in flags]

    def check(obs: Mapping[str, Any]) -> bool | None:
        f = obs["flags"]
        return None if any(f[i] for i in idx) else False

    return check


_CHECKS: dict[str, Callable[[Mapping[str, Any]], bool | None]] = {
    "follow_route": _done_when("route_complete"),
    "goto_search_area": _done_when("in_search_area"),
    "search_area": _done_when("target_detected"),
    "orbit_target": _done_when("target_classified", unless="target_detected"),
    "evade_threat": _applicable_when("threat_detected", "airborne_threat_near"),
    "avoid_threat_zone": _applicable_when("near_threat_zone"),
    "return_to_base": _done_when("at_base"),
    "report_target": _done_when("target_reported", unless="target_classified"),
}


class Vocabulary:
    """Every condition and action name of Recon-v0, with meanings and the leaf contract."""

    channels = CHANNELS

    def __init__(self) -> None:
        self.conditions: dict[str, ConditionSpec] = {
            name: ConditionSpec(name, meaning, _flag_test(i))
            for i, (name, meaning) in enumerate(FLAGS.items())}
        self.actions: dict[str, ActionSpec] = {}
        for channel, table in zip(CHANNELS, (MANOEUVRES, SENSOR_MODES, COMMS_MODES), strict=True):
            for value, (name, meaning) in enumerate(table.items()):
                self.actions[name] = ActionSpec(name, meaning, channel, value,
                                                instant=channel != "manoeuvre",
                                                check=_CHECKS.get(name, _proceed))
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


def _red_flag(name: str, done: bool) -> Callable[[Mapping[str, Any]], bool | None]:
    i = RED_FLAG_INDEX[name]

    def check(obs: Mapping[str, Any]) -> bool | None:
        if obs["flags"][i]:
            return True if done else None
        return None if done else False

    return check


class RedVocabulary:
    """The vocabulary of a controllable enemy fighter (one ``manoeuvre`` channel, action is
    the index of a red mode)."""

    channels = ("manoeuvre",)

    def __init__(self) -> None:
        self.conditions: dict[str, ConditionSpec] = {
            name: ConditionSpec(name, meaning, _flag_test(i))
            for i, (name, meaning) in enumerate(RED_FLAGS.items())}
        checks = {"intercept": _red_flag("blue_detected", done=False),
                  "return_to_station": _red_flag("on_station", done=True)}
        self.actions: dict[str, ActionSpec] = {
            name: ActionSpec(name, meaning, "manoeuvre", value, instant=False,
                             check=checks.get(name, _proceed))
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
