"""PPO reference point: training stays on training seeds, runs are reproducible, and compare
flies a trained policy on the same episodes as the trees."""

from __future__ import annotations

import zipfile

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("torch")
pytest.importorskip("stable_baselines3")

from baselines import load_tree  # noqa: E402
from baselines.compare import Entry, compare, load_entry, main, scenario_list  # noqa: E402
from baselines.ppo import (  # noqa: E402
    VALIDATION_SEED,
    PPOPolicy,
    RotatingScenario,
    TrainingSeedError,
    plot_curves,
    train,
    training_seeds,
)

TINY = {"rollout_steps": 128, "batch_size": 64, "n_epochs": 2}


def tiny_run(path, seed=0):
    return train("scenario3~*", 256, seed, path, n_envs=2, hyperparameters=TINY)


def weights(folder):
    return zipfile.ZipFile(folder / "model.zip").read("policy.pth")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ppo") / "run"
    tiny_run(folder)
    return folder


@pytest.mark.parametrize("first", [VALIDATION_SEED, 950, 1000, 899, -1])
def test_training_refuses_validation_and_heldout_seeds(tmp_path, first):
    with pytest.raises(TrainingSeedError, match="--first-seed.*never trained on"):
        train("scenario3~*", 256, 0, tmp_path / "run", n_envs=2, first_seed=first,
              hyperparameters=TINY)
    assert not (tmp_path / "run").exists()


def test_training_seeds_split_the_training_range():
    copies = training_seeds(10, 4)
    flat = sorted(s for c in copies for s in c)
    assert flat == list(range(10, VALIDATION_SEED)) and copies[1][:2] == [11, 15]


def test_rotating_scenario_plays_ge_cases_in_turn():
    env = RotatingScenario("scenario3~*", [5, 6])
    got = [env.reset(seed=123)[0] for _ in range(3)]  # the schedule, not reset's seed, rules
    direct = gym.make("Recon-v0", scenario="scenario3~5").reset(seed=5)[0]
    assert all(np.array_equal(got[0][k], direct[k]) for k in direct)
    assert not np.array_equal(got[0]["search_area"], got[1]["search_area"])
    assert all(np.array_equal(got[0][k], got[2][k]) for k in direct)  # wrapped around
    env.close()


def test_same_seed_same_model_and_same_evaluation(tmp_path):
    a, b, c = (tiny_run(tmp_path / n, seed) for n, seed in (("a", 0), ("b", 0), ("c", 1)))
    assert a["env_steps"] == 256 and a["versions"]["torch"].startswith("2.13.0")
    assert weights(tmp_path / "a") == weights(tmp_path / "b") != weights(tmp_path / "c")
    scenarios = scenario_list(["scenario3"], heldout=1)
    rows = [compare([load_entry(f"ppo:{tmp_path / n}")], scenarios, [0, 1], ["kinematic"])
            for n in ("a", "b")]
    assert [r["tree"] for r in rows[0]] == ["a (PPO)"] * 2 and rows[0][1]["episodes"] == 2
    assert [{**r, "tree": ""} for r in rows[0]] == [{**r, "tree": ""} for r in rows[1]]


def test_trains_and_flies_on_generator_draws(tmp_path):
    folder = tmp_path / "gen"
    meta = train("gen:default~*", 128, 0, folder, n_envs=2, hyperparameters=TINY)
    assert meta["scenario"] == "gen:default~*" and meta["env_steps"] == 128
    env = RotatingScenario("gen:default~*", [3])
    direct = gym.make("Recon-v0", scenario="gen:default~3").reset(seed=3)[0]
    assert all(np.array_equal(env.reset()[0][k], direct[k]) for k in direct)
    env.close()
    policy = PPOPolicy(folder)
    env = gym.make("Recon-v0", scenario="gen:default~1500000")
    assert env.action_space.contains(policy(env.reset(seed=0)[0]))


def test_policy_acts_in_the_behaviour_space_deterministically(run):
    policy = PPOPolicy(run)
    env = gym.make("Recon-v0", scenario="scenario3")
    obs, _ = env.reset(seed=0)
    policy.reset()
    action = policy(obs)
    assert env.action_space.contains(action) and np.array_equal(action, policy(obs))
    env.step(action)


def test_compare_gives_ppo_a_row_beside_the_trees(run, tmp_path, capsys):
    assert load_entry(str(run / "model.zip")) == load_entry(f"ppo:{run}")
    main(["--trees", "baseline", f"ppo:{run}", "--scenarios", "scenario3",
          "--heldout", "2", "--seeds", "2", "--workers", "1", "--out", str(tmp_path / "out")])
    md = (tmp_path / "out" / "compare.md").read_text()
    ppo_rows = [line for line in md.splitlines() if line.startswith("| run (PPO) |")]
    assert len(ppo_rows) == 2 and ppo_rows[1].endswith("| - | - |")
    assert "| scenario3 held-out (x2) | kinematic | 4 |" in ppo_rows[1]
    assert "| baseline | scenario3 |" in md and "written:" in capsys.readouterr().out


def test_ppo_and_tree_entries_mix_in_one_pool(run):
    entries = [Entry("baseline", load_tree("baseline")), load_entry(f"ppo:{run}")]
    scenarios = scenario_list(["scenario2"], heldout=1)
    serial = compare(entries, scenarios, [0, 1], ["kinematic"], workers=1)
    pooled = compare(entries, scenarios, [0, 1], ["kinematic"], workers=2)
    assert serial == pooled and [r["complexity"] is None for r in serial] == [False] * 2 + [
        True] * 2


def test_not_a_ppo_run_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="expected a baselines.ppo run folder"):
        load_entry(f"ppo:{tmp_path}")
    with pytest.raises(FileNotFoundError, match="missing model.zip"):
        PPOPolicy(tmp_path)


def test_training_curve_plot(run, tmp_path):
    png = plot_curves([run], tmp_path / "curves.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


@pytest.mark.parametrize("argv,needle", [
    (["train", "--scenario", "scenario1", "--steps", "0", "--out", "x"],
     "argument --steps: expected at least 1"),
    (["train", "--scenario", "scenario1", "--steps", "10", "--seed", "-1", "--out", "x"],
     "argument --seed: expected at least 0"),
])
def test_ppo_cli_refuses_bad_counts(argv, needle, capsys):
    from baselines.ppo import main as ppo_main

    with pytest.raises(SystemExit) as info:
        ppo_main(argv)
    assert info.value.code == 2 and needle in capsys.readouterr().err


def test_ppo_cli_names_an_unknown_scenario_in_one_line(tmp_path, capsys):
    from baselines.ppo import main as ppo_main

    assert ppo_main(["train", "--scenario", "nosuch", "--steps", "10",
                 "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert "nosuch" in err and err.count("\n") == 1
