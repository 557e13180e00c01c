"""baselines.compare writes one row per episode beside the aggregate table, and they agree."""

from __future__ import annotations

import csv
import statistics
from types import SimpleNamespace

import pytest

from baselines import load_tree
from baselines.compare import (
    EPISODE_COLUMNS,
    OUTCOME_COLUMNS,
    Entry,
    Episode,
    main,
    run_comparison,
    scenario_kind,
    scenario_list,
    to_markdown,
)
from recon_env.mission import MissionRecord

COLUMNS = ("tree", "scenario", "kind", "flight_model", "seed", "outcome", "score", "detected",
           "classified", "reported", "returned", "fuel_used_kg", "sim_time", "target_guarded_by")
TIERS = ("detected", "classified", "reported", "returned")


def read_csv(path):
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_cli_writes_episodes_csv_that_agrees_with_compare_csv(tmp_path, capsys):
    out = tmp_path / "out"
    main(["--trees", "baseline", "--scenarios", "scenario2", "--seeds", "2",
          "--flight-models", "kinematic", "--workers", "1", "--out", str(out)])
    assert "episodes.csv" in capsys.readouterr().out
    episodes, (row,) = read_csv(out / "episodes.csv"), read_csv(out / "compare.csv")
    assert tuple(episodes[0]) == EPISODE_COLUMNS and set(COLUMNS) <= set(EPISODE_COLUMNS)
    assert len(episodes) == int(row["episodes"]) == 2
    assert [(e["tree"], e["scenario"], e["flight_model"], e["seed"]) for e in episodes] == [
        ("baseline", "scenario2", "kinematic", "0"), ("baseline", "scenario2", "kinematic", "1")]
    assert {e["kind"] for e in episodes} == {""}  # the built-in scenarios carry no kind tag
    assert {e["pooled_as"] for e in episodes} == {row["scenario"]}
    for e in episodes:
        assert e["outcome"] in (*OUTCOME_COLUMNS, "nan_state", "envelope")
        assert {e[t] for t in TIERS} <= {"0", "1"}
        if e["outcome"] == "success":
            assert e["reported"] == e["returned"] == "1"
        assert float(e["fuel_used_kg"]) > 0 and float(e["sim_time"]) > 0
    # the aggregate row is these episodes: outcome counts, success rate, mean score
    for k in OUTCOME_COLUMNS:
        assert int(row[f"n_{k}"]) == sum(e["outcome"] == k for e in episodes)
    successes = sum(e["outcome"] == "success" for e in episodes)
    assert float(row["success_rate"]) == successes / len(episodes)
    assert float(row["mean_score"]) == pytest.approx(
        statistics.fmean(float(e["score"]) for e in episodes), rel=1e-12)
    assert int(row["n_guarded"]) == sum(e["target_guarded_by"] != "" for e in episodes)
    assert "n_aborted" in row


def test_held_out_episodes_name_their_variant_and_row():
    result = run_comparison([Entry("baseline", load_tree("baseline"))],
                            scenario_list(["scenario1"], heldout=2, heldout_seeds=[0]), [0],
                            ["kinematic"])
    assert [(e.scenario, e.pooled_as, e.seed) for e in result.episodes] == [
        ("scenario1", "scenario1", 0), ("scenario1~1000", "scenario1 held-out (x2)", 0),
        ("scenario1~1001", "scenario1 held-out (x2)", 0)]
    assert [(r["scenario"], r["episodes"]) for r in result.rows] == [
        ("scenario1", 1), ("scenario1 held-out (x2)", 2)]
    for r in result.rows:
        mine = [e for e in result.episodes if e.pooled_as == r["scenario"]]
        assert r["n_success"] == sum(e.outcome == "success" for e in mine)


def test_kind_is_read_from_the_scenario_when_it_has_one():
    mission = MissionRecord.from_info({"mission": {
        "outcome": "aborted", "score": 0.4, "sim_time": 812.0, "fuel_used_kg": 901.5,
        "target_guarded_by": None, "tiers": {"detected": True, "classified": False,
                                             "reported": False, "returned": False}}})
    tagged = SimpleNamespace(name="gen:hard~3", kind="belt_with_gap/hard")
    e = Episode.of(Entry("t", "climb"), "gen:hard", tagged, "jsbsim", 7, mission)
    assert (e.kind, e.scenario, e.outcome, e.detected, e.classified) == (
        "belt_with_gap/hard", "gen:hard~3", "aborted", 1, 0)
    assert e.target_guarded_by == ""
    assert scenario_kind(SimpleNamespace(name="x")) == ""


def test_aborted_is_an_outcome_column():
    assert "aborted" in OUTCOME_COLUMNS
    row = {"tree": "t", "scenario": "s", "flight_model": "kinematic", "episodes": 1,
           "success_rate": 0.0, "success_ci_low": 0.0, "success_ci_high": 1.0, "mean_score": 0.4,
           "score_ci": 0.0, **{f"n_{k}": int(k == "aborted") for k in OUTCOME_COLUMNS},
           "exposure_detected_s": 0.0, "exposure_tracked_s": 0.0, "exposure_engaged_s": 0.0,
           "complexity": 1, "depth": 1}
    head, _, line = to_markdown([row]).splitlines()
    assert "| success / shot down / crashed / fuel out / timeout / aborted |" in head
    assert "| 0 / 0 / 0 / 0 / 0 / 1 |" in line
