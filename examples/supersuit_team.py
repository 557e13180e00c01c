"""SuperSuit on the team env: flat observations, black death, and a Gymnasium vector env with
one row per blue aircraft (for a shared policy), as docs/parallel.md describes.

    pip install supersuit   # not a dependency of recon-bt; tested with SuperSuit 3.11.0
    python examples/supersuit_team.py [copies] [seed]

Flies one episode of random actions through the vector env (``copies`` copies of the team of
two on scenario4, in this process) and one through the team env with policy-flown fighters.
"""

from __future__ import annotations

import dataclasses
import sys

import gymnasium
import numpy as np
import supersuit as ss

import recon_env
from recon_env import Scenario, load_scenario


def blue_team(scenario: str = "scenario4") -> Scenario:
    """The scenario with its fighters on patrol rather than flown by policies: every agent is a
    blue aircraft, so all share one observation space and one action space."""
    sc = load_scenario(scenario)
    fighters = tuple(dataclasses.replace(a, controllable=False) for a in sc.air_threats)
    return dataclasses.replace(sc, air_threats=fighters)


def flat_box(space: gymnasium.spaces.Space) -> gymnasium.spaces.Box:
    """``space`` flattened (one-hot for Discrete) as a float32 Box: the bounds are 0/1 or
    float32 already, so nothing is rounded."""
    flat = gymnasium.spaces.flatten_space(space)
    return gymnasium.spaces.Box(flat.low.astype(np.float32), flat.high.astype(np.float32),
                                dtype=np.float32)


def flatten_observations(env):
    """Dict observations as one float32 vector per agent (``supersuit.flatten_v0`` only reshapes
    Box observations; black death and padding need Box ones)."""
    return ss.observation_lambda_v0(
        env, lambda obs, space: gymnasium.spaces.flatten(space, obs).astype(np.float32), flat_box)


def team_env(scenario: str = "scenario4", **kwargs):
    """The blue team as a parallel env whose agents never leave: an aircraft that has ended gets
    zero observations and zero rewards until the episode is over (``black_death_v3``)."""
    return ss.black_death_v3(flatten_observations(
        recon_env.parallel_env(scenario=blue_team(scenario), **kwargs)))


def team_vec_env(copies: int = 2, num_cpus: int = 0, scenario: str = "scenario4", **kwargs):
    """A Gymnasium vector env: one row per blue aircraft per copy of the team env
    (``num_cpus`` > 0: the copies step in that many processes)."""
    vec = ss.pettingzoo_env_to_vec_env_v1(team_env(scenario, **kwargs))
    return ss.concat_vec_envs_v1(vec, copies, num_cpus=num_cpus, base_class="gymnasium")


def mixed_env(scenario: str = "scenario4", **kwargs):
    """Blue aircraft and policy-flown fighters in one parallel env: observations flattened and
    padded to one length, dead agents blacked out. Their action spaces differ (MultiDiscrete,
    Discrete), which ``pad_action_space_v0`` cannot unify, so this one makes no vector env."""
    return ss.black_death_v3(ss.pad_observations_v0(flatten_observations(
        recon_env.parallel_env(scenario=scenario, **kwargs))))


def main() -> None:
    copies = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    vec = team_vec_env(copies)
    obs, _ = vec.reset(seed=seed)
    print(f"vector env: {vec.num_envs} rows (aircraft), observations {obs.shape} {obs.dtype}, "
          f"actions {vec.action_space}")
    returns, steps, rng = np.zeros(vec.num_envs), 0, np.random.default_rng(seed)
    done = np.zeros(vec.num_envs, dtype=bool)
    while not done.all():
        actions = rng.integers([10, 2, 2], size=(vec.num_envs, 3))
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        returns += np.where(done, 0.0, rewards)
        done |= (terminated | truncated).astype(bool)  # SuperSuit gives uint8 flags
        steps += 1
    print(f"first episode of every copy over after {steps} steps; return per row: "
          f"{np.round(returns, 3).tolist()}")
    vec.close()
    env = mixed_env()
    obs, _ = env.reset(seed=seed)
    print("mixed env:", {a: o.shape for a, o in obs.items()})
    steps = 0
    while env.agents:
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
        steps += 1
    print(f"mixed env episode over after {steps} steps")
    env.close()


if __name__ == "__main__":
    main()
