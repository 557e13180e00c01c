"""The simulation core of Recon-v0 and the parallel recon env, independent of Gymnasium.

A :class:`World` holds one or more blue recon aircraft (:class:`Blue`) and the threats. It
advances one decision step at a time: guidance turns each aircraft's manoeuvre into setpoints,
its flight model flies them for the decision interval at its own physics rate, enemies move,
and then the mission logic runs once per decision step (sensor, comms, threat levels, kill
model, fuel, score). Geometry is done at the decision rate, never per physics step.

Team rules: the target counts as detected, classified and reported for the team once any blue
aircraft does it. Each aircraft has its own fuel, exposure and kill bookkeeping and ends on its
own (returned home after the report, shot down, crashed, out of fuel). The team score is the
reached tiers detected/classified/reported plus the mean over aircraft of each aircraft's own
part (returned tier, success bonuses, minus its exposure penalty); with one aircraft this is
the single-agent mission score.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from recon_env.flight import FlightModel, Setpoint, StartState, make_flight_model
from recon_env.geometry import TWO_PI
from recon_env.guidance import GUIDANCE
from recon_env.scenario import Agent, Scenario
from recon_env.threats import EnemyAircraft, GroundSite, Threat, kills
from recon_env.vocabulary import FLAG_INDEX

TIERS = ("detected", "classified", "reported", "returned")
OUTCOMES = ("success", "shot_down", "crashed", "fuel_out", "nan_state", "envelope", "timeout")
Command = tuple[int, int, int, Setpoint | None]


def search_pattern(scenario: Scenario) -> list[tuple[float, float]]:
    """Lawnmower waypoints over the search area: east-west lanes one sensor swath apart."""
    area, swath = scenario.search_area, 1.6 * scenario.sensor.detect_range
    lanes = max(1, math.ceil(2.0 * area.radius / swath))
    points: list[tuple[float, float]] = []
    for i in range(lanes):
        dn = -area.radius + (i + 0.5) * (2.0 * area.radius / lanes)
        half = math.sqrt(max(area.radius ** 2 - dn ** 2, 0.0))
        ends = [(area.east - half, area.north + dn), (area.east + half, area.north + dn)]
        points.extend(ends if i % 2 == 0 else ends[::-1])
    return points


class Blue:
    """One blue recon aircraft: its flight model and its own share of the mission state."""

    def __init__(self, spec: Agent, flight: FlightModel, n_threats: int):
        self.spec, self.flight, self.name = spec, flight, spec.name
        self.n_threats = n_threats
        self.flags = np.zeros(len(FLAG_INDEX), dtype=np.int8)

    def reset(self, scenario: Scenario) -> None:
        sp = self.spec
        self.state = self.flight.reset(StartState(
            sp.east, sp.north, sp.altitude, sp.heading, sp.speed, sp.fuel_kg,
            scenario.origin_lat_deg, scenario.origin_lon_deg))
        self.waypoint = 0
        self.search_index = -1
        self.dwell_s = self.transmit_s = 0.0
        self.sensor_narrow = False
        self.hold_altitude: float | None = sp.altitude
        self.exposure_s = [0.0, 0.0, 0.0]
        self.distance_flown = 0.0
        self.outcome: str | None = None
        self.killed_by: str | None = None
        self.returned = False
        self.bonus = (0.0, 0.0)
        self.threat_level = 0
        self.levels = [0] * self.n_threats
        self.ranges = [math.inf] * self.n_threats
        self.near = [False] * self.n_threats
        self.engaged_s = [0.0] * self.n_threats

    @property
    def active(self) -> bool:
        return self.outcome is None


class World:
    """Blue recon aircraft on a reconnaissance mission among ground and airborne threats."""

    def __init__(self, scenario: Scenario, flight_model: str | FlightModel = "kinematic",
                 decision_hz: float = 1.0, **flight_kwargs: float):
        if not decision_hz > 0:
            raise ValueError(f"decision_hz must be positive, got {decision_hz}")
        self.scenario = scenario
        self.dt = 1.0 / decision_hz
        self.ground = [GroundSite(g) for g in scenario.ground_threats]
        self.air = [EnemyAircraft(a) for a in scenario.air_threats]
        self.threats: list[Threat] = [*self.ground, *self.air]
        if not isinstance(flight_model, str) and len(scenario.agents) > 1:
            raise ValueError("a flight-model instance flies one aircraft; pass a backend name "
                             "for a scenario with several blue agents")
        self.blues = [Blue(a, make_flight_model(flight_model, **flight_kwargs), len(self.threats))
                      for a in scenario.agents]
        self.search_points = search_pattern(scenario)
        self.rng = np.random.default_rng(0)

    @property
    def flight(self) -> FlightModel:
        """The lead aircraft's flight model."""
        return self.blues[0].flight

    # ------------------------------------------------------------------ episode
    def reset(self, rng: np.random.Generator) -> None:
        """Start an episode: place target and threats from ``rng``, reset aircraft and mission."""
        sc = self.scenario
        self.rng = rng
        area = sc.search_area
        if area.randomize_target:
            r, a = area.radius * 0.9 * math.sqrt(rng.random()), rng.random() * 2.0 * math.pi
            self.target = (area.east + r * math.sin(a), area.north + r * math.cos(a))
        else:
            self.target = (area.target_east, area.target_north)
        for t in self.threats:
            t.reset(rng)
        for b in self.blues:
            b.reset(sc)
        self.time = 0.0
        self.detected = self.classified = self.reported = False
        self.outcome: str | None = None
        self.score = 0.0
        for b in self.blues:
            self._sense(b)

    def step(self, commands: Sequence[Command | None],
             red_commands: dict[str, int] | None = None) -> float:
        """Advance one decision step; returns the team score increment (the step's reward).

        ``commands`` has one ``(manoeuvre, sensor, comms, setpoint or None)`` per blue aircraft
        (ignored, and may be None, for aircraft that have ended); ``red_commands`` maps the names
        of controllable enemy aircraft to a red mode (:data:`recon_env.vocabulary.RED_MODES`).
        """
        if self.outcome is not None:
            raise RuntimeError("step() after the episode ended; call reset()")
        lim, dt = self.scenario.limits, self.dt
        active = [(b, c) for b, c in zip(self.blues, commands, strict=True)
                  if b.outcome is None]
        for b, (manoeuvre, sensor, _, setpoint) in active:
            sp = setpoint if setpoint is not None else GUIDANCE[manoeuvre](self, b)
            # min(max(x, lo), hi) spelt as its two conditionals (same result, NaN included)
            alt, lo, hi = sp.altitude, lim.min_altitude, lim.max_altitude
            alt = lo if lo > alt else alt
            alt = hi if hi < alt else alt
            speed, lo, hi = sp.speed, lim.min_speed, lim.max_speed
            speed = lo if lo > speed else speed
            speed = hi if hi < speed else speed
            s = b.state
            e0, n0 = s.east, s.north
            s = b.state = b.flight.advance(
                Setpoint((sp.heading + math.pi) % TWO_PI - math.pi, alt, speed), dt)
            b.distance_flown += math.hypot(s.east - e0, s.north - n0)
            b.sensor_narrow = sensor == 1
        self.time += dt
        if self.air:
            reds = red_commands or {}
            for t in self.air:
                mode = reds.get(t.name, 0)
                t.move(dt, mode, self._chase(t) if mode == 1 else None)
        for b, command in active:
            self._mission(b, command[2] == 1)
        for b, _ in active:
            if b.outcome is None:
                self._threats(b)
        if self.time >= lim.time_limit_s - 1e-9:
            for b in self.blues:
                if b.outcome is None:
                    b.outcome = "timeout"
        for b in self.blues:
            if b.outcome is None:
                break
        else:  # no aircraft flies on
            self.outcome = self._team_outcome(active)
        previous, self.score = self.score, self._score()
        return self.score - previous

    # ------------------------------------------------------------------ mission logic
    def _mission(self, b: Blue, transmit: bool) -> None:
        """Faults, waypoints, sensor and comms of one aircraft."""
        sc, s, dt = self.scenario, b.state, self.dt
        e, n = s.east, s.north
        isfinite = math.isfinite
        if b.flight.fault is not None or not (isfinite(e) and isfinite(n)
                                              and isfinite(s.altitude)):
            b.outcome = b.flight.fault or "nan_state"
            return
        self._advance_waypoints(b)
        if not self.classified:
            sensor = sc.sensor
            de, dn = self.target[0] - e, self.target[1] - n
            d_target = math.hypot(de, dn)
            off = abs((math.atan2(de, dn) - s.heading + math.pi) % TWO_PI - math.pi)
            in_fov = off <= sensor.field_of_view / 2.0
            if not b.sensor_narrow and not self.detected and in_fov and \
                    d_target <= sensor.detect_range:
                self.detected = True
            if self.detected and in_fov and d_target <= sensor.classify_range:
                b.dwell_s += dt if b.sensor_narrow else dt * sensor.wide_dwell_rate
                self.classified = b.dwell_s >= sensor.dwell_s
        if transmit and self.classified and not self.reported and \
                math.hypot(sc.home.east - e, sc.home.north - n) <= sc.comms.range:
            b.transmit_s += dt
            self.reported = b.transmit_s >= sc.comms.transmit_s

    def _threats(self, b: Blue) -> None:
        """Threat levels, exposure, kills and the return home of one aircraft."""
        sc, dt = self.scenario, self.dt
        self._sense(b)
        if b.threat_level:
            b.exposure_s[b.threat_level - 1] += dt
        if b.threat_level >= 3:  # some threat engages: each one that does may kill
            levels, engaged = b.levels, b.engaged_s
            for i, t in enumerate(self.threats):
                if levels[i] >= 3:
                    engaged[i] += dt
                    if kills(t.kill, engaged[i], dt, self.rng):
                        b.outcome, b.killed_by = "shot_down", t.name
                        return
        s = b.state
        if self.reported and math.hypot(sc.home.east - s.east, sc.home.north - s.north) <= \
                sc.home.radius:
            b.returned, b.outcome = True, "returned"
            w = sc.score
            b.bonus = (w.fuel * s.fuel_kg / b.spec.fuel_kg,
                       w.time * max(0.0, 1.0 - self.time / sc.limits.time_limit_s))

    def _team_outcome(self, ended_now: list) -> str:
        if self.reported and any(b.returned for b in self.blues):
            return "success"
        if any(b.outcome == "timeout" for b in self.blues):
            return "timeout"
        last = ended_now[-1][0] if ended_now else self.blues[-1]
        return last.outcome or "timeout"

    def _passed(self, b: Blue, e: float, n: float) -> bool:
        """Inside the capture radius, or close and already abeam or behind (no endless circling
        round a point inside the turn radius)."""
        s, radius = b.state, self.scenario.route.capture_radius
        de, dn = e - s.east, n - s.north
        d = math.hypot(de, dn)
        return d <= radius or (d <= 2.5 * radius and abs(
            (math.atan2(de, dn) - s.heading + math.pi) % TWO_PI - math.pi) > math.pi / 2)

    def _advance_waypoints(self, b: Blue) -> None:
        wps = self.scenario.route.waypoints
        if b.waypoint < len(wps):
            wp = wps[b.waypoint]
            if self._passed(b, wp[0], wp[1]):
                b.waypoint += 1
        if b.search_index >= 0 and self._passed(b, *self.search_points[b.search_index]):
            b.search_index = (b.search_index + 1) % len(self.search_points)

    def _sense(self, b: Blue) -> None:
        """Threat levels on one aircraft and its condition flags from the current geometry."""
        sc, s = self.scenario, b.state
        e, n, alt = s.east, s.north, s.altitude
        levels, ranges, nears = b.levels, b.ranges, b.near
        level, near_air, near_zone = 0, False, False
        for i, t in enumerate(self.threats):
            lv, ranges[i], near = t.assess(e, n, alt)
            levels[i], nears[i] = lv, near
            if lv > level:
                level = lv
            if near:
                if t.is_air:
                    near_air = True
                else:
                    near_zone = True
        b.threat_level = level
        home, area, lim = sc.home, sc.search_area, sc.limits
        d_home = math.hypot(home.east - e, home.north - n)
        bingo = (d_home / b.spec.cruise_speed * lim.cruise_burn_kg_s * lim.bingo_margin
                 + lim.reserve_fuel_kg)
        b.flags[:] = (self.detected, self.classified, self.reported,
                      b.waypoint >= len(sc.route.waypoints),
                      math.hypot(area.east - e, area.north - n) <= area.radius,
                      d_home <= home.radius, d_home <= sc.comms.range,
                      level >= 1, level >= 2, level >= 3, near_air, near_zone, s.fuel_kg < bingo)

    def _chase(self, t: EnemyAircraft) -> tuple[float, float] | None:
        """Position of the nearest active blue aircraft this enemy detects, if any."""
        i = self.threats.index(t)
        seen = [b for b in self.blues if b.active and b.levels[i] > 0]
        if not seen:
            return None
        b = min(seen, key=lambda x: x.ranges[i])
        return b.state.east, b.state.north

    def _score(self) -> float:
        w = self.scenario.score
        total = w.detected * self.detected + w.classified * self.classified \
            + w.reported * self.reported
        n = len(self.blues)
        l1, l2, l3 = w.exposure_level_weights
        for b in self.blues:
            total += w.returned * b.returned / n
            if b.returned:
                total += b.bonus[0] / n
                total += b.bonus[1] / n
            e1, e2, e3 = b.exposure_s
            weighted = 0 + l1 * e1 + l2 * e2 + l3 * e3  # the order and start of sum()
            total -= w.exposure * (1.0 - math.exp(-weighted / w.exposure_scale_s)) / n
        return total

    def summary(self) -> dict:
        """The mission record put in ``info["mission"]`` at episode end."""
        record = {
            "outcome": self.outcome or "running",
            "score": self.score,
            "tiers": dict(zip(TIERS, (self.detected, self.classified, self.reported,
                                      any(b.returned for b in self.blues)), strict=True)),
            "sim_time": self.time,
            "agents": {b.name: self.agent_summary(b) for b in self.blues},
        }
        lead = record["agents"][self.blues[0].name]
        if len(self.blues) == 1:
            for key in ("exposure_s", "killed_by", "fuel_used_kg", "distance_flown_m"):
                record[key] = lead[key]
        return record

    def agent_summary(self, b: Blue) -> dict:
        return {
            "outcome": b.outcome or "running",
            "exposure_s": dict(zip(("detected", "tracked", "engaged"), b.exposure_s,
                                   strict=True)),
            "killed_by": b.killed_by,
            "fuel_used_kg": b.spec.fuel_kg - b.state.fuel_kg,
            "distance_flown_m": b.distance_flown,
        }
