"""Point-mass flight model with an F-16-like envelope: the fast default backend.

Heading, altitude and speed follow their setpoints through first-order laws limited by the
envelope (turn rate at the bank limit, climb and descent rates, acceleration); fuel burn grows
with speed and climb. Integration is explicit at ``physics_hz`` inside :meth:`advance`. It is
plain Python on local floats: one substep costs about half a microsecond, far less than numpy's
per-call overhead on 3-vectors, which is why it is not vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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
        steps = max(1, round(duration * self.physics_hz))
        dt = duration / steps
        east, north, alt, hdg, v, fuel = s.east, s.north, s.altitude, s.heading, s.speed, s.fuel_kg
        v_cmd = min(max(setpoint.speed, env.min_speed), env.max_speed)
        burn_k = (env.burn_at_ref_kg_s - env.burn_idle_kg_s) / env.burn_ref_speed ** 2
        # The loop is the hot path: locals only, and each min(max(x, lo), hi) is written as the
        # two conditionals it means (same result for NaN and signed zeros), so the arithmetic
        # is the same operations in the same order as the plain formulas.
        g_tan_bank = G * math.tan(env.max_bank)
        sp_heading, sp_altitude = setpoint.heading, setpoint.altitude
        k_heading, k_altitude, k_speed = env.heading_gain, env.altitude_gain, env.speed_gain
        min_climb, max_climb = -env.max_descent_rate, env.max_climb_rate
        min_accel, max_accel = -env.max_decel, env.max_accel
        burn_idle, burn_climb = env.burn_idle_kg_s, env.burn_per_climb_kg_s_per_mps
        sin, cos, sqrt = math.sin, math.cos, math.sqrt
        turn, climb = 0.0, 0.0
        for _ in range(steps):
            max_turn = g_tan_bank / v
            turn = k_heading * ((sp_heading - hdg + PI) % TWO_PI - PI)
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
            hdg = (hdg + turn * dt + PI) % TWO_PI - PI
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
                                   bank=math.atan(turn * v / G), climb_rate=climb)
        return self.state

    def close(self) -> None:
        """Nothing to release."""
