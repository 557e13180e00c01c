"""The trim in one process against the trim spread over a 2-worker pool, side by side (run by
hand: ``python benchmarks/trim_spread.py``).

The tree is the chosen baseline (24 nodes), described (simplified, pruned, trimmed) on
``--episodes`` variants of scenario1 from seed 900, the way a run with that many validation
episodes describes its pick. Both ways must give the same description; the script stops if
they do not. Target: the pool at least 1.6x faster than one process on 2 cores.
"""

from __future__ import annotations

import argparse
import time

import bt
from baselines.compare import load_entry
from ge.executors.pool import PoolExecutor
from ge.fitnesses.recon import RolloutFitness


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    args = parser.parse_args()
    tree = bt.to_text(bt.parse(load_entry("baseline").text))
    seeds = tuple(range(900, 900 + args.episodes))
    fitness = RolloutFitness(scenarios=("scenario1~*",))
    with PoolExecutor(fitness, 2) as pool:
        pool.map([(tree, seeds[:2])] * 2)  # warm: both workers have built an env
        t0 = time.perf_counter()
        serial = fitness.describe(tree, seeds)
        t1 = time.perf_counter()
        spread = fitness.describe(tree, seeds, pool)
        t2 = time.perf_counter()
    fitness.close()
    if spread != serial:
        raise SystemExit("the spread trim disagrees with the serial one")
    print(f"baseline tree trimmed on {args.episodes} scenario1 variants: "
          f"{serial['trim_evaluations']} trees scored, "
          f"{bt.complexity(bt.parse(serial['trimmed']))} nodes left, same result both ways")
    print(f"  one process         {t1 - t0:7.1f} s")
    print(f"  pool (2 workers)    {t2 - t1:7.1f} s   ({(t1 - t0) / (t2 - t1):.2f}x)")


if __name__ == "__main__":
    main()
