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
        644, ['success', None, True, True, True, True, 4.316836684902626, 644.0, 0.0, 0.0, 0.0,
         243.66906369761915, 140631.79782874123],
        [1317.78284, 2579.58374, 3000, -2.66930199, 220, 0.625124514, 0, 0, 3.0604825, 62112.4102,
         -4.4408921e-16, 2896.68848, -3.11487365, 64380.4609, 1, 1, 1, 0.357777774, 0, 0, 0, 0, 0,
         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0]),
    ('scenario2~5', 'mission', 1): (
        787, ['shot_down', 'sam-extra', True, False, False, False, 0.5002956067560143, 787.0,
         374.0, 231.0, 14.0, 377.5402401378439, 169693.60792128454],
        [25180.1035, 51426.6172, 3000, -2.6272428, 298.46109, 0.41916886, 0, 0, 3.12151694,
         3376.75659, -0.0590312853, 57260.2344, 2.58662295, 9109.50781, 1, 0.837499976, 0,
         0.437222213, 1, 0, 1.42493665, 2381.14941, 3, 1, 1, 0.89249748, 14401.3145, 0, 1, 1,
         0.47345984, 36363.6211, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 1, 1, 3]),
    ('scenario3', 'mission', 2): (
        781, ['success', None, True, True, True, True, 3.7685539974743967, 781.0, 495.0, 88.0, 9.0,
         323.32290837176157, 172525.57414274855],
        [1713.80493, 2400.47852, 3000, -2.52157021, 220, 0.502580166, 0, 0, 2.90575862, 62128.5117,
         -2.22044605e-15, 2949.47852, 2.97905445, 62662.3789, 1, 1, 1, 0.433888882, 1, 1,
         2.35112333, 29060.5469, 0, 1, 0, 2.73159409, 34877.9297, 0, 1, 1, 2.64044857, 53418.8633,
         0, 1, 0, 3.08462286, 72598.5, 0, 1, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0]),
    ('scenario4', 'mission', 3): (
        370, ['shot_down', 'red_0', False, False, False, False, -0.4807737839861164, 370.0, 277.0,
         27.0, 15.0, 169.2029534320825, 82172.98758069047],
        [15388.1543, 59332.4805, 3000, -0.343076319, 299.669678, 0.788496315, 0, 0, 1.38110626,
         11158.332, -2.54475284, 61295.5, 0, 0, 0, 0, 0, 0.154166669, 1, 1, 0.981725872,
         691.429688, 3, 1, 0, -2.48926067, 27178.8027, 0, 1, 0, 1.59738326, 32475.0605, 0, 1, 1,
         -2.0626986, 35164.1406, 0, 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 3]),
    ('scenario4', 'setpoints3', 3): (
        773, ['shot_down', 'red_1', False, False, False, False, -0.4572112693610648, 773.0, 189.0,
         23.0, 15.0, 549.7147836221823, 184837.82409078997],
        [-2474.14941, 31081.5195, 6308.68213, 2.6088171, 230.436798, 0.312856525, 0.146394521,
         6565.53857, -1.92800498, 43649.6523, 0.453341186, 31179.8379, 0, 0, 0, 0, 0, 0.322083324,
         1, 1, 2.89081454, 5103.73047, 3, 1, 0, -1.27945316, 9876.91016, 2, 1, 1, -1.92880487,
         37623.4531, 0, 1, 0, -1.7049377, 62011.5117, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1,
         3]),
    ('scenario3~1001', 'setpoints7', 0): (
        611, ['aborted', None, False, False, False, False, 0.5, 611.0, 0.0, 0.0, 0.0,
         443.5697260090275, 140005.0917945201],
        [-2071.92285, 1998.11731, 8208.55371, -2.19264388, 206.903168, 0.317585051, 2.19740438,
         24236.5352, 2.65235806, 60142.3555, -1.75247872, 2878.42603, 0, 0, 0, 0, 0, 0.339444458,
         1, 1, -2.81167912, 29012.8477, 0, 1, 0, 2.29829645, 32891.6758, 0, 1, 0, 2.52214742,
         48963.0195, 0, 1, 0, 2.88853097, 78415.6719, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1,
         0]),
    ('scenario1', 'setpoints3', 3): (
        892, ['fuel_out', None, False, False, False, False, 0.0, 892.0, 0.0, 0.0, 0.0, 650.0,
         214243.82319731297],
        [-6841.10889, 11741.6172, 7854.3623, 1.28535974, 239.595322, 0, -0.704281986, 39788.8672,
         -0.702122748, 57816.3281, 1.32867765, 13589.1992, 0, 0, 0, 0, 0, 0.49555555, 0, 0, 0, 0,
         0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1,
         0]),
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
    """The recording spans success, a kill by a SAM and by a fighter, fuel out and an abort."""
    outcomes = {(r[0], r[1]) for _, r, _ in EXPECTED.values()}
    assert {o for o, _ in outcomes} >= {"success", "shot_down", "fuel_out", "aborted"}
    assert any(k and k.startswith("sam") for _, k in outcomes)
    assert any(k and k.startswith("red") for _, k in outcomes)


CASES = [("scenario1", "mission", 0), ("scenario2~5", "mission", 1), ("scenario3", "mission", 2),
         ("scenario4", "mission", 3), ("scenario4", "setpoints3", 3),
         ("scenario3~1001", "setpoints7", 0), ("scenario1", "setpoints3", 3)]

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
