"""python -m ge plot: redraw a run's plot from its JSONL log."""

from __future__ import annotations

import json

from ge.cli import main


def record(g: int, success: float) -> dict:
    return {"generation": g, "best": 1.0 + g, "mean": 0.5 + g, "median": 0.5,
            "best_so_far": 1.0 + g, "success_rate": success, "complexity_best": 9,
            "complexity_mean": 11.0, "depth_best": 3, "depth_mean": 3.5}


def test_plot_redraws_from_the_log(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    (run / "generations.jsonl").write_text(
        "\n".join(json.dumps(record(g, 0.1 * g)) for g in range(4)) + "\n")
    assert main(["plot", str(run)]) == 0
    png = run / "progress.png"
    assert png.read_bytes()[:4] == b"\x89PNG" and f"plot: {png}" in capsys.readouterr().out
    assert main(["plot", str(run / "generations.jsonl"), "--out", str(tmp_path / "x.png")]) == 0
    assert (tmp_path / "x.png").is_file()


def test_plot_errors_name_the_file(tmp_path, capsys):
    assert main(["plot", str(tmp_path)]) == 2
    assert "no such run log" in capsys.readouterr().err
    bad = tmp_path / "generations.jsonl"
    bad.write_text(json.dumps(record(0, 0.0)) + "\n{oops\n")
    assert main(["plot", str(bad)]) == 2
    assert "line 2" in capsys.readouterr().err


def test_plot_overlays_several_runs(tmp_path, capsys):
    runs = []
    for k, n in enumerate((4, 6)):
        run = tmp_path / f"seed{k}"
        run.mkdir()
        (run / "generations.jsonl").write_text(
            "\n".join(json.dumps(record(g, 0.1 * g * (k + 1))) for g in range(n)) + "\n")
        runs.append(str(run))
    assert main(["plot", *runs]) == 2
    assert "needs --out" in capsys.readouterr().err
    out = tmp_path / "both.png"
    assert main(["plot", *runs, "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
