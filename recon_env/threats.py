"""Ground and airborne threats: placement, motion and the three defence-potential levels.

Level 0 = none, 1 = detected, 2 = tracked, 3 = engaged (the thesis's three threat levels). A
ground site's levels are concentric radii; an enemy aircraft's are ranges inside its radar cone.
A threat holds one level on each blue aircraft; :meth:`Threat.assess` computes it from the
aircraft's position, and the per-aircraft bookkeeping (engaged seconds, kills) lives with the
aircraft.
"""

from __future__ import annotations

import math

import numpy as np

from recon_env.geometry import TWO_PI, bearing
from recon_env.scenario import AirThreat, GroundThreat, KillModel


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


class Threat:
    """What both threat kinds share: a name, a position, a kill model."""

    is_air = False

    def __init__(self, name: str, kill: KillModel):
        self.name, self.kill = name, kill
        self.east = self.north = self.altitude = 0.0

    def assess(self, east: float, north: float, altitude: float) -> tuple[int, float, bool]:
        """(level, range, near) this threat holds on an aircraft at that position."""
        raise NotImplementedError


class GroundSite(Threat):
    def __init__(self, spec: GroundThreat):
        super().__init__(spec.name, spec.kill)
        self.spec = spec

    def reset(self, rng: np.random.Generator) -> None:
        de, dn = _jitter(rng, self.spec.jitter)
        self.east, self.north = self.spec.east + de, self.spec.north + dn

    def assess(self, east: float, north: float, altitude: float) -> tuple[int, float, bool]:
        s = self.spec
        d = math.hypot(east - self.east, north - self.north)
        level = (3 if d <= s.engagement_radius else 2 if d <= s.tracking_radius
                 else 1 if d <= s.detection_radius else 0)
        return level, d, d <= 1.25 * s.tracking_radius


class EnemyAircraft(Threat):
    """An enemy fighter, turn-rate limited. Uncontrolled, it flies its waypoint loop (patrol);
    a controllable one takes a red command each step
    (:data:`recon_env.vocabulary.RED_MODES`)."""

    is_air = True
    MAX_TURN_RATE = math.radians(9.0)

    def __init__(self, spec: AirThreat):
        super().__init__(spec.name, spec.kill)
        self.spec = spec
        self.route: list[tuple[float, float]] = []
        self.index = 0
        self.heading = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        s = self.spec
        self.route = []
        for e, n in s.route:
            de, dn = _jitter(rng, s.jitter)
            self.route.append((e + de, n + dn))
        (self.east, self.north), self.altitude, self.index = self.route[0], s.altitude, 1
        self.heading = bearing(self.east, self.north, *self.route[1])

    def move(self, dt: float, mode: int = 0, chase: tuple[float, float] | None = None) -> None:
        """Fly one step: patrol (0), intercept ``chase`` (1; patrol when None), return to the
        first route point (2) or hold course (3)."""
        east, north, heading, speed = self.east, self.north, self.heading, self.spec.speed
        if mode == 1 and chase is not None:
            goal: tuple[float, float] | None = chase
        elif mode == 2:
            goal = self.route[0]
        elif mode == 3:
            goal = None
        else:
            te, tn = self.route[self.index]
            if math.hypot(te - east, tn - north) < speed * dt * 2.0:
                self.index = (self.index + 1) % len(self.route)
            goal = self.route[self.index]
        if goal is not None:
            # wrap_angle and min(max(err, -limit), limit), written out (same operations)
            err = (math.atan2(goal[0] - east, goal[1] - north) - heading + math.pi) % TWO_PI \
                - math.pi
            limit = self.MAX_TURN_RATE * dt
            if -limit > err:
                err = -limit
            if limit < err:
                err = limit
            heading = self.heading = (heading + err + math.pi) % TWO_PI - math.pi
        step = speed * dt
        self.east = east + step * math.sin(heading)
        self.north = north + step * math.cos(heading)

    def assess(self, east: float, north: float, altitude: float) -> tuple[int, float, bool]:
        s = self.spec
        de, dn = east - self.east, north - self.north
        d = math.hypot(math.hypot(de, dn), altitude - self.altitude)
        off = abs((math.atan2(de, dn) - self.heading + math.pi) % TWO_PI - math.pi)
        in_cone = off <= s.radar_cone / 2.0
        level = (0 if not in_cone else 3 if d <= s.weapon_range
                 else 2 if d <= s.track_range else 1 if d <= s.radar_range else 0)
        return level, d, d <= 1.25 * s.radar_range
