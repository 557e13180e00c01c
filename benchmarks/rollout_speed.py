"""Episodes per second of the compiled episode runner against the gym loop, side by side.

    python benchmarks/rollout_speed.py [--seeds 5] [--generated 20] [--random-trees 20]
                                       [--jsbsim-seeds 1]

Both sides fly the same trees (baseline, classify_first, evolved_experiment3 and random PTC2
trees of the recon grammar) on the same seeds in one process, with no episode cache:

* reference: ``gymnasium.make("Recon-v0", ...)`` and ``bt.play`` (``bt.BTPolicy`` on the
  observation, every Gymnasium wrapper), the path every other flight takes;
* runner: :class:`ge.fitnesses.runner.EpisodeRunner` on an env from the same ``make``.

On scenario1, scenario3 and ``--generated`` draws of the default preset (building each
generated env counts on both sides) it prints ``speed-up scenario1 X``, ``speed-up scenario3
Y``, ``speed-up generated Z`` (target: each at least 10) and asserts that every episode record
is identical. Then the runner's simulated seconds per wall second on scenario3 with the
baseline tree, divided by the JSBSim env's with the same tree (target: at least 400).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence

import gymnasium as gym
import numpy as np

import bt
import recon_env  # noqa: F401 (registers Recon-v0)
from baselines import load_tree
from ge.fitnesses.runner import EpisodeRunner, unavailable
from ge.grammar import load_grammar
from ge.initialisation import Initialiser, InitSpec
from ge.mapper import Mapper

SHIPPED = ("baseline", "classify_first", "evolved_experiment3")


def trees(n_random: int, seed: int = 0) -> list[bt.Node]:
    """The shipped trees, then ``n_random`` PTC2 trees of the recon grammar."""
    mapper = Mapper(load_grammar("recon"), max_depth=20)
    init = Initialiser(mapper, 10**5, InitSpec(min_size=8, max_size=60, max_depth=14))
    drawn = [bt.parse(mapper(g).phenotype)
             for g in init.population(n_random, np.random.default_rng(seed))]
    return [bt.parse(load_tree(name)) for name in SHIPPED] + drawn


Fly = Callable[[gym.Env, bt.Node, int], bt.Episode]


def reference(env: gym.Env, tree: bt.Node, seed: int) -> bt.Episode:
    return bt.play(env, tree, seed)


_RUNNERS: dict[int, EpisodeRunner] = {}  # one runner per env, as the fitness keeps one


def fast(env: gym.Env, tree: bt.Node, seed: int) -> bt.Episode:
    runner = _RUNNERS.get(id(env))
    if runner is None or runner.env is not env:
        runner = _RUNNERS[id(env)] = EpisodeRunner(env)
    return runner.play(tree, seed)


def flown(fly: Fly, scenarios: Sequence[str], forest: Sequence[bt.Node],
          seeds: Sequence[int]) -> tuple[float, list[bt.Episode]]:
    """Wall seconds and episodes of every tree x seed on every scenario (each env built in the
    timed part)."""
    out: list[bt.Episode] = []
    start = time.perf_counter()
    for scenario in scenarios:
        env = gym.make("Recon-v0", scenario=scenario)
        out += [fly(env, tree, seed) for tree in forest for seed in seeds]
        env.close()
    return time.perf_counter() - start, out


def sim_rate(env: gym.Env, fly: Fly, tree: bt.Node, seeds: Sequence[int]) -> float:
    """Simulated seconds per wall second of ``tree`` on ``env``."""
    start, sim = time.perf_counter(), 0.0
    for seed in seeds:
        sim += fly(env, tree, seed).info["sim_time"]
    return sim / (time.perf_counter() - start)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=5, help="episode seeds per tree (default 5)")
    ap.add_argument("--generated", type=int, default=20, help="generated scenarios (default 20)")
    ap.add_argument("--random-trees", type=int, default=20, help="random grammar trees")
    ap.add_argument("--jsbsim-seeds", type=int, default=1, help="JSBSim episodes (0: skip)")
    args = ap.parse_args()
    reason = unavailable(gym.make("Recon-v0"))
    if reason:
        raise SystemExit(f"rollout_speed: the runner is unavailable: {reason}")
    forest, seeds = trees(args.random_trees), range(args.seeds)
    groups = {"scenario1": ["scenario1"], "scenario3": ["scenario3"],
              "generated": [f"gen:default~{k}" for k in range(args.generated)]}
    print(f"{len(forest)} trees x {len(seeds)} seeds; one process per side, no episode cache")
    for group, scenarios in groups.items():
        slow_s, slow = flown(reference, scenarios, forest, seeds)
        fast_s, quick = flown(fast, scenarios, forest, seeds)
        assert quick == slow, f"{group}: the runner's episodes differ from the gym loop's"
        steps = sum(e.steps for e in slow)
        print(f"  {group:10s} {len(slow):5d} episodes, {steps:7d} steps: gym loop "
              f"{len(slow) / slow_s:7.1f} ep/s ({slow_s / steps * 1e6:5.1f} us/step), runner "
              f"{len(quick) / fast_s:8.1f} ep/s ({fast_s / steps * 1e6:5.2f} us/step)  "
              f"records identical")
        print(f"speed-up {group} {slow_s / fast_s:.1f}")
    if args.jsbsim_seeds:
        tree = bt.parse(load_tree("baseline"))
        kinematic = sim_rate(gym.make("Recon-v0", scenario="scenario3"), fast, tree, range(5))
        jsb_seeds = range(args.jsbsim_seeds)
        jsbsim = sim_rate(gym.make("Recon-v0", scenario="scenario3", flight_model="jsbsim"),
                          reference, tree, jsb_seeds)
        print(f"  scenario3, baseline: runner {kinematic:,.0f} sim s per wall s, JSBSim env "
              f"{jsbsim:,.0f}")
        print(f"runner / JSBSim sim-time rate {kinematic / jsbsim:.0f}")


if __name__ == "__main__":
    main()
