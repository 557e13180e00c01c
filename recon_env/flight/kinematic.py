"""Point-mass flight model with an F-16-like envelope: the fast default backend.

Heading, altitude and speed follow their setpoints through first-order laws limited by the
envelope (turn rate at the bank limit, climb and descent rates, acceleration); fuel burn
follows speed x altitude tables measured on the JSBSim F-16 (level flight, and the extra in a
turn), plus terms for gaining energy (climbing, accelerating) and a credit for losing it
(descending, slowing down at idle), down to the idle burn.
Integration is explicit at ``physics_hz`` inside :meth:`advance`, on local floats (numpy's
per-call overhead on 3-vectors would cost more than the arithmetic).

Compiled by ``setup.py`` (Cython, pure-Python mode: the annotations below make the substep
loop C doubles with libm calls; ``kinematic.pxd`` declares the state and envelope as C fields
and :meth:`KinematicFlightModel.fly` as a C method, which the compiled world and episode runner
call without building Python objects), because the kinematic step must run some 50 times faster
than the JSBSim one; interpreted, one substep costs about half a microsecond. Both paths give the
same floats bit for bit (same operations in the same order; ``%`` keeps Python's semantics).
"""

from __future__ import annotations

import math
from array import array
from dataclasses import dataclass

import cython
from cython.cimports.libc.math import atan, cos, floor, sin, sqrt

from recon_env.flight.base import AircraftState, Setpoint, StartState, hold_state, state_of
from recon_env.geometry import wrap_angle

G = 9.80665
PI = math.pi
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Envelope:
    """Performance limits of the point-mass aircraft (SI units).

    Defaults follow the JSBSim F-16 flown by our autopilot, measured by
    ``benchmarks/calibrate_kinematic.py`` (figures in docs/jsbsim.md): level speeds 100-400 m/s,
    60 deg bank limit, climb 57 m/s, descent about 45 m/s at cruise, acceleration 10 m/s^2 and
    deceleration 2.5 m/s^2 (at 3000 m, with 500 kg of fuel: mid-mission for the built-in
    scenarios), and the level-flight fuel burn as a table: rows every ``burn_altitude_step`` m
    from 0 m, columns every ``burn_speed_step`` m/s from ``burn_speed_min``, interpolated
    bilinearly (altitude clamped to the rows, speed extrapolated along the edge columns), plus,
    in a turn, ``tan(bank)^2`` times ``turn_burn_table_kg_s`` (same grid; induced drag grows
    with the load factor squared, ``n^2 - 1 = tan(bank)^2``).
    Burn falls with altitude (0.42 kg/s at 200 m/s near the ground, 0.23 at 9000 m), rises
    steeply near 300 m/s, and a 60 deg turn adds 0.1-0.3 kg/s.

    Energy changes are charged per metre of energy height (``climb`` for a climb, ``v a / g``
    for an acceleration), by altitude on the same rows: ``climb_burn_kg_per_m`` while climbing,
    ``accel_burn_kg_per_m`` while speeding up (the autopilot's throttle saturates into the
    afterburner, so below 6000 m this costs 1.2-1.8 times a climb's rate) and a credit of
    ``energy_credit_kg_per_m`` while descending or slowing down, with the total never below
    ``idle_burn_kg_s`` (the F-16's fuel flow at idle throttle).
    """

    min_speed: float = 100.0
    max_speed: float = 400.0
    max_bank: float = math.radians(60.0)
    max_climb_rate: float = 57.0
    max_descent_rate: float = 45.0
    max_accel: float = 10.0
    max_decel: float = 2.5
    heading_gain: float = 1.0
    altitude_gain: float = 0.1
    speed_gain: float = 0.5
    burn_table_kg_s: tuple[tuple[float, ...], ...] = (
        (0.331, 0.373, 0.422, 0.492, 0.606, 0.728, 1.009),
        (0.298, 0.333, 0.374, 0.418, 0.502, 0.627, 0.877),
        (0.267, 0.296, 0.330, 0.367, 0.410, 0.539, 0.759),
        (0.245, 0.267, 0.293, 0.323, 0.358, 0.461, 0.653),
        (0.225, 0.241, 0.261, 0.284, 0.312, 0.413, 0.560),
        (0.230, 0.223, 0.239, 0.260, 0.285, 0.381, 0.499),
        (0.242, 0.209, 0.226, 0.249, 0.279, 0.352, 0.448),
        (0.249, 0.222, 0.217, 0.236, 0.265, 0.325, 0.405),
        (0.264, 0.238, 0.229, 0.234, 0.253, 0.298, 0.361),
    )
    turn_burn_table_kg_s: tuple[tuple[float, ...], ...] = (
        (0.043, 0.039, 0.036, 0.027, 0.007, 0.000, 0.000),
        (0.053, 0.039, 0.036, 0.032, 0.020, 0.004, 0.000),
        (0.066, 0.039, 0.035, 0.032, 0.030, 0.018, 0.010),
        (0.074, 0.049, 0.035, 0.032, 0.030, 0.030, 0.024),
        (0.081, 0.061, 0.035, 0.031, 0.029, 0.032, 0.036),
        (0.089, 0.069, 0.050, 0.030, 0.028, 0.033, 0.040),
        (0.097, 0.078, 0.059, 0.040, 0.027, 0.033, 0.043),
        (0.105, 0.085, 0.064, 0.049, 0.036, 0.034, 0.044),
        (0.112, 0.091, 0.089, 0.054, 0.048, 0.042, 0.043),
    )
    burn_altitude_step: float = 1500.0
    burn_speed_min: float = 150.0
    burn_speed_step: float = 25.0
    climb_burn_kg_per_m: tuple[float, ...] = (
        0.0078, 0.0079, 0.0074, 0.0071, 0.0094, 0.0142, 0.0160, 0.0165, 0.0191)
    accel_burn_kg_per_m: tuple[float, ...] = (
        0.0091, 0.0103, 0.0116, 0.0129, 0.0143, 0.0155, 0.0169, 0.0190, 0.0210)
    energy_credit_kg_per_m: tuple[float, ...] = (
        0.0063, 0.0057, 0.0051, 0.0048, 0.0046, 0.0050, 0.0064, 0.0050, 0.0003)
    idle_burn_kg_s: float = 0.095

    def __post_init__(self) -> None:
        rows = self.burn_table_kg_s
        if len(rows) < 2 or any(len(r) != len(rows[0]) for r in rows) or len(rows[0]) < 2:
            raise ValueError("Envelope.burn_table_kg_s must be a rectangular table, at least 2x2")
        if not all(b > 0.0 for r in rows for b in r):
            raise ValueError("Envelope.burn_table_kg_s must hold positive burn rates")
        turn = self.turn_burn_table_kg_s
        if len(turn) != len(rows) or any(len(r) != len(rows[0]) for r in turn):
            raise ValueError("Envelope.turn_burn_table_kg_s must have burn_table_kg_s's shape")
        if not all(b >= 0.0 for r in turn for b in r):
            raise ValueError("Envelope.turn_burn_table_kg_s must not be negative")
        for name in ("climb_burn_kg_per_m", "accel_burn_kg_per_m", "energy_credit_kg_per_m"):
            column = getattr(self, name)
            if len(column) != len(rows) or not all(c >= 0.0 for c in column):
                raise ValueError(f"Envelope.{name} must hold one non-negative value per "
                                 f"burn_table_kg_s row ({len(rows)})")
        if not self.idle_burn_kg_s > 0.0:
            raise ValueError("Envelope.idle_burn_kg_s must be positive")
        if self.burn_altitude_step <= 0.0 or self.burn_speed_step <= 0.0:
            raise ValueError("Envelope.burn_altitude_step and burn_speed_step must be positive")


@cython.cfunc
@cython.inline
@cython.boundscheck(False)
@cython.wraparound(False)
def _bilinear(table: cython.double[::1], k: cython.Py_ssize_t, cols: cython.Py_ssize_t,
              x: cython.double, y: cython.double) -> cython.double:
    """Interpolate a row-major table in the cell whose lower-left entry is ``k``."""
    return ((1.0 - x) * (table[k] + y * (table[k + 1] - table[k]))
            + x * (table[k + cols] + y * (table[k + cols + 1] - table[k + cols])))


@cython.cfunc
@cython.inline
@cython.boundscheck(False)
@cython.wraparound(False)
def _lerp(column: cython.double[::1], i: cython.Py_ssize_t, x: cython.double) -> cython.double:
    """Interpolate a per-row column between rows ``i`` and ``i + 1``."""
    return column[i] + x * (column[i + 1] - column[i])


@cython.cclass
class KinematicFlightModel:
    """The kinematic backend of the :class:`~recon_env.flight.base.FlightModel` interface.

    Its state lives in C doubles (declared in ``kinematic.pxd``), which the world reads
    directly through :meth:`fly`; ``state`` builds an :class:`AircraftState` of them.
    """

    def __init__(self, physics_hz: float = 10.0, envelope: Envelope | None = None):
        if physics_hz <= 0:
            raise ValueError(f"physics_hz must be positive, got {physics_hz}")
        self.physics_hz = physics_hz
        env = self.envelope = envelope or Envelope()
        self._burn = array("d", [b for row in env.burn_table_kg_s for b in row])
        self._turn_burn = array("d", [b for row in env.turn_burn_table_kg_s for b in row])
        self._climb_burn = array("d", env.climb_burn_kg_per_m)
        self._accel_burn = array("d", env.accel_burn_kg_per_m)
        self._credit = array("d", env.energy_credit_kg_per_m)
        self._min_speed, self._max_speed = env.min_speed, env.max_speed
        self._g_tan_bank = G * math.tan(env.max_bank)
        self._k_heading = env.heading_gain
        self._k_altitude = env.altitude_gain
        self._k_speed = env.speed_gain
        self._min_climb, self._max_climb = -env.max_descent_rate, env.max_climb_rate
        self._min_accel, self._max_accel = -env.max_decel, env.max_accel
        self._cols = len(env.burn_table_kg_s[0])
        self._top_row = len(env.burn_table_kg_s) - 2
        self._alt_step = env.burn_altitude_step
        self._speed_min = env.burn_speed_min
        self._speed_step = env.burn_speed_step
        self._idle = env.idle_burn_kg_s
        self._duration, self._steps = 0.0, 1
        hold_state(self, AircraftState(0.0, 0.0, 1000.0, 0.0, 200.0, 1000.0))
        self.fault = None

    def __reduce__(self) -> tuple:
        """Pickles with its state (a vector env's copy or a worker flies on from it)."""
        return type(self), (self.physics_hz, self.envelope), (self.state, self.fault)

    def __setstate__(self, state: tuple) -> None:
        s, self.fault = state
        hold_state(self, s)

    @property
    def state(self) -> AircraftState:
        """The current state, as a new :class:`AircraftState`."""
        return state_of(self)

    def reset(self, start: StartState) -> AircraftState:
        env = self.envelope
        speed = min(max(start.speed, env.min_speed), env.max_speed)
        hold_state(self, AircraftState(start.east, start.north, start.altitude,
                                wrap_angle(start.heading), speed, start.fuel_kg))
        self.fault = None
        return self.state

    def advance(self, setpoint: Setpoint, duration: float) -> AircraftState:
        """Fly the setpoints for ``duration`` seconds (a whole number of physics steps)."""
        self.fly(setpoint.heading, setpoint.altitude, setpoint.speed, duration)
        return self.state

    @cython.ccall
    @cython.boundscheck(False)
    @cython.wraparound(False)
    def fly(self, heading: cython.double, altitude: cython.double, speed: cython.double,
            duration: cython.double) -> cython.void:
        """Fly a heading, altitude and speed for ``duration`` seconds; the state fields (and
        ``fault``) change in place."""
        if duration != self._duration:  # Python's round() (half to even), once per duration
            self._duration, self._steps = duration, max(1, round(duration * self.physics_hz))
        steps: cython.Py_ssize_t = self._steps
        dt: cython.double = duration / steps
        east: cython.double = self.east
        north: cython.double = self.north
        alt: cython.double = self.altitude
        hdg: cython.double = self.heading
        v: cython.double = self.speed
        fuel: cython.double = self.fuel_kg
        # The loop is the hot path: locals only (interpreted, floor() is already an int: no
        # cast), and each min(max(x, lo), hi) is written as the
        # two conditionals it means (same result for NaN and signed zeros), so the arithmetic
        # is the same operations in the same order as the plain formulas.
        v_cmd: cython.double = speed
        lo: cython.double = self._min_speed
        hi: cython.double = self._max_speed
        v_cmd = lo if lo > v_cmd else v_cmd
        v_cmd = hi if hi < v_cmd else v_cmd
        g: cython.double = G
        pi: cython.double = PI
        two_pi: cython.double = TWO_PI
        g_tan_bank: cython.double = self._g_tan_bank
        sp_heading: cython.double = heading
        sp_altitude: cython.double = altitude
        k_heading: cython.double = self._k_heading
        k_altitude: cython.double = self._k_altitude
        k_speed: cython.double = self._k_speed
        min_climb: cython.double = self._min_climb
        max_climb: cython.double = self._max_climb
        min_accel: cython.double = self._min_accel
        max_accel: cython.double = self._max_accel
        burn: cython.double[::1] = self._burn
        turn_burn: cython.double[::1] = self._turn_burn
        cols: cython.Py_ssize_t = self._cols
        top_row: cython.Py_ssize_t = self._top_row
        alt_step: cython.double = self._alt_step
        speed_min: cython.double = self._speed_min
        speed_step: cython.double = self._speed_step
        climb_burn: cython.double[::1] = self._climb_burn
        accel_burn: cython.double[::1] = self._accel_burn
        credit: cython.double[::1] = self._credit
        idle: cython.double = self._idle
        rate: cython.double
        gain: cython.double
        x: cython.double
        y: cython.double
        i: cython.Py_ssize_t
        j: cython.Py_ssize_t
        k: cython.Py_ssize_t
        tan_bank: cython.double
        turn: cython.double = 0.0
        climb: cython.double = 0.0
        max_turn: cython.double
        accel: cython.double
        ground: cython.double
        _: cython.Py_ssize_t
        for _ in range(steps):
            max_turn = g_tan_bank / v
            turn = k_heading * ((sp_heading - hdg + pi) % two_pi - pi)
            if -max_turn > turn:
                turn = -max_turn
            if max_turn < turn:
                turn = max_turn
            climb = k_altitude * (sp_altitude - alt)
            if min_climb > climb:
                climb = min_climb
            if max_climb < climb:
                climb = max_climb
            accel = k_speed * (v_cmd - v)
            if min_accel > accel:
                accel = min_accel
            if max_accel < accel:
                accel = max_accel
            hdg = (hdg + turn * dt + pi) % two_pi - pi
            ground = v * v - climb * climb
            if 0.0 > ground:
                ground = 0.0
            ground = sqrt(ground)
            east += ground * sin(hdg) * dt
            north += ground * cos(hdg) * dt
            alt += climb * dt
            v += accel * dt
            # Bilinear in the burn table: altitude clamped to its rows, speed extrapolated.
            x = alt / alt_step
            i = cython.cast(cython.Py_ssize_t, floor(x)) if cython.compiled else floor(x)
            if i < 0:
                i = 0
            if i > top_row:
                i = top_row
            x -= i
            if x < 0.0:
                x = 0.0
            if x > 1.0:
                x = 1.0
            y = (v - speed_min) / speed_step
            j = cython.cast(cython.Py_ssize_t, floor(y)) if cython.compiled else floor(y)
            if j < 0:
                j = 0
            if j > cols - 2:
                j = cols - 2
            y -= j
            k = i * cols + j
            tan_bank = turn * v / g
            rate = (_bilinear(burn, k, cols, x, y)
                    + tan_bank * tan_bank * _bilinear(turn_burn, k, cols, x, y))
            gain = v * accel / g  # energy height gained per second by speeding up
            rate += (_lerp(accel_burn, i, x) if gain > 0.0 else _lerp(credit, i, x)) * gain
            rate += (_lerp(climb_burn, i, x) if climb > 0.0 else _lerp(credit, i, x)) * climb
            if idle > rate:
                rate = idle
            fuel -= rate * dt
        if fuel <= 0.0:
            fuel, self.fault = 0.0, "fuel_out"
        if alt <= 0.0:
            alt, self.fault = 0.0, "crashed"
        self.east, self.north, self.altitude, self.heading = east, north, alt, hdg
        self.speed, self.fuel_kg = v, fuel
        self.bank, self.pitch, self.climb_rate = atan(turn * v / g), 0.0, climb

    def close(self) -> None:
        """Nothing to release."""
