"""The pick study scores picks on seeds no pick saw, within runs and across groups of runs."""

import argparse

import pytest

from ge.config import load_config
from ge.fitness import Fitness
from ge.pick_study import Candidates, best_run, main, on_seeds, seed_range, study
from ge.run import run_evolution


def flown(complexity, **by_seed):
    """A candidate flown on seeds s1, s2, ...: each a (score, succeeded) pair."""
    episodes = [{"seed": int(k[1:]), "score": score, "outcome": "success" if ok else "shot_down"}
                for k, (score, ok) in by_seed.items()]
    return Fitness(sum(e["score"] for e in episodes) / len(episodes),
                   {"complexity": complexity, "depth": 2, "episodes": episodes})


# run x: the small candidate is lucky on seeds 1-2 and fails the judge (seed 9); seed 3 shows it
LUCKY = flown(10, s1=(5, True), s2=(5, True), s3=(0, False), s9=(0, False))
STEADY = flown(12, s1=(4, True), s2=(4, True), s3=(4, True), s9=(4, True))
X = Candidates("x", "best", ("complexity", "depth"), [LUCKY, STEADY])
Y = Candidates("y", "best", ("complexity", "depth"),
               [flown(8, s1=(3, True), s2=(3, True), s3=(3, True), s9=(4, True))])


def test_a_longer_validation_exposes_the_lucky_candidate():
    short, longer = study([X, Y], [(1, 2), (1, 2, 3)], (9,), group=2)
    assert short["within"] == 0.5 and longer["within"] == 1.0  # x's pick fails, then succeeds
    assert short["across"] == 0.0 and short["best"] == 1.0  # the group picked x's lucky tree
    assert longer["across"] == 1.0
    assert (short["nodes"], longer["nodes"]) == (9.0, 10.0)


def test_rules_are_compared_on_every_validation_range():
    # the small tree's mean 3.17 on seeds 1-3 lies within one standard error (1.15) of the
    # big one's 4, so one_se picks it there, and it fails the judge
    big = flown(12, s1=(6, True), s2=(2, True), s3=(4, True), s9=(4, True))
    small = flown(5, s1=(3, True), s2=(3, True), s3=(3.5, True), s9=(0, False))
    z = Candidates("z", "best", ("complexity", "depth"), [big, small])
    rows = study([z], [(1, 2, 3)], (9,), group=1, rules=("best", "one_se"))
    assert [(r["rule"], r["within"], r["nodes"]) for r in rows] == [
        ("best", 1.0, 12.0), ("one_se", 0.0, 5.0)]
    assert study([z], [(1, 2, 3)], (9,), group=1)[0]["rule"] == "own"


def test_on_seeds_gives_what_the_rollout_fitness_would():
    fit = on_seeds(LUCKY, (2, 3))
    assert fit.value == 2.5 and fit.extra["success_rate"] == 0.5
    assert [e["seed"] for e in fit.extra["episodes"]] == [2, 3]


def test_best_run_takes_the_value_then_fewer_nodes():
    picks = [Fitness(3.0, {"complexity": 9}), None, Fitness(3.0, {"complexity": 7}),
             Fitness(float("-inf"))]
    assert best_run(picks) == 2
    assert best_run([None, Fitness(0.1)]) == 1


def test_seed_ranges():
    assert seed_range("900-903") == (900, 901, 902, 903)
    assert seed_range("7") == (7,)
    for bad in ("9-1", "a-b"):
        with pytest.raises(argparse.ArgumentTypeError):
            seed_range(bad)


def test_a_judge_seen_by_a_validation_is_refused(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--validation", "900-929", "--judge", "920-960"])
    assert "--judge shares seeds with --validation (e.g. 920)" in capsys.readouterr().err


def test_a_folder_that_is_not_a_run(tmp_path, capsys):
    assert main([str(tmp_path), "--validation", "900-901", "--judge", "800-801"]) == 2
    assert "needs summary.json" in capsys.readouterr().err


def test_on_a_real_run(tmp_path, capsys):
    quick = ("run.population=10", "run.generations=1", "run.workers=1", "run.progress=false",
             "evaluation.validation_episodes=2", "evaluation.validation_top=3")
    cfg = load_config("ge/configs/quickstart.toml", quick).with_overrides(out=str(tmp_path))
    result = run_evolution(cfg)
    out = tmp_path / "table.md"
    assert main([str(tmp_path), "--validation", "900-901", "900-903", "--judge", "800-801",
                 "--groups", "1", "--workers", "1", "--out", str(out)]) == 0
    text = out.read_text()
    assert text == capsys.readouterr().out
    own, longer = (line.split(" | ") for line in text.splitlines() if line.startswith("| own |"))
    assert own[2] == "2" and longer[2] == "4"
    # on the run's own validation seeds the study makes the run's own pick
    assert own[4] == f"{result.summary['best_extra']['complexity']:.1f}"
    assert main([str(tmp_path), "--validation", "900-901", "--judge", "800-801", "--groups", "1",
                 "--workers", "1", "--rules", "best", "one_se"]) == 0
    rules = [line.split(" | ")[0] for line in capsys.readouterr().out.splitlines()
             if " | 900-901 | " in line]
    assert rules == ["| best", "| one_se"]
