"""The kinematic model burns fuel like the JSBSim F-16 it was calibrated on.

Both models fly the same steady level legs, turns at the bank limit, climbs, descents and
speed changes, at the calibration's weight (500 kg of fuel, mid-mission for the built-in
scenarios); the kinematic burn must stay within a few per cent of JSBSim's, at altitudes and
speeds between the tables' measured points too, so a tree that trades altitude, turning or
speed for endurance behaves alike on both flight models.
"""

from __future__ import annotations

import pytest

from recon_env.flight.base import Setpoint
from recon_env.flight.kinematic import Envelope, KinematicFlightModel

from .conftest import _start_state

FUEL_KG = 500.0  # benchmarks/calibrate_kinematic.py's default weight


def _burn(model, altitude: float, speed: float, climb_to: float | None = None) -> float:
    """kg/s over 60 s (20 s when climbing) after settling."""
    model.reset(_start_state(altitude=altitude, speed=speed, fuel_kg=FUEL_KG))
    setpoint = Setpoint(0.0, altitude if climb_to is None else climb_to, speed)
    settle, window = (60, 60) if climb_to is None else (10, 20)
    for _ in range(settle):
        model.advance(setpoint, 1.0)
    before = model.state.fuel_kg
    for _ in range(window):
        model.advance(setpoint, 1.0)
    assert model.fault is None
    return (before - model.state.fuel_kg) / window


@pytest.mark.parametrize(
    ("altitude", "speed"),
    [(800.0, 210.0), (3000.0, 220.0), (5200.0, 190.0), (8200.0, 240.0), (11000.0, 265.0)],
)
def test_level_burn_matches_jsbsim_between_table_points(model, altitude, speed):
    kinematic = _burn(KinematicFlightModel(), altitude, speed)
    assert kinematic == pytest.approx(_burn(model, altitude, speed), rel=0.04)


def test_burn_falls_with_altitude_as_in_jsbsim(model):
    low, high = (_burn(KinematicFlightModel(), a, 220.0) for a in (1000.0, 9000.0))
    assert high < 0.7 * low
    assert high / low == pytest.approx(_burn(model, 9000.0, 220.0) / _burn(model, 1000.0, 220.0),
                                       rel=0.04)


def test_climb_burn_matches_jsbsim(model):
    kinematic = _burn(KinematicFlightModel(), 1000.0, 220.0, climb_to=6000.0)
    assert kinematic == pytest.approx(_burn(model, 1000.0, 220.0, climb_to=6000.0), rel=0.1)


@pytest.mark.parametrize(
    ("change", "words"),
    [({"burn_table_kg_s": ((0.3, 0.4),)}, "rectangular"),
     ({"burn_table_kg_s": ((0.3, 0.4), (0.3,))}, "rectangular"),
     ({"burn_table_kg_s": ((0.3, 0.4), (0.3, 0.0))}, "positive"),
     ({"burn_speed_step": 0.0}, "burn_speed_step"),
     ({"turn_burn_table_kg_s": ((0.1, 0.1),)}, "shape"),
     ({"burn_table_kg_s": ((0.3, 0.4), (0.3, 0.4)),
       "turn_burn_table_kg_s": ((0.1, 0.1), (0.1, -0.1))}, "negative"),
     ({"accel_burn_kg_per_m": (0.01, 0.01)}, "accel_burn_kg_per_m"),
     ({"climb_burn_kg_per_m": (-0.01,) * 9}, "climb_burn_kg_per_m"),
     ({"energy_credit_kg_per_m": (0.01,) * 10}, "energy_credit_kg_per_m"),
     ({"idle_burn_kg_s": 0.0}, "idle_burn_kg_s")],
)
def test_bad_burn_tables_are_refused(change, words):
    with pytest.raises(ValueError, match=words):
        Envelope(**change)


def _turn_burn(model, altitude: float, speed: float) -> float:
    """kg/s over 60 s of a level turn at the bank limit, after 40 s of settling."""
    state = model.reset(_start_state(altitude=altitude, speed=speed, fuel_kg=FUEL_KG))
    for _ in range(40):
        state = model.advance(Setpoint(state.heading + 2.0, altitude, speed), 1.0)
    before = model.state.fuel_kg
    for _ in range(60):
        state = model.advance(Setpoint(state.heading + 2.0, altitude, speed), 1.0)
    assert model.fault is None
    return (before - model.state.fuel_kg) / 60


@pytest.mark.parametrize(("altitude", "speed"), [(1000.0, 220.0), (6000.0, 220.0), (9000.0, 260.0)])
def test_turn_burn_matches_jsbsim(model, altitude, speed):
    kinematic = _turn_burn(KinematicFlightModel(), altitude, speed)
    assert kinematic > 1.2 * _burn(KinematicFlightModel(), altitude, speed)
    assert kinematic == pytest.approx(_turn_burn(model, altitude, speed), rel=0.06)


def _leg_fuel(model, altitude: float, speed: float, to_altitude: float, to_speed: float) -> float:
    """kg over 120 s flying towards new altitude and speed setpoints, after 20 s settled."""
    model.reset(_start_state(altitude=altitude, speed=speed, fuel_kg=FUEL_KG))
    for _ in range(20):
        model.advance(Setpoint(0.0, altitude, speed), 1.0)
    before = model.state.fuel_kg
    for _ in range(120):
        model.advance(Setpoint(0.0, to_altitude, to_speed), 1.0)
    assert model.fault is None
    return before - model.state.fuel_kg


@pytest.mark.parametrize(
    ("altitude", "speed", "to_altitude", "to_speed"),
    [(2200.0, 180.0, 2200.0, 240.0), (7000.0, 220.0, 7000.0, 290.0),
     (4000.0, 250.0, 4000.0, 190.0), (5000.0, 220.0, 3500.0, 220.0)],
)
def test_energy_changes_burn_as_in_jsbsim(model, altitude, speed, to_altitude, to_speed):
    """Speeding up costs afterburner fuel, slowing down and descending save some (idle): a
    model that charged only the level burn would be 20-33 % off on these legs."""
    kinematic = _leg_fuel(KinematicFlightModel(), altitude, speed, to_altitude, to_speed)
    assert kinematic == pytest.approx(
        _leg_fuel(model, altitude, speed, to_altitude, to_speed), rel=0.05)
