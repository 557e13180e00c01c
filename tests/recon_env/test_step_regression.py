"""Regression: whole episodes end exactly where they ended when these values were recorded.

Each case flies a full kinematic episode under a fixed policy (an observation-driven mission
policy, or seeded random setpoints) and compares the final mission record and the last
observation with values stored here, to about 1e-6. Any change of behaviour — a threat radius,
the integration, guidance, sensing, the score, the observation — moves them. When a change of
behaviour is intended, re-record with ``python tests/recon_env/test_step_regression.py`` and
paste the printed table (and say so in the commit message).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import recon_env  # noqa: F401  (registers Recon-v0)
from recon_env.vocabulary import FLAG_INDEX, MANOEUVRE_INDEX

BOX_FIELDS = ("own", "waypoint", "search_area", "home", "target", "progress", "threats")


def mission_policy(obs: dict) -> np.ndarray:
    """Route, search, orbit and report, home; evade when engaged, skirt SAM rings."""
    f = {name: bool(obs["flags"][i]) for name, i in FLAG_INDEX.items()}
    if f["threat_engaged"]:
        return np.array([MANOEUVRE_INDEX["evade_threat"], 0, 0])
    if f["near_threat_zone"]:
        return np.array([MANOEUVRE_INDEX["avoid_threat_zone"], 0, int(f["target_classified"])])
    if not f["route_complete"]:
        return np.array([MANOEUVRE_INDEX["follow_route"], 0, 0])
    if not f["target_detected"]:
        return np.array([MANOEUVRE_INDEX["search_area"], 0, 0])
    if not f["target_classified"]:
        return np.array([MANOEUVRE_INDEX["orbit_target"], 1, 0])
    return np.array([MANOEUVRE_INDEX["return_to_base"], 0, 1])


class RandomSetpoints:
    """Seeded random setpoint actions, each held for 5-79 steps."""

    def __init__(self, seed: int):
        self.rng, self.left, self.action = np.random.default_rng(seed), 0, None

    def __call__(self, obs: dict) -> np.ndarray:
        if self.left <= 0:
            self.action = self.rng.uniform(-1.0, 1.0, 5)
            self.left = int(self.rng.integers(5, 80))
        self.left -= 1
        return self.action


def play(scenario: str, policy: str, seed: int) -> tuple[int, dict, list[float]]:
    """(steps, mission record, last observation's Box fields and flags, flat)."""
    mode = "behaviour" if policy == "mission" else "setpoint"
    act = mission_policy if policy == "mission" else RandomSetpoints(int(policy[-1]))
    env = gym.make("Recon-v0", scenario=scenario, action_mode=mode).unwrapped
    obs, _ = env.reset(seed=seed)
    steps, done, info = 0, False, {}
    while not done:
        obs, _, terminated, truncated, info = env.step(act(obs))
        steps += 1
        done = terminated or truncated
    last = [float(x) for k in BOX_FIELDS for x in np.ravel(obs[k])]
    last += [float(x) for x in obs["flags"]] + [float(obs["threat_level"])]
    return steps, info["mission"], last


def record(mission: dict) -> list:
    """The numbers and names of a mission record that the test compares."""
    e = mission["exposure_s"]
    return [mission["outcome"], mission["killed_by"], *mission["tiers"].values(),
            float(mission["score"]), float(mission["sim_time"]), e["detected"], e["tracked"],
            e["engaged"], float(mission["fuel_used_kg"]), float(mission["distance_flown_m"])]


# (scenario, policy, seed) -> (steps, record, last observation); recorded with the kinematic
# model at its defaults (10 Hz physics, 1 Hz decisions, 4 threat rows).
EXPECTED = {
    ('scenario1', 'mission', 0): (
        645, ['success', None, True, True, True, True, 4.3165859021687725, 645.0, 0.0, 0.0, 0.0,
         243.95998769452422, 140927.32375795403],
        [1339.47778, 2622.35278, 3000, -2.66934848, 220, 0.624676943, 0, 0, 3.06046844, 62064.6016,
         4.4408921e-16, 2944.64502, -3.11480522, 64332.5273, 1, 1, 1, 0.358333319, 0, 0, 0, 0, 0,
         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0]),
    ('scenario2~5', 'mission', 1): (
        873, ['shot_down', 'sam-extra', True, False, False, False, 0.5001105752971136, 873.0,
         428.0, 263.0, 14.0, 417.986472175353, 187989.8841285553],
        [24985.2383, 51459.2305, 3000, -2.56415915, 296.565765, 0.356943876, 0, 0, 3.11273694,
         3445.56787, -0.125424892, 57204.1484, 2.54485917, 9071.06934, 1, 0.850000024, 0,
         0.485000014, 1, 0, 1.38002956, 2187.97925, 3, 1, 1, 0.890391171, 5649.85205, 3, 1, 1,
         0.274191469, 32974.1055, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 1, 1, 3]),
    ('scenario3', 'mission', 2): (
        784, ['success', None, True, True, True, True, 3.7683572409761164, 784.0, 488.0, 89.0, 9.0,
         322.90393125650087, 173288.4309973797],
        [1717.74622, 2400.02832, 3000, -2.52039456, 220, 0.50322473, 0, 0, 2.9045217, 62127.4492,
         1.77635684e-15, 2951.40454, 2.97781944, 62661.0391, 1, 1, 1, 0.435555547, 1, 1,
         2.36446095, 28635.582, 0, 1, 0, 2.73030543, 34877.5508, 0, 1, 1, 2.65043116, 53414.7734,
         0, 1, 0, 3.0833981, 72596.7812, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0]),
    ('scenario4', 'mission', 3): (
        370, ['shot_down', 'red_0', False, False, False, False, -0.4807737839861164, 370.0, 277.0,
         27.0, 15.0, 168.8513978029746, 82097.58885306485],
        [15339.4932, 59254.2656, 3000, -0.360642701, 299.262878, 0.788935781, 0, 0, 1.39487731,
         11240.0566, -2.52763534, 61207.582, 0, 0, 0, 0, 0, 0.154166669, 1, 1, 0.989646912,
         783.272278, 3, 1, 0, -2.47252679, 27089.498, 0, 1, 0, 1.61313105, 32545.7012, 0, 1, 1,
         -2.04466391, 35073.5039, 0, 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 3]),
    ('scenario4', 'setpoints3', 3): (
        775, ['shot_down', 'red_1', False, False, False, False, -0.45349275539466827, 775.0, 179.0,
         23.0, 15.0, 546.6369269141053, 186492.42725823593],
        [-2678.73608, 30532.3418, 6224.76855, 2.75623798, 230.436752, 0.316703856, -0.0655698031,
         6146.74219, -2.07964921, 44205.5625, 0.297844261, 30649.625, 0, 0, 0, 0, 0, 0.322916657,
         1, 1, 2.85997033, 4985.01465, 3, 1, 0, -1.47429037, 10218.3525, 2, 1, 1, -2.08875656,
         37905.2539, 0, 1, 0, -1.8572371, 62512.707, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 3]),
    ('scenario3~1001', 'setpoints7', 0): (
        898, ['fuel_out', None, False, False, False, False, 0.0, 898.0, 0.0, 0.0, 0.0, 650.0,
         194750.86903338748],
        [-18862.457, 7741.75781, 9364.00684, -1.77819049, 209.779526, 0, 2.51879454, 25055.6738,
         2.51256347, 64876.5664, -2.54473138, 20389.3867, 0, 0, 0, 0, 0, 0.49888888, 1, 1,
         2.71147084, 31242.5781, 0, 1, 0, 2.42253804, 33727.2109, 0, 1, 0, 2.45541143, 52078.0547,
         0, 1, 0, 2.66709399, 86375.3438, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0]),
}


@pytest.mark.parametrize("case", list(EXPECTED), ids=lambda c: "-".join(map(str, c)))
def test_episode_matches_recording(case):
    steps, mission, last = play(*case)
    want_steps, want_record, want_last = EXPECTED[case]
    got = record(mission)
    assert steps == want_steps
    assert got[:6] == want_record[:6]  # outcome, killed_by, tiers
    assert got[6:] == pytest.approx(want_record[6:], rel=1e-6, abs=1e-6)
    assert last == pytest.approx(want_last, rel=1e-6, abs=1e-6)


def test_cases_cover_outcomes_and_threats():
    """The recording spans success, a kill by a SAM and by a fighter, and fuel out."""
    outcomes = {(r[0], r[1]) for _, r, _ in EXPECTED.values()}
    assert {o for o, _ in outcomes} >= {"success", "shot_down", "fuel_out"}
    assert any(k and k.startswith("sam") for _, k in outcomes)
    assert any(k and k.startswith("red") for _, k in outcomes)


CASES = [("scenario1", "mission", 0), ("scenario2~5", "mission", 1), ("scenario3", "mission", 2),
         ("scenario4", "mission", 3), ("scenario4", "setpoints3", 3),
         ("scenario3~1001", "setpoints7", 0)]

if __name__ == "__main__":
    import textwrap

    print("EXPECTED = {")
    for c in CASES:
        steps, mission, last = play(*c)
        body = f"{steps}, {record(mission)!r},\n[{', '.join(f'{x:.9g}' for x in last)}]),"
        print(f"    {c!r}: (")
        for line in body.splitlines():
            print(textwrap.fill(line, 99, initial_indent=" " * 8, subsequent_indent=" " * 9))
    print("}")
