"""Measure the JSBSim F-16 under our autopilot, to set the kinematic model's envelope.

    python benchmarks/calibrate_kinematic.py [--fuel-kg 500]

Flies ``JSBSimFlightModel`` (60 Hz) through steady manoeuvres and prints, per altitude:
sustained turn rate at the autopilot's bank limit (with the bank it reached and whether
the speed held), climb and descent rates, the level-flight speed range, the acceleration
and deceleration between 160 and 290 m/s, and the fuel burn in level flight against speed
and altitude and its extra in turns (printed as the kinematic model's burn tables), and the
extra burn per metre of energy height gained by climbing or accelerating and saved by
descending or slowing down (printed as the per-row columns; measured against the kinematic
model with those terms off, so run it after the level tables are in). Every figure is an
average over a settled window, not a peak. About a minute of wall time.
"""

from __future__ import annotations

import argparse
import itertools
import math

from recon_env.flight.base import Setpoint, StartState
from recon_env.flight.jsbsim_model import JSBSimFlightModel
from recon_env.flight.kinematic import Envelope, KinematicFlightModel

ALTITUDES = (150.0, 3000.0, 6000.0, 9000.0)
SPEEDS = (150.0, 200.0, 250.0, 300.0)
BURN_ALTITUDES = tuple(1500.0 * i for i in range(9))  # flown at 150 m for the 0 m row
BURN_SPEEDS = tuple(150.0 + 25.0 * j for j in range(7))
G = 9.80665


def _start(alt: float, speed: float, fuel_kg: float) -> StartState:
    return StartState(0.0, 0.0, alt, 0.0, speed, fuel_kg, 47.0, 8.0)


def sustained_turn(model: JSBSimFlightModel, alt: float, speed: float, fuel: float) -> str:
    """Turn rate (deg/s) and bank (deg) over seconds 40..100 of a continuous level turn."""
    state = model.reset(_start(alt, speed, fuel))
    headings, banks, speeds, alts = [], [], [], []
    for t in range(100):
        state = model.advance(Setpoint(state.heading + 2.0, alt, speed), 1.0)
        if model.fault:
            return f"fault {model.fault}"
        if t >= 40:
            headings.append(state.heading)
            banks.append(abs(state.bank))
            speeds.append(state.speed)
            alts.append(state.altitude)
    turned = sum(math.remainder(b - a, 2 * math.pi) for a, b in itertools.pairwise(headings))
    rate = math.degrees(abs(turned) / (len(headings) - 1))
    bank = math.degrees(sum(banks) / len(banks))
    v = sum(speeds) / len(speeds)
    held = "held" if abs(v - speed) < 5 and max(abs(h - alt) for h in alts) < 50 else "NOT held"
    return f"{rate:5.2f} deg/s at {bank:4.1f} deg bank, v {v:5.1f} ({held})"


def vertical_rate(
    model: JSBSimFlightModel, alt0: float, alt1: float, speed: float, fuel: float
) -> tuple[float, float]:
    """(mean climb rate m/s while more than 300 m from the target, seconds to within 50 m)."""
    model.reset(_start(alt0, speed, fuel))
    rates, reached = [], math.nan
    for t in range(900):
        state = model.advance(Setpoint(0.0, alt1, speed), 1.0)
        if model.fault:
            return math.nan, math.nan
        if abs(state.altitude - alt1) > 300.0 and t > 5:
            rates.append(state.climb_rate)
        if abs(state.altitude - alt1) < 50.0:
            reached = float(t + 1)
            break
    return (sum(rates) / len(rates) if rates else math.nan), reached


def holds_level(model: JSBSimFlightModel, alt: float, speed: float, fuel: float) -> bool:
    """Whether 180 s of level flight at ``speed`` stays within 50 m and 5 m/s, no fault."""
    model.reset(_start(alt, speed, fuel))
    for _ in range(180):
        state = model.advance(Setpoint(0.0, alt, speed), 1.0)
        if model.fault or abs(state.altitude - alt) > 50.0 or abs(state.speed - speed) > 5.0:
            return False
    return True


def top_speed(model: JSBSimFlightModel, alt: float, fuel: float) -> tuple[float, float]:
    """(speed m/s, Mach) after 240 s of asking for 400 m/s in level flight."""
    model.reset(_start(alt, 250.0, fuel))
    for _ in range(240):
        state = model.advance(Setpoint(0.0, alt, 400.0), 1.0)
    return state.speed, model.fdm["velocities/mach"]


def acceleration(model: JSBSimFlightModel, alt: float, v0: float, v1: float, fuel: float) -> float:
    """Mean acceleration (m/s^2) between ``v0`` and ``v1`` (from 10 m/s beyond), level."""
    model.reset(_start(alt, v0 - math.copysign(10.0, v1 - v0), fuel))
    sign, t0 = math.copysign(1.0, v1 - v0), None
    for t in range(600):
        state = model.advance(Setpoint(0.0, alt, v1 + 10.0 * sign), 1.0)
        if t0 is None and sign * (state.speed - v0) >= 0.0:
            t0 = t
        if sign * (state.speed - v1) >= 0.0:
            return math.nan if t0 is None else (v1 - v0) / (t - t0)
    return math.nan


def burn(
    model: JSBSimFlightModel, alt: float, speed: float, fuel: float, climb_to: float | None = None
) -> float:
    """Fuel flow (kg/s) over 60 s after 60 s of settling (level, or climbing to ``climb_to``)."""
    model.reset(_start(alt, speed, fuel))
    sp = Setpoint(0.0, alt if climb_to is None else climb_to, speed)
    for _ in range(60 if climb_to is None else 10):
        model.advance(sp, 1.0)
    before = model.state.fuel_kg
    for _ in range(60 if climb_to is None else 20):
        model.advance(sp, 1.0)
    seconds = 60 if climb_to is None else 20
    return (before - model.state.fuel_kg) / seconds if model.fault is None else math.nan


def turn_burn(model: JSBSimFlightModel, alt: float, speed: float, fuel: float) -> float:
    """Extra fuel flow (kg/s) per unit tan^2(bank) in a level turn at the bank limit, over 60 s
    after 40 s of settling, above the level-flight burn."""
    state = model.reset(_start(alt, speed, fuel))
    for _ in range(40):
        state = model.advance(Setpoint(state.heading + 2.0, alt, speed), 1.0)
    before, tan2 = model.state.fuel_kg, 0.0
    for _ in range(60):
        state = model.advance(Setpoint(state.heading + 2.0, alt, speed), 1.0)
        tan2 += math.tan(state.bank) ** 2 / 60.0
    if model.fault is not None:
        return math.nan
    return ((before - model.state.fuel_kg) / 60.0 - burn(model, alt, speed, fuel)) / tan2


Leg = tuple[float, float, float, float]  # start altitude and speed, then the setpoints flown


def energy_legs(alt: float) -> dict[str, tuple[Leg, ...]]:
    """The legs that measure a row's climb, acceleration and energy-loss burn."""
    a0 = max(alt - 500.0, 150.0)
    return {"climb": ((a0, 220.0, a0 + 1000.0, 220.0),),
            "accel": ((alt, 176.0, alt, 220.0), (alt, 220.0, alt, 300.0)),
            "credit": ((a0 + 1000.0, 220.0, a0, 220.0), (alt, 220.0, alt, 176.0),
                       (alt, 300.0, alt, 220.0))}


def leg_fuel(model: JSBSimFlightModel | KinematicFlightModel, leg: Leg, fuel: float) -> float:
    """Fuel (kg) over 150 s flying a leg's setpoints, after 20 s settled at its start."""
    a0, v0, a1, v1 = leg
    model.reset(_start(a0, v0, fuel))
    for _ in range(20):
        model.advance(Setpoint(0.0, a0, v0), 1.0)
    before = model.state.fuel_kg
    for _ in range(150):
        model.advance(Setpoint(0.0, a1, v1), 1.0)
    return before - model.state.fuel_kg


def energy_burn(jsbsim: JSBSimFlightModel, level_only: KinematicFlightModel,
                legs: tuple[Leg, ...], fuel: float) -> float:
    """JSBSim's burn beyond the level tables' over some legs, per metre of energy height
    changed (``altitude + v^2 / 2g``), in kg/m."""
    extra = sum(leg_fuel(jsbsim, leg, fuel) - leg_fuel(level_only, leg, fuel) for leg in legs)
    height = sum(abs(a1 - a0 + (v1 * v1 - v0 * v0) / (2.0 * G)) for a0, v0, a1, v1 in legs)
    return abs(extra) / height


def _print_table(name: str, rows: list[list[float]]) -> None:
    """A burn table as the Envelope field (rows 0, 1500, ... 12000 m), the 0 m row extrapolated
    linearly from the rows flown at 150 m and 1500 m, negative noise shown as 0."""
    rows = [[a + (a - b) / 9.0 for a, b in zip(rows[0], rows[1], strict=True)], *rows[1:]]
    print(f"\nAs Envelope.{name} (rows 0, 1500, ... 12000 m; columns 150, 175, ... 300 m/s):")
    print("    (")
    for row in rows:
        print("        (" + ", ".join(f"{max(b, 0.0):.3f}" for b in row) + "),")
    print("    )")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fuel-kg", type=float, default=500.0,
                        help="fuel on board: the weight flown (default: mid-mission of the "
                        "built-in scenarios, which carry 650-800 kg; at 2500 kg the F-16 burns "
                        "4 %% more in cruise)")
    fuel = parser.parse_args().fuel_kg
    model = JSBSimFlightModel()
    bank_max = math.degrees(model.fdm["ap/bank-limit-max-rad"])
    print(
        f"JSBSim F-16 + recon autopilot, fuel {fuel:.0f} kg, bank limit {bank_max:.0f} deg "
        f"(lower where dynamic pressure is low)"
    )
    print("\nSustained level turn (g tan(bank)/V for reference):")
    for alt in ALTITUDES:
        for v in SPEEDS:
            print(f"  {alt:6.0f} m {v:5.0f} m/s: {sustained_turn(model, alt, v, fuel)}")
    print("\nClimb / descent at constant speed (mean rate, time to reach):")
    for v in (150.0, 220.0, 300.0):
        for a0, a1 in ((300.0, 4000.0), (4000.0, 9000.0), (9000.0, 4000.0), (4000.0, 300.0)):
            rate, secs = vertical_rate(model, a0, a1, v, fuel)
            print(f"  {v:5.0f} m/s {a0:6.0f} -> {a1:6.0f} m: {rate:+6.1f} m/s, {secs:5.0f} s")
    print("\nLevel-flight speed range (slowest of 100..160 m/s held level for 180 s; speed")
    print("  after 240 s asking for 400 m/s, full afterburner):")
    for alt in ALTITUDES:
        slow = next(
            (
                v
                for v in (100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0)
                if holds_level(model, alt, v, fuel)
            ),
            math.nan,
        )
        fast, mach = top_speed(model, alt, fuel)
        print(f"  {alt:6.0f} m: min {slow:5.0f} m/s, max {fast:5.1f} m/s (Mach {mach:.2f})")
    print("\nLevel acceleration 160 -> 290 m/s and deceleration 290 -> 160 m/s (mean):")
    for alt in ALTITUDES:
        up = acceleration(model, alt, 160.0, 290.0, fuel)
        down = acceleration(model, alt, 290.0, 160.0, fuel)
        print(f"  {alt:6.0f} m: {up:+5.1f} m/s^2, {down:+5.1f} m/s^2")
    print("\nFuel burn, level flight (kg/s):")
    print("  " + " " * 8 + "".join(f"{v:8.0f}" for v in BURN_SPEEDS) + "  m/s")
    level, turn = [], []
    for alt in BURN_ALTITUDES:
        flown = max(alt, 150.0)
        level.append([burn(model, flown, v, fuel) for v in BURN_SPEEDS])
        turn.append([turn_burn(model, flown, v, fuel) for v in BURN_SPEEDS])
        print(f"  {flown:6.0f} m" + "".join(f"{b:8.3f}" for b in level[-1]))
    print("\nExtra burn in a level turn at the bank limit, per unit tan^2(bank) (kg/s):")
    for alt, row in zip(BURN_ALTITUDES, turn, strict=True):
        print(f"  {max(alt, 150.0):6.0f} m" + "".join(f"{b:8.3f}" for b in row))
    _print_table("burn_table_kg_s", level)
    _print_table("turn_burn_table_kg_s", turn)
    print(
        "\nFuel burn climbing (kg/s) at 220 m/s from 1000 m to 6000 m: "
        f"{burn(model, 1000.0, 220.0, fuel, climb_to=6000.0):.3f}"
    )
    zeros = (0.0,) * len(BURN_ALTITUDES)
    level_only = KinematicFlightModel(envelope=Envelope(
        climb_burn_kg_per_m=zeros, accel_burn_kg_per_m=zeros, energy_credit_kg_per_m=zeros,
        idle_burn_kg_s=1e-9))
    columns: dict[str, list[float]] = {"climb": [], "accel": [], "credit": []}
    print("\nBurn per metre of energy height beyond the level tables (g/m):")
    print(f"  {'':8}{'climb':>8}{'accel':>8}{'credit':>8}")
    for alt in BURN_ALTITUDES:
        for name, legs in energy_legs(max(alt, 150.0)).items():
            columns[name].append(energy_burn(model, level_only, legs, fuel))
        print(f"  {max(alt, 150.0):6.0f} m" + "".join(
            f"{1000.0 * c[-1]:8.2f}" for c in columns.values()))
    for name, field in (("climb", "climb_burn_kg_per_m"), ("accel", "accel_burn_kg_per_m"),
                        ("credit", "energy_credit_kg_per_m")):
        print(f"As Envelope.{field}: ("
              + ", ".join(f"{c:.4f}" for c in columns[name]) + ")")


if __name__ == "__main__":
    main()
