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

Compiled by ``setup.py`` (Cython, pure-Python mode: :class:`Blue` and :class:`World` are
extension types with typed attributes, the per-step helpers C methods on C doubles), because
the kinematic step must run some 50 times faster than the JSBSim one and the interpreted
mission logic alone costs more than that budget. The ``.py`` file runs unchanged without the
build, with the same results bit for bit (distances are ``sqrt(x * x + y * y)``, correctly
rounded on both paths, where ``math.hypot`` would be CPython's own algorithm; other math is the
libm that Python calls too).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cython
import numpy as np
from cython.cimports.libc.math import atan2, exp, fabs, isfinite, sqrt

from recon_env.flight import FlightModel, Setpoint, StartState, make_flight_model
from recon_env.geometry import TWO_PI
from recon_env.guidance import GUIDANCE
from recon_env.scenario import Agent, Scenario
from recon_env.threats import EnemyAircraft, GroundSite, kills
from recon_env.vocabulary import FLAG_INDEX

TIERS = ("detected", "classified", "reported", "returned")
OUTCOMES = ("success", "aborted", "shot_down", "crashed", "fuel_out", "nan_state", "envelope",
            "timeout")
Command = tuple[int, int, int, Setpoint | None]
_PI = math.pi
# the flag slots, by name (recon_env.vocabulary.FLAG_INDEX is the one table of them)
_TARGET_DETECTED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["target_detected"])
_TARGET_CLASSIFIED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["target_classified"])
_TARGET_REPORTED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["target_reported"])
_ROUTE_COMPLETE = cython.declare(cython.Py_ssize_t, FLAG_INDEX["route_complete"])
_IN_SEARCH_AREA = cython.declare(cython.Py_ssize_t, FLAG_INDEX["in_search_area"])
_AT_BASE = cython.declare(cython.Py_ssize_t, FLAG_INDEX["at_base"])
_IN_COMMS_RANGE = cython.declare(cython.Py_ssize_t, FLAG_INDEX["in_comms_range"])
_THREAT_DETECTED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["threat_detected"])
_THREAT_TRACKED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["threat_tracked"])
_THREAT_ENGAGED = cython.declare(cython.Py_ssize_t, FLAG_INDEX["threat_engaged"])
_AIRBORNE_THREAT_NEAR = cython.declare(cython.Py_ssize_t, FLAG_INDEX["airborne_threat_near"])
_NEAR_THREAT_ZONE = cython.declare(cython.Py_ssize_t, FLAG_INDEX["near_threat_zone"])
_FUEL_LOW = cython.declare(cython.Py_ssize_t, FLAG_INDEX["fuel_low"])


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


@cython.cclass
class Blue:
    """One blue recon aircraft: its flight model and its own share of the mission state."""

    spec = cython.declare(object, visibility="public")
    flight = cython.declare(object, visibility="public")
    name = cython.declare(object, visibility="public")
    n_threats = cython.declare(cython.Py_ssize_t, visibility="public")
    flags = cython.declare(object, visibility="public")
    state = cython.declare(object, visibility="public")
    waypoint = cython.declare(cython.Py_ssize_t, visibility="public")
    search_index = cython.declare(cython.Py_ssize_t, visibility="public")
    dwell_s = cython.declare(cython.double, visibility="public")
    transmit_s = cython.declare(cython.double, visibility="public")
    sensor_narrow = cython.declare(cython.bint, visibility="public")
    hold_altitude = cython.declare(object, visibility="public")
    exposure_s = cython.declare(list, visibility="public")
    distance_flown = cython.declare(cython.double, visibility="public")
    outcome = cython.declare(object, visibility="public")
    killed_by = cython.declare(object, visibility="public")
    returned = cython.declare(cython.bint, visibility="public")
    aborted = cython.declare(cython.bint, visibility="public")
    fuel_low = cython.declare(cython.bint, visibility="public")
    left_home = cython.declare(cython.bint, visibility="public")
    bonus = cython.declare(tuple, visibility="public")
    threat_level = cython.declare(cython.Py_ssize_t, visibility="public")
    levels = cython.declare(list, visibility="public")
    ranges = cython.declare(list, visibility="public")
    near = cython.declare(list, visibility="public")
    engaged_s = cython.declare(list, visibility="public")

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
        self.hold_altitude = sp.altitude  # a float, or None while climbing or descending
        self.exposure_s = [0.0, 0.0, 0.0]
        self.distance_flown = 0.0
        self.outcome = None  # or why it ended: returned, shot_down, crashed, ...
        self.killed_by = None  # or the name of the threat that shot it down
        self.returned = self.aborted = False
        self.fuel_low = False  # latched: once the bingo estimate says turn home, it stays
        self.left_home = False  # has been outside the home radius this episode
        self.bonus = (0.0, 0.0)
        self.threat_level = 0
        self.levels = [0] * self.n_threats
        self.ranges = [math.inf] * self.n_threats
        self.near = [False] * self.n_threats
        self.engaged_s = [0.0] * self.n_threats

    @property
    def active(self) -> bool:
        return self.outcome is None


@cython.cclass
class World:
    """Blue recon aircraft on a reconnaissance mission among ground and airborne threats."""

    scenario = cython.declare(object, visibility="public")
    dt = cython.declare(cython.double, visibility="public")
    ground = cython.declare(list, visibility="public")
    air = cython.declare(list, visibility="public")
    threats = cython.declare(list, visibility="public")
    blues = cython.declare(list, visibility="public")
    search_points = cython.declare(list, visibility="public")
    rng = cython.declare(object, visibility="public")
    target = cython.declare(tuple, visibility="public")
    time = cython.declare(cython.double, visibility="public")
    detected = cython.declare(cython.bint, visibility="public")
    classified = cython.declare(cython.bint, visibility="public")
    reported = cython.declare(cython.bint, visibility="public")
    outcome = cython.declare(object, visibility="public")
    score = cython.declare(cython.double, visibility="public")

    def __init__(self, scenario: Scenario, flight_model: str | FlightModel = "kinematic",
                 decision_hz: float = 1.0, **flight_kwargs: float):
        if not decision_hz > 0:
            raise ValueError(f"decision_hz must be positive, got {decision_hz}")
        self.scenario = scenario
        self.dt = 1.0 / decision_hz
        self.ground = [GroundSite(g) for g in scenario.ground_threats]
        self.air = [EnemyAircraft(a) for a in scenario.air_threats]
        self.threats = [*self.ground, *self.air]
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
        self.outcome = None  # the team outcome once no aircraft flies on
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
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        b: Blue
        alt: cython.double
        speed: cython.double
        lo: cython.double
        hi: cython.double
        e0: cython.double
        n0: cython.double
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
            heading: cython.double = sp.heading
            s = b.state = b.flight.advance(
                Setpoint((heading + pi) % two_pi - pi, alt, speed), dt)
            e1: cython.double = s.east
            n1: cython.double = s.north
            de: cython.double = e1 - e0
            dn: cython.double = n1 - n0
            b.distance_flown += sqrt(de * de + dn * dn)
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
        previous: cython.double = self.score
        self.score = self._score()
        return self.score - previous

    # ------------------------------------------------------------------ mission logic
    @cython.cfunc
    def _mission(self, b: Blue, transmit: cython.bint) -> cython.void:
        """Faults, waypoints, sensor and comms of one aircraft."""
        sc, s, dt = self.scenario, b.state, self.dt
        e: cython.double = s.east
        n: cython.double = s.north
        if b.flight.fault is not None or not (isfinite(e) and isfinite(n)
                                              and isfinite(s.altitude)):
            b.outcome = b.flight.fault or "nan_state"
            return
        self._advance_waypoints(b)
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        if not self.classified:
            sensor = sc.sensor
            target_e: cython.double = self.target[0]
            target_n: cython.double = self.target[1]
            de: cython.double = target_e - e
            dn: cython.double = target_n - n
            d_target: cython.double = sqrt(de * de + dn * dn)
            heading: cython.double = s.heading
            off: cython.double = fabs((atan2(de, dn) - heading + pi) % two_pi - pi)
            field_of_view: cython.double = sensor.field_of_view
            in_fov: cython.bint = off <= field_of_view / 2.0
            detect_range: cython.double = sensor.detect_range
            classify_range: cython.double = sensor.classify_range
            if not b.sensor_narrow and not self.detected and in_fov and \
                    d_target <= detect_range:
                self.detected = True
            if self.detected and in_fov and d_target <= classify_range:
                wide_dwell_rate: cython.double = sensor.wide_dwell_rate
                b.dwell_s += dt if b.sensor_narrow else dt * wide_dwell_rate
                dwell_s: cython.double = sensor.dwell_s
                self.classified = b.dwell_s >= dwell_s
        if transmit and self.classified and not self.reported:
            home_e: cython.double = sc.home.east
            home_n: cython.double = sc.home.north
            comms_range: cython.double = sc.comms.range
            he: cython.double = home_e - e
            hn: cython.double = home_n - n
            if sqrt(he * he + hn * hn) <= comms_range:
                b.transmit_s += dt
                transmit_s: cython.double = sc.comms.transmit_s
                self.reported = b.transmit_s >= transmit_s

    @cython.cfunc
    def _threats(self, b: Blue) -> cython.void:
        """Threat levels, exposure, kills and the return home of one aircraft: success after
        the report, else an abort once it has left, turned home on bingo fuel and is back with
        no classified target to report (one that is classified may still report from base)."""
        sc, dt = self.scenario, self.dt
        i: cython.Py_ssize_t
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
        home_e: cython.double = sc.home.east
        home_n: cython.double = sc.home.north
        e: cython.double = s.east
        n: cython.double = s.north
        home_radius: cython.double = sc.home.radius
        de: cython.double = home_e - e
        dn: cython.double = home_n - n
        if sqrt(de * de + dn * dn) > home_radius:
            return
        if self.reported:
            b.returned, b.outcome = True, "returned"
            w = sc.score
            b.bonus = (w.fuel * s.fuel_kg / b.spec.fuel_kg,
                       w.time * max(0.0, 1.0 - self.time / sc.limits.time_limit_s))
        elif b.fuel_low and b.left_home and not self.classified:  # nothing left to report
            b.aborted, b.outcome = True, "aborted"

    def _team_outcome(self, ended_now: list) -> str:
        if self.reported and any(b.returned for b in self.blues):
            return "success"
        if any(b.outcome == "timeout" for b in self.blues):
            return "timeout"
        last = ended_now[-1][0] if ended_now else self.blues[-1]
        return last.outcome or "timeout"

    @cython.cfunc
    def _passed(self, b: Blue, e: cython.double, n: cython.double) -> cython.bint:
        """Inside the capture radius, or close and already abeam or behind (no endless circling
        round a point inside the turn radius)."""
        s = b.state
        radius: cython.double = self.scenario.route.capture_radius
        east: cython.double = s.east
        north: cython.double = s.north
        heading: cython.double = s.heading
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        de: cython.double = e - east
        dn: cython.double = n - north
        d: cython.double = sqrt(de * de + dn * dn)
        return d <= radius or (d <= 2.5 * radius and fabs(
            (atan2(de, dn) - heading + pi) % two_pi - pi) > pi / 2)

    @cython.cfunc
    def _advance_waypoints(self, b: Blue) -> cython.void:
        wps = self.scenario.route.waypoints
        if b.waypoint < len(wps):
            wp = wps[b.waypoint]
            if self._passed(b, wp[0], wp[1]):
                b.waypoint += 1
        if b.search_index >= 0:
            point = self.search_points[b.search_index]
            if self._passed(b, point[0], point[1]):
                b.search_index = (b.search_index + 1) % len(self.search_points)

    @cython.cfunc
    def _sense(self, b: Blue) -> cython.void:
        """Threat levels on one aircraft and its condition flags from the current geometry."""
        sc, s = self.scenario, b.state
        e, n, alt = s.east, s.north, s.altitude
        levels, ranges, nears = b.levels, b.ranges, b.near
        level: cython.Py_ssize_t = 0
        lv: cython.Py_ssize_t
        i: cython.Py_ssize_t
        near_air: cython.bint = False
        near_zone: cython.bint = False
        near: cython.bint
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
        east: cython.double = e
        north: cython.double = n
        home_e: cython.double = home.east
        home_n: cython.double = home.north
        he: cython.double = home_e - east
        hn: cython.double = home_n - north
        d_home: cython.double = sqrt(he * he + hn * hn)
        cruise_speed: cython.double = b.spec.cruise_speed
        cruise_burn: cython.double = lim.cruise_burn_kg_s
        bingo_margin: cython.double = lim.bingo_margin
        reserve: cython.double = lim.reserve_fuel_kg
        bingo: cython.double = (d_home / cruise_speed * cruise_burn * bingo_margin + reserve)
        area_e: cython.double = area.east
        area_n: cython.double = area.north
        area_radius: cython.double = area.radius
        home_radius: cython.double = home.radius
        comms_range: cython.double = sc.comms.range
        fuel: cython.double = s.fuel_kg
        flags: cython.schar[::1] = b.flags  # slots by name: vocabulary.FLAG_INDEX
        flags[_TARGET_DETECTED] = self.detected
        flags[_TARGET_CLASSIFIED] = self.classified
        flags[_TARGET_REPORTED] = self.reported
        flags[_ROUTE_COMPLETE] = b.waypoint >= len(sc.route.waypoints)
        ae: cython.double = area_e - east
        an: cython.double = area_n - north
        flags[_IN_SEARCH_AREA] = sqrt(ae * ae + an * an) <= area_radius
        flags[_AT_BASE] = d_home <= home_radius
        flags[_IN_COMMS_RANGE] = d_home <= comms_range
        flags[_THREAT_DETECTED] = level >= 1
        flags[_THREAT_TRACKED] = level >= 2
        flags[_THREAT_ENGAGED] = level >= 3
        flags[_AIRBORNE_THREAT_NEAR] = near_air
        flags[_NEAR_THREAT_ZONE] = near_zone
        if d_home > home_radius:
            b.left_home = True
        if fuel < bingo:
            b.fuel_low = True
        flags[_FUEL_LOW] = b.fuel_low

    def _chase(self, t: EnemyAircraft) -> tuple[float, float] | None:
        """Position of the nearest active blue aircraft this enemy detects, if any."""
        i = self.threats.index(t)
        seen = [b for b in self.blues if b.active and b.levels[i] > 0]
        if not seen:
            return None
        b = min(seen, key=lambda x: x.ranges[i])
        return b.state.east, b.state.north

    @cython.cfunc
    def _score(self) -> cython.double:
        w = self.scenario.score
        w_detected: cython.double = w.detected
        w_classified: cython.double = w.classified
        w_reported: cython.double = w.reported
        w_returned: cython.double = w.returned
        w_aborted: cython.double = w.aborted
        w_exposure: cython.double = w.exposure
        scale: cython.double = w.exposure_scale_s
        total: cython.double = w_detected * self.detected + w_classified * self.classified \
            + w_reported * self.reported
        n: cython.Py_ssize_t = len(self.blues)
        l1: cython.double
        l2: cython.double
        l3: cython.double
        e1: cython.double
        e2: cython.double
        e3: cython.double
        b: Blue
        l1, l2, l3 = w.exposure_level_weights
        for b in self.blues:
            total += w_returned * b.returned / n
            total += w_aborted * b.aborted / n
            if b.returned:
                total += b.bonus[0] / n
                total += b.bonus[1] / n
            e1, e2, e3 = b.exposure_s
            weighted: cython.double = 0 + l1 * e1 + l2 * e2 + l3 * e3  # as sum() adds
            total -= w_exposure * (1.0 - exp(-weighted / scale)) / n
        return total

    def summary(self) -> dict:
        """The mission record put in ``info["mission"]`` at episode end."""
        record = {
            "outcome": self.outcome or "running",
            "score": self.score,
            "tiers": dict(zip(TIERS, (self.detected, self.classified, self.reported,
                                      any(b.returned for b in self.blues)), strict=True)),
            "sim_time": self.time,
            "target_guarded_by": self.target_guard(),
            "agents": {b.name: self.agent_summary(b) for b in self.blues},
        }
        lead = record["agents"][self.blues[0].name]
        if len(self.blues) == 1:
            for key in ("exposure_s", "killed_by", "fuel_used_kg", "distance_flown_m"):
                record[key] = lead[key]
        return record

    def target_guard(self) -> str | None:
        """The ground site whose engagement ring holds the target (the nearest if several), or
        None: such a target cannot be classified without flying into or along that ring."""
        te: cython.double = self.target[0]
        tn: cython.double = self.target[1]
        guard, nearest = None, math.inf
        for g in self.ground:
            ge: cython.double = g.east - te
            gn: cython.double = g.north - tn
            d: cython.double = sqrt(ge * ge + gn * gn)
            if d <= g.spec.engagement_radius and d < nearest:
                guard, nearest = g.name, d
        return guard

    def agent_summary(self, b: Blue) -> dict:
        return {
            "outcome": b.outcome or "running",
            "exposure_s": dict(zip(("detected", "tracked", "engaged"), b.exposure_s,
                                   strict=True)),
            "killed_by": b.killed_by,
            "fuel_used_kg": b.spec.fuel_kg - b.state.fuel_kg,
            "distance_flown_m": b.distance_flown,
        }
