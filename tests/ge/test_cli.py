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
    assert "pruned:" in capsys.readouterr().out
