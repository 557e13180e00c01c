"""The oracle: a scripted pilot that is told where the target is, to check that missions are
solvable.

It is no baseline and is never compared with trees: it cheats (it reads the target's true
position and the sites' jittered positions from the world). It flies straight to the target
along the shortest way around the ground sites' engagement rings (a visibility graph over
points on the inflated rings), orbits the target inside classification range with the narrow
sensor once detected (or passes over it, for a sensor whose field of view cannot see the side),
turns away from any fighter that tracks it, and flies home the same way, reporting on the way.
It flies the :class:`~recon_env.world.World` directly with setpoint commands (no Gymnasium
layer, so thousands of missions take minutes), seeded as ``Recon-v0.reset(seed)`` is.

``python -m recon_env.oracle SCENARIO... --seeds 20`` prints its success rate per scenario.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from gymnasium.utils import seeding

from recon_env.flight import Setpoint
from recon_env.geometry import bearing, wrap_angle
from recon_env.scenario import Scenario, ScenarioError, load_scenario
from recon_env.world import World

BLOCK = 1.03  # a segment is blocked when it passes within this x a site's engagement radius
INFLATE = 1.15  # the graph's points lie on rings this x the engagement radius (or further)
RING_POINTS = 16  # graph nodes per ring


@dataclass(frozen=True)
class OracleResult:
    scenario: str
    kind: str
    seed: int
    outcome: str
    score: float


def _blocked(p: np.ndarray, q: np.ndarray, circles: np.ndarray) -> np.ndarray:
    """For segments p[i] -> q[i] (arrays (..., 2)), whether any circle (C, 3) cuts them."""
    if len(circles) == 0:
        return np.zeros(np.broadcast_shapes(p.shape, q.shape)[:-1], dtype=bool)
    d = (q - p)[..., None, :]
    c = circles[:, :2]
    rel = c - p[..., None, :]
    length2 = np.maximum((d * d).sum(-1), 1e-9)
    t = np.clip((rel * d).sum(-1) / length2, 0.0, 1.0)
    gap = rel - t[..., None] * d
    return ((gap * gap).sum(-1) < circles[:, 2] ** 2).any(-1)


def plan(start: tuple[float, float], goal: tuple[float, float],
         circles: np.ndarray) -> list[tuple[float, float]]:
    """The shortest polyline start -> goal that stays out of the circles (E, N, radius), over a
    visibility graph of points on rings larger than the circles (by INFLATE / BLOCK); [goal]
    when none is in the way, or when no way round exists."""
    s, g = np.array(start), np.array(goal)
    if not _blocked(s, g, circles):
        return [goal]
    angles = np.linspace(0.0, 2.0 * math.pi, RING_POINTS, endpoint=False)
    ring = np.stack([np.sin(angles), np.cos(angles)], -1) / math.cos(math.pi / RING_POINTS)
    points = (circles[:, None, :2]
              + INFLATE / BLOCK * circles[:, None, 2:3] * ring).reshape(-1, 2)
    inside = ((points[:, None, :] - circles[None, :, :2]) ** 2).sum(-1) < circles[:, 2] ** 2
    nodes = np.concatenate([s[None], points[~inside.any(-1)], g[None]])
    free = ~_blocked(nodes[:, None, :], nodes[None, :, :], circles)
    cost = np.where(free, np.hypot(*(nodes[:, None, :] - nodes[None, :, :]).transpose(2, 0, 1)),
                    np.inf)
    n = len(nodes)
    dist, prev, done = np.full(n, np.inf), np.full(n, -1), np.zeros(n, dtype=bool)
    dist[0] = 0.0
    for _ in range(n):
        i = int(np.argmin(np.where(done, np.inf, dist)))
        if done[i] or not np.isfinite(dist[i]):
            break
        done[i] = True
        better = dist[i] + cost[i] < dist
        dist[better], prev[better] = dist[i] + cost[i][better], i
    if not np.isfinite(dist[-1]):
        return [goal]
    path, i = [], n - 1
    while i > 0:
        path.append((float(nodes[i][0]), float(nodes[i][1])))
        i = int(prev[i])
    return path[::-1]


class Oracle:
    """Flies the lead aircraft of a world that has been reset."""

    def __init__(self, world: World):
        self.w, self.b = world, world.blues[0]
        sc = world.scenario
        self.altitude = sc.route.waypoints[-1][2]
        self.wide_sides = sc.sensor.field_of_view >= math.radians(200.0)
        self.path: list[tuple[float, float]] = []
        self.goal: tuple[float, float] | None = None

    def _circles(self, goal: tuple[float, float]) -> np.ndarray:
        s = self.b.state
        rows = []
        for g in self.w.ground:
            r = BLOCK * g.spec.engagement_radius
            holds_goal = math.hypot(goal[0] - g.east, goal[1] - g.north) <= r
            holds_us = math.hypot(s.east - g.east, s.north - g.north) <= r
            if not (holds_goal or holds_us):
                rows.append((g.east, g.north, r))
        return np.array(rows, dtype=float).reshape(-1, 3)

    def _heading_to(self, goal: tuple[float, float]) -> float:
        s = self.b.state
        here = np.array([s.east, s.north])
        for g in self.w.ground:  # inside a ring that does not hold the goal: straight out
            r = BLOCK * g.spec.engagement_radius
            if (math.hypot(s.east - g.east, s.north - g.north) < r
                    and math.hypot(goal[0] - g.east, goal[1] - g.north) > r):
                self.goal = None
                return bearing(g.east, g.north, s.east, s.north)
        circles = self._circles(goal)
        if goal != self.goal or _blocked(here, np.array(self.path[0]), circles):
            self.goal, self.path = goal, plan((s.east, s.north), goal, circles)
        for k in range(len(self.path) - 1, 0, -1):  # the furthest path point in plain view
            if not _blocked(here, np.array(self.path[k]), circles):
                del self.path[:k]
                break
        if len(self.path) > 1 and math.hypot(self.path[0][0] - s.east,
                                             self.path[0][1] - s.north) < 1000.0:
            del self.path[0]
        return bearing(s.east, s.north, *self.path[0])

    def _escape(self) -> float | None:
        """Out of the radar cone of the nearest fighter that tracks us, if one does: square to
        its heading, on the side we already lie."""
        w, b, s = self.w, self.b, self.b.state
        worst = [i for i, t in enumerate(w.threats) if t.is_air and b.levels[i] >= 2]
        if not worst:
            return None
        t = w.threats[min(worst, key=lambda i: b.ranges[i])]
        side = wrap_angle(bearing(t.east, t.north, s.east, s.north) - t.heading)
        return t.heading + math.copysign(math.pi / 2, side)

    def command(self) -> tuple[int, int, int, Setpoint]:
        w, b, s = self.w, self.b, self.b.state
        sc = w.scenario
        sensor = int(w.detected and not w.classified)
        comms = int(w.classified)
        heading = self._escape()
        speed = b.spec.cruise_speed
        if heading is None and not w.classified:
            d = math.hypot(w.target[0] - s.east, w.target[1] - s.north)
            classify = sc.sensor.classify_range
            if w.detected and d <= 1.3 * classify:
                heading = self._orbit(d, classify) if self.wide_sides else self._pass(d, classify)
            else:
                heading = self._heading_to(w.target)
        elif heading is None:
            heading = self._heading_to((sc.home.east, sc.home.north))
        return 0, sensor, comms, Setpoint(heading, self.altitude, speed)

    def _orbit(self, d: float, classify: float) -> float:
        s, radius = self.b.state, 0.6 * self.w.scenario.sensor.classify_range
        outward = bearing(*self.w.target, s.east, s.north)
        correction = min(max(1.5 * (d - radius) / radius, -math.pi / 3), math.pi / 2)
        return outward + math.pi / 2 + correction

    def _pass(self, d: float, classify: float) -> float:
        """Over the target and on, then back once beyond 0.8 x classification range."""
        s = self.b.state
        to_target = bearing(s.east, s.north, *self.w.target)
        if d > 0.8 * classify or abs(wrap_angle(to_target - s.heading)) < math.pi / 2:
            return to_target
        return s.heading


def fly(scenario: Scenario | str, seed: int, flight_model: str = "kinematic") -> OracleResult:
    """One oracle episode on ``scenario`` with episode seed ``seed``."""
    sc = load_scenario(scenario)
    world = World(sc, flight_model)
    world.reset(seeding.np_random(seed)[0])
    oracle = Oracle(world)
    while world.outcome is None:
        world.step([oracle.command()])
    return OracleResult(sc.name, sc.kind, seed, world.outcome, world.score)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m recon_env.oracle",
                                     description="The oracle's success rate per scenario.")
    parser.add_argument("scenarios", nargs="+", help="built-in names, TOML paths, NAME~K, "
                        "gen:PRESET~K")
    parser.add_argument("--seeds", type=int, default=10, help="episode seeds 0..N-1")
    parser.add_argument("--flight-model", default="kinematic", choices=("kinematic", "jsbsim"))
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error("--seeds: expected at least 1")
    try:
        scenarios = [load_scenario(s) for s in args.scenarios]
    except ScenarioError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for sc in scenarios:
        runs = [fly(sc, k, args.flight_model) for k in range(args.seeds)]
        outcomes = Counter(r.outcome for r in runs)
        print(f"{sc.name:<28} {outcomes['success'] / len(runs):5.2f}  "
              + ", ".join(f"{o} {n}" for o, n in outcomes.most_common()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
