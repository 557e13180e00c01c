"""Speed of the kinematic Recon-v0: simulated seconds per wall second and per-step cost.

    python benchmarks/env_speed.py [--episodes N] [--scenario scenario3] [--parts]

Runs a random policy at the default decision rate, and, side by side in the same run, the bare
World (no Gymnasium observation building) so the cost of the env layer is visible as a ratio.
Target (issue 2): at least 2,000 simulated seconds per wall second on scenario3.
``--parts`` adds a breakdown of one env step: the median cost per call of ``World.step`` and the
observation, timed by wrappers in a third run, and of the kinematic model's ``fly`` called on
its own (medians, so that other load on a shared machine disturbs them little).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import gymnasium as gym
import numpy as np

import recon_env
import recon_env.env
from recon_env.flight.kinematic import KinematicFlightModel
from recon_env.world import World


def random_actions(n: int = 4096) -> list[tuple[int, int, int]]:
    """The same random behaviour sequence for both loops."""
    rng = np.random.default_rng(0)
    return [tuple(int(x) for x in rng.integers([10, 2, 2])) for _ in range(n)]


def run_env(scenario: str, episodes: int) -> tuple[float, int, float]:
    env = gym.make("Recon-v0", scenario=scenario).unwrapped
    actions = [np.array(a) for a in random_actions()]
    sim, steps = 0.0, 0
    start = time.perf_counter()
    for ep in range(episodes):
        env.reset(seed=ep)
        while True:
            _, _, term, trunc, info = env.step(actions[steps % 4096])
            steps += 1
            if term or trunc:
                sim += info["sim_time"]
                break
    return sim, steps, time.perf_counter() - start


def run_world(scenario: str, episodes: int) -> tuple[float, int, float]:
    world = World(recon_env.load_scenario(scenario))
    actions = [[(*a, None)] for a in random_actions()]
    sim, steps = 0.0, 0
    start = time.perf_counter()
    for ep in range(episodes):
        world.reset(np.random.default_rng(ep))
        while world.outcome is None:
            world.step(actions[steps % 4096])
            steps += 1
        sim += world.time
    return sim, steps, time.perf_counter() - start


def _timed(f: Callable, samples: list[int]) -> Callable:
    def wrapper(*args, **kwargs):
        t = time.perf_counter_ns()
        result = f(*args, **kwargs)
        samples.append(time.perf_counter_ns() - t)
        return result
    return wrapper


def parts(scenario: str, episodes: int) -> dict[str, float]:
    """Median us per call of env.step and its parts (wrappers cost ~0.1 us each)."""
    samples: dict[str, list[int]] = {k: [] for k in ("step", "world", "observe")}

    class TimedWorld(World):  # World may be an extension type, whose methods cannot be patched
        step = _timed(World.step, samples["world"])

    originals = (recon_env.env.ReconEnv.step, recon_env.env.World, recon_env.env.observe)
    recon_env.env.ReconEnv.step = _timed(originals[0], samples["step"])
    recon_env.env.World = TimedWorld
    recon_env.env.observe = _timed(originals[2], samples["observe"])
    try:
        run_env(scenario, episodes)
    finally:
        recon_env.env.ReconEnv.step, recon_env.env.World, recon_env.env.observe = originals
    out = {k: statistics.median(v) / 1e3 for k, v in samples.items()}
    # the world flies the kinematic model through its C method fly(), called here directly
    model, rng, times = KinematicFlightModel(), np.random.default_rng(0), []
    for heading, altitude, speed in rng.uniform((-3.0, 500.0, 150.0), (3.0, 9000.0, 350.0),
                                                (2000, 3)):
        t = time.perf_counter_ns()
        model.fly(heading, altitude, speed, 1.0)
        times.append(time.perf_counter_ns() - t)
    out["fly"] = statistics.median(times) / 1e3
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--scenario", default="scenario3")
    ap.add_argument("--parts", action="store_true", help="add a per-part breakdown of a step")
    args = ap.parse_args()
    results = {"Recon-v0 (env)": run_env(args.scenario, args.episodes),
               "World only": run_world(args.scenario, args.episodes)}
    print(f"{args.scenario}, random behaviour policy, decision rate 1 Hz, kinematic model, "
          f"{args.episodes} episodes")
    for name, (sim, steps, wall) in results.items():
        print(f"  {name:15s} {sim / wall:10,.0f} sim s per wall s   "
              f"{wall / steps * 1e6:7.1f} us per step   ({steps} steps)")
    (s1, n1, w1), (s2, n2, w2) = results.values()
    print(f"  env / world speed ratio: {(s1 / w1) / (s2 / w2):.2f}   (target: env >= 2,000 "
          f"sim s per wall s: {'met' if s1 / w1 >= 2000 else 'NOT met'})")
    if args.parts:
        p = parts(args.scenario, args.episodes)
        print(f"  one env step, median us per call: env.step {p['step']:.1f} = World.step "
              f"{p['world']:.1f} (of which the flight model's fly, alone, about {p['fly']:.1f}) "
              f"+ observation {p['observe']:.1f} + env layer "
              f"{p['step'] - p['world'] - p['observe']:.1f}")


if __name__ == "__main__":
    main()
