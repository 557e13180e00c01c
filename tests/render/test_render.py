"""The top-down map: frame shape, change with motion, what is drawn when, modes and errors."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.utils.passive_env_checker import env_render_passive_checker
from pettingzoo.test import parallel_api_test

import recon_env
from recon_env.generator import draw_dict, load_distribution
from recon_env.render import (
    AIRCRAFT,
    HEADER_HEIGHT,
    TARGET,
    TITLE_HEIGHT,
    TRACK_COLOURS,
    DisplayUnavailableError,
    HumanWindow,
    MapRenderer,
)
from recon_env.scenario import parse_scenario


def colour_mask(frame: np.ndarray, colour: tuple[int, int, int]) -> np.ndarray:
    return np.all(frame == np.array(colour, dtype=np.uint8), axis=-1)


def near(mask: np.ndarray, xy: tuple[float, float], radius: int = 12) -> bool:
    x, y = int(round(xy[0])), int(round(xy[1]))
    return bool(mask[max(y - radius, 0):y + radius, max(x - radius, 0):x + radius].any())


def test_rgb_array_frame_shape_and_metadata():
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    assert "rgb_array" in env.metadata["render_modes"] and env.metadata["render_fps"] > 0
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (640, 640, 3) and frame.dtype == np.uint8


def test_external_checkers_accept_the_rendering_envs():
    """Gymnasium's env and render checkers on rgb_array, PettingZoo's parallel API test (the
    default check_env, which also builds "human", is the test below)."""
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=True)
    env.reset(seed=0)
    env_render_passive_checker(env.unwrapped)
    parallel_api_test(recon_env.parallel_env(scenario="scenario4", render_mode="rgb_array"),
                      num_cycles=30)


def test_frame_changes_as_the_aircraft_moves():
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    world, renderer = env.unwrapped.world, env.unwrapped.renderer.map
    start = renderer.to_pixel(world.blues[0].state.east, world.blues[0].state.north)
    for _ in range(30):
        env.step(np.array([1, 0, 0]))
    later = env.render()
    moved = renderer.to_pixel(world.blues[0].state.east, world.blues[0].state.north)
    changed = np.any(first != later, axis=-1)
    assert near(changed, moved, 6) and near(changed, start, 12)
    # the track from start to here is drawn in a threat-level colour
    track = np.zeros(changed.shape, dtype=bool)
    for colour in TRACK_COLOURS:
        track |= colour_mask(later, colour)
    s0, s1 = world.scenario.agent, world.blues[0].state
    assert near(track, renderer.to_pixel((s0.east + s1.east) / 2, (s0.north + s1.north) / 2), 6)


def test_track_is_coloured_by_threat_level(fly):
    """Flying the example tree on scenario3 meets tracking threats: the frame shows the track in
    the 'tracked' colour, and in no colour of a level the aircraft never reached."""
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    start = env.render()  # the legend already shows every colour
    levels: set[int] = set()
    fly(env, seed=0, steps=300,
        each_step=lambda e: levels.add(e.unwrapped.world.blues[0].threat_level))
    frame = env.render()
    for level, colour in enumerate(TRACK_COLOURS):
        drawn = colour_mask(frame, colour) & ~colour_mask(start, colour)
        assert drawn.any() == (level in levels), level
    assert 2 in levels


def test_target_drawn_once_detected_and_true_position_only_in_debug():
    env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
    env.reset(seed=0)
    world, renderer = env.unwrapped.world, env.unwrapped.renderer.map
    target_px = renderer.to_pixel(*world.target)
    before = renderer.frame()
    assert not near(colour_mask(before, TARGET), target_px)
    renderer.show_true_target = True
    debug = renderer.frame()
    assert np.any(debug != before)  # the grey cross at the true position
    renderer.show_true_target = False
    world.detected = True
    after = renderer.frame()
    assert near(colour_mask(after, TARGET), target_px)


def test_status_line_below_the_title_changes_with_time():
    env = gym.make("Recon-v0", scenario="scenario1", render_mode="rgb_array")
    env.reset(seed=0)
    a = env.render()
    env.step(np.array([0, 0, 0]))
    b = env.render()
    assert np.array_equal(a[:TITLE_HEIGHT], b[:TITLE_HEIGHT])  # same episode, same title
    assert np.any(a[TITLE_HEIGHT:HEADER_HEIGHT] != b[TITLE_HEIGHT:HEADER_HEIGHT])


def test_same_seed_same_frames(fly):
    frames = []
    for _ in range(2):
        env = gym.make("Recon-v0", scenario="scenario3", render_mode="rgb_array")
        fly(env, seed=3, steps=120)
        frames.append(env.render())
    assert np.array_equal(frames[0], frames[1])


def test_no_renderer_without_render_mode():
    env = gym.make("Recon-v0", scenario="scenario1")
    env.reset(seed=0)
    assert env.unwrapped.renderer is None
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.unwrapped.render() is None


def test_unknown_render_mode_is_rejected():
    with pytest.raises(ValueError, match="render_mode"), pytest.warns(UserWarning):
        gym.make("Recon-v0", render_mode="ascii")


def test_render_before_reset_is_an_error():
    env = gym.make("Recon-v0", render_mode="rgb_array").unwrapped  # past the order enforcer
    with pytest.raises(RuntimeError, match="reset"):
        env.render()


def test_map_size_is_validated():
    env = gym.make("Recon-v0")
    with pytest.raises(ValueError, match="width and height"):
        MapRenderer(env.unwrapped.world, width=50, height=640)


def test_human_mode_without_display_warns_and_draws_off_screen(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    with pytest.warns(RuntimeWarning, match="needs a display .* drawing off-screen"):
        env = gym.make("Recon-v0", render_mode="human")
    env.reset(seed=0)
    env.step(np.array([1, 0, 0]))
    assert env.render() is None  # human mode returns nothing, as Gymnasium expects
    with pytest.raises(DisplayUnavailableError, match="rgb_array"):
        HumanWindow(4)


def test_gymnasiums_checker_with_its_defaults_passes_headless(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.warns(RuntimeWarning, match="drawing off-screen"):
        check_env(gym.make("Recon-v0", render_mode="rgb_array").unwrapped)


def test_human_mode_with_a_non_interactive_backend_raises(monkeypatch):
    import matplotlib

    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(matplotlib, "get_backend", lambda: "agg")
    monkeypatch.setattr("matplotlib.pyplot.get_backend", lambda: "agg")
    with pytest.raises(DisplayUnavailableError, match="backend"):
        HumanWindow(4)


def test_parallel_env_renders_every_blue_aircraft():
    env = recon_env.parallel_env(scenario="scenario4", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step({a: (np.array([1, 0, 0]) if a in env.blue_agents else 0) for a in env.agents})
    frame = env.render()
    assert frame.shape == (640, 640, 3)
    renderer = env.renderer.map
    assert len(env.world.blues) > 1
    aircraft = colour_mask(frame, AIRCRAFT)
    for b in env.world.blues:
        assert near(aircraft, renderer.to_pixel(b.state.east, b.state.north), 6), b.name


def test_every_engagement_ring_shows_through_its_neighbours_outer_rings():
    """Sites overlapping as in a belt: the middle of each site's engagement ring is drawn red,
    though the next site's detection and tracking rings cover it."""
    data = draw_dict(load_distribution("easy"), 0)
    e, n = (c / 2 for c in data["search_area"]["center_m"])
    data["air_threats"] = []
    data["ground_threats"] = [
        {"name": f"sam-{i}", "east_m": e + 5000.0 * i, "north_m": n, "detection_radius_m": 12000.0,
         "tracking_radius_m": 8000.0, "engagement_radius_m": 3000.0,
         "kill": {"model": "exposure", "seconds": 20.0}} for i in range(3)]
    env = gym.make("Recon-v0", scenario=parse_scenario(data, "belt"), render_mode="rgb_array")
    env.reset(seed=0)
    frame, renderer = env.render(), env.unwrapped.renderer.map
    red = (frame[..., 0].astype(int) - frame[..., 1]) > 40  # engagement red, not orange
    for i in range(3):  # most of the disc inside 0.8 of the ring (a route may cross it)
        x, y = renderer.to_pixel(e + 5000.0 * i, n)
        r = 0.8 * 3000.0 * renderer.scale
        yy, xx = np.ogrid[:frame.shape[0], :frame.shape[1]]
        disc = (xx - x) ** 2 + (yy - y) ** 2 < r * r
        assert red[disc].mean() > 0.8, (i, red[disc].mean())
