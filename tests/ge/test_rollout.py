"""The rollout bridge: BT phenotypes flown on Recon-v0, scores, caching-friendly determinism."""

import pickle

import pytest

import bt
import ge.fitnesses.trees
from ge.config import parse_config
from ge.engine import Evolution
from ge.evaluation import SerialExecutor, evaluate_safely
from ge.executors.pool import PoolExecutor
from ge.fitness import Fitness
from ge.fitnesses.recon import VARIANT_POOL, RolloutFitness
from ge.run import run_evolution

GOOD = ("reactive_fallback(reactive_sequence(target_classified, sensor_wide, report_target, "
        "return_to_base), reactive_sequence(target_detected, sensor_narrow, comms_silent, "
        "orbit_target), search_area)")


@pytest.fixture(scope="module")
def fitness():
    fit = RolloutFitness(scenarios=("scenario1",))
    yield fit
    fit.close()


def test_a_mission_tree_succeeds_and_its_score_is_the_return(fitness):
    result = fitness(GOOD, (100,))
    (episode,) = result.extra["episodes"]
    assert episode["outcome"] == "success" and result.extra["success_rate"] == 1.0
    assert episode["score"] == pytest.approx(episode["return"], abs=1e-9)
    assert result.value == episode["score"] > 4.0
    tree = bt.parse(GOOD)
    assert (result.extra["complexity"], result.extra["depth"]) == (bt.complexity(tree),
                                                                   bt.depth(tree))


def test_a_lazy_tree_fails_and_evaluations_repeat_exactly(fitness):
    lazy = fitness("hold_course", (100, 101))
    assert lazy.extra["success_rate"] == 0.0 and lazy.value < 1.0
    assert [e["seed"] for e in lazy.extra["episodes"]] == [100, 101]
    assert fitness(GOOD, (100,)) == fitness(GOOD, (100,))


def test_unknown_leaves_give_the_worst_fitness(fitness):
    result = evaluate_safely(fitness, "fallback(fly_to_moon, hold_course)", (100,))
    assert result.failed and "fly_to_moon" in result.extra["error"]


def test_pickling_drops_the_warm_env(fitness):
    fitness(GOOD, (100,))
    clone = pickle.loads(pickle.dumps(fitness))
    assert clone._envs == {} and fitness._envs
    assert clone(GOOD, (100,)) == fitness(GOOD, (100,))


def test_describe_simplifies_prunes_and_trims_without_losing_score(fitness):
    padded = GOOD.replace("search_area)", "inverter(inverter(search_area)), climb)")
    info = fitness.describe(padded, (100,))
    pruned, trimmed = bt.parse(info["pruned"]), bt.parse(info["trimmed"])
    assert bt.complexity(trimmed) < bt.complexity(pruned) < bt.complexity(bt.parse(padded))
    assert fitness(info["pruned"], (100,)).value == fitness(padded, (100,)).value
    floor, got = fitness(info["pruned"], (100,)), fitness(info["trimmed"], (100,))
    assert got.value >= floor.value and got.extra["success_rate"] >= floor.extra["success_rate"]
    assert info["trim_evaluations"] > 0 and "trimmed " in info["metrics"]
    untrimmed = RolloutFitness(scenarios=("scenario1",), trim=False)
    try:
        assert "trimmed" not in untrimmed.describe(padded, (100,))
    finally:
        untrimmed.close()


def test_describe_spread_over_workers_gives_what_one_process_does(monkeypatch):
    monkeypatch.setattr(ge.fitnesses.trees, "CHUNK", 1)  # a task per seed, two scenarios each
    family = RolloutFitness(scenarios=("scenario1", "scenario1~*"))
    padded = GOOD.replace("search_area)", "inverter(inverter(search_area)), climb)")
    seeds = (900, 901, 902)
    try:
        with PoolExecutor(family, 2) as pool:
            assert family.spread(pool, padded, seeds) == family(padded, seeds)
            assert family.describe(padded, seeds, pool) == family.describe(padded, seeds)
    finally:
        family.close()


class LeafScore(RolloutFitness):
    """Flies nothing. Episode 1 scores 1 (a success) when the tree holds leaf a, episode 2 when
    it holds c; a tree with both but without t trades: episode 1 scores 0.5 (still a success),
    episode 2 scores 3."""

    vocabulary = None

    def __call__(self, phenotype, seeds):
        names = {n.name for n in bt.parse(phenotype).walk() if n.is_leaf}
        one, two = float("a" in names), float("c" in names)
        if one and two and "t" not in names:
            one, two = 0.5, 3.0
        episodes = [{"score": x, "outcome": "success" if x else "shot_down"} for x in (one, two)]
        return Fitness((one + two) / 2, {"success_rate": (one > 0) / 2 + (two > 0) / 2,
                                         "episodes": episodes})


def test_trim_drops_nodes_greedily_while_every_episode_holds():
    scorer = LeafScore()
    tree = bt.parse("fallback(sequence(a, b), inverter(d), c, e, t)")
    trimmed, fit, tried = scorer.trimmed(tree, (1, 2), scorer(bt.to_text(tree), (1, 2)))
    assert bt.to_text(trimmed) == "fallback(a, c, t)" and fit.value == 1.0
    assert tried > 3  # the smaller trees without a, c or t were scored and refused


def test_trim_never_trades_one_episode_for_another():
    scorer = LeafScore()
    assert scorer("fallback(a, c)", (1, 2)).value > scorer("fallback(a, c, t)", (1, 2)).value
    tree = bt.parse("fallback(a, c, t)")  # dropping t: a better mean, the same success rate,
    # but a worse episode 1
    trimmed, _, _ = scorer.trimmed(tree, (1, 2), scorer(bt.to_text(tree), (1, 2)))
    assert trimmed == tree


def test_recon_evolution_is_the_same_serial_and_pooled():
    cfg = parse_config({
        "run": {"seed": 3, "population": 8, "generations": 1, "progress": False},
        "grammar": {"file": "recon", "max_depth": 20},
        "init": {"min_size": 12, "max_size": 30, "max_depth": 12},
        "evaluation": {"episodes": 1, "seed": 100},
        "fitness": {"kind": "rollout", "scenarios": ["scenario1"]},
    }, "tiny-recon")
    fit = RolloutFitness(scenarios=("scenario1",))
    serial = Evolution(cfg, fit, SerialExecutor(fit)).run()
    with PoolExecutor(fit, 2) as pool:
        pooled = Evolution(cfg, fit, pool).run()
    strip = [{k: v for k, v in h.items() if k != "wall_time"} for h in serial.history]
    assert strip == [{k: v for k, v in h.items() if k != "wall_time"} for h in pooled.history]
    assert [i.fitness for i in serial.population] == [i.fitness for i in pooled.population]


def test_a_family_plays_variant_k_with_seed_k_and_keeps_a_bounded_pool():
    fit = RolloutFitness(scenarios=("scenario1~*", "scenario2~*"))
    assert fit.cases((3, 4)) == [("scenario1~3", 3), ("scenario1~4", 4), ("scenario2~3", 3),
                                 ("scenario2~4", 4)]
    mixed = RolloutFitness(scenarios=("scenario1", "scenario1~*"))
    assert mixed.cases((3,)) == [("scenario1", 3), ("scenario1~3", 3)]
    result = fit(GOOD, (5,))
    assert [e["scenario"] for e in result.extra["episodes"]] == ["scenario1~5", "scenario2~5"]
    plain = RolloutFitness(scenarios=("scenario1", "scenario2"))
    assert plain.cases((5,)) == [("scenario1", 5), ("scenario2", 5)]
    assert [e["score"] for e in result.extra["episodes"]] != [
        e["score"] for e in plain(GOOD, (5,)).extra["episodes"]]
    for k in range(40):
        fit.env(f"scenario1~{k}")
    assert len(fit._envs) <= VARIANT_POOL + 3
    fit.close()
    plain.close()


def test_a_variant_run_picks_its_tree_on_validation_variants(tmp_path):
    cfg = parse_config({
        "run": {"seed": 3, "population": 6, "generations": 1, "progress": False,
                "out": str(tmp_path / "run")},
        "grammar": {"file": "recon"},
        "init": {"min_size": 12, "max_size": 30},
        "evaluation": {"episodes": 1, "seed": 10, "rotate_seeds": True,
                       "validation_episodes": 2, "validation_top": 2},
        "fitness": {"kind": "rollout", "scenarios": ["scenario1~*"]},
    }, "variants.toml")
    result = run_evolution(cfg)
    summary = result.summary
    assert summary["selected_on"] == "validation seeds 900-901"
    picked = summary["validation"][0]
    assert picked["phenotype"] == summary["best_phenotype"]
    assert picked["fitness"] == summary["best_fitness"] == max(
        v["fitness"] for v in summary["validation"])
    scenarios = {e["scenario"] for e in result.best.fitness.extra["episodes"]}
    assert scenarios == {"scenario1~900", "scenario1~901"}
    assert "pruned" in summary["tree"]


def test_validation_flight_model_builds_the_same_fitness_on_that_model():
    from ge.config import ConfigError
    from ge.plugins import build_fitness
    from ge.run import build_validation_fitness

    data = {"grammar": {"file": "recon"}, "fitness": {
        "kind": "rollout", "scenarios": ["scenario2~*"], "validation_flight_model": "jsbsim"},
            "evaluation": {"episodes": 1, "validation_episodes": 3}}
    cfg = parse_config(data, "v.toml")
    validation = build_validation_fitness(cfg, build_fitness(cfg))
    assert (validation.flight_model, validation.scenarios) == ("jsbsim", ("scenario2~*",))
    data["fitness"]["validation_flight_model"] = ""
    cfg = parse_config(data, "v.toml")
    assert build_validation_fitness(cfg, build_fitness(cfg)) is None
    with pytest.raises(ConfigError, match="unknown key 'validation_flight_model'"):
        parse_config({"grammar": {"file": "santafe"}, "fitness": {"kind": "santafe"},
                      "evaluation": {"validation_flight_model": "jsbsim"}}, "ant.toml")


def test_validation_scenarios_are_flown_by_the_pick_and_checked_like_the_training_ones():
    from ge.config import ConfigError
    from ge.plugins import build_fitness
    from ge.run import build_validation_fitness

    def cfg(**fitness):
        return parse_config({"grammar": {"file": "recon"}, "fitness": {
            "kind": "rollout", "scenarios": ["gen:default~*"], **fitness},
            "evaluation": {"episodes": 1, "validation_episodes": 3,
                           "validation_seed": 1_000_000}}, "v.toml")

    wide = cfg(validation_scenarios=["gen:default~*", "gen:hard~*"])
    validation = build_validation_fitness(wide, build_fitness(wide))
    assert validation.scenarios == ("gen:default~*", "gen:hard~*")
    assert validation.flight_model == "kinematic"
    assert validation.validation_note == " (gen:default~*, gen:hard~*)"
    assert [s for s, _ in validation.cases((1_000_000,))] == [
        "gen:default~1000000", "gen:hard~1000000"]
    with pytest.raises(ConfigError, match=r"v.toml: \[fitness\] validation_scenarios: .*nowhere"):
        cfg(validation_scenarios=["gen:nowhere~*"])
    with pytest.raises(ConfigError, match="not both"):
        cfg(validation_scenarios=["scenario1~*"])
    with pytest.raises(ConfigError, match="validation_scenarios must be empty without"):
        parse_config({"grammar": {"file": "recon"}, "fitness": {
            "kind": "rollout", "scenarios": ["scenario1"], "validation_scenarios": ["scenario2"]},
            "evaluation": {"episodes": 1}}, "v.toml")


def test_stratified_training_draws_hold_each_ground_template_and_the_pick_flies_plain_ones():
    from ge.config import ConfigError
    from ge.plugins import build_fitness
    from ge.run import build_validation_fitness
    from recon_env.generator import Strata, load_distribution, template_of

    def cfg(fitness=None, **evaluation):
        return parse_config({"grammar": {"file": "recon"}, "fitness": {
            "kind": "rollout", "scenarios": ["gen:default~*"], "stratify": "ground",
            **(fitness or {})}, "evaluation": {"episodes": 10, "validation_episodes": 3,
                                               "validation_seed": 1_000_000, **evaluation}},
            "s.toml")

    good = cfg()
    fitness = build_fitness(good)
    strata = Strata(load_distribution("default"))
    cases = fitness.cases(tuple(range(30, 40)))
    assert cases == [(f"gen:default~{strata.draw(k)}", k) for k in range(30, 40)]
    fit = fitness("reactive_fallback(orbit_target, search_area)", tuple(range(30, 40)))
    assert [e["scenario"] for e in fit.extra["episodes"]] == [c for c, _ in cases]
    assert {template_of(e["kind"]) for e in fit.extra["episodes"]} == set(strata.names)
    validation = build_validation_fitness(good, fitness)  # plain draws, even with no
    # validation_scenarios of its own
    assert validation.stratify == "" and validation.scenarios == ("gen:default~*",)
    assert validation.cases((1_000_000,)) == [("gen:default~1000000", 1_000_000)]
    assert fitness.refined().cases((31,)) == fitness.cases((31,))  # refining stays stratified
    with pytest.raises(ConfigError, match=r"s.toml: \[fitness\] stratify must be .*ground"):
        cfg({"stratify": "sea"})
    with pytest.raises(ConfigError, match=r"\[fitness\] stratify must be empty unless"):
        cfg({"scenarios": ["scenario1~*"]})
    with pytest.raises(ConfigError, match=r"\[fitness\] stratify must be empty without"):
        cfg(validation_episodes=0)
    with pytest.raises(ConfigError, match=r"stratify must be such that the stratified draws"):
        cfg(seed=999_000)  # a rare template's draws run past the training range
