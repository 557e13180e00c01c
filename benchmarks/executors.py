"""Executors side by side: evaluations per second of serial, process pool and Ray on one
generation of recon rollouts (run by hand: ``python benchmarks/executors.py``).

The generation is the first one of ``ge/configs/quickstart.toml`` (PTC2 trees of the recon
grammar, scenario1, kinematic flight model), de-duplicated, each tree flown on ``--episodes``
seeds. All three executors are started and warmed (every worker/actor has built its env) before
timing; then ``--rounds`` rounds each time the three in turn on the same tasks, and the median
per executor is reported with the ratios (targets: pool >= 1.7x serial, Ray >= 0.85x pool).
The fitnesses of the three must agree exactly; the script stops if they do not.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ge.config import load_config
from ge.evaluation import Executor, SerialExecutor, Task
from ge.executors.pool import PoolExecutor
from ge.executors.ray_executor import RayExecutor
from ge.fitnesses.recon import RolloutFitness
from ge.grammar import load_grammar
from ge.initialisation import Initialiser
from ge.mapper import Mapper


def generation(population: int, episodes: int) -> list[Task]:
    """The distinct phenotypes of the quick start's generation 0, with their seeds."""
    cfg = load_config("quickstart")
    g = cfg.grammar
    mapper = Mapper(load_grammar(g.file), g.wraps, g.max_depth, g.consume_single)
    genomes = Initialiser(mapper, g.codon_size, cfg.init).population(
        population, np.random.default_rng(cfg.run.seed))
    texts = dict.fromkeys(p for p in (mapper(x).phenotype for x in genomes) if p is not None)
    seeds = tuple(range(cfg.evaluation.seed, cfg.evaluation.seed + episodes))
    return [(t, seeds) for t in texts]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=60)
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    tasks = generation(args.population, args.episodes)
    fitness = RolloutFitness(scenarios=("scenario1",))
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    executors: dict[str, Executor] = {
        "serial": SerialExecutor(fitness),
        "pool (2 workers)": PoolExecutor(fitness, 2),
        "ray (2 CPUs)": RayExecutor(fitness, workers=2),
    }
    try:
        reference = None
        for name, executor in executors.items():  # warm up: envs built, Ray actors placed
            values = [f.value for f in executor.map(tasks)]
            reference = reference or values
            if values != reference:
                raise SystemExit(f"{name} disagrees with serial: the executors are not equal")
        times: dict[str, list[float]] = {name: [] for name in executors}
        for _ in range(args.rounds):
            for name, executor in executors.items():
                t0 = time.perf_counter()
                executor.map(tasks)
                times[name].append(time.perf_counter() - t0)
    finally:
        for executor in executors.values():
            executor.close()
        ray.shutdown()
    rate = {name: len(tasks) / statistics.median(t) for name, t in times.items()}
    print(f"one generation: {len(tasks)} distinct recon trees x {args.episodes} episodes "
          f"(scenario1, kinematic), median of {args.rounds} rounds, same fitnesses on all three")
    for name, r in rate.items():
        spread = ", ".join(f"{len(tasks) / t:.1f}" for t in times[name])
        print(f"  {name:17} {r:7.1f} evaluations/s   (rounds: {spread})")
    serial, pool, on_ray = rate.values()
    print(f"pool / serial = {pool / serial:.2f}x (target >= 1.7)   "
          f"ray / pool = {on_ray / pool:.2f}x (target >= 0.85)")


if __name__ == "__main__":
    main()
