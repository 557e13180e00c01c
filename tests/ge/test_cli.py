"""The command line end to end on a tiny Santa Fe run."""

import json

import pytest

from ge.cli import main

CONFIG = """
[run]
seed = 2
population = 30
generations = 3
[grammar]
file = "santafe"
[init]
max_size = 20
max_depth = 8
[fitness]
kind = "santafe"
"""


def test_evolve_writes_log_summary_and_plot(tmp_path, capsys):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(CONFIG)
    out = tmp_path / "out"
    assert main(["evolve", "--config", str(cfg), "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "best tree:" in printed and str(out / "progress.png") in printed
    lines = (out / "generations.jsonl").read_text().splitlines()
    assert [json.loads(x)["generation"] for x in lines] == [0, 1, 2, 3]
    csv_rows = (out / "generations.csv").read_text().splitlines()
    assert len(csv_rows) == 5 and csv_rows[0].startswith("generation,best,mean")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 2 and summary["best_phenotype"] in printed
    assert summary["selected_on"] == "training" and "validation" not in summary
    assert (out / "progress.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_config_exits_with_a_message(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(CONFIG + "\n[selection]\nsize = 3\n")
    assert main(["evolve", "--config", str(cfg), "--out", str(tmp_path / "o")]) == 2
    assert "bad.toml: [selection] unknown key 'size'" in capsys.readouterr().err


@pytest.mark.slow
def test_quickstart_config_runs_and_finds_a_mission_tree(tmp_path, capsys):
    out = tmp_path / "qs"
    assert main(["evolve", "--config", "ge/configs/quickstart.toml", "--out", str(out),
                 "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["best_extra"]["success_rate"] == 1.0
    printed = capsys.readouterr().out
    assert "pruned:" in printed
    won = int(printed.strip().splitlines()[-1].split(":")[1].split(" of ")[0])
    assert won >= 18, f"the quick start's tree succeeds on {won} of 20 unseen seeds"


ROLLOUT = """
[run]
seed = 3
population = 8
generations = 1
[grammar]
file = "recon"
max_depth = 20
[init]
min_size = 12
max_size = 30
max_depth = 12
[evaluation]
episodes = 1
seed = 100
[fitness]
kind = "rollout"
scenarios = ["scenario1"]
trim = false
"""


def test_describe_trims_a_finished_run_again(tmp_path, capsys):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(ROLLOUT)
    out = tmp_path / "run"
    assert main(["evolve", "--config", str(cfg), "--out", str(out), "--quiet"]) == 0
    before = json.loads((out / "summary.json").read_text())
    assert "pruned" in before["tree"] and "trimmed" not in before["tree"]
    capsys.readouterr()
    assert main(["describe", str(out)]) == 0
    after = json.loads((out / "summary.json").read_text())
    assert after["tree"]["pruned"] == before["tree"]["pruned"]
    assert after["tree"]["trimmed"] in capsys.readouterr().out
    assert "trimmed: " in (out / "best.txt").read_text()
    assert {k: v for k, v in after.items() if k != "tree"} == {
        k: v for k, v in before.items() if k != "tree"}


def test_describe_names_a_folder_that_is_not_a_finished_run(tmp_path, capsys):
    assert main(["describe", str(tmp_path)]) == 2
    assert f"{tmp_path}: a finished run folder needs summary.json" in capsys.readouterr().err


def test_help_names_the_command_it_was_called_by_and_shows_no_rst(monkeypatch, capsys):
    import sys

    monkeypatch.setattr(sys, "argv", ["/usr/bin/recon-evolve", "--help"])
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert out.startswith("usage: recon-evolve") and "``" not in out


def test_an_out_that_is_a_file_or_unwritable_is_one_line(tmp_path, capsys):
    import os

    target = tmp_path / "file"
    target.write_text("keep")
    assert main(["evolve", "--config", "santafe", "--out", str(target), "--quiet",
                 "--generations", "1"]) == 2
    assert "is a file, not an output folder" in capsys.readouterr().err
    assert target.read_text() == "keep"
    locked = tmp_path / "ro"
    locked.mkdir()
    os.chmod(locked, 0o500)
    try:
        if os.access(locked, os.W_OK):  # root writes anyway: nothing to test here
            return
        assert main(["evolve", "--config", "santafe", "--out", str(locked / "run"), "--quiet",
                     "--generations", "1"]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ") and "Permission denied" in err and err.count("\n") == 1
    finally:
        os.chmod(locked, 0o700)


def test_a_bad_grammar_fails_before_the_folder_is_touched(tmp_path, capsys):
    bad = tmp_path / "bad.bnf"
    bad.write_text("<s> ::= <t>\n")
    config = tmp_path / "c.toml"
    config.write_text(f'[grammar]\nfile = "{bad}"\n[fitness]\nkind = "santafe"\n')
    out = tmp_path / "run"
    assert main(["evolve", "--config", str(config), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bad.bnf" in err and "generations" not in err  # no progress bar was started
    assert not out.exists()


def test_a_finished_run_goes_on_to_more_generations_as_if_planned(tmp_path, capsys):
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(CONFIG)
    out, straight = tmp_path / "out", tmp_path / "straight"
    assert main(["evolve", "--config", str(cfg), "--out", str(out), "--quiet"]) == 0
    assert main(["evolve", "--resume", str(out), "--generations", "2", "--quiet"]) == 2
    assert "--generations 2 is below the 3 generations" in capsys.readouterr().err
    assert main(["evolve", "--resume", str(out), "--generations", "5", "--quiet"]) == 0
    assert main(["evolve", "--config", str(cfg), "--out", str(straight), "--generations", "5",
                 "--quiet"]) == 0

    def log(run):
        return [{k: v for k, v in json.loads(x).items() if k != "wall_time"}
                for x in (run / "generations.jsonl").read_text().splitlines()]

    assert [r["generation"] for r in log(out)] == list(range(6))
    assert log(out) == log(straight)
    assert json.loads((out / "summary.json").read_text())["generations"] == 5
