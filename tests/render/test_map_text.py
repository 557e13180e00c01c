"""The map's words: the title line (tree, scenario, seed, flight model), the status line (threat
level, or shot down) and the legend (track colours, threat rings, radar cones)."""

from __future__ import annotations

from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest

import recon_env
from recon_env.render import (
    LEGEND,
    RING_COLOURS,
    ROUTE,
    TITLE_HEIGHT,
    MapRenderer,
    status_text,
    threat_text,
    title_text,
)

FOLLOW_ROUTE = np.array([1, 0, 0])  # on scenario3 this flies over sam-route, which kills


def shot_down_env():
    """Recon-v0 on scenario3, seed 0, flown along the route until sam-route shoots it down."""
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(FOLLOW_ROUTE)
    assert env.unwrapped.world.blues[0].outcome == "shot_down"
    return env


def test_title_names_the_tree_scenario_seed_and_flight_model(drawn_text):
    env = gym.make("Recon-v0", scenario="scenario3")
    env.reset(seed=5)
    world = env.unwrapped.world
    renderer = MapRenderer(world, tree="recon_tree")
    renderer.reset()
    renderer.frame()
    title = "tree recon_tree   scenario scenario3   seed 5   flight model kinematic"
    assert renderer.title() == title and title in drawn_text


def test_the_envs_own_map_names_scenario_seed_and_flight_model(drawn_text):
    env = gym.make("Recon-v0", scenario="scenario2", render_mode="rgb_array")
    env.reset(seed=7)
    frame = env.render()
    assert "scenario scenario2   seed 7   flight model kinematic" in drawn_text
    assert not any(text.startswith("tree") for text in drawn_text)  # no tree is flying
    assert frame[:TITLE_HEIGHT].std() > 0  # the title band holds text
    env.unwrapped.renderer.map.tree = "mine"  # a caller that flies a tree names it
    env.render()
    assert "tree mine   scenario scenario2   seed 7   flight model kinematic" in drawn_text


def test_title_under_jsbsim_names_it():
    pytest.importorskip("recon_env.flight.jsbsim_model")
    env = gym.make("Recon-v0", scenario="scenario1", flight_model="jsbsim",
                   render_mode="rgb_array")
    try:
        env.reset(seed=2)
        assert env.unwrapped.renderer.map.title().endswith("seed 2   flight model jsbsim")
    finally:
        env.close()


def test_title_says_when_an_episode_was_not_seeded_anew():
    env = gym.make("Recon-v0", scenario="scenario1", render_mode="rgb_array")
    renderer = env.unwrapped.renderer.map
    env.reset()
    assert "random seed" in renderer.title()
    env.reset(seed=3)
    assert "seed 3   " in renderer.title()
    env.reset()  # the same random stream, one episode on: not what seed=3 gives
    assert "seed 3, episode 2   " in renderer.title()
    env.reset(seed=3)
    assert "seed 3   " in renderer.title()


def test_title_text_parts():
    assert title_text(None, "scenario1", None, "kinematic") == \
        "scenario scenario1   seed unknown   flight model kinematic"
    assert title_text("t", "s", 2 ** 64 - 1, "jsbsim", episode=3) == \
        "tree t   scenario s   seed 18446744073709551615, episode 3   flight model jsbsim"
    assert "   random seed   " in title_text("t", "s", 2 ** 64, "jsbsim")


def test_parallel_env_title_names_its_seed():
    env = recon_env.parallel_env(scenario="scenario4", render_mode="rgb_array")
    env.reset(seed=4)
    assert env.renderer.map.title() == "scenario scenario4   seed 4   flight model kinematic"


def test_status_says_shot_down_once_killed(drawn_text):
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(FOLLOW_ROUTE)
    assert threat_text(env.unwrapped.world.blues).startswith("threat ")
    env = shot_down_env()
    world = env.unwrapped.world
    assert threat_text(world.blues) == "shot down"
    assert status_text(world).endswith("kg   shot down") and "threat" not in status_text(world)
    drawn_text.clear()
    env.render()
    assert status_text(world) in drawn_text and "shot_down" in drawn_text


def test_status_names_each_shot_down_aircraft_of_a_team():
    def blue(name, outcome, level):
        return SimpleNamespace(name=name, outcome=outcome, active=outcome is None,
                               threat_level=level)

    team = [blue("blue_0", None, 2), blue("blue_1", "shot_down", 3)]
    assert threat_text(team) == "threat tracked   blue_1 shot down"
    team = [blue("blue_0", "returned", 0), blue("blue_1", "shot_down", 3)]
    assert threat_text(team) == "blue_1 shot down"
    assert threat_text([blue("blue_0", "returned", 0)]) == "threat none"


def test_legend_explains_rings_and_radar_cones(drawn_text):
    headings = [heading for heading, _ in LEGEND]
    labels = {label: (kind, colour) for _, entries in LEGEND for label, kind, colour in entries}
    assert headings == ["track: threat level", "threats"]
    assert [labels[f"{name} ring"] for name in ("detection", "tracking", "engagement")] == \
        [("ring", colour) for colour in RING_COLOURS]
    assert labels["fighter radar cone"][0] == "cone"
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    for text in [*headings, *labels]:
        assert text in drawn_text, text


def test_legend_leaves_home_base_visible():
    """On scenario3 home base sits in the lower left corner, where the legend goes by default:
    the legend moves to a freer corner and the home square stays drawn."""
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(30):  # off the home square, north along the route
        env.step(FOLLOW_ROUTE)
    frame = env.render()
    sc = env.unwrapped.scenario
    x, y = env.unwrapped.renderer.map.to_pixel(sc.home.east, sc.home.north)
    assert tuple(frame[round(y) + 3, round(x) - 3]) == ROUTE  # not under the legend's panel
