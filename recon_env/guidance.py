"""The env's own guidance: one function per manoeuvre, turning a behaviour into setpoints.

Each takes the world and one blue aircraft and returns the heading, altitude and speed its
autopilot should hold for the next decision step. :data:`GUIDANCE` lists them in the order of
:data:`recon_env.vocabulary.MANOEUVRES` (the manoeuvre channel's action values).

Compiled by ``setup.py`` (Cython, untyped: some 5% of the kinematic step, which must run some
50 times faster than the JSBSim one); the same file runs interpreted without the build.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

from recon_env.flight import Setpoint
from recon_env.geometry import bearing, distance, wrap_angle
from recon_env.vocabulary import MANOEUVRES

if TYPE_CHECKING:
    from recon_env.world import Blue, World


def level(b: Blue) -> float:
    """The altitude a level manoeuvre holds: latched when levelling off after a climb or
    descent (re-targeting the current altitude every step would let the aircraft creep)."""
    if b.hold_altitude is None:
        b.hold_altitude = b.state.altitude
    return b.hold_altitude


def _toward(w: World, b: Blue, e: float, n: float, altitude: float | None = None,
            speed: float | None = None) -> Setpoint:
    s = b.state
    return Setpoint(bearing(s.east, s.north, e, n), level(b) if altitude is None else altitude,
                    b.spec.cruise_speed if speed is None else speed)


def goal(w: World, b: Blue) -> tuple[float, float]:
    """Where the mission wants this aircraft next: route, then search area, then home."""
    sc = w.scenario
    if b.waypoint < len(sc.route.waypoints):
        return sc.route.waypoints[b.waypoint][:2]
    if not w.classified:
        return sc.search_area.east, sc.search_area.north
    return sc.home.east, sc.home.north


def hold_course(w: World, b: Blue) -> Setpoint:
    return Setpoint(b.state.heading, level(b), b.spec.cruise_speed)


def follow_route(w: World, b: Blue) -> Setpoint:
    wps = w.scenario.route.waypoints
    if b.waypoint >= len(wps):
        return hold_course(w, b)
    e, n, alt = wps[b.waypoint]
    b.hold_altitude = alt
    return _toward(w, b, e, n, alt)


def goto_search_area(w: World, b: Blue) -> Setpoint:
    area = w.scenario.search_area
    return _toward(w, b, area.east, area.north)


def search_area(w: World, b: Blue) -> Setpoint:
    points = w.search_points
    if b.search_index < 0:
        s = b.state
        b.search_index = min(range(len(points)),
                             key=lambda i: distance(s.east, s.north, *points[i]))
    return _toward(w, b, *points[b.search_index])


def orbit_target(w: World, b: Blue) -> Setpoint:
    """Clockwise orbit at 0.6 x classification range, target on the right wing."""
    if not w.detected:
        return hold_course(w, b)
    s = b.state
    radius = 0.6 * w.scenario.sensor.classify_range
    d = distance(*w.target, s.east, s.north)
    outward = bearing(*w.target, s.east, s.north)
    correction = min(max(1.5 * (d - radius) / radius, -math.pi / 3), math.pi / 2)
    return Setpoint(outward + math.pi / 2 + correction, level(b), 0.8 * b.spec.cruise_speed)


def evade_threat(w: World, b: Blue) -> Setpoint:
    """Fly straight away from the threat holding the highest level (nearest first) at full
    speed; enemy aircraft close by count even before they detect us."""
    candidates = [i for i, t in enumerate(w.threats)
                  if b.levels[i] > 0 or (t.is_air and b.near[i])]
    if not candidates:
        return hold_course(w, b)
    t = w.threats[min(candidates, key=lambda i: (-b.levels[i], b.ranges[i]))]
    s = b.state
    return Setpoint(bearing(t.east, t.north, s.east, s.north), level(b),
                    w.scenario.limits.max_speed)


def avoid_threat_zone(w: World, b: Blue) -> Setpoint:
    """Skirt the nearest ground site's tracking ring on the side nearer the current goal."""
    s = b.state
    sites = [i for i, t in enumerate(w.threats) if not t.is_air and b.near[i]]
    if not sites:
        return hold_course(w, b)
    i = min(sites, key=lambda k: b.ranges[k] - w.threats[k].spec.tracking_radius)
    g = w.threats[i]
    ring = 1.15 * g.spec.tracking_radius
    outward = bearing(g.east, g.north, s.east, s.north)
    to_goal = bearing(s.east, s.north, *goal(w, b))
    if abs(wrap_angle(to_goal - outward)) < math.pi / 2:
        return Setpoint(to_goal, level(b), b.spec.cruise_speed)  # the goal lies away: go
    push = min(max(1.5 * (ring - b.ranges[i]) / ring, 0.0), math.pi / 2)
    left, right = outward - math.pi / 2 + push, outward + math.pi / 2 - push
    # the side nearer the goal; left on a tie (as min((left, right), key=...) picks)
    heading = right if abs(wrap_angle(right - to_goal)) < abs(wrap_angle(left - to_goal)) \
        else left
    return Setpoint(heading, level(b), b.spec.cruise_speed)


def return_to_base(w: World, b: Blue) -> Setpoint:
    home = w.scenario.home
    return _toward(w, b, home.east, home.north)


def climb(w: World, b: Blue) -> Setpoint:
    b.hold_altitude = None  # level manoeuvres latch wherever the climb stops
    return Setpoint(b.state.heading, w.scenario.limits.max_altitude, b.spec.cruise_speed)


def descend(w: World, b: Blue) -> Setpoint:
    b.hold_altitude = None
    return Setpoint(b.state.heading, w.scenario.limits.min_altitude, b.spec.cruise_speed)


GUIDANCE: tuple[Callable[[World, Blue], Setpoint], ...] = tuple(
    globals()[name] for name in MANOEUVRES)
