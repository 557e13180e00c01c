"""GE speed, measured side by side in one run (run by hand: ``python benchmarks/ge_speed.py``).

1. Mapping throughput (genomes/s) of ge.mapper on the recon grammars, against a
   straightforward recursive mapper on the same genomes, and against PonyGE2's figures
   measured on this machine class (about 45,000/s on a small BT grammar, 4,000/s on deep ones).
2. The engine's own overhead per generation at population 500 with a free fitness
   (a CRC of the phenotype), against PonyGE2's 75-100 ms.
3. Speed-up of evaluating one generation of recon rollouts on 2 workers vs 1.
4. Wall time of one GE generation of recon rollouts (100 PTC2 trees x 30 episodes on scenario3,
   2 workers) by the gym loop (``[fitness] episode_loop = "gym"``, the reference path) and by
   the compiled episode runner (the default), with the same fitnesses asserted.
"""

from __future__ import annotations

import argparse
import statistics
import time
import zlib

import numpy as np

from ge.config import parse_config
from ge.engine import Evolution
from ge.evaluation import SerialExecutor
from ge.executors.pool import PoolExecutor
from ge.grammar import Grammar, load_grammar
from ge.initialisation import Initialiser, InitSpec
from ge.mapper import Mapper

PONYGE2_SMALL, PONYGE2_DEEP, PONYGE2_OVERHEAD_MS = 45_000, 4_000, (75, 100)


class _Invalid(Exception):
    pass


def recursive_map(grammar: Grammar, genome: list[int], max_depth: int) -> str | None:
    """The textbook recursive mapper (no wraps), as a reference for speed."""
    pos = 0

    def expand(rule: int, depth: int) -> str:
        nonlocal pos
        if depth > max_depth:
            raise _Invalid
        r = grammar.rule_list[rule]
        choice = 0
        if r.arity > 1:
            if pos >= len(genome):
                raise _Invalid
            choice = genome[pos] % r.arity
            pos += 1
        return "".join(s.text if s.terminal else expand(grammar.rules[s.text].index, depth + 1)
                       for s in r.productions[choice].symbols)

    try:
        return expand(grammar.start.index, 1)
    except _Invalid:
        return None


def genomes(grammar: Grammar, n: int, spec: InitSpec, seed: int = 0) -> list[list[int]]:
    mapper = Mapper(grammar, max_depth=90)
    return Initialiser(mapper, 100_000, spec).population(n, np.random.default_rng(seed))


def rate(fn, items, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for g in items:
            fn(g)
        best = min(best, time.perf_counter() - t0)
    return len(items) / best


def mapping() -> None:
    cases = [
        ("recon, small (PTC2 10-40)", "recon", InitSpec(min_size=10, max_size=40, max_depth=12),
         PONYGE2_SMALL),
        ("recon_free, deep (PTC2 150-300)", "recon_free",
         InitSpec(min_size=150, max_size=300, max_depth=40), PONYGE2_DEEP),
    ]
    print("1. mapping throughput (genomes/s, best of 3)")
    for label, name, spec, ponyge in cases:
        grammar = load_grammar(name)
        pop = genomes(grammar, 2000, spec)
        mapper = Mapper(grammar, max_depth=90)
        assert all(mapper(g).phenotype == recursive_map(grammar, g, 90) for g in pop[:200])
        ours = rate(mapper, pop)
        ref = rate(lambda g, gr=grammar: recursive_map(gr, g, 90), pop)
        nodes = statistics.fmean(mapper.derive(g)[0].size() for g in pop)
        print(f"   {label:34s} {nodes:6.1f} expansions/genome: ours {ours:9,.0f}/s, recursive "
              f"{ref:9,.0f}/s ({ours / ref:.1f}x), vs PonyGE2 {ponyge:,}/s: {ours / ponyge:.1f}x")


def overhead(generations: int) -> None:
    cfg = parse_config({
        "run": {"seed": 1, "population": 500, "generations": generations, "progress": False},
        "grammar": {"file": "recon", "max_depth": 20},
        "init": {"min_size": 10, "max_size": 40, "max_depth": 12},
        "selection": {"elitism": 5},
        "variation": {"mutation_prob": 0.05},
        "fitness": {"kind": "santafe"},  # required by the schema; the free fitness below flies
    }, "overhead")

    def free(phenotype: str, seeds: tuple[int, ...]) -> float:
        return float(zlib.crc32(phenotype.encode()) % 1000)

    evolution = Evolution(cfg, free)
    evolution.start()
    times = []
    for _ in range(generations):
        t0 = time.perf_counter()
        evolution.step()
        times.append(time.perf_counter() - t0)
    ms = 1000 * statistics.median(times)
    lo, hi = PONYGE2_OVERHEAD_MS
    print(f"2. engine overhead, population 500, free fitness: median {ms:.1f} ms/generation over "
          f"{generations} (PonyGE2 {lo}-{hi} ms: {lo / ms:.1f}-{hi / ms:.1f}x less)")


def speedup(population: int, episodes: int, repeats: int) -> None:
    from ge.fitnesses.recon import RolloutFitness

    grammar = load_grammar("recon")
    mapper = Mapper(grammar, max_depth=20)
    pop = genomes(grammar, population, InitSpec(min_size=10, max_size=40, max_depth=12), seed=3)
    seeds = tuple(range(100, 100 + episodes))
    tasks = [(mapper(g).phenotype, seeds) for g in pop]
    fitness = RolloutFitness(scenarios=("scenario1",))
    serial = SerialExecutor(fitness)
    serial.map(tasks[:1])  # build the warm env
    t1 = t2 = float("inf")
    with PoolExecutor(fitness, 2) as pool:
        pool.map(tasks[:4])  # start both workers and their envs
        for _ in range(repeats):  # alternate, keep the best of each (the machine is shared)
            t0 = time.perf_counter()
            one = serial.map(tasks)
            t1 = min(t1, time.perf_counter() - t0)
            t0 = time.perf_counter()
            two = pool.map(tasks)
            t2 = min(t2, time.perf_counter() - t0)
    assert [f.value for f in one] == [f.value for f in two]
    print(f"3. one generation of recon rollouts ({population} trees x {episodes} episodes, "
          f"scenario1, kinematic): 1 worker {t1:.2f} s, 2 workers {t2:.2f} s, "
          f"speed-up {t1 / t2:.2f}x (best of {repeats}, same fitnesses)")


def generation(population: int, episodes: int) -> None:
    from ge.fitnesses.recon import RolloutFitness

    grammar = load_grammar("recon")
    mapper = Mapper(grammar, max_depth=20)
    pop = genomes(grammar, population, InitSpec(min_size=10, max_size=40, max_depth=12), seed=4)
    seeds = tuple(range(100, 100 + episodes))
    tasks = [(mapper(g).phenotype, seeds) for g in pop]
    wall, values = {}, {}
    for loop in ("gym", "auto"):
        with PoolExecutor(RolloutFitness(scenarios=("scenario3",), episode_loop=loop), 2) as pool:
            pool.map(tasks[:4])  # start both workers and their envs
            t0 = time.perf_counter()
            values[loop] = [f.value for f in pool.map(tasks)]
            wall[loop] = time.perf_counter() - t0
    assert values["gym"] == values["auto"], "the runner's fitnesses differ from the gym loop's"
    print(f"4. one generation ({population} trees x {episodes} episodes, scenario3, kinematic, "
          f"2 workers): gym loop {wall['gym']:.1f} s, compiled runner {wall['auto']:.1f} s, "
          f"{wall['gym'] / wall['auto']:.1f}x faster (same fitnesses)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--population", type=int, default=40, help="rollout speed-up population")
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--skip-rollouts", action="store_true")
    parser.add_argument("--generation", type=int, nargs=2, default=(100, 30),
                        metavar=("TREES", "EPISODES"), help="section 4's generation (0 0: skip)")
    args = parser.parse_args()
    mapping()
    overhead(args.generations)
    if not args.skip_rollouts:
        speedup(args.population, args.episodes, args.repeats)
        if all(args.generation):
            generation(*args.generation)


if __name__ == "__main__":
    main()
