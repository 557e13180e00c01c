"""The experiment report generator, end to end on a tiny GE run."""

from __future__ import annotations

import pytest

import bt
from baselines import load_tree
from baselines.report import (
    ExperimentError,
    load_experiment,
    main,
    pick_run,
    training_scenario,
    tree_picture,
    verdict,
)

TINY_GE = """
[run]
seed = 1
population = 8
generations = 1
out = "unused"
workers = 1
progress = false
[grammar]
file = "recon"
max_depth = 20
[init]
method = "ptc2"
min_size = 8
max_size = 20
max_depth = 10
[evaluation]
episodes = 1
seed = 5
[fitness]
kind = "rollout"
scenarios = ["scenario1"]
"""


def test_report_end_to_end(tmp_path, capsys):
    (tmp_path / "tiny.toml").write_text(TINY_GE)
    exp = tmp_path / "exp.toml"
    exp.write_text(f"""
[experiment]
name = "tiny"
title = "Tiny experiment"
ge_config = "{tmp_path / 'tiny.toml'}"
ge_seeds = [1, 2]
eval_seeds = 2
heldout = 1
heldout_seeds = 1
out = "{tmp_path / 'results'}"
report = "{tmp_path / 'docs' / 'tiny.md'}"
""")
    assert main(["--config", str(exp), "--workers", "1"]) == 0
    report = (tmp_path / "docs" / "tiny.md").read_text()
    assert "# Tiny experiment" in report and "## Verdict" in report
    assert "| baseline | scenario1 | kinematic | 2 |" in report
    assert "| baseline | scenario1 held-out (x1) | kinematic | 1 |" in report
    assert "ge-seed1 (evolved)" in report and "ge-seed2 (evolved)" in report
    assert "simplified, pruned and trimmed; picked on" in report
    assert (tmp_path / "docs" / "tiny_progress.png").read_bytes()[:4] == b"\x89PNG"
    # --reuse reads the runs instead of evolving again
    mtime = (tmp_path / "results" / "tiny" / "ge-seed1" / "summary.json").stat().st_mtime
    assert main(["--config", str(exp), "--workers", "1", "--reuse"]) == 0
    assert (tmp_path / "results" / "tiny" / "ge-seed1" / "summary.json").stat().st_mtime == mtime
    assert "report:" in capsys.readouterr().out
    # without --reuse or --overwrite the finished runs are refused, one line and exit 2
    assert main(["--config", str(exp), "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert "ge-seed1: holds a run already; pass --reuse to read it" in err


def test_bad_experiment_config(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[experiment]\nname = "x"\ntitle = "t"\nge_config = "q"\nge_seeds = [1]\n'
                   'colour = "red"\n')
    with pytest.raises(ExperimentError, match=r"bad\.toml.*unknown key\(s\) colour"):
        load_experiment(bad)
    bad.write_text('[experiment]\nname = "x"\ntitle = "t"\nge_config = "q"\nge_seeds = [1]\n'
                   'heldout_seeds = -1\n')
    with pytest.raises(ExperimentError, match=r"bad\.toml.*heldout_seeds >= 0"):
        load_experiment(bad)
    with pytest.raises(ExperimentError, match="no such experiment config"):
        load_experiment(tmp_path / "none.toml")


def test_a_bad_experiment_is_one_line_and_exit_2(tmp_path, capsys):
    none = tmp_path / "none.toml"
    assert main(["--config", str(none)]) == 2
    assert capsys.readouterr().err == f"error: {none}: no such experiment config\n"


@pytest.mark.parametrize("n", [1, 2, 3])
def test_shipped_experiments_load(n):
    from ge.config import load_config

    exp = load_experiment(f"experiment{n}")
    cfg = load_config(exp.ge_config)
    assert training_scenario(exp) == f"scenario{n}"
    assert exp.report == f"docs/experiments/experiment{n}.md"
    e = cfg.evaluation
    train = {k for g in range(cfg.run.generations + 1) for k in e.seeds(g)}
    assert not train & set(range(exp.eval_seeds))  # evaluated on seeds it never trained on
    assert max(train | set(e.validation_seeds())) < 1000  # nor on the held-out variants


def _row(tree: str, scenario: str, rate: float, low: float, high: float, nodes: int) -> dict:
    return {"tree": tree, "scenario": scenario, "flight_model": "jsbsim", "success_rate": rate,
            "success_ci_low": low, "success_ci_high": high, "mean_score": rate,
            "complexity": nodes}


def test_the_verdict_speaks_for_the_run_picked_on_validation_not_the_best_row():
    summaries = [{"best_fitness": 2.6, "best_extra": {"complexity": 7}},
                 {"best_fitness": 3.8, "best_extra": {"complexity": 22}},
                 {"best_fitness": 3.8, "best_extra": {"complexity": 13}}]
    assert pick_run(summaries) == 2  # best validation fitness, fewer nodes on the tie
    assert pick_run([{"best_fitness": None}, {"best_fitness": 0.1}]) == 1
    rows = [_row("baseline", "s held-out", 0.90, 0.85, 0.94, 24),
            _row("run-a (evolved)", "s held-out", 0.99, 0.96, 1.00, 7),  # lucky on the test rows
            _row("run-c (evolved)", "s held-out", 0.80, 0.74, 0.84, 13)]
    (line,) = verdict(rows, "run-c (evolved)", ["baseline"])
    assert "run-c (evolved), 13 nodes) loses to the best baseline (baseline" in line
    assert "0.80 vs 0.90" in line


def test_tree_drawn_as_text_without_graphviz_and_said(tmp_path, monkeypatch, capsys):
    def no_dot(dot_text, path):
        raise bt.GraphvizError("Graphviz's 'dot' program is not on PATH")

    monkeypatch.setattr(bt, "write_picture", no_dot)
    markdown = tree_picture(load_tree("baseline"), tmp_path / "x_baseline.png")
    assert markdown.startswith("```\n") and "reactive_fallback" in markdown
    assert "x_baseline.png drawn as text" in capsys.readouterr().err
