"""Point-mass flight model with an F-16-like envelope: the fast default backend.

Heading, altitude and speed follow their setpoints through first-order laws limited by the
envelope (turn rate at the bank limit, climb and descent rates, acceleration); fuel burn grows
with speed and climb. Integration is explicit at ``physics_hz`` inside :meth:`advance`, on
local floats (numpy's per-call overhead on 3-vectors would cost more than the arithmetic).

Compiled by ``setup.py`` (Cython, pure-Python mode: the annotations below make the substep
loop C doubles with libm calls), because the kinematic step must run some 50 times faster than
the JSBSim one; interpreted, one substep costs about half a microsecond. Both paths give the
same floats bit for bit (same operations in the same order; ``%`` keeps Python's semantics).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cython
from cython.cimports.libc.math import atan, cos, sin, sqrt

from recon_env.flight.base import AircraftState, Setpoint, StartState
from recon_env.geometry import wrap_angle

G = 9.80665
PI = math.pi
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Envelope:
    """Performance limits of the point-mass aircraft (SI units).

    Defaults follow the JSBSim F-16 flown by our autopilot at 3000 m, measured by
    ``benchmarks/calibrate_kinematic.py`` (figures in docs/jsbsim.md): level speeds 100-400 m/s,
    60 deg bank limit, climb 57 m/s, descent about 45 m/s at cruise, acceleration 8 m/s^2 and
    deceleration 2 m/s^2, level burn 0.29 / 0.35 / 0.43 kg/s at 150 / 200 / 250 m/s (fitted by
    idle + k v^2 through 0.38 kg/s at 220 m/s; it under-reads near 300 m/s) and 0.009 kg/s
    more per m/s of climb.
    """

    min_speed: float = 100.0
    max_speed: float = 400.0
    max_bank: float = math.radians(60.0)
    max_climb_rate: float = 57.0
    max_descent_rate: float = 45.0
    max_accel: float = 8.0
    max_decel: float = 2.0
    heading_gain: float = 1.0
    altitude_gain: float = 0.1
    speed_gain: float = 0.5
    burn_idle_kg_s: float = 0.2
    burn_at_ref_kg_s: float = 0.38
    burn_ref_speed: float = 220.0
    burn_per_climb_kg_s_per_mps: float = 0.009


class KinematicFlightModel:
    """The kinematic backend of the :class:`~recon_env.flight.base.FlightModel` interface."""

    def __init__(self, physics_hz: float = 10.0, envelope: Envelope | None = None):
        if physics_hz <= 0:
            raise ValueError(f"physics_hz must be positive, got {physics_hz}")
        self.physics_hz = physics_hz
        self.envelope = envelope or Envelope()
        self.state = AircraftState(0.0, 0.0, 1000.0, 0.0, 200.0, 1000.0)
        self.fault: str | None = None

    def reset(self, start: StartState) -> AircraftState:
        env = self.envelope
        speed = min(max(start.speed, env.min_speed), env.max_speed)
        self.state = AircraftState(start.east, start.north, start.altitude,
                                   wrap_angle(start.heading), speed, start.fuel_kg)
        self.fault = None
        return self.state

    def advance(self, setpoint: Setpoint, duration: float) -> AircraftState:
        """Fly the setpoints for ``duration`` seconds (a whole number of physics steps)."""
        env = self.envelope
        s = self.state
        steps: cython.Py_ssize_t = max(1, round(duration * self.physics_hz))
        dt: cython.double = duration / steps
        east: cython.double = s.east
        north: cython.double = s.north
        alt: cython.double = s.altitude
        hdg: cython.double = s.heading
        v: cython.double = s.speed
        fuel: cython.double = s.fuel_kg
        v_cmd: cython.double = min(max(setpoint.speed, env.min_speed), env.max_speed)
        burn_k: cython.double = (env.burn_at_ref_kg_s - env.burn_idle_kg_s) \
            / env.burn_ref_speed ** 2
        # The loop is the hot path: locals only, and each min(max(x, lo), hi) is written as the
        # two conditionals it means (same result for NaN and signed zeros), so the arithmetic
        # is the same operations in the same order as the plain formulas.
        g: cython.double = G
        pi: cython.double = PI
        two_pi: cython.double = TWO_PI
        g_tan_bank: cython.double = G * math.tan(env.max_bank)
        sp_heading: cython.double = setpoint.heading
        sp_altitude: cython.double = setpoint.altitude
        k_heading: cython.double = env.heading_gain
        k_altitude: cython.double = env.altitude_gain
        k_speed: cython.double = env.speed_gain
        min_climb: cython.double = -env.max_descent_rate
        max_climb: cython.double = env.max_climb_rate
        min_accel: cython.double = -env.max_decel
        max_accel: cython.double = env.max_accel
        burn_idle: cython.double = env.burn_idle_kg_s
        burn_climb: cython.double = env.burn_per_climb_kg_s_per_mps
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
            fuel -= (burn_idle + burn_k * v * v + burn_climb * (0.0 if 0.0 > climb else climb)) * dt
        if fuel <= 0.0:
            fuel, self.fault = 0.0, "fuel_out"
        if alt <= 0.0:
            alt, self.fault = 0.0, "crashed"
        self.state = AircraftState(east, north, alt, hdg, v, fuel,
                                   bank=atan(turn * v / g), climb_rate=climb)
        return self.state

    def close(self) -> None:
        """Nothing to release."""
