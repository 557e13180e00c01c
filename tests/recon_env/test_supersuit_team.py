"""The SuperSuit recipe of docs/parallel.md (examples/supersuit_team.py): what works on the team
env, what does not, and the one-step-late episode end of SuperSuit 3.11's black death."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import recon_env

ss = pytest.importorskip("supersuit")

SCRIPT = Path(__file__).parents[2] / "examples" / "supersuit_team.py"
FOLLOW_ROUTE = np.array([1, 0, 0])


@pytest.fixture(scope="module")
def recipe():
    spec = importlib.util.spec_from_file_location("supersuit_team", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_team_env_keeps_every_aircraft_and_blacks_out_the_ended_ones(recipe):
    env = recipe.team_env()
    obs, _ = env.reset(seed=3)
    world = env.unwrapped.world
    assert env.agents == ["blue_0", "blue_1"]  # the fighters patrol: no red agents
    for agent, o in obs.items():
        space = env.observation_space(agent)
        assert o.shape == (55,) and o.dtype == np.float32 and space.contains(o)
    returns = dict.fromkeys(env.agents, 0.0)
    rng = np.random.default_rng(3)
    steps = end = 0
    blacked_out = False
    last = None  # the aircraft that ended last
    while env.agents:
        ended = [b.name for b in world.blues if not b.active]  # before this step
        last = next((b.name for b in world.blues if b.active), last)
        obs, rewards, terms, truncs, infos = env.step(
            {a: rng.integers([10, 2, 2]) for a in env.agents})
        steps += 1
        for agent, reward in rewards.items():
            returns[agent] += reward
        if world.outcome is None:
            for agent in ended:  # an aircraft that ended gets zeros from the next step on
                assert not obs[agent].any() and rewards[agent] == 0.0
                blacked_out = True
        elif not end:
            end = steps
            assert not any(terms.values()) and not any(truncs.values()), (
                "SuperSuit now ends the episode on its last step (black_death's AND of "
                "terminations and truncations fixed, SuperSuit PR #265): update docs/parallel.md")
            records = [info["mission"] for info in infos.values() if "mission" in info]
            assert records and records[0]["score"] == pytest.approx(world.score)
    assert blacked_out
    # one more step (actions ignored): zero observations, zero rewards, everyone done
    assert steps == end + 1 and all(terms.values()) and all(truncs.values())
    assert not any(o.any() for o in obs.values()) and not any(rewards.values())
    # the aircraft that flew longest collected every step's team reward: the team score
    assert returns[last] == pytest.approx(world.score)


def test_vector_env_has_a_row_per_aircraft_and_resets_itself(recipe):
    vec = recipe.team_vec_env(copies=2)
    obs, _ = vec.reset(seed=0)
    assert vec.num_envs == 4 and obs.shape == (4, 55) and obs.dtype == np.float32
    rng = np.random.default_rng(0)
    for _ in range(4000):
        obs, rewards, terminated, truncated, infos = vec.step(
            rng.integers([10, 2, 2], size=(4, 3)))
        if terminated.any() or truncated.any():
            break
    assert obs.shape == (4, 55) and rewards.shape == (4,)
    assert terminated.dtype == np.uint8  # SuperSuit's flags, not bool
    done = (terminated | truncated).astype(bool)
    assert done[:2].all() or done[2:].all()  # a team's rows end together (black death)
    ended = [info for info, d in zip(infos, done, strict=True) if d]
    assert ended and all(not info["terminal_observation"].any() for info in ended)  # late end
    vec.step(rng.integers([10, 2, 2], size=(4, 3)))  # the ended copy was reset: it steps on
    vec.close()


def test_vector_env_in_worker_processes(recipe):
    vec = recipe.team_vec_env(copies=2, num_cpus=2)
    try:
        obs, _ = vec.reset(seed=0)
        for _ in range(5):
            obs, rewards, *_ = vec.step(np.tile(FOLLOW_ROUTE, (4, 1)))
        assert obs.shape == (4, 55) and rewards.shape == (4,)
    finally:
        vec.close()


def test_mixed_env_pads_observations_but_not_actions(recipe):
    env = recipe.mixed_env()
    obs, _ = env.reset(seed=0)
    assert sorted(obs) == ["blue_0", "blue_1", "red_0", "red_1"]
    assert {o.shape for o in obs.values()} == {(55,)}
    with pytest.raises(AssertionError, match="same general shape"):
        ss.pad_action_space_v0(recipe.mixed_env())
    with pytest.raises(AssertionError, match="action spaces not consistent"):
        ss.pettingzoo_env_to_vec_env_v1(recipe.mixed_env())


def test_wrappers_that_need_box_observations_refuse_the_dict_ones():
    with pytest.raises(AttributeError, match="low"):
        ss.flatten_v0(recon_env.parallel_env(scenario="scenario4")).reset(seed=0)
    with pytest.raises(AssertionError, match="Box"):
        ss.black_death_v3(recon_env.parallel_env(scenario="scenario4")).reset(seed=0)


def test_vector_env_needs_black_death(recipe):
    """Without black death the team's aircraft, which end one by one, break the vector env."""
    vec = ss.pettingzoo_env_to_vec_env_v1(recipe.flatten_observations(
        recon_env.parallel_env(scenario=recipe.blue_team())))
    vec.reset(seed=3)
    rng = np.random.default_rng(3)
    with pytest.raises(AssertionError, match="varying numbers of active agents"):
        for _ in range(4000):
            vec.step(rng.integers([10, 2, 2], size=(2, 3)))


def test_the_script_runs():
    done = subprocess.run([sys.executable, str(SCRIPT), "1", "0"], capture_output=True,
                          text=True, timeout=300, check=True)
    assert "vector env: 2 rows (aircraft), observations (2, 55) float32" in done.stdout
    assert "mixed env episode over" in done.stdout


def test_the_doc_quotes_the_script():
    doc = (SCRIPT.parents[1] / "docs" / "parallel.md").read_text(encoding="utf-8")
    section = doc[doc.index("## SuperSuit"):]
    block = section[section.index("```python\n") + 10:section.index("```\n\n")]
    script = SCRIPT.read_text(encoding="utf-8")
    assert "def team_vec_env(" in block
    for part in block.split("\n\n\n")[1:]:  # each function verbatim, after the imports
        assert part.strip() in script, part
    assert set(block.split("\n\n\n")[0].split("\n")) <= set(script.split("\n"))
