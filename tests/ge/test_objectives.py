"""Fitness objectives over an evaluation's episodes (ge.fitnesses.trees.OBJECTIVES)."""

import statistics

import pytest

from ge.fitnesses.recon import RolloutFitness
from ge.fitnesses.trees import objective_value

EPISODES = [{"score": s, "kind": k} for s, k in
            [(4.0, "a"), (4.0, "a"), (4.0, "a"), (0.0, "b"), (2.0, "b"), (1.0, "c"),
             (3.0, "c"), (4.0, "c")]]


def test_the_mean_is_the_mean_score():
    assert objective_value(EPISODES) == pytest.approx(22 / 8)


def test_kind_mean_weighs_each_kind_once_however_often_it_was_drawn():
    assert objective_value(EPISODES, "kind_mean") == pytest.approx((4.0 + 1.0 + 8 / 3) / 3)


def test_cvar25_is_the_mean_of_the_worst_quarter():
    assert objective_value(EPISODES, "cvar25") == pytest.approx((0.0 + 1.0) / 2)
    assert objective_value(EPISODES[:3], "cvar25") == 4.0  # at least one episode


GROUND = [{"score": s, "kind": f"default:{g}+air{i}", "ground": g} for i, (s, g) in
          enumerate([(4.0, "none"), (2.0, "none"), (1.0, "belt_gap"), (2.0, "belt_gap"),
                     (3.0, "guarded_target")])]


def test_worst_ground_is_the_mean_of_the_template_done_worst():
    assert objective_value(GROUND, "worst_ground") == pytest.approx(1.5)
    assert objective_value(GROUND, "mean_worst_ground") == pytest.approx((1.5 + 12 / 5) / 2)
    # records without a ground template are grouped by their kind tag
    assert objective_value(EPISODES, "worst_ground") == pytest.approx(1.0)


def test_unknown_objective_is_refused():
    with pytest.raises(ValueError, match="objective"):
        objective_value(EPISODES, "median")


def test_the_recon_fitness_records_each_episode_kind_and_scores_by_its_objective():
    tree = "reactive_fallback(reactive_sequence(report_target, return_to_base), orbit_target, " \
           "search_area)"
    seeds = tuple(range(1_000_000, 1_000_012))
    mean = RolloutFitness(scenarios=("gen:default~*",))(tree, seeds)
    kinds = {e["kind"] for e in mean.extra["episodes"]}
    assert len(kinds) > 1 and all(k.startswith("default:") for k in kinds)
    fair = RolloutFitness(scenarios=("gen:default~*",), objective="kind_mean")(tree, seeds)
    assert fair.value == pytest.approx(objective_value(mean.extra["episodes"], "kind_mean"))
    assert fair.extra["mean_score"] == mean.value
    assert all(e["ground"] == e["kind"].split(":")[1].split("+")[0]
               for e in mean.extra["episodes"])
    worst = RolloutFitness(scenarios=("gen:default~*",), objective="worst_ground")(tree, seeds)
    assert worst.value == min(
        statistics.fmean(e["score"] for e in mean.extra["episodes"] if e["ground"] == g)
        for g in {e["ground"] for e in mean.extra["episodes"]})
