"""JSBSimFlightModel: reset, determinism, faults, bad input, aircraft cache."""

from __future__ import annotations

import dataclasses
import math

import pytest

from recon_env.flight.base import Setpoint, StartState
from recon_env.flight.jsbsim_model import AUTOPILOT_SYSTEM, JSBSimFlightModel, prepare_aircraft_dir
from recon_env.geometry import LocalFrame


def _episode(model, start, plan):
    states = [model.reset(start)]
    states += [model.advance(sp, 1.0) for sp in plan]
    return states, model.fault


A = StartState(12000.0, -30000.0, 2000.0, 0.3, 210.0, 2000.0, 47.0, 8.0)
B = StartState(0.0, 0.0, 6000.0, -2.0, 250.0, 4000.0, -33.0, 151.0)
PLAN_A = [Setpoint(2.0, 2500.0, 230.0)] * 40 + [Setpoint(-1.0, 1500.0, 180.0)] * 40
PLAN_B = [Setpoint(0.0, 5000.0, 200.0)] * 50


def test_episode_after_other_episodes_equals_fresh_instance_bitwise():
    reference = _episode(JSBSimFlightModel(), A, PLAN_A)
    model = JSBSimFlightModel()
    _episode(model, B, PLAN_B)
    _episode(model, A, PLAN_A[:17])
    _episode(model, B, PLAN_B[::-1])
    assert _episode(model, A, PLAN_A) == reference
    assert _episode(model, A, PLAN_A) == reference


def test_episode_after_slow_flight_equals_fresh_instance_bitwise():
    cruise = [Setpoint(0.3, 2000.0, 210.0)] * 5
    reference = _episode(JSBSimFlightModel(), A, cruise)
    model = JSBSimFlightModel()
    _episode(model, A, [Setpoint(2.0, 2500.0, 120.0)] * 60)  # slow: the flaps come down
    assert model.fdm["fcs/tef-control"] > 0.5
    assert _episode(model, A, cruise) == reference


def test_same_episode_is_identical_run_to_run():
    first = _episode(JSBSimFlightModel(), B, PLAN_B)
    second = _episode(JSBSimFlightModel(), B, PLAN_B)
    assert first == second
    assert first[0][-1] != first[0][0]  # it did fly somewhere


def test_reset_places_the_aircraft_at_the_start(model):
    state = model.reset(A)
    assert state.east == pytest.approx(A.east, abs=1e-3)
    assert state.north == pytest.approx(A.north, abs=1e-3)
    assert state.altitude == pytest.approx(A.altitude, abs=1e-3)
    assert state.heading == pytest.approx(A.heading, abs=1e-9)
    assert state.speed == pytest.approx(A.speed, abs=1e-6)
    assert state.fuel_kg == pytest.approx(A.fuel_kg, abs=1e-6)
    assert model.fault is None
    assert model.fdm["gear/gear-pos-norm"] == 0.0
    assert model.fdm["propulsion/engine/set-running"] == 1.0


def test_straight_flight_far_from_origin_keeps_its_enu_heading(model):
    # 100 km east of the origin local north differs from the origin's by ~0.9 deg;
    # the reported heading and the heading setpoint are both in the origin's frame.
    start = StartState(100000.0, 0.0, 3000.0, 0.0, 220.0, 2500.0, 47.0, 8.0)
    model.reset(start)
    states = [model.advance(Setpoint(0.0, 3000.0, 220.0), 1.0) for _ in range(120)]
    assert abs(states[-1].east - 100000.0) < 30.0  # due north in the ENU frame
    assert states[-1].north > 25000.0
    assert abs(states[-1].heading) < 0.005


def test_local_frame_round_trip_and_scale():
    frame = LocalFrame.from_degrees(47.0, 8.0)
    for east, north in [(0.0, 0.0), (150000.0, -80000.0), (-5000.0, 120000.0)]:
        lat, lon = frame.to_geodetic(east, north)
        e, n, _ = frame.to_local(lat, lon)
        assert e == pytest.approx(east, abs=1e-5)
        assert n == pytest.approx(north, abs=1e-5)
    lat, _lon = frame.to_geodetic(0.0, 111_200.0)  # ~1 degree of latitude
    assert math.degrees(lat) - 47.0 == pytest.approx(1.0, abs=0.01)


def test_fractional_durations_carry_to_the_next_call(model):
    model.reset(A)
    for _ in range(100):
        model.advance(Setpoint(0.3, 2000.0, 210.0), 0.01)  # 0.6 physics steps each
    assert model.fdm.get_sim_time() == pytest.approx(1.0, abs=1.01 / 60.0)


def test_physics_rate_is_configurable():
    model = JSBSimFlightModel(physics_hz=120.0)
    assert model.fdm.get_delta_t() == pytest.approx(1.0 / 120.0)
    model.reset(A)
    model.advance(Setpoint(0.3, 2000.0, 210.0), 1.0)
    assert model.fdm.get_sim_time() == pytest.approx(1.0)
    assert model.fault is None


def test_descending_into_the_ground_is_a_crash(model):
    model.reset(StartState(0.0, 0.0, 400.0, 0.0, 200.0, 2000.0, 47.0, 8.0))
    for _ in range(60):
        state = model.advance(Setpoint(0.0, 0.0, 200.0), 1.0)
        if model.fault:
            break
    assert model.fault == "crashed"
    assert 0.0 < state.altitude < 60.0
    frozen = model.advance(Setpoint(0.0, 3000.0, 200.0), 1.0)  # no raise, no motion
    assert frozen == state


def test_running_the_tanks_dry_is_fuel_out(model):
    model.reset(StartState(0.0, 0.0, 3000.0, 0.0, 250.0, 3.0, 47.0, 8.0))
    for _ in range(60):
        state = model.advance(Setpoint(0.0, 3000.0, 300.0), 1.0)
        if model.fault:
            break
    assert model.fault == "fuel_out"
    assert state.fuel_kg < 0.5


def test_leaving_the_envelope_is_reported(model):
    model.reset(A)
    model.fdm["ap/max-load-factor"] = 1.5  # a 60-degree level turn pulls 2 g
    for _ in range(30):
        model.advance(Setpoint(A.heading + 2.0, 2000.0, 210.0), 1.0)
        if model.fault:
            break
    assert model.fault == "envelope"
    model.fdm["ap/max-load-factor"] = 9.0  # the F-16 limit again: the same turn is fine
    model.reset(A)
    model.advance(Setpoint(A.heading + 2.0, 2000.0, 210.0), 30.0)
    assert model.fault is None


def test_non_finite_state_is_a_fault_and_the_next_episode_is_clean():
    reference = _episode(JSBSimFlightModel(), A, PLAN_A[:20])
    model = JSBSimFlightModel()
    model.reset(A)
    model.fdm["ap/k-load-factor-p"] = math.nan  # elevator, then the whole state
    state = model.advance(Setpoint(0.3, 2000.0, 250.0), 1.0)
    assert model.fault == "nan_state"
    assert all(math.isfinite(v) for v in dataclasses.astuple(state))  # last good state
    model.fdm["ap/k-load-factor-p"] = 0.15
    assert _episode(model, A, PLAN_A[:20]) == reference


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"physics_hz": 0.0}, "physics_hz"),
        ({"physics_hz": math.inf}, "physics_hz"),
        ({"aircraft": "c172x"}, "aircraft"),
    ],
)
def test_bad_constructor_arguments_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        JSBSimFlightModel(**kwargs)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"fuel_kg": 7000.0}, "fuel_kg"),
        ({"fuel_kg": -1.0}, "fuel_kg"),
        ({"altitude": math.nan}, "altitude"),
        ({"speed": 20.0}, "speed"),
        ({"origin_lat_deg": 95.0}, "origin_lat_deg"),
    ],
)
def test_bad_start_states_name_the_field(model, change, field):
    values = {**A.__dict__, **change}
    with pytest.raises(ValueError, match=field):
        model.reset(StartState(**values))


def test_bad_duration_raises(model):
    model.reset(A)
    with pytest.raises(ValueError, match="duration"):
        model.advance(Setpoint(0.0, 2000.0, 200.0), -1.0)


def test_aircraft_cache_holds_the_patched_model(tmp_path):
    root = prepare_aircraft_dir("f16", cache_root=tmp_path)
    model_xml = (root / "f16" / "f16.xml").read_text()
    ours = f'<system file="{AUTOPILOT_SYSTEM}"/>'
    assert model_xml.count(ours) == 1
    assert model_xml.index(ours) < model_xml.index("<flight_control")
    assert (root / "f16" / "Systems" / f"{AUTOPILOT_SYSTEM}.xml").is_file()
    assert prepare_aircraft_dir("f16", cache_root=tmp_path) == root  # reused, not rebuilt
    assert [p.name for p in root.iterdir()] == ["f16"]  # no staging leftovers


def test_construction_prints_nothing(capfd):
    JSBSimFlightModel().close()
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_scratch_folders_live_in_the_cache_and_dead_processes_ones_are_swept(tmp_path):
    import os
    import socket
    import subprocess
    import sys

    from recon_env.flight.jsbsim_model import _cache_root, scratch_dir

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    host = socket.gethostname()
    left = tmp_path / "scratch" / f"{host}-{dead.pid}-abc123"  # what a SIGKILL leaves
    alive = tmp_path / "scratch" / f"{host}-{os.getppid()}-def456"
    other_host = tmp_path / "scratch" / f"elsewhere-{dead.pid}-ghi789"
    for folder in (left, alive, other_host):
        folder.mkdir(parents=True)
    mine = scratch_dir(tmp_path)
    assert not left.exists() and alive.exists() and other_host.exists()
    assert mine.parent == tmp_path / "scratch" and mine.name.startswith(f"{host}-{os.getpid()}-")
    model = JSBSimFlightModel()
    assert model._scratch.parent == _cache_root() / "scratch"
