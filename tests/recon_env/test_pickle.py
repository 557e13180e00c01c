"""An env copied by pickling mid-episode flies on exactly as the original (SuperSuit's vector
envs and worker processes copy envs this way; the world's C fields must travel with it)."""

from __future__ import annotations

import cloudpickle
import gymnasium as gym
import numpy as np
import pytest

import recon_env


def fly_on(env, seed: int) -> list:
    """Random behaviour actions to the episode's end: every step's output, comparable."""
    rng, out = np.random.default_rng(seed), []
    while True:
        obs, reward, terminated, truncated, info = env.step(rng.integers([10, 2, 2]))
        out.append((reward, terminated, truncated, {k: np.asarray(v).tolist()
                                                     for k, v in obs.items()}))
        if terminated or truncated:
            return [*out, info]


@pytest.mark.parametrize("scenario", ["scenario3", "scenario4", "gen:hard~3"])
def test_a_pickled_copy_flies_on_identically(scenario):
    env = gym.make("Recon-v0", scenario=scenario).unwrapped
    env.reset(seed=4)
    rng = np.random.default_rng(1)
    for _ in range(120):
        env.step(rng.integers([10, 2, 2]))
    twin = cloudpickle.loads(cloudpickle.dumps(env))
    assert twin.world is not env.world and twin.world.time == env.world.time == 120.0
    assert fly_on(twin, 2) == fly_on(env, 2)


def team_rewards(env) -> list:
    rng, out = np.random.default_rng(3), []
    while env.agents:
        actions = {a: rng.integers(env.action_space(a).nvec) if hasattr(env.action_space(a), "nvec")
                   else np.int64(rng.integers(env.action_space(a).n)) for a in env.agents}
        out.append(env.step(actions)[1])
    return out


def test_a_pickled_team_env_flies_on_identically():
    env = recon_env.parallel_env(scenario="scenario4")
    env.reset(seed=1)
    twin = cloudpickle.loads(cloudpickle.dumps(env))
    assert team_rewards(twin) == team_rewards(env)
