"""Mission logic, tested directly on the World with hand-placed geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from recon_env.vocabulary import FLAG_INDEX, MANOEUVRE_INDEX

HOLD = MANOEUVRE_INDEX["hold_course"]
ORBIT = MANOEUVRE_INDEX["orbit_target"]
TARGET = {"randomize_target": False, "target_m": [28000.0, 62000.0]}


def near_target(make_scenario, east_offset, north_offset, heading_deg, **tables):
    agent = {"east_m": 28000.0 + east_offset, "north_m": 62000.0 + north_offset,
             "heading_deg": heading_deg}
    return make_scenario(agent=agent, search_area=TARGET, **tables)


def test_detection_needs_range(make_scenario, make_world):
    # 7 km south of the target flying north: out of the 6 km detection range at first.
    w = make_world(near_target(make_scenario, 0.0, -7500.0, 0.0))
    assert not w.detected
    w.step([(HOLD, 0, 0, None)])  # 220 m closer: 7.28 km, still out of range
    assert not w.detected
    for _ in range(10):
        w.step([(HOLD, 0, 0, None)])
    assert w.detected and w.blues[0].flags[FLAG_INDEX["target_detected"]]


def test_detection_needs_field_of_view(make_scenario, make_world):
    # 3 km north of the target flying north: the target is behind, outside a 240 deg FOV.
    w = make_world(near_target(make_scenario, 0.0, 3000.0, 0.0, sensor={"field_of_view_deg": 240}))
    w.step([(HOLD, 0, 0, None)])
    assert not w.detected
    # The same geometry with a 360 deg sensor detects at once.
    w = make_world(near_target(make_scenario, 0.0, 3000.0, 0.0, sensor={"field_of_view_deg": 360}))
    w.step([(HOLD, 0, 0, None)])
    assert w.detected


def test_narrow_sensor_does_not_detect(make_scenario, make_world):
    w = make_world(near_target(make_scenario, 0.0, -3000.0, 0.0))
    w.step([(HOLD, 1, 0, None)])
    assert not w.detected


def test_classification_needs_dwell_in_narrow_mode(make_scenario, make_world):
    w = make_world(near_target(make_scenario, 0.0, -3000.0, 0.0,
                               sensor={"dwell_s": 20.0, "wide_dwell_rate": 0.0}))
    w.step([(HOLD, 0, 0, None)])
    assert w.detected
    for _ in range(30):  # orbit with the wide sensor: no dwell accumulates at rate 0
        w.step([(ORBIT, 0, 0, None)])
    assert w.blues[0].dwell_s == 0.0 and not w.classified
    for i in range(19):
        w.step([(ORBIT, 1, 0, None)])
        assert not w.classified, f"classified after {i + 1} s of a 20 s dwell"
    w.step([(ORBIT, 1, 0, None)])
    assert w.classified and w.blues[0].dwell_s == pytest.approx(20.0)


def test_wide_mode_classifies_at_its_lower_rate(make_scenario, make_world):
    w = make_world(near_target(make_scenario, 0.0, -3000.0, 0.0,
                               sensor={"dwell_s": 20.0, "wide_dwell_rate": 0.25}))
    steps = 0
    while not w.classified:
        w.step([(ORBIT, 0, 0, None)])
        steps += 1
    assert 80 <= steps <= 100  # 20 s of dwell at a quarter rate: at least 80 s in view


def test_classification_needs_classify_range(make_scenario, make_world):
    # Detected at 5.5 km (inside 6 km detection) but beyond 5 km classification range, flying away.
    w = make_world(near_target(make_scenario, 0.0, 5500.0, 0.0, sensor={"field_of_view_deg": 360}))
    for _ in range(5):
        w.step([(HOLD, 1 if w.detected else 0, 0, None)])
    assert w.detected and w.blues[0].dwell_s == 0.0


def test_orbit_keeps_target_in_range(make_scenario, make_world):
    w = make_world(near_target(make_scenario, 0.0, -4000.0, 0.0))
    w.step([(HOLD, 0, 0, None)])
    ranges = []
    for _ in range(120):
        w.step([(ORBIT, 1, 0, None)])
        ranges.append(math.dist((w.blues[0].state.east, w.blues[0].state.north), w.target))
    assert w.classified
    assert max(ranges[30:]) < w.scenario.sensor.classify_range


def classified_world(make_scenario, make_world, **tables):
    w = make_world(near_target(make_scenario, 0.0, -3000.0, 0.0, sensor={"dwell_s": 0.0},
                               **tables))
    w.step([(HOLD, 0, 0, None)])
    w.step([(ORBIT, 1, 0, None)])
    assert w.classified
    return w


def test_reporting_needs_comms_range(make_scenario, make_world):
    # Target 67 km from home; comms range 35 km: a report cannot go out from the target.
    w = classified_world(make_scenario, make_world)
    for _ in range(20):
        w.step([(ORBIT, 1, 1, None)])
    assert not w.reported and w.blues[0].transmit_s == 0.0
    # With 100 km comms range it goes out after transmit_s seconds.
    w = classified_world(make_scenario, make_world, comms={"range_m": 100000.0, "transmit_s": 5})
    for _ in range(4):
        w.step([(ORBIT, 1, 1, None)])
    assert not w.reported
    w.step([(ORBIT, 1, 1, None)])
    assert w.reported


def test_success_after_report_at_base(make_scenario, make_world):
    w = classified_world(make_scenario, make_world, comms={"range_m": 100000.0, "transmit_s": 1})
    w.step([(ORBIT, 1, 1, None)])
    assert w.reported and w.outcome is None
    rtb = MANOEUVRE_INDEX["return_to_base"]
    while w.outcome is None:
        w.step([(rtb, 0, 0, None)])
    assert w.outcome == "success" and w.blues[0].returned
    s = w.scenario.score
    assert w.score > s.detected + s.classified + s.reported + s.returned


GROUND = [{"name": "sam", "east_m": 0.0, "north_m": 30000.0, "detection_radius_m": 20000.0,
           "tracking_radius_m": 12000.0, "engagement_radius_m": 6000.0,
           "kill": {"model": "exposure", "seconds": 10.0}}]


def test_each_ground_threat_level_is_entered_and_scored(make_scenario, make_world):
    # Start 25 km south of the site and fly straight at it.
    w = make_world(make_scenario(ground_threats=GROUND,
                                 agent={"east_m": 0.0, "north_m": 5000.0, "heading_deg": 0.0}))
    seen, scores = [], []
    while w.outcome is None:
        w.step([(HOLD, 0, 0, None)])
        seen.append(w.blues[0].threat_level)
        scores.append(w.score)
    assert seen[:10] == [0] * 10
    assert {1, 2, 3} <= set(seen)
    assert seen.index(1) < seen.index(2) < seen.index(3)
    assert all(b < a for a, b in zip(scores[seen.index(1):], scores[seen.index(1) + 1:],
                                     strict=False))  # every exposed second costs score
    assert all(x > 0 for x in w.blues[0].exposure_s)
    # Exposure kill model: shot down after exactly 10 s engaged.
    assert w.outcome == "shot_down" and w.blues[0].killed_by == "sam"
    assert w.blues[0].exposure_s[2] == pytest.approx(10.0)


def test_mission_record_names_the_site_guarding_the_target(make_scenario, make_world):
    # The target 28 km E, 62 km N; one site 5 km from it (inside its 6 km engagement ring), one
    # 3 km from it (nearer), one 8 km away (outside); the nearest guard is named.
    sites = [dict(GROUND[0], name=name, east_m=28000.0 + de, north_m=62000.0)
             for name, de in (("far", 8000.0), ("guard", 5000.0), ("near", -3000.0))]
    w = make_world(make_scenario(ground_threats=sites, search_area=TARGET))
    assert w.summary()["target_guarded_by"] == "near"
    w = make_world(make_scenario(ground_threats=sites[:1], search_area=TARGET))
    assert w.summary()["target_guarded_by"] is None
    assert make_world(make_scenario(search_area=TARGET)).summary()["target_guarded_by"] is None


def test_higher_threat_level_costs_more(make_scenario, make_world):
    costs = []
    for north in (5000.0 + 7000.0, 30000.0 - 9000.0, 30000.0 - 3000.0):  # levels 1, 2, 3
        sc = make_scenario(ground_threats=[dict(GROUND[0], kill={"model": "exposure",
                                                                 "seconds": 1000.0})],
                           agent={"east_m": 0.0, "north_m": north, "heading_deg": 90.0,
                                  "speed_mps": 150.0})
        w = make_world(sc)
        w.step([(HOLD, 0, 0, None)])
        costs.append(-w.score)
    assert 0 < costs[0] < costs[1] < costs[2]


def test_probability_kill_model_is_seeded(make_scenario, make_world):
    sam = dict(GROUND[0], kill={"model": "probability", "per_second": 0.2})
    sc = make_scenario(ground_threats=[sam],
                       agent={"east_m": 0.0, "north_m": 29000.0, "heading_deg": 90.0,
                              "speed_mps": 150.0})

    def time_of_kill(seed):
        w = make_world(sc, seed)
        while w.outcome is None:
            w.step([(MANOEUVRE_INDEX["orbit_target"], 0, 0, None)])  # not detected: holds course
        return w.outcome, w.time

    kills = [time_of_kill(seed) for seed in range(8)]
    assert all(outcome == "shot_down" for outcome, _ in kills)
    assert len({t for _, t in kills}) > 1  # the draw depends on the seed
    assert kills == [time_of_kill(seed) for seed in range(8)]  # and only on the seed


def test_airborne_threat_levels_need_radar_cone(make_scenario, make_world):
    bandit = {"name": "b", "route": [[0.0, 20000.0], [0.0, -20000.0]], "altitude_m": 3000.0,
              "speed_mps": 200.0, "radar_range_m": 20000.0, "track_range_m": 12000.0,
              "weapon_range_m": 6000.0, "radar_cone_deg": 120.0,
              "kill": {"model": "exposure", "seconds": 1000.0}}
    # Bandit flies south from 20 km north; we fly north at it: head-on, inside its cone.
    w = make_world(make_scenario(air_threats=[bandit]))
    levels = []
    for _ in range(60):
        w.step([(HOLD, 0, 0, None)])
        levels.append(w.blues[0].threat_level)
    assert {1, 2, 3} <= set(levels)
    # Behind it (it flies away from us): never in its cone.
    w = make_world(make_scenario(air_threats=[dict(bandit, route=[[0.0, 5000.0],
                                                                   [0.0, 60000.0]])],
                                 agent={"speed_mps": 150.0}))
    for _ in range(30):
        w.step([(HOLD, 0, 0, None)])
        assert w.blues[0].threat_level == 0


def test_fuel_runs_out(make_scenario, make_world):
    w = make_world(make_scenario(agent={"fuel_kg": 50.0}))
    steps = 0
    while w.outcome is None:
        w.step([(HOLD, 0, 0, None)])
        steps += 1
    assert w.outcome == "fuel_out"
    assert 120 < steps < 145  # 50 kg at about 0.38 kg/s
    assert w.blues[0].flags[FLAG_INDEX["fuel_low"]]


def test_fuel_low_flag_follows_bingo(make_scenario, make_world):
    w = make_world(make_scenario())
    assert not w.blues[0].flags[FLAG_INDEX["fuel_low"]]
    far = make_scenario(agent={"east_m": 0.0, "north_m": 400000.0})
    assert make_world(far).blues[0].flags[FLAG_INDEX["fuel_low"]]


RTB = MANOEUVRE_INDEX["return_to_base"]
# 60 km north of home flying north: the bingo estimate is 0.494 kg per km + 200 kg, 334.6 kg here.
OUT_NORTH = {"east_m": 0.0, "north_m": 60000.0, "heading_deg": 0.0}


def fly_until_end(w, manoeuvre, limit=2000):
    fuel_low = []
    for _ in range(limit):
        w.step([(manoeuvre, 0, 0, None)])
        fuel_low.append(bool(w.blues[0].flags[FLAG_INDEX["fuel_low"]]))
        if w.outcome is not None:
            break
    return fuel_low


def test_fuel_low_latches_after_turning_home(make_scenario, make_world):
    # 10 kg above bingo flying away: fuel_low comes on within some 12 s. Then turning home, the
    # estimate falls faster (0.49 kg/s) than the fuel (0.38 kg/s): the flag must stay on.
    w = make_world(make_scenario(agent={**OUT_NORTH, "fuel_kg": 345.0}))
    assert not w.blues[0].flags[FLAG_INDEX["fuel_low"]]
    outbound = []
    while not outbound or not outbound[-1]:
        outbound += fly_until_end(w, HOLD, limit=1)
        assert len(outbound) < 30
    homebound = fly_until_end(w, RTB)
    assert all(homebound), f"fuel_low went off at step {homebound.index(False)} on the way home"


def test_bingo_return_without_report_is_aborted(make_scenario, make_world):
    w = make_world(make_scenario(agent={**OUT_NORTH, "fuel_kg": 330.0}))
    assert w.blues[0].flags[FLAG_INDEX["fuel_low"]]
    fly_until_end(w, RTB)
    assert w.outcome == "aborted" and w.blues[0].aborted and not w.blues[0].returned
    assert w.blues[0].state.fuel_kg > 150.0  # safe at base, not run dry
    assert w.score == pytest.approx(w.scenario.score.aborted)  # no tier, no exposure
    assert w.summary()["outcome"] == "aborted"


def test_a_classified_target_can_still_be_reported_from_base_on_bingo(make_scenario,
                                                                      make_world):
    w = make_world(make_scenario(agent={**OUT_NORTH, "fuel_kg": 330.0}))
    w.classified = w.detected = True  # classified out there, not yet reported
    for _ in range(400):  # home in silence: at base on bingo, but not aborted
        w.step([(RTB, 0, 0, None)])
        assert w.outcome is None
        if w.blues[0].flags[FLAG_INDEX["at_base"]]:
            break
    assert w.blues[0].flags[FLAG_INDEX["at_base"]] and w.blues[0].flags[FLAG_INDEX["fuel_low"]]
    while w.outcome is None:
        w.step([(RTB, 0, 1, None)])  # now transmit
    assert w.outcome == "success"


def test_back_at_base_without_bingo_flies_on(make_scenario, make_world):
    w = make_world(make_scenario(agent={**OUT_NORTH, "fuel_kg": 2000.0}))
    for _ in range(400):
        w.step([(RTB, 0, 0, None)])
    assert w.blues[0].flags[FLAG_INDEX["at_base"]] and w.outcome is None


def test_start_at_base_on_bingo_is_not_aborted(make_scenario, make_world):
    w = make_world(make_scenario(agent={"fuel_kg": 150.0}))  # below the 200 kg reserve
    assert w.blues[0].flags[FLAG_INDEX["fuel_low"]]
    for _ in range(10):  # 2.2 km: still inside the 3 km home radius
        w.step([(HOLD, 0, 0, None)])
        assert w.outcome is None


def test_aborted_score_weight_must_stay_below_detection(make_scenario):
    from recon_env.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="score.aborted: expected below score.detected"):
        make_scenario(score={"aborted": 1.0})
    assert make_scenario(score={"aborted": 0.0, "detected": 0.0}).score.aborted == 0.0


def test_timeout(make_scenario, make_world):
    w = make_world(make_scenario(limits={"time_limit_s": 30.0}))
    for _ in range(29):
        w.step([(HOLD, 0, 0, None)])
        assert w.outcome is None
    w.step([(HOLD, 0, 0, None)])
    assert w.outcome == "timeout"


def test_guidance_reaches_route_and_home(make_scenario, make_world):
    w = make_world(make_scenario())
    for _ in range(600):
        w.step([(MANOEUVRE_INDEX["follow_route"], 0, 0, None)])
        if w.blues[0].flags[FLAG_INDEX["route_complete"]]:
            break
    assert w.blues[0].flags[FLAG_INDEX["route_complete"]]
    for _ in range(600):
        w.step([(MANOEUVRE_INDEX["return_to_base"], 0, 0, None)])
        if w.blues[0].flags[FLAG_INDEX["at_base"]]:
            break
    assert w.blues[0].flags[FLAG_INDEX["at_base"]]


def test_search_pattern_finds_target_anywhere(make_scenario, make_world):
    rng = np.random.default_rng(5)
    for _ in range(5):
        r, a = 9000.0 * math.sqrt(rng.random()), rng.random() * 2 * math.pi
        target = [25000.0 + r * math.sin(a), 60000.0 + r * math.cos(a)]
        w = make_world(make_scenario(search_area={"randomize_target": False, "target_m": target},
                                     agent={"north_m": 45000.0, "east_m": 15000.0}))
        for _ in range(1500):
            w.step([(MANOEUVRE_INDEX["search_area"], 0, 0, None)])
            if w.detected:
                break
        assert w.detected, f"target at {target} not found"


def test_the_world_writes_every_flag_by_its_name():
    from pathlib import Path

    import recon_env.world
    from recon_env.vocabulary import FLAGS

    source = (Path(recon_env.__file__).parent / "world.py").read_text()
    for name in FLAGS:
        slot = f"_{name.upper()}"
        assert f'{slot} = cython.declare(cython.Py_ssize_t, FLAG_INDEX["{name}"])' in source
        assert f"flags[{slot}] = " in source, f"world.py never writes flag {name}"


def test_avoid_threat_zone_skirts_toward_the_goal_last_flown(make_scenario, make_world):
    # A site 12 km ahead; the route's waypoint lies beyond it to the north-west, the search
    # area to the north-east, home behind. Skirting goes round the side of the goal the
    # aircraft last steered for: the route before any goal-directed manoeuvre.
    site = dict(GROUND[0], east_m=0.0, north_m=32000.0)
    avoid = MANOEUVRE_INDEX["avoid_threat_zone"]

    def east_north_after(first, classified=False):
        w = make_world(make_scenario(
            ground_threats=[site], agent={"east_m": 0.0, "north_m": 20000.0, "heading_deg": 0.0},
            route={"waypoints": [[-25000.0, 40000.0, 3000.0]]},
            search_area={"center_m": [25000.0, 45000.0], "target_m": [25000.0, 45000.0]}))
        if first is not None:
            w.step([(MANOEUVRE_INDEX[first], 0, 0, None)])
        w.classified = classified
        for _ in range(60):
            w.step([(avoid, 0, 0, None)])
        return w.blues[0].east, w.blues[0].north

    assert east_north_after(None)[0] < -1000.0
    assert east_north_after("follow_route")[0] < -1000.0
    assert east_north_after("goto_search_area")[0] > 1000.0
    assert east_north_after("search_area")[0] > 1000.0
    assert east_north_after("return_to_base")[1] < 20000.0  # turned for home: the site lies away
    # the search area is no goal once the target is classified: home is
    assert east_north_after("goto_search_area", classified=True)[1] < 20000.0
    assert east_north_after("hold_course")[0] < -1000.0  # no goal of its own: still the route
