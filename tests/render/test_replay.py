"""python -m baselines.replay: PNG, GIF and ACMI of one tree on scenario3, on both flight models."""

from __future__ import annotations

from importlib import resources

import pytest
from PIL import Image

from baselines.compare import load_entry, play
from baselines.replay import GifFrames, _stem, main, replay, summary_text
from recon_env import load_scenario


@pytest.mark.parametrize("flight_model", ["kinematic", "jsbsim"])
def test_replay_writes_png_gif_and_acmi(tmp_path, tree_file, parse_acmi, capsys, flight_model):
    if flight_model == "jsbsim":
        pytest.importorskip("recon_env.flight.jsbsim_model")
    code = main(["--tree", str(tree_file), "--scenario", "scenario3", "--seed", "0",
                 "--flight-model", flight_model, "--out", str(tmp_path), "--gif-frames", "30"])
    assert code == 0
    printed = capsys.readouterr().out
    stem = f"recon_tree_scenario3_seed0_{flight_model}"
    for kind in ("png", "gif", "acmi"):
        path = tmp_path / f"{stem}.{kind}"
        assert f"{kind}: {path}" in printed and path.stat().st_size > 1000
    assert "outcome success" in printed and "tiers reached: detected, classified" in printed
    png = Image.open(tmp_path / f"{stem}.png")
    assert png.size == (800, 800)
    gif = Image.open(tmp_path / f"{stem}.gif")
    assert gif.size == (480, 480) and 15 <= gif.n_frames <= 31
    acmi = parse_acmi((tmp_path / f"{stem}.acmi").read_text(encoding="utf-8"))
    assert any(e[1] == "Landed" for e in acmi.events)


def test_replay_maps_are_titled_with_the_tree(tmp_path, tree_file, drawn_text):
    replay(str(tree_file), "scenario3", 0, tmp_path, gif_frames=4)
    title = "tree recon_tree   scenario scenario3   seed 0   flight model kinematic"
    assert drawn_text.count(title) >= 5  # every GIF frame and the PNG


def test_replay_is_deterministic(tmp_path, tree_file):
    a = replay(str(tree_file), "scenario3", 4, tmp_path / "a", gif_frames=10)
    b = replay(str(tree_file), "scenario3", 4, tmp_path / "b", gif_frames=10)
    assert a.mission == b.mission
    for kind in ("png", "gif", "acmi"):
        assert getattr(a, kind).read_bytes() == getattr(b, kind).read_bytes(), kind


def test_gif_frames_stay_evenly_spread_and_end_on_the_last_step():
    frames = GifFrames(10)
    for step in range(96):
        frames.offer(step, lambda: Image.new("RGB", (4, 4)))
    frames.finish(95, lambda: Image.new("RGB", (4, 4)))
    gaps = {b - a for a, b in zip(frames.steps[:-2], frames.steps[1:-1], strict=True)}
    assert gaps == {frames.stride} and frames.steps[0] == 0 and frames.steps[-1] == 95
    assert 5 <= len(frames.steps) <= 11


def test_bad_tree_reports_file_and_line(tmp_path, capsys):
    bad = tmp_path / "bad.bt"
    bad.write_text("reactive_fallback(\n  follow_route,\n  fly_to_the_moon)\n")
    assert main(["--tree", str(bad), "--scenario", "scenario3", "--seed", "0",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "bad.bt" in err and "fly_to_the_moon" in err


def test_missing_tree_file_is_an_error(tmp_path, capsys):
    assert main(["--tree", str(tmp_path / "none.bt"), "--scenario", "scenario3", "--seed", "0",
                 "--out", str(tmp_path)]) == 2
    assert "none.bt" in capsys.readouterr().err


def test_replay_draws_the_tree_by_tick_counts(tmp_path, tree_file, monkeypatch):
    result = replay(str(tree_file), "scenario3", 0, tmp_path / "with", gif_frames=4)
    dot = result.tree_dot.read_text(encoding="utf-8")
    assert "ticks" in dot and '"#d9d9d9"' in dot  # some branch of the tree never ran
    if result.tree_png is not None:  # Graphviz installed
        assert result.tree_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    monkeypatch.setattr("shutil.which", lambda name: None)
    result = replay(str(tree_file), "scenario3", 0, tmp_path / "without", gif_frames=4)
    assert result.tree_png is None and "'dot' program is not on PATH" in result.note
    assert result.tree_dot.is_file()


def test_summary_names_the_site_guarding_the_target():
    mission = play(load_entry("baseline"), load_scenario("scenario1~100"), "kinematic", 100)
    assert "target inside the engagement ring of sam-extra" in summary_text(mission)
    mission = play(load_entry("baseline"), load_scenario("scenario1~100"), "kinematic", 101)
    assert "engagement ring" not in summary_text(mission)


def test_replay_cli_refuses_bad_seeds_and_an_out_that_is_a_file(tmp_path, capsys):
    from baselines.replay import main

    with pytest.raises(SystemExit) as info:
        main(["--tree", "baseline", "--scenario", "scenario1", "--seed", "-1", "--out", "x"])
    assert info.value.code == 2 and "--seed: expected at least 0" in capsys.readouterr().err
    target = tmp_path / "file.txt"
    target.write_text("keep me")
    assert main(["--tree", "baseline", "--scenario", "scenario1", "--seed", "0",
                 "--out", str(target)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    assert target.read_text() == "keep me"


def test_files_of_a_generated_mission_land_in_out_whatever_its_name(tmp_path, tree_file):
    dist = tmp_path / "dists.d" / "mine.toml"
    dist.parent.mkdir()
    dist.write_text((resources.files("recon_env") / "distributions" / "easy.toml").read_text())
    out = tmp_path / "out"
    done = replay(str(tree_file), f"gen:{dist}~2", 0, out, gif_frames=2)
    stem = "recon_tree_gen_mine~2_seed0_kinematic"
    assert (done.png, done.gif, done.acmi) == tuple(out / f"{stem}.{k}" for k in ("png", "gif",
                                                                                   "acmi"))
    assert all(p.is_file() and p.name.startswith(stem) for p in out.iterdir())
    assert _stem("t", "validation:v2/x", 0, "jsbsim") == "t_validation_v2_x_seed0_jsbsim"
