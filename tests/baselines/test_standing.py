"""baselines.standing judges trees against the better reference as issue 23's goal does."""

from __future__ import annotations

import pytest

from baselines import standing


def flights(tree, model, rates):
    """Ten episodes a row, ``rates[row]`` of them successes."""
    return [(tree, row, model, "success" if k < won else "shot_down", row, str(k))
            for row, won in rates.items() for k in range(10)]


EPISODES = (flights("baseline", "kinematic", {"f1": 10, "f2": 8, "f3": 2})
            + flights("classify_first", "kinematic", {"f1": 9, "f2": 9, "f3": 3})
            + flights("pick", "kinematic", {"f1": 10, "f2": 10, "f3": 2})
            + flights("lucky", "kinematic", {"f1": 6, "f2": 10, "f3": 10}))


def test_the_lead_is_over_the_better_reference_and_the_gaps_over_each_rows_best():
    pick, lucky = standing.standings(EPISODES, ["baseline", "classify_first"])
    assert (pick.tree, pick.episodes) == ("pick", 30)
    assert pick.success == pytest.approx(22 / 30)
    assert pick.lead == pytest.approx(1 / 30)  # both references score 21 of 30
    assert pick.level and (pick.worst_row, pick.far_behind) == ("f3", ())
    assert pick.worst_gap == pytest.approx(-0.1)  # f3: 0.2 against classify_first's 0.3
    assert lucky.lead == pytest.approx(26 / 30 - 21 / 30) and lucky.level
    assert (lucky.worst_row, lucky.far_behind) == ("f1", ("f1",))  # 0.4 behind baseline's 1.0
    assert not standing.standings(EPISODES, ["baseline", "classify_first"], margin=-0.05)[0].level


def test_each_flight_model_is_judged_alone():
    more = EPISODES + flights("baseline", "jsbsim", {"f1": 5}) + flights("pick", "jsbsim",
                                                                          {"f1": 4})
    found = standing.standings(more, ["baseline"])
    assert [(s.tree, s.flight_model) for s in found] == [
        ("classify_first", "kinematic"), ("pick", "kinematic"), ("lucky", "kinematic"),
        ("pick", "jsbsim")]
    assert found[-1].lead == pytest.approx(-0.1) and found[-1].level is False
    text = standing.to_markdown(found, ["baseline"])
    assert "jsbsim: 0 of 1 level; success median 0.400 (0.400-0.400)" in text
    # classify_first 21, pick 22 and lucky 26 of 30
    assert "kinematic: 3 of 3 level; success median 0.733 (0.700-0.867)" in text


@pytest.mark.parametrize("episodes, against, says", [
    (flights("pick", "kinematic", {"f1": 1}), ["baseline"], "baseline: no kinematic episodes"),
    (flights("baseline", "kinematic", {"f1": 1, "f2": 1}) + flights("pick", "kinematic",
                                                                     {"f1": 1}),
     ["baseline"], "pick: flew other rows than the references on kinematic"),
    (flights("baseline", "kinematic", {"f1": 1}) + flights("classify_first", "kinematic",
                                                            {"f2": 1}),
     ["baseline", "classify_first"], "classify_first: flew other rows than baseline on kinematic"),
    (flights("baseline", "kinematic", {"f1": 1}) * 2, ["baseline"],
     "baseline: kinematic episode f1 seed 0 is given twice"),
])
def test_trees_that_cannot_be_judged_are_named(episodes, against, says):
    with pytest.raises(standing.StandingError, match=says):
        standing.standings(episodes, against)


def test_the_cli_reads_several_files_as_one(tmp_path, capsys):
    header = "tree,scenario,pooled_as,flight_model,outcome,seed\n"
    (tmp_path / "refs.csv").write_text(header + "baseline,f1,f1,jsbsim,success,0\n"
                                       "baseline,f1,f1,jsbsim,timeout,1\n")
    (tmp_path / "pick.csv").write_text(header + "pick,f1,f1,jsbsim,success,0\n"
                                       "pick,f1,f1,jsbsim,success,1\n")
    assert standing.main([str(tmp_path / "pick.csv"), str(tmp_path / "refs.csv"),
                          "--against", "baseline"]) == 0
    out = capsys.readouterr().out
    assert "| pick | jsbsim | 2 | 1.000 | +0.500 | yes | f1 (+0.50) | - |" in out
    assert standing.main([str(tmp_path / "refs.csv"), "--against", "baseline"]) == 2
    refs = tmp_path / "refs.csv"
    assert capsys.readouterr().err == f"error: {refs}: no tree besides the references\n"
    assert standing.main([str(tmp_path / "pick.csv"), "--against", "baseline"]) == 2
    assert capsys.readouterr().err == "error: baseline: no jsbsim episodes of this reference tree\n"


def test_references_in_reads_only_the_references_from_its_files(tmp_path, capsys):
    header = "tree,scenario,pooled_as,flight_model,outcome,seed\n"
    (tmp_path / "refs.csv").write_text(header + "baseline,f1,f1,jsbsim,timeout,0\n"
                                       "seed5 (evolved),f1,f1,jsbsim,timeout,0\n")
    (tmp_path / "pick.csv").write_text(header + "seed5 (evolved),f1,f1,jsbsim,success,0\n")
    files = [str(tmp_path / "pick.csv"), str(tmp_path / "refs.csv")]
    assert standing.main([*files, "--against", "baseline"]) == 2
    assert "seed5 (evolved): jsbsim episode f1 seed 0 is given twice" in capsys.readouterr().err
    assert standing.main([files[0], "--references-in", files[1], "--against", "baseline"]) == 0
    assert "| seed5 (evolved) | jsbsim | 1 | 1.000 | +1.000 | yes |" in capsys.readouterr().out
