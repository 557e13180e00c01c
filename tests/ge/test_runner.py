"""The compiled episode runner flies exactly the gym loop's episodes (ge.fitnesses.runner).

Every shipped tree on every built-in scenario and on generated ones, random grammar trees,
step limits and node tick counts: the runner's bt.Episode equals bt.play's field by field
(return, steps, terminated, truncated, and the final info with the mission record)."""

from __future__ import annotations

import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bt
import recon_env  # noqa: F401 (registers Recon-v0)
from baselines import list_trees, load_tree
from ge.fitnesses import runner
from ge.fitnesses.recon import RolloutFitness
from ge.grammar import load_grammar
from ge.initialisation import Initialiser, InitSpec
from ge.mapper import Mapper

pytestmark = pytest.mark.skipif(
    runner.unavailable(gym.make("Recon-v0")) is not None,
    reason="the compiled core is not built")

BUILT_IN = ("scenario1", "scenario2", "scenario3", "scenario4")
GENERATED = ("gen:easy~1", "gen:default~2", "gen:default~5", "gen:hard~3", "gen:hard~8",
             "gen:hard~13")


def both(scenario: str, tree: bt.Node, seeds, **make) -> tuple[list, list]:
    """(gym loop's episodes, runner's episodes) of ``tree`` on ``seeds``, one env each."""
    ref_env = gym.make("Recon-v0", scenario=scenario, **make)
    run_env = gym.make("Recon-v0", scenario=scenario, **make)
    fast = runner.EpisodeRunner(run_env)
    return ([bt.play(ref_env, tree, s) for s in seeds], [fast.play(tree, s) for s in seeds])


@pytest.mark.parametrize("scenario", BUILT_IN + GENERATED)
def test_every_shipped_tree_flies_the_same_episodes(scenario):
    outcomes = set()
    for name in list_trees():
        tree = bt.parse(load_tree(name))
        reference, fast = both(scenario, tree, range(3))
        assert fast == reference, name
        outcomes |= {e.info["mission"]["outcome"] for e in fast}
    assert outcomes  # the comparison saw whole missions


def grammar_trees(n: int, seed: int) -> list[bt.Node]:
    """PTC2 trees of the recon grammar, as GE's first generation draws them."""
    mapper = Mapper(load_grammar("recon"), max_depth=20)
    init = Initialiser(mapper, 10**5, InitSpec(min_size=8, max_size=60, max_depth=14))
    rng = np.random.default_rng(seed)
    return [bt.parse(mapper(g).phenotype) for g in init.population(n, rng)]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**6), st.sampled_from(("scenario3", "gen:hard~3", "gen:default~9")))
def test_random_grammar_trees_fly_the_same_episodes(seed, scenario):
    (tree,) = grammar_trees(1, seed)
    reference, fast = both(scenario, tree, [seed % 1000])
    assert fast == reference


def test_step_limits_truncate_as_the_gym_loop_does():
    tree = bt.parse(load_tree("baseline"))
    for limit in (1, 37, 400):
        ref_env = gym.make("Recon-v0", scenario="scenario3", max_episode_steps=limit)
        run_env = gym.make("Recon-v0", scenario="scenario3", max_episode_steps=limit)
        assert runner.EpisodeRunner(run_env).play(tree, 2) == bt.play(ref_env, tree, 2)
        env = gym.make("Recon-v0", scenario="scenario3")
        reference = bt.play(env, tree, 2, max_steps=limit)
        fast = runner.EpisodeRunner(env).play(tree, 2, max_steps=limit)
        assert fast == reference and fast.truncated and fast.steps == limit


def test_node_tick_counts_equal_the_engine_trace():
    tree = bt.parse(load_tree("classify_first"))
    env = gym.make("Recon-v0", scenario="scenario2")
    slow, fast = bt.Trace(tree, record=False), bt.Trace(tree, record=False)
    for seed in range(4):
        bt.play(env, tree, seed, trace=slow)
        runner.EpisodeRunner(env).play(tree, seed, trace=fast)
    assert fast.counts == slow.counts and sum(fast.counts) > 1000


@pytest.mark.parametrize("make, reason", [
    ({"render_mode": "rgb_array"}, "render_mode"),
    ({"action_mode": "setpoint"}, "action_mode"),
])
def test_envs_it_cannot_fly_say_why(make, reason):
    env = gym.make("Recon-v0", **make)
    assert reason in runner.unavailable(env)
    with pytest.raises(ValueError, match=reason):
        runner.EpisodeRunner(env)


def test_a_tree_over_another_vocabulary_is_refused():
    env = gym.make("Recon-v0")
    other = bt.ScriptedVocabulary(["c"], {"a": ("manoeuvre", False)})
    with pytest.raises(bt.NotFlatError):
        bt.compile_program(bt.parse("fallback(c, a)"), other)
    with pytest.raises(bt.BindError):
        runner.EpisodeRunner(env).play(bt.parse("fallback(c, a)"), 0)


def test_the_rollout_fitness_and_its_description_are_the_same_on_both_loops():
    phenotype = load_tree("classify_first")
    fits, described = [], []
    for loop in ("auto", "gym"):
        fitness = RolloutFitness(scenarios=("scenario3", "scenario2~*"), episode_loop=loop)
        assert (fitness.runner("scenario3") is None) == (loop == "gym")
        fits.append(fitness(phenotype, (0, 1, 2)))
        described.append(fitness.describe(phenotype, (0, 1)))
    assert fits[0] == fits[1] and fits[0].extra["episodes"]
    assert described[0] == described[1] and "trimmed" in described[0]


def test_without_the_compiled_world_the_fitness_flies_the_gym_loop():
    code = ("import gymnasium as gym, recon_env\n"
            "from ge.fitnesses import runner\n"
            "from ge.fitnesses.recon import RolloutFitness\n"
            "print(runner.unavailable(gym.make('Recon-v0')))\n"
            "f = RolloutFitness(scenarios=('scenario1',))\n"
            "print(f.runner('scenario1'), f('goto_search_area', (0,)).value)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "RECON_PURE_PYTHON": "1"},
                          check=True, timeout=300)
    reason, fitness = done.stdout.splitlines()
    assert "recon_env.world does not run compiled" in reason
    assert fitness.startswith("None ")
