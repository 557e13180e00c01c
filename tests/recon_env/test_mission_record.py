"""MissionRecord: the typed mission record, from an episode's final info."""

from __future__ import annotations

import gymnasium as gym

import bt
import recon_env
from recon_env.mission import MissionRecord


def test_record_from_a_real_episode():
    env = gym.make("Recon-v0", scenario="scenario1")
    tree = bt.parse("fallback(sequence(fuel_low, return_to_base), follow_route)",
                    env.unwrapped.vocabulary)
    episode = bt.play(env, tree, seed=1)
    mission = MissionRecord.from_info(episode.info, kind="k")
    raw = episode.info["mission"]
    assert mission.outcome == raw["outcome"] and mission.score == raw["score"]
    assert abs(mission.score - episode.total_return) < 1e-9
    assert mission.tiers == raw["tiers"] and mission.kind == "k"
    assert mission.fuel_used_kg == raw["fuel_used_kg"] > 0
    assert mission.exposure_engaged_s == raw["exposure_s"]["engaged"]
    assert mission.success == (raw["outcome"] == "success")


def test_team_record_reads_the_lead_aircraft():
    env = recon_env.parallel_env(scenario="scenario4")
    env.reset(seed=0)
    w = env.unwrapped.world if hasattr(env, "unwrapped") else env.world
    record = MissionRecord.from_info({"mission": w.summary()})
    lead = w.summary()["agents"][w.blues[0].name]
    assert record.fuel_used_kg == lead["fuel_used_kg"] and record.outcome == "running"
