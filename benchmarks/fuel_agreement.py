"""Does a tree burn the same fuel on both flight models? The kinematic model's calibration
checked where it matters: whole episodes, not single legs.

    python benchmarks/fuel_agreement.py [--tree baseline] [--scenario scenario1]
                                        [--variants 20] [--seeds 2] [--episodes]

Flies the tree (a shipped name, a ``.bt`` file or a ge run folder) on held-out variants of the
scenario (seeds from 1000) with episode seeds 0..N-1, once on the kinematic model and once on
JSBSim, in two processes side by side. Trajectories diverge (a target found a few seconds
later sends the aircraft elsewhere), so the figure compared is fuel per kilometre flown, per
episode: JSBSim's over the kinematic model's. Prints its median and range, and the outcome
counts on each model. About 25 s for the defaults on 2 cores.
"""

from __future__ import annotations

import argparse
import statistics
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

from baselines.compare import load_entry, play
from recon_env.scenario import load_scenario

Episode = tuple[str, float, float]  # outcome, fuel used (kg), distance flown (km)


def fly(tree: str, model: str, cases: list[tuple[str, int]]) -> list[Episode]:
    """Every case's outcome, fuel used and distance flown on one flight model."""
    entry = load_entry(tree)
    out = []
    for scenario, seed in cases:
        mission = play(entry, load_scenario(scenario), model, seed)
        out.append((mission.outcome, mission.fuel_used_kg, mission.distance_flown_m / 1000.0))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", default="baseline")
    ap.add_argument("--scenario", default="scenario1")
    ap.add_argument("--variants", type=int, default=20)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--episodes", action="store_true", help="print every episode")
    args = ap.parse_args()
    cases = [(f"{args.scenario}~{1000 + v}", s)
             for v in range(args.variants) for s in range(args.seeds)]
    with ProcessPoolExecutor(2) as pool:
        kin, jsb = pool.map(fly, [args.tree] * 2, ["kinematic", "jsbsim"], [cases] * 2)
    ratios = []
    for (scenario, seed), k, j in zip(cases, kin, jsb, strict=True):
        ratio = (j[1] / j[2]) / (k[1] / k[2])
        ratios.append(ratio)
        if args.episodes:
            print(f"{scenario} seed {seed}: kinematic {k[0]} {k[1]:.0f} kg {k[2]:.0f} km, "
                  f"JSBSim {j[0]} {j[1]:.0f} kg {j[2]:.0f} km, per-km ratio {ratio:.3f}")
    print(f"{args.tree} on {len(cases)} held-out episodes of {args.scenario}: fuel per km, "
          f"JSBSim / kinematic: median {statistics.median(ratios):.3f}, "
          f"range {min(ratios):.3f}-{max(ratios):.3f}")
    for name, episodes in (("kinematic", kin), ("JSBSim", jsb)):
        print(f"  outcomes {name}: {dict(Counter(e[0] for e in episodes))}")


if __name__ == "__main__":
    main()
