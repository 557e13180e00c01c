"""Recon-v0 as a Gymnasium environment: API, spaces, determinism, bad input."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import FlattenObservation

import recon_env
from recon_env import InvalidActionError

SCENARIOS = recon_env.list_scenarios()


def test_builtins_are_listed():
    assert {"scenario1", "scenario2", "scenario3"} <= set(SCENARIOS)


def test_make_without_import_in_fresh_interpreter():
    code = ("import gymnasium as gym; e = gym.make('recon_env:Recon-v0', scenario='scenario2');"
            "o, i = e.reset(seed=1); print(sorted(o))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "flags" in out.stdout and "threats" in out.stdout


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("mode", ["behaviour", "setpoint"])
def test_check_env(scenario, mode):
    env = gym.make("Recon-v0", scenario=scenario, action_mode=mode)
    check_env(env.unwrapped, skip_render_check=True)


def test_scenario_argument_forms(tmp_path):
    loaded = recon_env.load_scenario("scenario1")
    path = tmp_path / "mine.toml"
    path.write_text((recon_env.scenario.resources.files("recon_env") / "scenarios" /
                     "scenario1.toml").read_text())
    for form in ("scenario1", str(path), path, loaded):
        env = gym.make("Recon-v0", scenario=form)
        assert env.unwrapped.scenario.search_area == loaded.search_area


def rollout(env, seed, actions_seed, steps=None):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(actions_seed)
    env.action_space.seed(int(rng.integers(1 << 31)))
    trace, total = [obs], 0.0
    n = 0
    while True:
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        trace.append((obs, r, term, trunc, info))
        total += r
        n += 1
        if term or trunc or (steps and n >= steps):
            return trace, total, info


def same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and np.array_equal(a, b)
    return a == b


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_same_seed_same_episode(scenario):
    env1 = gym.make("Recon-v0", scenario=scenario)
    env2 = gym.make("Recon-v0", scenario=scenario)
    rollout(env2, 99, 3)  # an earlier episode must not leak into the next one
    t1, _, _ = rollout(env1, 7, 11)
    t2, _, _ = rollout(env2, 7, 11)
    assert same(t1, t2)


def test_seed_moves_target_and_threats():
    env = gym.make("Recon-v0", scenario="scenario3").unwrapped
    env.reset(seed=1)
    a = (env.world.target, [(t.east, t.north) for t in env.world.threats])
    env.reset(seed=2)
    b = (env.world.target, [(t.east, t.north) for t in env.world.threats])
    assert a[0] != b[0] and a[1] != b[1]


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_random_policy_100_episodes(scenario):
    env = gym.make("Recon-v0", scenario=scenario)
    outcomes = set()
    for ep in range(100):
        _, total, info = rollout(env, ep, ep)
        m = info["mission"]
        assert m["score"] == pytest.approx(total, abs=1e-9)
        assert info["sim_time"] == m["sim_time"] > 0
        outcomes.add(m["outcome"])
    assert outcomes <= {"success", "shot_down", "crashed", "fuel_out", "timeout", "aborted"}



BAD_BEHAVIOUR = [np.array([10, 0, 0]), np.array([-1, 0, 0]), np.array([0, 2, 0]),
                 np.array([1.5, 0, 0]), np.array([np.nan, 0, 0]), [0, 0], "follow_route", None,
                 np.array([[0, 0, 0]])]
BAD_SETPOINT = [np.array([np.nan, 0, 0, 0, 0]), np.array([2.0, 0, 0, 0, 0]),
                np.array([0, 0, 0, 0]), "x", None, np.array([np.inf, 0, 0, 0, 0])]


@pytest.mark.parametrize("mode,bad", [("behaviour", b) for b in BAD_BEHAVIOUR]
                         + [("setpoint", b) for b in BAD_SETPOINT])
def test_bad_action_raises_and_leaves_world_intact(mode, bad):
    env = gym.make("Recon-v0", scenario="scenario2", action_mode=mode).unwrapped
    ref = gym.make("Recon-v0", scenario="scenario2", action_mode=mode).unwrapped
    good = env.action_space.sample() * 0
    env.reset(seed=3)
    ref.reset(seed=3)
    env.step(good)
    ref.step(good)
    with pytest.raises(InvalidActionError, match="Recon-v0"):
        env.step(bad)
    assert same(env.step(good), ref.step(good))


def test_step_after_end_raises():
    env = gym.make("Recon-v0", scenario="scenario1").unwrapped
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0, 0, 0]))


def test_flatten_observation():
    env = FlattenObservation(gym.make("Recon-v0", scenario="scenario3"))
    obs, _ = env.reset(seed=0)
    assert obs.ndim == 1 and env.observation_space.contains(obs)


def test_bad_constructor_arguments():
    with pytest.raises(ValueError, match="action_mode"):
        gym.make("Recon-v0", action_mode="joystick")
    with pytest.raises(ValueError, match="flight_model"):
        gym.make("Recon-v0", flight_model="xplane")
    with pytest.raises(recon_env.ScenarioError, match="built-in"):
        gym.make("Recon-v0", scenario="no_such_scenario")


@pytest.mark.parametrize("seed", [3.9, -1, "3", np.int64(3)])
def test_bad_seeds_are_refused_as_gymnasium_refuses_them_on_both_envs(seed):
    import gymnasium

    import recon_env

    with pytest.raises(gymnasium.error.Error, match="Seed must be"):
        gymnasium.make("Recon-v0").unwrapped.reset(seed=seed)
    with pytest.raises(gymnasium.error.Error, match="Seed must be"):
        recon_env.parallel_env(scenario="scenario4").reset(seed=seed)


def test_the_team_env_seeds_as_before():
    import recon_env

    a, b = recon_env.parallel_env(scenario="scenario4"), recon_env.parallel_env(
        scenario="scenario4")
    a.reset(seed=5)
    b.world.reset(np.random.default_rng(5))
    assert a.world.target == b.world.target


@pytest.mark.parametrize("flight_model", ["kinematic", "jsbsim"])
def test_a_closed_env_says_so_and_closes_twice_quietly(flight_model):
    import gymnasium

    import recon_env

    env = gymnasium.make("Recon-v0", flight_model=flight_model).unwrapped
    env.reset(seed=0)
    env.close()
    env.close()
    for call in (lambda: env.reset(seed=0), lambda: env.step(np.array([0, 0, 0]))):
        with pytest.raises(gymnasium.error.ClosedEnvironmentError, match="after close"):
            call()
    team = recon_env.parallel_env(scenario="scenario4", flight_model=flight_model)
    team.reset(seed=0)
    team.close()
    team.close()
    with pytest.raises(gymnasium.error.ClosedEnvironmentError, match="after close"):
        team.reset(seed=0)


def test_complex_setpoints_and_non_dict_team_actions_are_refused():
    import gymnasium

    import recon_env
    from recon_env import InvalidActionError

    env = gymnasium.make("Recon-v0", action_mode="setpoint").unwrapped
    env.reset(seed=0)
    with pytest.raises(InvalidActionError, match="setpoint action must be 5 finite numbers"):
        env.step(np.array([0.1 + 0.5j, 0, 0, 0, 0]))
    team = recon_env.parallel_env(scenario="scenario4")
    team.reset(seed=0)
    for bad in ([1, 2], None):
        with pytest.raises(InvalidActionError, match="actions must be a dict"):
            team.step(bad)


def test_the_manual_is_the_class_docstring_laid_out_like_gymnasiums():
    import recon_env

    doc = recon_env.ReconEnv.__doc__
    headings = ["## Description", "## Action Space", "## Observation Space", "## Rewards",
                "## Starting State", "## Episode End", "## Arguments", "## Version History"]
    positions = [doc.find(h) for h in headings]
    assert -1 not in positions and positions == sorted(positions)
