"""Fuel arithmetic for scenario authors: what the kinematic model burns, and what a mission needs.

    python -m recon_env.fuel SCENARIO [--speed-step 25] [--altitude-step 1500]

prints the kinematic flight model's level-flight burn (kg/s and kg per 100 km) by speed and
altitude over the scenario's ``[limits]``, then, for each blue aircraft, the fuel on board, the
straight-line legs start -> route waypoints -> search-area centre -> home, the fuel that flight
needs at cruise speed, and the margin (fuel / need). SCENARIO is anything ``load_scenario``
takes (a built-in name, a TOML path, ``NAME~K``).

The burn figures are the model's own: each is measured by flying
:class:`~recon_env.flight.kinematic.KinematicFlightModel` one second in steady level flight
(no formula is repeated here). Level burn does not depend on the weight in that model; turns,
climbs and speed changes cost more (docs/jsbsim.md). :func:`fuel_need` is the estimate, for
code that sets fuel margins (``fuel_kg = margin * fuel_need(s).need_kg``).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

from recon_env.flight import Envelope, KinematicFlightModel, Setpoint, StartState
from recon_env.scenario import Agent, Scenario, ScenarioError, load_scenario


def level_burn_kg_s(altitude: float, speed: float, envelope: Envelope | None = None) -> float:
    """The kinematic model's fuel flow (kg/s) in steady level flight at ``altitude`` (m) and
    ``speed`` (m/s; the model holds it within its envelope's speed range)."""
    model = KinematicFlightModel(envelope=envelope)
    start = model.reset(StartState(0.0, 0.0, altitude, 0.0, speed, 100.0, 0.0, 0.0))
    end = model.advance(Setpoint(0.0, altitude, start.speed), 1.0)
    if model.fault is not None:
        raise ValueError(f"level flight at {altitude:g} m and {speed:g} m/s: {model.fault}")
    return start.fuel_kg - end.fuel_kg


def flown_speed(speed: float, envelope: Envelope | None = None) -> float:
    """The speed the kinematic model flies when asked for ``speed`` (its envelope's range)."""
    env = envelope or Envelope()
    return min(max(speed, env.min_speed), env.max_speed)


@dataclass(frozen=True)
class BurnTable:
    """Level-flight burn by altitude (rows) and speed (columns)."""

    speeds_mps: tuple[float, ...]
    altitudes_m: tuple[float, ...]
    kg_s: tuple[tuple[float, ...], ...]  # kg_s[row][column]
    flown_speeds_mps: tuple[float, ...]  # the speeds the model holds (within its envelope)

    def kg_per_100km(self, row: int, column: int) -> float:
        return self.kg_s[row][column] / self.flown_speeds_mps[column] * 1.0e5


def _grid(lo: float, hi: float, step: float, extra: Sequence[float] = ()) -> tuple[float, ...]:
    """lo, hi, the multiples of ``step`` between them and ``extra`` (within lo..hi), sorted."""
    inner = [k * step for k in range(math.floor(lo / step) + 1, math.ceil(hi / step))]
    points = {lo, hi, *inner, *(x for x in extra if lo <= x <= hi)}
    return tuple(sorted(points))


def burn_table(scenario: Scenario, speed_step: float = 25.0, altitude_step: float = 1500.0,
               envelope: Envelope | None = None) -> BurnTable:
    """The level burn over the scenario's speed and altitude limits: their ends, the multiples
    of the steps between them, and every blue aircraft's cruise speed."""
    if not (speed_step > 0 and altitude_step > 0):
        raise ValueError("speed_step and altitude_step must be positive")
    lim = scenario.limits
    cruise = [_cruise_speed(scenario, a) for a in scenario.agents]
    speeds = _grid(lim.min_speed, lim.max_speed, speed_step, cruise)
    altitudes = _grid(lim.min_altitude, lim.max_altitude, altitude_step)
    return BurnTable(speeds, altitudes, tuple(
        tuple(level_burn_kg_s(alt, v, envelope) for v in speeds) for alt in altitudes),
        tuple(flown_speed(v, envelope) for v in speeds))


@dataclass(frozen=True)
class Leg:
    """One straight leg of the estimate, flown toward ``altitude_m`` at cruise speed."""

    start: str
    end: str
    distance_m: float
    altitude_m: float
    time_s: float
    fuel_kg: float

    @property
    def burn_kg_s(self) -> float:
        """The leg's mean burn (above the level burn while climbing or speeding up)."""
        return self.fuel_kg / self.time_s if self.time_s > 0 else 0.0


@dataclass(frozen=True)
class FuelNeed:
    """The fuel one aircraft needs to fly start -> route waypoints -> search-area centre ->
    home in straight lines at cruise speed: the climbs, descents and speed changes to each
    leg's altitude and cruise speed included; no search, no turns, no reserve.
    ``margin`` = fuel on board / need."""

    agent: str
    fuel_kg: float
    cruise_speed_mps: float
    legs: tuple[Leg, ...]

    @property
    def distance_m(self) -> float:
        return sum(leg.distance_m for leg in self.legs)

    @property
    def time_s(self) -> float:
        return sum(leg.time_s for leg in self.legs)

    @property
    def need_kg(self) -> float:
        return sum(leg.fuel_kg for leg in self.legs)

    @property
    def margin(self) -> float:
        return self.fuel_kg / self.need_kg if self.need_kg > 0 else math.inf


def _cruise_speed(scenario: Scenario, agent: Agent) -> float:
    """The speed the world lets the guidance fly at cruise (clipped to the scenario's limits)."""
    lim = scenario.limits
    return min(max(agent.cruise_speed, lim.min_speed), lim.max_speed)


def _fly_straight(model: KinematicFlightModel, setpoint: Setpoint,
                  distance: float) -> tuple[float, float]:
    """Fly ``setpoint`` in a straight line for ``distance`` metres over the ground, in 1 s
    steps (the last one interpolated); returns (seconds, kg)."""
    time = fuel = covered = 0.0
    while covered < distance:
        before = model.state
        after = model.advance(setpoint, 1.0)
        if model.fault is not None:
            raise ValueError(f"the fuel estimate's flight ended: {model.fault}")
        step = math.hypot(after.east - before.east, after.north - before.north)
        share = min(1.0, (distance - covered) / step)
        time += share
        fuel += share * (before.fuel_kg - after.fuel_kg)
        covered += step
    return time, fuel


def fuel_need(scenario: Scenario, agent: Agent | None = None,
              envelope: Envelope | None = None) -> FuelNeed:
    """The straight-line fuel estimate for ``agent`` (default the lead ``[agent]``).

    Flies the kinematic model from the agent's start (altitude, speed) along the legs at the
    scenario's cruise speed, each leg toward the altitude it is flown at: a waypoint's own;
    after the route the last waypoint's, which the guidance goes on holding (speeds and
    altitudes clipped to ``[limits]``, as the world clips setpoints).
    """
    sc = scenario
    a = agent or sc.agent
    lim = sc.limits
    speed = _cruise_speed(sc, a)

    def clip(altitude: float) -> float:
        return min(max(altitude, lim.min_altitude), lim.max_altitude)

    wps = sc.route.waypoints
    points = [("start", a.east, a.north, a.altitude)]
    points += [(f"waypoint {i + 1}", e, n, clip(alt)) for i, (e, n, alt) in enumerate(wps)]
    held = clip(wps[-1][2]) if wps else clip(a.altitude)
    points += [("search area", sc.search_area.east, sc.search_area.north, held),
               ("home", sc.home.east, sc.home.north, held)]
    model = KinematicFlightModel(envelope=envelope)
    model.reset(StartState(0.0, 0.0, a.altitude, 0.0, a.speed, 1.0e6, 0.0, 0.0))
    legs = []
    for (name0, e0, n0, _), (name1, e1, n1, alt) in pairwise(points):
        d = math.hypot(e1 - e0, n1 - n0)
        time, fuel = _fly_straight(model, Setpoint(0.0, alt, speed), d)
        legs.append(Leg(name0, name1, d, alt, time, fuel))
    return FuelNeed(a.name, a.fuel_kg, speed, tuple(legs))


def _format_table(table: BurnTable, cruise: Sequence[float], per_100km: bool) -> list[str]:
    head = "".join(f"{v:>6g}{'*' if v in cruise else ' '}" for v in table.speeds_mps)
    lines = [f"{'altitude':>9} {head}  (m/s; * cruise)"]
    for r, alt in enumerate(table.altitudes_m):
        if per_100km:
            cells = [f"{table.kg_per_100km(r, c):>6.0f}" for c in range(len(table.speeds_mps))]
        else:
            cells = [f"{b:>6.3f}" for b in table.kg_s[r]]
        lines.append(f"{alt:>7g} m {' '.join(cells)}")
    return lines


def report(scenario: Scenario, speed_step: float = 25.0, altitude_step: float = 1500.0) -> str:
    """The text ``python -m recon_env.fuel`` prints."""
    sc, lim = scenario, scenario.limits
    table = burn_table(sc, speed_step, altitude_step)
    cruise = [_cruise_speed(sc, a) for a in sc.agents]
    lines = [f"{sc.name}: kinematic model, fuel burn in level flight over the scenario's limits "
             f"({lim.min_speed:g}-{lim.max_speed:g} m/s, {lim.min_altitude:g}-"
             f"{lim.max_altitude:g} m); turns, climbs and speeding up cost more", "", "kg/s"]
    lines += _format_table(table, cruise, False)
    lines += ["", "kg per 100 km"]
    lines += _format_table(table, cruise, True)
    for a in sc.agents:
        need = fuel_need(sc, a)
        lines += ["", f"{need.agent}: {need.fuel_kg:g} kg of fuel on board; straight legs at "
                      f"{need.cruise_speed_mps:g} m/s (cruise):"]
        for leg in need.legs:
            lines.append(f"  {leg.start + ' -> ' + leg.end:<28} {leg.distance_m / 1000:6.1f} km "
                         f"at {leg.altitude_m:5g} m  {leg.time_s:5.0f} s  {leg.burn_kg_s:.3f} "
                         f"kg/s  {leg.fuel_kg:4.0f} kg")
        lines.append(f"  {'total':<28} {need.distance_m / 1000:6.1f} km {'':10} "
                     f"{need.time_s:5.0f} s {'':11}{need.need_kg:4.0f} kg")
        lines.append(f"  margin {need.margin:.2f} (fuel / need; the search, turns and "
                     f"detours come out of it)")
    lines += ["", f"fuel_low (bingo) once fuel < time home at cruise x {lim.cruise_burn_kg_s:g} "
                  f"kg/s x {lim.bingo_margin:g} + {lim.reserve_fuel_kg:g} kg ([limits])"]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    parser = argparse.ArgumentParser(prog="python -m recon_env.fuel",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", help="built-in scenario name, TOML path or NAME~K")
    parser.add_argument("--speed-step", type=float, default=25.0,
                        help="columns every this many m/s (default 25)")
    parser.add_argument("--altitude-step", type=float, default=1500.0,
                        help="rows every this many metres (default 1500)")
    args = parser.parse_args(argv)
    if not (args.speed_step > 0 and args.altitude_step > 0):
        parser.error("--speed-step and --altitude-step must be positive")
    try:
        scenario = load_scenario(args.scenario)
    except ScenarioError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(report(scenario, args.speed_step, args.altitude_step))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
