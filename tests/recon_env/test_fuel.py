"""recon_env.fuel: the kinematic model's burn by speed and altitude, and the fuel a scenario's
straight-line mission needs, checked against kinematic episodes that fly that mission."""

from __future__ import annotations

import math

import numpy as np
import pytest

from recon_env.flight.kinematic import Envelope
from recon_env.fuel import burn_table, fuel_need, level_burn_kg_s, main
from recon_env.scenario import load_scenario
from recon_env.vocabulary import MANOEUVRE_INDEX
from recon_env.world import World

HIGH_FAST = {"route": {"waypoints": [[0.0, 25000.0, 9000.0], [15000.0, 45000.0, 9000.0]]},
             "agent": {"cruise_speed_mps": 250.0}}
LOW_SLOW = {"route": {"waypoints": [[0.0, 25000.0, 1000.0], [15000.0, 45000.0, 1000.0]]},
            "agent": {"cruise_speed_mps": 180.0}, "limits": {"time_limit_s": 3000.0}}


def test_level_burn_is_the_models_table_at_its_points():
    table = Envelope().burn_table_kg_s
    assert level_burn_kg_s(3000.0, 225.0) == pytest.approx(table[2][3], rel=1e-9)
    assert level_burn_kg_s(9000.0, 175.0) == pytest.approx(table[6][1], rel=1e-9)
    between = level_burn_kg_s(3750.0, 237.5)  # bilinear: the mean of the cell's corners
    assert between == pytest.approx((table[2][3] + table[2][4] + table[3][3] + table[3][4]) / 4)


def test_burn_table_spans_the_limits_and_the_cruise_speed(make_scenario):
    sc = make_scenario(limits={"min_speed_mps": 160.0, "max_speed_mps": 260.0,
                               "min_altitude_m": 500.0, "max_altitude_m": 6000.0})
    table = burn_table(sc)
    assert table.speeds_mps == (160.0, 175.0, 200.0, 220.0, 225.0, 250.0, 260.0)
    assert table.altitudes_m == (500.0, 1500.0, 3000.0, 4500.0, 6000.0)
    assert table.kg_s[2][3] == pytest.approx(fuel_need(sc).legs[1].burn_kg_s)
    assert table.kg_per_100km(2, 3) == pytest.approx(table.kg_s[2][3] / 220.0 * 1e5)


def fly_the_estimate(scenario) -> float:
    """Fuel a kinematic episode burns flying the route, to the search-area centre and home."""
    w = World(scenario)
    w.reset(np.random.default_rng(0))
    b, home, area = w.blues[0], scenario.home, scenario.search_area
    phase = "follow_route"
    while True:
        s = b.state
        if phase == "follow_route" and b.waypoint >= len(scenario.route.waypoints):
            phase = "goto_search_area"
        if phase == "goto_search_area" and math.hypot(
                s.east - area.east, s.north - area.north) <= scenario.route.capture_radius:
            phase = "return_to_base"
        if phase == "return_to_base" and math.hypot(
                s.east - home.east, s.north - home.north) <= home.radius:
            return scenario.agent.fuel_kg - s.fuel_kg
        w.step([(MANOEUVRE_INDEX[phase], 0, 0, None)])
        assert b.outcome is None


@pytest.mark.parametrize("tables", [{}, HIGH_FAST, LOW_SLOW], ids=["scenario1", "high", "low"])
def test_need_matches_a_kinematic_episode_within_5_percent(make_scenario, tables):
    """The episode turns at the waypoints and the search area and stops at the home radius,
    which the straight legs do not (measured: 0.4-3.8 % apart)."""
    sc = make_scenario(**tables)
    need = fuel_need(sc)
    assert fly_the_estimate(sc) == pytest.approx(need.need_kg, rel=0.05)
    assert need.margin == pytest.approx(sc.agent.fuel_kg / need.need_kg)
    assert need.distance_m == pytest.approx(133_000.0, rel=1e-3)  # 25 + 25 + 18 + 65 km


def test_need_counts_the_climb_to_the_route(make_scenario):
    """Climbing from the start's 3000 m to a 9000 m route costs some 68 kg beyond the level
    burn at 9000 m (the model's climb term), and the estimate carries it."""
    need = fuel_need(make_scenario(route=HIGH_FAST["route"]))
    level = sum(level_burn_kg_s(9000.0, 220.0) * leg.time_s for leg in need.legs)
    assert need.need_kg > level + 50.0
    assert need.legs[-1].burn_kg_s == pytest.approx(level_burn_kg_s(9000.0, 220.0), rel=1e-3)


def test_every_blue_aircraft_gets_its_own_estimate():
    sc = load_scenario("scenario4")
    needs = [fuel_need(sc, a) for a in sc.agents]
    assert [n.agent for n in needs] == ["blue_0", "blue_1"]
    assert needs[0].legs[0].distance_m != needs[1].legs[0].distance_m


def test_cli_prints_the_table_and_the_margin(capsys):
    assert main(["scenario1"]) == 0
    out = capsys.readouterr().out
    assert "kg per 100 km" in out and "margin 2.99" in out
    assert "search area -> home" in out


def test_cli_unknown_scenario_is_a_one_line_error(capsys):
    assert main(["no-such-scenario"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("error: no-such-scenario: no such scenario file")
    assert captured.err.count("\n") == 1


def test_cli_refuses_a_bad_step():
    with pytest.raises(SystemExit) as exc:
        main(["scenario1", "--speed-step", "0"])
    assert exc.value.code == 2
