"""The observation of one recon aircraft: a Dict space of named fields, and how to fill it.

Fields (float32 unless noted; bearings are relative to the aircraft's heading, radians in
[-pi, pi), clockwise positive; ranges are horizontal metres):

- ``own``: east, north, altitude (m), heading (rad from north), speed (m/s), fuel fraction
- ``flags`` (MultiBinary): the condition flags, in :data:`recon_env.vocabulary.FLAGS` order
- ``threat_level`` (Discrete 4): highest level any threat holds on us (0 none .. 3 engaged)
- ``waypoint``, ``search_area``, ``home``: bearing, range to the next route waypoint (zeros
  once the route is complete), to the search-area centre, to home base
- ``target``: bearing, range, known (1 once detected; all zeros before)
- ``progress``: classification dwell fraction, report transmission fraction, time fraction
- ``threats`` (K x 5): the K nearest known threats, nearest first, each row: known (1/0),
  airborne (1/0), bearing, range, level; ground sites are always known (briefed), enemy aircraft
  once within the aircraft's threat-warning range. Unused rows are zeros.

:func:`observe` is compiled by ``setup.py`` (Cython, pure-Python mode: its arithmetic runs on
C doubles), because it runs at every step and the kinematic step must run some 50 times
faster than the JSBSim one. Without the build the same file runs interpreted, with the same
float32 values bit for bit (distances are ``sqrt(x * x + y * y)`` on both paths).
"""

from __future__ import annotations

import math

import cython
import numpy as np
from cython.cimports.libc.math import atan2, sqrt
from gymnasium import spaces

from recon_env.geometry import bearing, distance, wrap_angle
from recon_env.vocabulary import FLAGS

MAX_RANGE = 2.0e6
PI = math.pi
TWO_PI = 2.0 * math.pi

# The layout of the float buffer, written once: field -> (low, high) per component, in buffer
# order; observe() writes at these offsets, slices the Box fields out of the buffer by them,
# and observation_space() builds the Boxes from them. The threat rows follow.
BOX_FIELDS: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "own": ((-MAX_RANGE, -MAX_RANGE, 0.0, -PI, 0.0, 0.0),
            (MAX_RANGE, MAX_RANGE, 30000.0, PI, 1000.0, 1.0)),
    "waypoint": ((-PI, 0.0), (PI, MAX_RANGE)),
    "search_area": ((-PI, 0.0), (PI, MAX_RANGE)),
    "home": ((-PI, 0.0), (PI, MAX_RANGE)),
    "target": ((-PI, 0.0, 0.0), (PI, MAX_RANGE, 1.0)),
    "progress": ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
}
THREAT_ROW = ((0.0, 0.0, -PI, 0.0, 0.0), (1.0, 1.0, PI, MAX_RANGE, 3.0))


def _offsets() -> dict[str, tuple[int, int]]:
    out, start = {}, 0
    for name, (low, _) in BOX_FIELDS.items():
        out[name] = (start, start + len(low))
        start += len(low)
    return out


OFFSETS = _offsets()  # field -> (start, stop) in the buffer
OBS_FLOATS = OFFSETS["progress"][1]  # the Box fields; the threat rows follow
_OWN = cython.declare(cython.Py_ssize_t, OFFSETS["own"][0])
_WAYPOINT = cython.declare(cython.Py_ssize_t, OFFSETS["waypoint"][0])
_SEARCH_AREA = cython.declare(cython.Py_ssize_t, OFFSETS["search_area"][0])
_HOME = cython.declare(cython.Py_ssize_t, OFFSETS["home"][0])
_TARGET = cython.declare(cython.Py_ssize_t, OFFSETS["target"][0])
_PROGRESS = cython.declare(cython.Py_ssize_t, OFFSETS["progress"][0])
_ROW = cython.declare(cython.Py_ssize_t, len(THREAT_ROW[0]))
# the Box fields' slices of the buffer, made once (a dict comprehension per step costs 0.4 us)
_SLICES = tuple((name, slice(start, stop)) for name, (start, stop) in OFFSETS.items())


def observation_space(max_threats: int) -> spaces.Dict:
    """The Dict observation space for ``max_threats`` threat rows."""
    f32 = np.float32

    def box(name: str) -> spaces.Box:
        low, high = BOX_FIELDS[name]
        return spaces.Box(np.array(low, f32), np.array(high, f32), dtype=f32)

    return spaces.Dict({
        "own": box("own"),
        "flags": spaces.MultiBinary(len(FLAGS)),
        "threat_level": spaces.Discrete(4),
        **{name: box(name) for name in ("waypoint", "search_area", "home", "target",
                                         "progress")},
        "threats": spaces.Box(np.tile(np.array(THREAT_ROW[0], f32), (max_threats, 1)),
                              np.tile(np.array(THREAT_ROW[1], f32), (max_threats, 1)),
                              dtype=f32),
    })


def observe(world, blue, max_threats: int, warning_range: float) -> dict[str, np.ndarray | int]:
    """Fill one blue aircraft's observation from a :class:`~recon_env.world.World`.

    Every float is written into one fresh float32 buffer (through a C view of it when
    compiled); the Box fields are views of that buffer, so each call returns new arrays that
    share nothing with an earlier observation.
    """
    sc = world.scenario
    e: cython.double = blue.east
    n: cython.double = blue.north
    hdg: cython.double = blue.heading
    max_range: cython.double = MAX_RANGE
    pi: cython.double = PI
    two_pi: cython.double = TWO_PI
    # own: the clamps mirror min(max(x, lo), hi), NaN and signed zeros included
    east: cython.double = -max_range if -max_range > e else e
    north: cython.double = -max_range if -max_range > n else n
    alt: cython.double = blue.altitude
    alt = 0.0 if 0.0 > alt else alt
    speed: cython.double = blue.speed
    speed = 0.0 if 0.0 > speed else speed
    fuel_kg: cython.double = blue.fuel_kg
    full_kg: cython.double = sc.agent.fuel_kg
    fuel: cython.double = fuel_kg / full_kg
    fuel = 0.0 if 0.0 > fuel else fuel
    dwell: cython.double = _fraction(world.classified, blue.dwell_s, sc.sensor.dwell_s)
    transmit: cython.double = _fraction(world.reported, blue.transmit_s, sc.comms.transmit_s)
    time: cython.double = world.time
    time_limit: cython.double = sc.limits.time_limit_s
    elapsed: cython.double = time / time_limit
    buf = np.zeros(OBS_FLOATS + _ROW * max_threats, np.float32)
    values: cython.float[::1] = buf
    values[_OWN] = max_range if max_range < east else east
    values[_OWN + 1] = max_range if max_range < north else north
    values[_OWN + 2] = 30000.0 if 30000.0 < alt else alt
    values[_OWN + 3] = (hdg + pi) % two_pi - pi
    values[_OWN + 4] = 1000.0 if 1000.0 < speed else speed
    values[_OWN + 5] = 1.0 if 1.0 < fuel else fuel
    values[_PROGRESS] = dwell
    values[_PROGRESS + 1] = transmit
    values[_PROGRESS + 2] = 1.0 if 1.0 < elapsed else elapsed
    # bearing (relative to the heading) and range of each point fill values[slot:slot + 2]
    area, home, wps = sc.search_area, sc.home, sc.route.waypoints
    _bearing_range(values, _SEARCH_AREA, area.east, area.north, e, n, hdg)
    _bearing_range(values, _HOME, home.east, home.north, e, n, hdg)
    if blue.waypoint < len(wps):
        wp = wps[blue.waypoint]
        _bearing_range(values, _WAYPOINT, wp[0], wp[1], e, n, hdg)
    if world.detected:
        _bearing_range(values, _TARGET, world.target_east, world.target_north, e, n, hdg)
        values[_TARGET + 2] = 1.0
    ranges, levels, threats = blue.ranges, blue.levels, world.threats
    rows = sorted([(ranges[i], i) for i, t in enumerate(threats)
                   if not t.is_air or ranges[i] <= warning_range])
    slot: cython.Py_ssize_t = OBS_FLOATS
    for _, i in rows[:max_threats]:
        t = threats[i]
        values[slot] = 1.0
        values[slot + 1] = 1.0 if t.is_air else 0.0
        _bearing_range(values, slot + 2, t.east, t.north, e, n, hdg)
        values[slot + 4] = levels[i]
        slot += _ROW
    (n0, s0), (n1, s1), (n2, s2), (n3, s3), (n4, s4), (n5, s5) = _SLICES
    obs = {n0: buf[s0], n1: buf[s1], n2: buf[s2], n3: buf[s3], n4: buf[s4], n5: buf[s5]}
    obs["flags"] = blue.flags.copy()
    obs["threat_level"] = blue.threat_level
    obs["threats"] = buf[OBS_FLOATS:].reshape(max_threats, _ROW)
    return obs


@cython.cfunc
def _fraction(done: cython.bint, have: cython.double, need: cython.double) -> cython.double:
    """Progress of a timed task: 1 once done, else ``have / need`` capped at 1."""
    if done:
        return 1.0
    f: cython.double = have / (1e-9 if 1e-9 > need else need)
    return 1.0 if 1.0 < f else f


@cython.cfunc
def _bearing_range(values: cython.float[::1], slot: cython.Py_ssize_t, te: cython.double,
                   tn: cython.double, e: cython.double, n: cython.double,
                   hdg: cython.double) -> cython.void:
    """values[slot], values[slot + 1] = bearing relative to ``hdg``, clamped range of the point
    ``te``, ``tn`` seen from ``e``, ``n``."""
    pi: cython.double = PI
    two_pi: cython.double = TWO_PI
    max_range: cython.double = MAX_RANGE
    de: cython.double = te - e
    dn: cython.double = tn - n
    values[slot] = (atan2(de, dn) - hdg + pi) % two_pi - pi  # as wrap_angle does
    d: cython.double = sqrt(de * de + dn * dn)
    values[slot + 1] = max_range if max_range < d else d


def red_observation_space(n_blue: int) -> spaces.Dict:
    """Observation of a controllable enemy fighter: own state, every blue aircraft, flags.

    - ``own``: east, north, altitude (m), heading (rad), speed (m/s)
    - ``blues`` (n_blue x 4): active (1/0), bearing relative to our heading, range (m), the
      level we hold on it (0 .. 3); rows follow the scenario's blue order
    - ``flags`` (MultiBinary): :data:`recon_env.vocabulary.RED_FLAGS` in order
    """
    f32 = np.float32
    return spaces.Dict({
        "own": spaces.Box(np.array([-MAX_RANGE, -MAX_RANGE, 0, -PI, 0], f32),
                          np.array([MAX_RANGE, MAX_RANGE, 30000, PI, 1000], f32), dtype=f32),
        "blues": spaces.Box(np.tile(np.array([0, -PI, 0, 0], f32), (n_blue, 1)),
                            np.tile(np.array([1, PI, MAX_RANGE, 3], f32), (n_blue, 1)),
                            dtype=f32),
        "flags": spaces.MultiBinary(3),
    })


def observe_red(world, index: int) -> dict[str, np.ndarray]:
    """Observation of ``world.threats[index]``, a controllable enemy fighter."""
    t = world.threats[index]
    blues = np.zeros((len(world.blues), 4), dtype=np.float32)
    for row, b in enumerate(world.blues):
        if b.active:
            d = min(distance(t.east, t.north, b.state.east, b.state.north), MAX_RANGE)
            blues[row] = (1.0, wrap_angle(bearing(t.east, t.north, b.state.east, b.state.north)
                                          - t.heading), d, b.levels[index])
    levels = blues[:, 3]
    station = distance(t.east, t.north, *t.route[0]) <= 5000.0
    return {
        "own": np.array([min(max(t.east, -MAX_RANGE), MAX_RANGE),
                         min(max(t.north, -MAX_RANGE), MAX_RANGE), t.altitude,
                         wrap_angle(t.heading), t.spec.speed], dtype=np.float32),
        "blues": blues,
        "flags": np.array([levels.max() >= 1, levels.max() >= 3, station], dtype=np.int8),
    }
