"""A shared team tree evolved on the parallel recon env (scenario4)."""

from __future__ import annotations

import pytest

from ge.config import load_config
from ge.errors import ConfigError
from ge.fitnesses.recon import RolloutFitness, TeamRolloutFitness, settings

BASELINE_LIKE = ("reactive_fallback(reactive_sequence(near_threat_zone, avoid_threat_zone), "
                 "reactive_sequence(target_classified, report_target, return_to_base), "
                 "reactive_sequence(target_detected, sensor_narrow, orbit_target), search_area)")


def test_team_config_builds_a_team_fitness():
    cfg = load_config("team_scenario4")
    fit = RolloutFitness.from_settings(settings(cfg))
    assert isinstance(fit, TeamRolloutFitness) and fit.scenarios == ("scenario4",)


def test_team_fitness_flies_every_blue():
    fit = TeamRolloutFitness()
    result = fit(BASELINE_LIKE, (0,))
    episode = result.extra["episodes"][0]
    assert episode["score"] == pytest.approx(result.value) == pytest.approx(episode["return"])
    assert episode["outcome"] == "success" and all(episode["tiers"].values())
    assert result.extra["complexity"] == 13
    # a different tree gives a different team score: the tree really flies the blues
    assert fit("hold_course", (0,)).value < result.value


def test_team_config_needs_a_factory(tmp_path):
    bad = tmp_path / "bad.toml"
    shipped = load_config("team_scenario4").path
    content = open(shipped).read().replace('"recon_env:parallel_env"', '"Recon-v0"')
    bad.write_text(content)
    with pytest.raises(ConfigError, match="module:function"):
        load_config(bad)


def test_a_team_tree_is_described_and_trimmed_like_a_single_one():
    fit = TeamRolloutFitness()
    info = fit.describe(BASELINE_LIKE, (0,))
    floor, got = fit(info["pruned"], (0,)), fit(info["trimmed"], (0,))
    assert got.value >= floor.value and got.extra["complexity"] <= floor.extra["complexity"]
