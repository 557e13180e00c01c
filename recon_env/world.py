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

Guidance is the world's own: one branch per manoeuvre (:meth:`World._guide`) turns the
manoeuvre channel's value into heading, altitude and speed setpoints.

Compiled by ``setup.py`` (Cython, pure-Python mode): :class:`Blue` and :class:`World` are
extension types whose state is C fields declared in ``world.pxd`` (the scenario's numbers read
once at construction, aircraft state as C doubles, per-threat views acquired once), guidance and
mission logic are C methods, and :meth:`World.step_behaviour` is a C-callable step, so the
compiled episode runner drives this same code without building a Python object per step.
The kinematic step must run some 50 times faster than the JSBSim one (here about 1 us per
decision step; a whole runner step, tree tick included, 0.7-1.1 us in
``benchmarks/rollout_speed.py``). The ``.py`` file runs unchanged
without the build, with the same results bit for bit (distances are ``sqrt(x * x + y * y)``,
correctly rounded on both paths; other math is the libm that Python calls too).
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Sequence

import cython
import numpy as np
from cython.cimports.libc.math import atan2, exp, fabs, isfinite, sqrt

from recon_env.flight import AircraftState, FlightModel, Setpoint, StartState, make_flight_model
from recon_env.flight.base import hold_state, state_of
from recon_env.flight.kinematic import KinematicFlightModel
from recon_env.geometry import TWO_PI
from recon_env.scenario import Agent, Scenario
from recon_env.threats import EnemyAircraft, GroundSite, Threat, kills
from recon_env.vocabulary import FLAG_INDEX, MANOEUVRE_INDEX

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
# the manoeuvre channel's values, by name (recon_env.vocabulary.MANOEUVRES is the one table)
_FOLLOW_ROUTE = cython.declare(cython.int, MANOEUVRE_INDEX["follow_route"])
_GOTO_SEARCH_AREA = cython.declare(cython.int, MANOEUVRE_INDEX["goto_search_area"])
_SEARCH_AREA = cython.declare(cython.int, MANOEUVRE_INDEX["search_area"])
_ORBIT_TARGET = cython.declare(cython.int, MANOEUVRE_INDEX["orbit_target"])
_EVADE_THREAT = cython.declare(cython.int, MANOEUVRE_INDEX["evade_threat"])
_AVOID_THREAT_ZONE = cython.declare(cython.int, MANOEUVRE_INDEX["avoid_threat_zone"])
_RETURN_TO_BASE = cython.declare(cython.int, MANOEUVRE_INDEX["return_to_base"])
_CLIMB = cython.declare(cython.int, MANOEUVRE_INDEX["climb"])
_DESCEND = cython.declare(cython.int, MANOEUVRE_INDEX["descend"])
_N_MANOEUVRES = cython.declare(cython.int, len(MANOEUVRE_INDEX))


def _world(scenario: Scenario, flight_model: str | FlightModel, decision_hz: float,
           flight_kwargs: dict[str, float]) -> World:
    """A world built as ``World(...)`` was (what an unpickled world starts from)."""
    return World(scenario, flight_model, decision_hz, **flight_kwargs)


@cython.cclass
class Blue:
    """One blue recon aircraft: its flight model and its own share of the mission state (C
    fields declared in ``world.pxd``)."""

    def __init__(self, spec: Agent, flight: FlightModel, n_threats: int):
        self.spec, self.flight, self.name = spec, flight, spec.name
        self.kinematic = flight if isinstance(flight, KinematicFlightModel) else None
        self.n_threats = n_threats
        self.cruise_speed, self.full_fuel_kg = spec.cruise_speed, spec.fuel_kg
        self.flags = np.zeros(len(FLAG_INDEX), dtype=np.int8)
        # array.array, not numpy: read from Python (interpreted, or by the observation), an
        # element is a Python float or int, as the compiled path's values become
        self.levels = array("i", [0]) * n_threats
        self.ranges = array("d", [math.inf]) * n_threats
        self.near = array("b", [0]) * n_threats
        self.engaged_s = array("d", [0.0]) * n_threats
        self._flags, self._levels, self._ranges = self.flags, self.levels, self.ranges
        self._near, self._engaged = self.near, self.engaged_s
        self.manoeuvre = self.sensor = self.comms = 0
        self.stepping = self.has_setpoint = False
        self.sp_heading = self.sp_altitude = self.sp_speed = 0.0

    def reset(self, scenario: Scenario) -> None:
        sp = self.spec
        hold_state(self, self.flight.reset(StartState(
            sp.east, sp.north, sp.altitude, sp.heading, sp.speed, sp.fuel_kg,
            scenario.origin_lat_deg, scenario.origin_lon_deg)))
        self.waypoint = 0
        self.search_index = -1
        self.dwell_s = self.transmit_s = 0.0
        self.sensor_narrow = False
        # level manoeuvres hold hold_alt while holding; climbing or descending clears it
        self.hold_alt, self.holding = sp.altitude, True
        self.goal = -1
        self.exposure = [0.0, 0.0, 0.0]
        self.distance_flown = 0.0
        self.outcome = None  # or why it ended: returned, shot_down, crashed, ...
        self.killed_by = None  # or the name of the threat that shot it down
        self.returned = self.aborted = False
        self.fuel_low = False  # latched: once the bingo estimate says turn home, it stays
        self.left_home = False  # has been outside the home radius this episode
        self.bonus = (0.0, 0.0)
        self.threat_level = 0
        for i in range(self.n_threats):
            self.levels[i], self.ranges[i], self.near[i], self.engaged_s[i] = 0, math.inf, 0, 0.0

    def __reduce__(self) -> tuple:
        """Pickles with its mission state (a vector env's copy or a worker flies on from it)."""
        return type(self), (self.spec, self.flight, self.n_threats), (
            self.state, self.waypoint, self.search_index, self.dwell_s, self.transmit_s,
            self.sensor_narrow, list(self.exposure), self.distance_flown, self.outcome,
            self.killed_by, self.returned, self.aborted, self.fuel_low, self.left_home,
            self.bonus, self.threat_level, self.hold_alt, self.holding, self.goal,
            self.flags.tolist(),
            self.levels.tolist(), self.ranges.tolist(), self.near.tolist(),
            self.engaged_s.tolist())

    def __setstate__(self, state: tuple) -> None:
        (s, self.waypoint, self.search_index, self.dwell_s, self.transmit_s, self.sensor_narrow,
         exposure, self.distance_flown, self.outcome, self.killed_by, self.returned,
         self.aborted, self.fuel_low, self.left_home, self.bonus, self.threat_level,
         self.hold_alt, self.holding, self.goal, flags, levels, ranges, near, engaged) = state
        hold_state(self, s)
        self.exposure = exposure
        self.flags[:] = flags  # in place: the typed views keep pointing at these arrays
        for i in range(self.n_threats):
            self.levels[i], self.ranges[i], self.near[i], self.engaged_s[i] = \
                levels[i], ranges[i], near[i], engaged[i]

    @property
    def state(self) -> AircraftState:
        """The aircraft's state after the last decision step, as a new AircraftState."""
        return state_of(self)

    @property
    def exposure_s(self) -> list[float]:
        """Seconds spent at threat levels detected, tracked, engaged."""
        return list(self.exposure)

    @property
    def hold_altitude(self) -> float | None:
        """The altitude level manoeuvres hold, or None while climbing or descending."""
        return self.hold_alt if self.holding else None

    @property
    def active(self) -> bool:
        return self.outcome is None


@cython.cclass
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
        self.threats = [*self.ground, *self.air]
        if not isinstance(flight_model, str) and len(scenario.agents) > 1:
            raise ValueError("a flight-model instance flies one aircraft; pass a backend name "
                             "for a scenario with several blue agents")
        self.blues = [Blue(a, make_flight_model(flight_model, **flight_kwargs), len(self.threats))
                      for a in scenario.agents]
        self.search_points = search_pattern(scenario)
        self.rng = np.random.default_rng(0)
        self._read_scenario(scenario)
        self._init_args = (scenario, flight_model, decision_hz, flight_kwargs)
        self.time = self.score = 0.0
        self.target_east = self.target_north = 0.0
        self.detected = self.classified = self.reported = False
        self.outcome = None

    def __reduce__(self) -> tuple:
        """Pickles with its episode state (SuperSuit's vector envs copy an env by pickling)."""
        return _world, self._init_args, (
            self.ground, self.air, self.blues, self.rng, self.time, self.score,
            self.target_east, self.target_north, self.detected, self.classified, self.reported,
            self.outcome)

    def __setstate__(self, state: tuple) -> None:
        (self.ground, self.air, self.blues, self.rng, self.time, self.score, self.target_east,
         self.target_north, self.detected, self.classified, self.reported, self.outcome) = state
        self.threats = [*self.ground, *self.air]

    def _read_scenario(self, sc: Scenario) -> None:
        """The scenario's numbers as C values (the scenario is read-only once the world has it)."""
        lim, home, area, sensor, w = sc.limits, sc.home, sc.search_area, sc.sensor, sc.score
        self._min_alt, self._max_alt = lim.min_altitude, lim.max_altitude
        self._min_speed, self._max_speed = lim.min_speed, lim.max_speed
        self._time_limit = lim.time_limit_s
        self._cruise_burn, self._bingo_margin = lim.cruise_burn_kg_s, lim.bingo_margin
        self._reserve = lim.reserve_fuel_kg
        self._home_e, self._home_n, self._home_radius = home.east, home.north, home.radius
        self._comms_range, self._transmit_need = sc.comms.range, sc.comms.transmit_s
        self._area_e, self._area_n, self._area_radius = area.east, area.north, area.radius
        self._fov, self._detect_range = sensor.field_of_view, sensor.detect_range
        self._classify_range, self._dwell_need = sensor.classify_range, sensor.dwell_s
        self._wide_dwell_rate = sensor.wide_dwell_rate
        self._capture_radius = sc.route.capture_radius
        # flat (east, north, altitude) and (east, north) rows, as array.array for Python floats
        self._route = array("d", [x for wp in sc.route.waypoints for x in wp[:3]])
        self._n_route = len(sc.route.waypoints)
        self._search = array("d", [x for point in self.search_points for x in point])
        self._n_search = len(self.search_points)
        self._w_detected, self._w_classified = w.detected, w.classified
        self._w_reported, self._w_returned, self._w_aborted = w.reported, w.returned, w.aborted
        self._w_exposure, self._exposure_scale = w.exposure, w.exposure_scale_s
        self._l1, self._l2, self._l3 = w.exposure_level_weights
        self._w_fuel, self._w_time = w.fuel, w.time

    @property
    def flight(self) -> FlightModel:
        """The lead aircraft's flight model."""
        return self.blues[0].flight

    @property
    def target(self) -> tuple[float, float]:
        """The target's east, north (m) this episode."""
        return self.target_east, self.target_north

    # ------------------------------------------------------------------ episode
    def reset(self, rng: np.random.Generator) -> None:
        """Start an episode: place target and threats from ``rng``, reset aircraft and mission."""
        sc = self.scenario
        self.rng = rng
        area = sc.search_area
        if area.randomize_target:
            r, a = area.radius * 0.9 * math.sqrt(rng.random()), rng.random() * 2.0 * math.pi
            self.target_east, self.target_north = (area.east + r * math.sin(a),
                                                   area.north + r * math.cos(a))
        else:
            self.target_east, self.target_north = area.target_east, area.target_north
        for t in self.threats:
            t.reset(rng)
        b: Blue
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
        b: Blue
        for b, command in zip(self.blues, commands, strict=True):
            b.stepping = b.outcome is None
            if b.stepping:
                manoeuvre, sensor, comms, setpoint = command
                if not 0 <= manoeuvre < _N_MANOEUVRES:
                    raise ValueError(f"manoeuvre must be 0-{_N_MANOEUVRES - 1}, "
                                     f"got {manoeuvre!r}")
                b.manoeuvre, b.sensor, b.comms = manoeuvre, sensor == 1, comms == 1
                b.has_setpoint = setpoint is not None
                if b.has_setpoint:
                    b.sp_heading, b.sp_altitude = setpoint.heading, setpoint.altitude
                    b.sp_speed = setpoint.speed
        return self._advance(red_commands)

    @cython.ccall
    def step_behaviour(self, manoeuvre: cython.int, sensor: cython.int,
                       comms: cython.int) -> cython.double:
        """``step([(manoeuvre, sensor, comms, None)])`` of a one-aircraft world, callable from C
        without building a tuple (the compiled episode runner's step): the same code path."""
        if self.outcome is not None:
            raise RuntimeError("step() after the episode ended; call reset()")
        if len(self.blues) != 1 or not 0 <= manoeuvre < _N_MANOEUVRES:
            raise ValueError("step_behaviour: one aircraft and a manoeuvre of MANOEUVRES")
        b: Blue = self.blues[0]
        b.stepping, b.has_setpoint = True, False
        b.manoeuvre, b.sensor, b.comms = manoeuvre, sensor == 1, comms == 1
        return self._advance(None)

    @cython.cfunc
    def _advance(self, red_commands: object) -> cython.double:
        """The decision step of every aircraft whose ``stepping`` is set, and of the threats."""
        dt: cython.double = self.dt
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        b: Blue
        kin: KinematicFlightModel
        t: EnemyAircraft
        alt: cython.double
        speed: cython.double
        heading: cython.double
        lo: cython.double
        hi: cython.double
        e0: cython.double
        n0: cython.double
        de: cython.double
        dn: cython.double
        for b in self.blues:
            if not b.stepping:
                continue
            if not b.has_setpoint:
                self._guide(b)
            # min(max(x, lo), hi) spelt as its two conditionals (same result, NaN included)
            alt, lo, hi = b.sp_altitude, self._min_alt, self._max_alt
            alt = lo if lo > alt else alt
            alt = hi if hi < alt else alt
            speed, lo, hi = b.sp_speed, self._min_speed, self._max_speed
            speed = lo if lo > speed else speed
            speed = hi if hi < speed else speed
            heading = (b.sp_heading + pi) % two_pi - pi
            e0, n0 = b.east, b.north
            if b.kinematic is not None:
                kin = b.kinematic
                kin.fly(heading, alt, speed, dt)
                b.east, b.north, b.altitude, b.heading = kin.east, kin.north, kin.altitude, \
                    kin.heading
                b.speed, b.fuel_kg, b.bank, b.climb_rate = kin.speed, kin.fuel_kg, kin.bank, \
                    kin.climb_rate
                b.pitch = kin.pitch
            else:
                hold_state(b, b.flight.advance(Setpoint(heading, alt, speed), dt))
            de, dn = b.east - e0, b.north - n0
            b.distance_flown += sqrt(de * de + dn * dn)
            b.sensor_narrow = b.sensor == 1
        self.time += dt
        mode: cython.int
        for t in self.air:
            mode = 0 if red_commands is None else red_commands.get(t.name, 0)
            chase = self._chase(t) if mode == 1 else None
            if chase is None:
                t.move_c(dt, mode, False, 0.0, 0.0)
            else:
                t.move_c(dt, mode, True, chase[0], chase[1])
        for b in self.blues:
            if b.stepping:
                self._mission(b, b.comms == 1)
        for b in self.blues:
            if b.stepping and b.outcome is None:
                self._threats(b)
        if self.time >= self._time_limit - 1e-9:
            for b in self.blues:
                if b.outcome is None:
                    b.outcome = "timeout"
        for b in self.blues:
            if b.outcome is None:
                break
        else:  # no aircraft flies on
            self.outcome = self._team_outcome()
        previous: cython.double = self.score
        self.score = self._score()
        return self.score - previous

    # ------------------------------------------------------------------ guidance
    @cython.cfunc
    def _guide(self, b: Blue) -> cython.void:
        """The env's own guidance: the manoeuvre's heading, altitude and speed setpoints, into
        ``b.sp_*`` (one branch per manoeuvre, in :data:`recon_env.vocabulary.MANOEUVRES`'s
        order)."""
        m: cython.int = b.manoeuvre
        if m == _FOLLOW_ROUTE or m == _GOTO_SEARCH_AREA or m == _SEARCH_AREA or \
                m == _RETURN_TO_BASE:
            b.goal = m  # avoid_threat_zone skirts toward it
        if m == _FOLLOW_ROUTE:
            if b.waypoint >= self._n_route:
                self._hold_course(b)
            else:
                b.hold_alt, b.holding = self._route[3 * b.waypoint + 2], True
                self._toward(b, self._route[3 * b.waypoint], self._route[3 * b.waypoint + 1],
                             b.hold_alt)
        elif m == _GOTO_SEARCH_AREA:
            self._toward(b, self._area_e, self._area_n, self._level(b))
        elif m == _SEARCH_AREA:
            self._search_area(b)
        elif m == _ORBIT_TARGET:
            self._orbit_target(b)
        elif m == _EVADE_THREAT:
            self._evade_threat(b)
        elif m == _AVOID_THREAT_ZONE:
            self._avoid_threat_zone(b)
        elif m == _RETURN_TO_BASE:
            self._toward(b, self._home_e, self._home_n, self._level(b))
        elif m == _CLIMB or m == _DESCEND:
            b.holding = False  # level manoeuvres latch wherever the climb or descent stops
            b.sp_heading, b.sp_speed = b.heading, b.cruise_speed
            b.sp_altitude = self._max_alt if m == _CLIMB else self._min_alt
        else:  # hold_course
            self._hold_course(b)

    @cython.cfunc
    def _level(self, b: Blue) -> cython.double:
        """The altitude a level manoeuvre holds: latched when levelling off after a climb or
        descent (re-targeting the current altitude every step would let the aircraft creep)."""
        if not b.holding:
            b.hold_alt, b.holding = b.altitude, True
        return b.hold_alt

    @cython.cfunc
    def _toward(self, b: Blue, e: cython.double, n: cython.double,
                altitude: cython.double) -> cython.void:
        b.sp_heading = atan2(e - b.east, n - b.north)
        b.sp_altitude, b.sp_speed = altitude, b.cruise_speed

    @cython.cfunc
    def _hold_course(self, b: Blue) -> cython.void:
        b.sp_heading, b.sp_altitude, b.sp_speed = b.heading, self._level(b), b.cruise_speed

    @cython.cfunc
    def _search_area(self, b: Blue) -> cython.void:
        """The lawnmower pattern, from the nearest of its points (the first of equals)."""
        i: cython.Py_ssize_t
        de: cython.double
        dn: cython.double
        d: cython.double
        best: cython.double = 0.0
        if b.search_index < 0:
            for i in range(self._n_search):
                de, dn = self._search[2 * i] - b.east, self._search[2 * i + 1] - b.north
                d = sqrt(de * de + dn * dn)
                if i == 0 or d < best:
                    best, b.search_index = d, i
        self._toward(b, self._search[2 * b.search_index], self._search[2 * b.search_index + 1],
                     self._level(b))

    @cython.cfunc
    def _orbit_target(self, b: Blue) -> cython.void:
        """Clockwise orbit at 0.6 x classification range, target on the right wing."""
        if not self.detected:
            self._hold_course(b)
            return
        pi: cython.double = _PI
        radius: cython.double = 0.6 * self._classify_range
        de: cython.double = b.east - self.target_east
        dn: cython.double = b.north - self.target_north
        d: cython.double = sqrt(de * de + dn * dn)
        outward: cython.double = atan2(de, dn)
        correction: cython.double = 1.5 * (d - radius) / radius
        correction = -pi / 3 if -pi / 3 > correction else correction
        correction = pi / 2 if pi / 2 < correction else correction
        b.sp_heading = outward + pi / 2 + correction
        b.sp_altitude, b.sp_speed = self._level(b), 0.8 * b.cruise_speed

    @cython.cfunc
    def _evade_threat(self, b: Blue) -> cython.void:
        """Fly straight away from the threat holding the highest level (nearest first) at full
        speed; enemy aircraft close by count even before they detect us."""
        i: cython.Py_ssize_t
        best: cython.Py_ssize_t = -1
        t: Threat
        for i in range(b.n_threats):
            t = self.threats[i]
            if b._levels[i] > 0 or (t.is_air and b._near[i]):
                if best < 0 or b._levels[i] > b._levels[best] or (
                        b._levels[i] == b._levels[best] and b._ranges[i] < b._ranges[best]):
                    best = i
        if best < 0:
            self._hold_course(b)
            return
        t = self.threats[best]
        b.sp_heading = atan2(b.east - t.east, b.north - t.north)
        b.sp_altitude, b.sp_speed = self._level(b), self._max_speed

    @cython.cfunc
    def _avoid_threat_zone(self, b: Blue) -> cython.void:
        """Skirt the nearest ground site's tracking ring on the side nearer the goal the aircraft
        last flew toward (route, search area until the target is classified, or home)."""
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        i: cython.Py_ssize_t
        best: cython.Py_ssize_t = -1
        g: GroundSite
        margin: cython.double
        best_margin: cython.double = 0.0
        for i in range(len(self.ground)):  # the ground sites lead the threat list
            if b._near[i]:
                g = self.ground[i]
                margin = b._ranges[i] - g.tracking_radius
                if best < 0 or margin < best_margin:
                    best, best_margin = i, margin
        if best < 0:
            self._hold_course(b)
            return
        g = self.ground[best]
        ring: cython.double = 1.15 * g.tracking_radius
        outward: cython.double = atan2(b.east - g.east, b.north - g.north)
        goal_e: cython.double
        goal_n: cython.double
        # the goal of the last goal-directed manoeuvre (route, search area or home; the area's
        # is spent once the target is classified: then home); before any, or once the route it
        # followed is flown, the mission's: route, area, then home
        searching: cython.bint = b.goal == _GOTO_SEARCH_AREA or b.goal == _SEARCH_AREA
        if b.goal == _RETURN_TO_BASE or (searching and self.classified):
            goal_e, goal_n = self._home_e, self._home_n
        elif searching:
            goal_e, goal_n = self._area_e, self._area_n
        elif b.waypoint < self._n_route:
            goal_e, goal_n = self._route[3 * b.waypoint], self._route[3 * b.waypoint + 1]
        elif not self.classified:
            goal_e, goal_n = self._area_e, self._area_n
        else:
            goal_e, goal_n = self._home_e, self._home_n
        to_goal: cython.double = atan2(goal_e - b.east, goal_n - b.north)
        if fabs((to_goal - outward + pi) % two_pi - pi) < pi / 2:
            b.sp_heading = to_goal  # the goal lies away: go
            b.sp_altitude, b.sp_speed = self._level(b), b.cruise_speed
            return
        push: cython.double = 1.5 * (ring - b._ranges[best]) / ring
        push = 0.0 if 0.0 > push else push
        push = pi / 2 if pi / 2 < push else push
        left: cython.double = outward - pi / 2 + push
        right: cython.double = outward + pi / 2 - push
        # the side nearer the goal; left on a tie
        b.sp_heading = right if fabs((right - to_goal + pi) % two_pi - pi) < \
            fabs((left - to_goal + pi) % two_pi - pi) else left
        b.sp_altitude, b.sp_speed = self._level(b), b.cruise_speed

    # ------------------------------------------------------------------ mission logic
    @cython.cfunc
    def _mission(self, b: Blue, transmit: cython.bint) -> cython.void:
        """Faults, waypoints, sensor and comms of one aircraft."""
        dt: cython.double = self.dt
        e: cython.double = b.east
        n: cython.double = b.north
        fault = b.kinematic.fault if b.kinematic is not None else b.flight.fault
        if fault is not None or not (isfinite(e) and isfinite(n) and isfinite(b.altitude)):
            b.outcome = fault or "nan_state"
            return
        self._advance_waypoints(b)
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        de: cython.double
        dn: cython.double
        if not self.classified:
            de, dn = self.target_east - e, self.target_north - n
            d_target: cython.double = sqrt(de * de + dn * dn)
            off: cython.double = fabs((atan2(de, dn) - b.heading + pi) % two_pi - pi)
            in_fov: cython.bint = off <= self._fov / 2.0
            if not b.sensor_narrow and not self.detected and in_fov and \
                    d_target <= self._detect_range:
                self.detected = True
            if self.detected and in_fov and d_target <= self._classify_range:
                b.dwell_s += dt if b.sensor_narrow else dt * self._wide_dwell_rate
                self.classified = b.dwell_s >= self._dwell_need
        if transmit and self.classified and not self.reported:
            de, dn = self._home_e - e, self._home_n - n
            if sqrt(de * de + dn * dn) <= self._comms_range:
                b.transmit_s += dt
                self.reported = b.transmit_s >= self._transmit_need

    @cython.cfunc
    def _threats(self, b: Blue) -> cython.void:
        """Threat levels, exposure, kills and the return home of one aircraft: success after
        the report, else an abort once it has left, turned home on bingo fuel and is back with
        no classified target to report (one that is classified may still report from base)."""
        dt: cython.double = self.dt
        i: cython.Py_ssize_t
        t: Threat
        self._sense(b)
        if b.threat_level:
            b.exposure[b.threat_level - 1] += dt
        if b.threat_level >= 3:  # some threat engages: each one that does may kill
            for i in range(b.n_threats):
                if b._levels[i] >= 3:
                    b._engaged[i] += dt
                    t = self.threats[i]
                    if kills(t.kill, b._engaged[i], dt, self.rng):
                        b.outcome, b.killed_by = "shot_down", t.name
                        return
        de: cython.double = self._home_e - b.east
        dn: cython.double = self._home_n - b.north
        if sqrt(de * de + dn * dn) > self._home_radius:
            return
        if self.reported:
            b.returned, b.outcome = True, "returned"
            unused: cython.double = 1.0 - self.time / self._time_limit
            b.bonus = (self._w_fuel * b.fuel_kg / b.full_fuel_kg,
                       self._w_time * (unused if unused > 0.0 else 0.0))
        elif b.fuel_low and b.left_home and not self.classified:  # nothing left to report
            b.aborted, b.outcome = True, "aborted"

    def _team_outcome(self) -> str:
        if self.reported and any(b.returned for b in self.blues):
            return "success"
        if any(b.outcome == "timeout" for b in self.blues):
            return "timeout"
        last: Blue = self.blues[-1]
        b: Blue
        for b in reversed(self.blues):  # the last aircraft that flew this step
            if b.stepping:
                last = b
                break
        return last.outcome or "timeout"

    @cython.cfunc
    def _passed(self, b: Blue, e: cython.double, n: cython.double) -> cython.bint:
        """Inside the capture radius, or close and already abeam or behind (no endless circling
        round a point inside the turn radius)."""
        radius: cython.double = self._capture_radius
        pi: cython.double = _PI
        two_pi: cython.double = TWO_PI
        de: cython.double = e - b.east
        dn: cython.double = n - b.north
        d: cython.double = sqrt(de * de + dn * dn)
        return d <= radius or (d <= 2.5 * radius and fabs(
            (atan2(de, dn) - b.heading + pi) % two_pi - pi) > pi / 2)

    @cython.cfunc
    def _advance_waypoints(self, b: Blue) -> cython.void:
        if b.waypoint < self._n_route:
            if self._passed(b, self._route[3 * b.waypoint], self._route[3 * b.waypoint + 1]):
                b.waypoint += 1
        if b.search_index >= 0:
            k: cython.Py_ssize_t = 2 * b.search_index
            if self._passed(b, self._search[k], self._search[k + 1]):
                b.search_index = (b.search_index + 1) % self._n_search

    @cython.cfunc
    def _sense(self, b: Blue) -> cython.void:
        """Threat levels on one aircraft and its condition flags from the current geometry."""
        e: cython.double = b.east
        n: cython.double = b.north
        level: cython.int = 0
        lv: cython.int
        i: cython.Py_ssize_t
        t: Threat
        near_air: cython.bint = False
        near_zone: cython.bint = False
        for i in range(b.n_threats):
            t = self.threats[i]
            lv = t.assess_c(e, n, b.altitude)
            b._levels[i], b._ranges[i], b._near[i] = lv, t.last_range, t.last_near
            if lv > level:
                level = lv
            if t.last_near:
                if t.is_air:
                    near_air = True
                else:
                    near_zone = True
        b.threat_level = level
        he: cython.double = self._home_e - e
        hn: cython.double = self._home_n - n
        d_home: cython.double = sqrt(he * he + hn * hn)
        bingo: cython.double = (d_home / b.cruise_speed * self._cruise_burn * self._bingo_margin
                                + self._reserve)
        ae: cython.double = self._area_e - e
        an: cython.double = self._area_n - n
        flags: cython.schar[::1] = b._flags  # slots by name: vocabulary.FLAG_INDEX
        flags[_TARGET_DETECTED] = self.detected
        flags[_TARGET_CLASSIFIED] = self.classified
        flags[_TARGET_REPORTED] = self.reported
        flags[_ROUTE_COMPLETE] = b.waypoint >= self._n_route
        flags[_IN_SEARCH_AREA] = sqrt(ae * ae + an * an) <= self._area_radius
        flags[_AT_BASE] = d_home <= self._home_radius
        flags[_IN_COMMS_RANGE] = d_home <= self._comms_range
        flags[_THREAT_DETECTED] = level >= 1
        flags[_THREAT_TRACKED] = level >= 2
        flags[_THREAT_ENGAGED] = level >= 3
        flags[_AIRBORNE_THREAT_NEAR] = near_air
        flags[_NEAR_THREAT_ZONE] = near_zone
        if d_home > self._home_radius:
            b.left_home = True
        if b.fuel_kg < bingo:
            b.fuel_low = True
        flags[_FUEL_LOW] = b.fuel_low

    def _chase(self, t: EnemyAircraft) -> tuple[float, float] | None:
        """Position of the nearest active blue aircraft this enemy detects, if any."""
        i = self.threats.index(t)
        seen = [b for b in self.blues if b.active and b.levels[i] > 0]
        if not seen:
            return None
        b = min(seen, key=lambda x: x.ranges[i])
        return b.east, b.north

    @cython.cfunc
    def _score(self) -> cython.double:
        total: cython.double = self._w_detected * self.detected \
            + self._w_classified * self.classified + self._w_reported * self.reported
        n: cython.Py_ssize_t = len(self.blues)
        b: Blue
        for b in self.blues:
            total += self._w_returned * b.returned / n
            total += self._w_aborted * b.aborted / n
            if b.returned:
                total += b.bonus[0] / n
                total += b.bonus[1] / n
            weighted: cython.double = 0 + self._l1 * b.exposure[0] + self._l2 * b.exposure[1] \
                + self._l3 * b.exposure[2]  # as sum() adds
            total -= self._w_exposure * (1.0 - exp(-weighted / self._exposure_scale)) / n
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
        te: cython.double = self.target_east
        tn: cython.double = self.target_north
        guard, nearest = None, math.inf
        g: GroundSite
        for g in self.ground:
            ge: cython.double = g.east - te
            gn: cython.double = g.north - tn
            d: cython.double = sqrt(ge * ge + gn * gn)
            if d <= g.engagement_radius and d < nearest:
                guard, nearest = g.name, d
        return guard

    def agent_summary(self, b: Blue) -> dict:
        return {
            "outcome": b.outcome or "running",
            "exposure_s": dict(zip(("detected", "tracked", "engaged"), b.exposure_s,
                                   strict=True)),
            "killed_by": b.killed_by,
            "fuel_used_kg": b.full_fuel_kg - b.fuel_kg,
            "distance_flown_m": b.distance_flown,
        }
