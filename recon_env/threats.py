"""Ground and airborne threats: placement, motion and the three defence-potential levels.

Level 0 = none, 1 = detected, 2 = tracked, 3 = engaged (the thesis's three threat levels). A
ground site's levels are concentric radii; an enemy aircraft's are ranges inside its radar cone.
A threat holds one level on each blue aircraft; :meth:`Threat.assess` computes it from the
aircraft's position, and the per-aircraft bookkeeping (engaged seconds, kills) lives with the
aircraft.

Compiled by ``setup.py`` (Cython, pure-Python mode: the threats are extension types whose
geometry runs on C doubles), because :meth:`Threat.assess` runs for every threat on every
aircraft at every decision step and the kinematic step must run some 50 times faster than the
JSBSim one. Without the build the same file runs interpreted, with the same results bit for
bit (distances are ``sqrt(x * x + y * y)`` on both paths).
"""

from __future__ import annotations

import math
from array import array

import cython
import numpy as np
from cython.cimports.libc.math import atan2, cos, fabs, sin, sqrt

from recon_env.geometry import TWO_PI, bearing
from recon_env.scenario import AirThreat, GroundThreat, KillModel

_PI = math.pi


def _jitter(rng: np.random.Generator, radius: float) -> tuple[float, float]:
    """A uniform random offset inside a disc (always draws, so draw order never depends on it)."""
    r, a = radius * math.sqrt(rng.random()), rng.random() * 2.0 * math.pi
    return r * math.sin(a), r * math.cos(a)


def kills(kill: KillModel, engaged_s: float, dt: float, rng: np.random.Generator) -> bool:
    """Whether a threat engaging for ``engaged_s`` seconds so far (this step's ``dt`` included)
    shoots the aircraft down during this step."""
    if kill.model == "exposure":
        return engaged_s >= kill.seconds
    return bool(rng.random() < 1.0 - (1.0 - kill.per_second) ** dt)


@cython.cclass
class Threat:
    """What both threat kinds share: a name, a position, a kill model (C fields declared in
    ``threats.pxd``)."""

    def __init__(self, name: str, kill: KillModel, is_air: bool):
        self.name, self.kill, self.is_air = name, kill, is_air
        self.east = self.north = self.altitude = 0.0
        self.last_range, self.last_near = math.inf, False

    def __reduce__(self) -> tuple:
        """Pickles with its state (a vector env's copy or a worker flies on from it)."""
        return type(self), (self.spec,), self._state()

    def _state(self) -> tuple:
        return self.east, self.north, self.altitude, self.last_range, self.last_near

    def __setstate__(self, state: tuple) -> None:
        self.east, self.north, self.altitude, self.last_range, self.last_near = state[:5]

    def assess(self, east: float, north: float, altitude: float) -> tuple[int, float, bool]:
        """(level, range, near) this threat holds on an aircraft at that position."""
        level = self.assess_c(east, north, altitude)
        return level, self.last_range, self.last_near

    @cython.cfunc
    def assess_c(self, east: cython.double, north: cython.double,
                 altitude: cython.double) -> cython.int:
        """The level on an aircraft at that position; range and near go to ``last_range`` and
        ``last_near`` (the compiled world reads them without a tuple)."""
        raise NotImplementedError


@cython.cclass
class GroundSite(Threat):
    """A SAM site: concentric detection, tracking and engagement rings (the spec's radii, read
    once as C doubles)."""

    def __init__(self, spec: GroundThreat):
        super().__init__(spec.name, spec.kill, False)
        self.spec = spec
        self.detection_radius = spec.detection_radius
        self.tracking_radius = spec.tracking_radius
        self.engagement_radius = spec.engagement_radius

    def reset(self, rng: np.random.Generator) -> None:
        de, dn = _jitter(rng, self.spec.jitter)
        self.east, self.north = self.spec.east + de, self.spec.north + dn

    @cython.cfunc
    def assess_c(self, east: cython.double, north: cython.double,
                 altitude: cython.double) -> cython.int:
        de: cython.double = east - self.east
        dn: cython.double = north - self.north
        d: cython.double = sqrt(de * de + dn * dn)
        self.last_range, self.last_near = d, d <= 1.25 * self.tracking_radius
        return (3 if d <= self.engagement_radius else 2 if d <= self.tracking_radius
                else 1 if d <= self.detection_radius else 0)


@cython.cclass
class EnemyAircraft(Threat):
    """An enemy fighter, turn-rate limited. Uncontrolled, it flies its waypoint loop (patrol);
    a controllable one takes a red command each step
    (:data:`recon_env.vocabulary.RED_MODES`)."""

    MAX_TURN_RATE = math.radians(9.0)

    def __init__(self, spec: AirThreat):
        super().__init__(spec.name, spec.kill, True)
        # the spec's numbers (a frozen dataclass), read once as C doubles
        self.spec = spec
        self._speed = spec.speed
        self._radar_range = spec.radar_range
        self._track_range = spec.track_range
        self._weapon_range = spec.weapon_range
        self._radar_cone = spec.radar_cone
        self._max_turn_rate = self.MAX_TURN_RATE
        self.route = []
        self._route = array("d")
        self.index = 0
        self.heading = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        s = self.spec
        self.route = []
        for e, n in s.route:
            de, dn = _jitter(rng, s.jitter)
            self.route.append((e + de, n + dn))
        self._route = array("d", [x for point in self.route for x in point])  # flat, for C
        (self.east, self.north), self.altitude, self.index = self.route[0], s.altitude, 1
        self.heading = bearing(self.east, self.north, *self.route[1])

    def _state(self) -> tuple:
        return (*Threat._state(self), list(self.route), self.index, self.heading)

    def __setstate__(self, state: tuple) -> None:
        Threat.__setstate__(self, state)
        self.route, self.index, self.heading = state[5:]
        self._route = array("d", [x for point in self.route for x in point])

    def move(self, dt: float, mode: int = 0, chase: tuple[float, float] | None = None) -> None:
        """Fly one step: patrol (0), intercept ``chase`` (1; patrol when None), return to the
        first route point (2) or hold course (3)."""
        if chase is None:
            self.move_c(dt, mode, False, 0.0, 0.0)
        else:
            self.move_c(dt, mode, True, chase[0], chase[1])

    @cython.cfunc
    def move_c(self, dt: cython.double, mode: cython.int, has_chase: cython.bint,
               chase_e: cython.double, chase_n: cython.double) -> cython.void:
        """:meth:`move` on C values (``has_chase``: whether ``chase_e``, ``chase_n`` hold a
        position to intercept)."""
        east: cython.double = self.east
        north: cython.double = self.north
        heading: cython.double = self.heading
        speed: cython.double = self._speed
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        steer: cython.bint = True
        goal_e: cython.double
        goal_n: cython.double
        if mode == 1 and has_chase:
            goal_e, goal_n = chase_e, chase_n
        elif mode == 2:
            goal_e, goal_n = self._route[0], self._route[1]
        elif mode == 3:
            steer = False
        else:
            de: cython.double = self._route[2 * self.index] - east
            dn: cython.double = self._route[2 * self.index + 1] - north
            if sqrt(de * de + dn * dn) < speed * dt * 2.0:
                self.index = (self.index + 1) % len(self.route)
            goal_e, goal_n = self._route[2 * self.index], self._route[2 * self.index + 1]
        if steer:
            # wrap_angle and min(max(err, -limit), limit), written out (same operations)
            err: cython.double = (atan2(goal_e - east, goal_n - north) - heading + pi) % two_pi \
                - pi
            limit: cython.double = self._max_turn_rate * dt
            if -limit > err:
                err = -limit
            if limit < err:
                err = limit
            heading = self.heading = (heading + err + pi) % two_pi - pi
        step: cython.double = speed * dt
        self.east = east + step * sin(heading)
        self.north = north + step * cos(heading)

    @cython.cfunc
    def assess_c(self, east: cython.double, north: cython.double,
                 altitude: cython.double) -> cython.int:
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        de: cython.double = east - self.east
        dn: cython.double = north - self.north
        da: cython.double = altitude - self.altitude
        d: cython.double = sqrt(de * de + dn * dn + da * da)
        off: cython.double = fabs((atan2(de, dn) - self.heading + pi) % two_pi - pi)
        in_cone: cython.bint = off <= self._radar_cone / 2.0
        self.last_range, self.last_near = d, d <= 1.25 * self._radar_range
        return (0 if not in_cone else 3 if d <= self._weapon_range
                else 2 if d <= self._track_range else 1 if d <= self._radar_range else 0)
