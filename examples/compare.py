"""Evolution against its generation 0 and against random search at equal budget.

    python examples/compare.py examples/cartpole/cartpole.toml --runs 5

For each run seed 1..N, three rows, each picked on the config's validation seeds and flown on
its unseen test seeds (``[fitness] test_seed``, ``test_episodes`` of the gym plugin):

- ``evolved``: the config as it is;
- ``generation 0``: the same run stopped before any variation (``run.generations = 0``; the
  same seed draws the same initial trees);
- ``random search``: as many random trees from the same initialisation as the evolution
  evaluated (``run.population = its evaluations``, ``run.generations = 0``).

Prints a markdown table (one line per run and a mean per row); runs go to ``--out``.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

from ge.config import load_config
from ge.fitnesses.gym import UNSEEN
from ge.run import run_evolution


def one(config: str, seed: int, out: Path, assignments: tuple[str, ...] = ()) -> dict[str, Any]:
    """One run of ``config`` with run seed ``seed``: its numbers and its tree."""
    cfg = load_config(config, assignments).with_overrides(seed=seed, out=str(out),
                                                          progress=False)
    start = time.perf_counter()
    summary = run_evolution(cfg, progress=False, overwrite=True).summary  # its own scratch runs
    tree = summary["tree"]
    return {"seed": seed, "evaluations": summary["evaluations"],
            "validation": summary["validation"][0]["fitness"],
            "unseen": float(tree[UNSEEN]), "tree": tree.get("trimmed", tree["pruned"]),
            "seconds": time.perf_counter() - start}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("config")
    parser.add_argument("--runs", type=int, default=1, help="run seeds 1..N")
    parser.add_argument("--out", default="runs/compare")
    args = parser.parse_args()
    out = Path(args.out) / Path(args.config).stem
    rows: dict[str, list[dict[str, Any]]] = {"evolved": [], "generation 0": [],
                                             "random search": []}
    for seed in range(1, args.runs + 1):
        evolved = one(args.config, seed, out / "evolved" / str(seed))
        rows["evolved"].append(evolved)
        rows["generation 0"].append(one(args.config, seed, out / "gen0" / str(seed),
                                        ("run.generations=0",)))
        rows["random search"].append(one(
            args.config, seed, out / "random" / str(seed),
            ("run.generations=0", f"run.population={evolved['evaluations']}")))
    print("| row | seed | evaluations | validation | unseen | s | tree |")
    print("|---|---|---|---|---|---|---|")
    for name, runs in rows.items():
        for r in runs:
            print(f"| {name} | {r['seed']} | {r['evaluations']} | {r['validation']:.1f} | "
                  f"{r['unseen']:.1f} | {r['seconds']:.0f} | "
                  f"`{r['tree']}` |")
    print()
    print("| row | runs | mean evaluations | mean unseen return | min | max |")
    print("|---|---|---|---|---|---|")
    for name, runs in rows.items():
        unseen = [r["unseen"] for r in runs]
        print(f"| {name} | {len(runs)} | {statistics.fmean(r['evaluations'] for r in runs):.0f} "
              f"| {statistics.fmean(unseen):.1f} | {min(unseen):.1f} | {max(unseen):.1f} |")


if __name__ == "__main__":
    main()
