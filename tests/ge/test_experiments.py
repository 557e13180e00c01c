"""The experiment table's columns count what they say."""

import json

import pytest

import bt
from ge.experiments import one_run, table

RUN = {"scenario": "s1", "seed": 1, "best_fitness": 4.0, "best_success": True, "first_success": 3,
       "gen0_success": False, "gen0_best": 2.0, "complexity": 10, "depth": 3,
       "unseen_success": 1.0, "flown_complexity": 8}


def row(records):
    return table(records).splitlines()[2].split(" | ")


def test_columns():
    records = [
        RUN,
        dict(RUN, seed=2, first_success=0, gen0_success=True, gen0_best=3.5),  # new, better
        dict(RUN, seed=3, first_success=0, gen0_success=True, gen0_best=4.0),  # was in gen 0
        dict(RUN, seed=4, best_success=False, first_success=None, best_fitness=2.0,
             unseen_success=0.0),
    ]
    cells = row(records)
    assert cells[1:6] == ["4", "3/4", "2/4", "1/4", "0 (0-3)"]
    assert cells[6] == "2/4"
    assert cells[-3].startswith("0.75 ± 0.50")
    assert cells[-2] == "1.00 1.00 1.00 0.00"
    assert cells[-1].startswith("8.00 ± 0.00")


def test_a_reused_run_gives_the_record_of_the_run_that_made_it(tmp_path, monkeypatch):
    import ge.experiments

    quick = ("run.population=12", "run.generations=1", "evaluation.validation_episodes=2")
    args = ("ge/configs/quickstart.toml", quick, 3, None, str(tmp_path / "seed3"), (1000,))
    first = one_run(*args)
    assert first["trimmed"] is not None
    assert first["flown_complexity"] == bt.complexity(bt.parse(first["trimmed"]))  # users' tree
    assert first["unseen_success"] in (0.0, 1.0)

    def no_evolution(*_, **__):
        raise AssertionError("a reused run must not evolve again")

    monkeypatch.setattr(ge.experiments, "run_evolution", no_evolution)
    assert one_run(*args, reuse=True) == first


def test_without_scenarios_the_configs_own_are_trained_on(tmp_path):
    from ge.experiments import main

    quick = ["--set", "run.population=8", "--set", "run.generations=1",
             "--set", "evaluation.validation_episodes=2",
             "--set", 'fitness.scenarios=["scenario2"]']
    assert main(["recon", "--config", "ge/configs/quickstart.toml", "--seeds", "1",
                 "--out", str(tmp_path), "--test-seeds", *quick]) == 0
    (record,) = json.loads((tmp_path / "runs.json").read_text())
    assert record["scenario"] == "scenario2"
    summary = json.loads((tmp_path / "recon" / "seed1" / "summary.json").read_text())
    assert summary["best_phenotype"] is not None


def test_a_seed_range_runs_those_seeds_only(tmp_path, capsys):
    from ge.experiments import main, run_seeds

    assert run_seeds("3") == (1, 2, 3) and run_seeds("11-13") == (11, 12, 13)
    quick = ["--set", "run.population=8", "--set", "run.generations=1",
             "--set", "evaluation.validation_episodes=2"]
    assert main(["recon", "--config", "ge/configs/quickstart.toml", "--seeds", "4-4",
                 "--out", str(tmp_path), "--test-seeds", *quick]) == 0
    assert [r["seed"] for r in json.loads((tmp_path / "runs.json").read_text())] == [4]
    assert sorted(p.name for p in (tmp_path / "recon").iterdir()) == ["seed4"]
    # a later range adds its runs to the record; the earlier run's stays
    assert main(["recon", "--config", "ge/configs/quickstart.toml", "--seeds", "2-2",
                 "--out", str(tmp_path), "--test-seeds", *quick]) == 0
    assert [r["seed"] for r in json.loads((tmp_path / "runs.json").read_text())] == [2, 4]
    assert (tmp_path / "table.md").read_text().splitlines()[2].split(" | ")[1] == "2"
    assert "all 2 runs recorded" in capsys.readouterr().out
    (tmp_path / "runs.json").write_text("not json")
    assert main(["recon", "--config", "ge/configs/quickstart.toml", "--seeds", "3-3",
                 "--out", str(tmp_path), "--test-seeds", *quick]) == 2
    assert capsys.readouterr().err.startswith(f"error: {tmp_path / 'runs.json'}: not the runs")
    assert not (tmp_path / "recon" / "seed3").exists()  # refused before any run
    capsys.readouterr()
    for bad in ["0", "5-2", "ten"]:
        with pytest.raises(SystemExit) as stop:
            main(["recon", "--config", "ge/configs/quickstart.toml", "--seeds", bad])
        assert stop.value.code == 2
        assert "--seeds" in capsys.readouterr().err


def test_records_merge_in_the_order_the_scenarios_came():
    from ge.experiments import merged

    earlier = [{"scenario": "scenario2", "seed": 1}, {"scenario": "scenario10", "seed": 1},
               {"scenario": "scenario10", "seed": 2, "old": True}]
    now = [{"scenario": "scenario10", "seed": 2}, {"scenario": "scenario2", "seed": 2}]
    assert merged(earlier, now) == [
        {"scenario": "scenario2", "seed": 1}, {"scenario": "scenario2", "seed": 2},
        {"scenario": "scenario10", "seed": 1}, {"scenario": "scenario10", "seed": 2}]
    assert merged([], now) == now  # a first command keeps its own order


def test_a_runs_json_of_other_records_is_refused(tmp_path):
    from ge.errors import GEError
    from ge.experiments import read_records

    path = tmp_path / "runs.json"
    assert read_records(path) == []
    for text in ['["scenario seed"]', '{"scenario": 1, "seed": 1}', '[{"seed": 1}]']:
        path.write_text(text)
        with pytest.raises(GEError, match="not the runs.json of an experiment"):
            read_records(path)


def test_a_folder_that_cannot_be_used_is_one_line_before_any_run(tmp_path, capsys):
    from ge.experiments import main

    quick = ["--set", "run.population=8", "--set", "run.generations=1",
             "--set", "evaluation.validation_episodes=2"]
    command = ["recon", "--config", "ge/configs/quickstart.toml", "--seeds", "1",
               "--out", str(tmp_path), "--test-seeds", *quick]
    assert main(command) == 0
    capsys.readouterr()
    folder = tmp_path / "recon" / "seed1"
    for more, says in [([], f"error: {folder}: holds a run already; pass --reuse"),
                       (["--reuse", "--set", "variation.mutation_prob=0.5"],
                        f"error: {folder}: the run was evolved from another config"
                        f" (ge/configs/quickstart.toml; variation.mutation_prob: ")]:
        assert main(command + more) == 2
        err = capsys.readouterr().err
        assert err.startswith(says) and err.count("\n") == 1
    (folder / "summary.json").unlink()  # as a killed run leaves it
    assert main(command + ["--reuse"]) == 2
    assert capsys.readouterr().err.startswith(f"error: {folder}: holds an unfinished run")


def test_the_workers_end_when_the_experiment_is_killed(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    import psutil

    config = tmp_path / "long.toml"
    config.write_text('[run]\nseed = 1\npopulation = 30\ngenerations = 100000\n'
                      '[grammar]\nfile = "santafe"\n[init]\nmax_size = 20\nmax_depth = 8\n'
                      '[fitness]\nkind = "santafe"\n')
    parent = subprocess.Popen([sys.executable, "-m", "ge.experiments", "santafe", "--config",
                               str(config), "--seeds", "1", "--out", str(tmp_path / "out")])
    workers = []
    try:
        run = tmp_path / "out" / "santafe" / "seed1" / "generations.jsonl"
        deadline = time.monotonic() + 120
        while not run.is_file() and time.monotonic() < deadline:  # a worker is evolving
            time.sleep(0.2)
        workers = psutil.Process(parent.pid).children(recursive=True)
        assert run.is_file() and workers
        parent.send_signal(signal.SIGTERM)
        parent.wait(timeout=30)
        _, alive = psutil.wait_procs(workers, timeout=30)
        assert not alive
    finally:
        parent.kill()
        for worker in workers:  # only when the test fails: never leave an evolution running
            if worker.is_running():
                worker.kill()
