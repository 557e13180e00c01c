"""baselines.breakdown splits generator episodes by template, and compare writes its table."""

from __future__ import annotations

import pytest

from baselines import breakdown
from baselines.compare import main as compare_main

EPISODES = [
    ("a", "kinematic", "default:none+patrol_near_home", "success"),
    ("a", "kinematic", "hard:guarded_target+none", "shot_down"),
    ("a", "kinematic", "hard:guarded_target+patrol_near_home", "success"),
    ("a", "kinematic", "sam_belt_wide", "success"),  # a suite file: not a generator draw
    ("b", "kinematic", "default:none+patrol_near_home", "timeout"),
]


def test_a_tally_counts_each_episode_once_per_table():
    a, b = breakdown.tally(EPISODES)
    assert (a.tree, a.episodes, a.success, a.shot_down) == ("a", 3, 2, 1)
    assert a.by_template == {"ground none": [1, 1], "ground guarded_target": [1, 2],
                             "air patrol_near_home": [2, 2], "air none": [0, 1]}
    assert (b.tree, b.episodes, b.success) == ("b", 1, 0)
    table = breakdown.to_markdown([a, b]).splitlines()
    assert table[0] == ("| tree | model | episodes | success | shot down | ground none | "
                        "ground guarded_target | air none | air patrol_near_home |")
    assert table[2] == ("| a | kinematic | 3 | 0.667 | 1 | 1.00 (1) | 0.50 (2) | 0.00 (1) "
                        "| 1.00 (2) |")
    assert table[3] == "| b | kinematic | 1 | 0.000 | 0 | 0.00 (1) | - | - | 0.00 (1) |"


def test_compare_writes_the_table_of_its_episodes_and_the_cli_reads_it_again(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert compare_main(["--trees", "baseline", "classify_first", "--generated",
                         "hard:1000000:4", "easy:1000000:3", "--workers", "1", "--quiet",
                         "--out", str(out)]) == 0
    written = (out / "by_template.md").read_text()
    assert written in capsys.readouterr().out
    rows = written.splitlines()[2:]
    assert [r.split(" | ")[2] for r in rows] == ["7", "7"]  # both sets pooled, per tree
    assert breakdown.main([str(out / "episodes.csv")]) == 0
    assert capsys.readouterr().out == written
    # a later flight without generator draws leaves no table of episodes it did not fly
    assert compare_main(["--trees", "baseline", "--scenarios", "scenario1", "--seeds", "1",
                         "--workers", "1", "--quiet", "--out", str(out)]) == 0
    assert not (out / "by_template.md").exists()


@pytest.mark.parametrize("content, says", [
    (None, "No such file or directory"),
    ("tree,seed\nbaseline,0\n", "not an episodes.csv of baselines.compare (no column "
                                "flight_model, kind, outcome)"),
    ("tree,flight_model,kind,outcome\nbaseline,kinematic,scenario1,success\n",
     "no episode on a generator draw"),
    ("tree,flight_model,kind,outcome\nbaseline,kinematic\n", "line 2: too few fields"),
])
def test_a_file_that_cannot_be_read_is_one_line_and_exit_2(tmp_path, capsys, content, says):
    path = tmp_path / "episodes.csv"
    if content is not None:
        path.write_text(content)
    assert breakdown.main([str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}") and says in err and err.count("\n") == 1
