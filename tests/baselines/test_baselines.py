"""Baseline trees fly; the comparison and held-out variants are reproducible and correct."""

from __future__ import annotations

import json

import gymnasium as gym
import pytest

import bt
import recon_env
from baselines import list_trees, load_tree
from baselines.compare import (
    Entry,
    compare,
    load_entries,
    load_entry,
    main,
    play,
    scenario_list,
    wilson,
)
from recon_env.variants import scenario_variant
from recon_env.world import OUTCOMES

SCENARIOS = recon_env.list_scenarios()


def test_shipped_trees():
    names = list_trees()
    assert "baseline" in names and len([n for n in names if n.startswith("variant_")]) == 4
    for name in names:
        tree = bt.parse(load_tree(name), recon_env.vocabulary(), source=name)
        assert bt.complexity(tree) > 5


@pytest.mark.parametrize("name", list_trees())
def test_each_tree_flies_every_scenario(name):
    outcomes = {}
    for sc in SCENARIOS:
        mission = play(load_tree(name), recon_env.load_scenario(sc), "kinematic", 0)
        assert mission.outcome in OUTCOMES
        outcomes[sc] = mission.outcome
    if name == "baseline":
        assert outcomes["scenario1"] == "success"


def test_reset_on_tick_placement_matters():
    """The thesis compared baselines differing only in reset-on-tick decorators: so do we.
    Without resets the memory fallback keeps flying a branch whose guard no longer holds."""
    sc = recon_env.load_scenario("scenario3")
    wins = {name: sum(play(load_tree(name), sc, "kinematic", seed).outcome == "success"
                      for seed in range(6))
            for name in ("variant_a_no_reset", "variant_c_priority_reset")}
    assert wins["variant_a_no_reset"] == 0 and wins["variant_c_priority_reset"] >= 2


def test_classify_first_classifies_a_guarded_target():
    """Variant 100 of scenario1 puts the target inside a SAM site's engagement ring: the chosen
    baseline breaks away from the trackers and comes home unclassified when its fuel runs low,
    classify_first orbits the target first and brings the report home."""
    sc = recon_env.load_scenario("scenario1~100")
    base, first = (play(load_tree(name), sc, "kinematic", 100)
                   for name in ("baseline", "classify_first"))
    assert base.target_guarded_by == first.target_guarded_by == "sam-extra"
    assert (base.outcome, base.classified) == ("aborted", False)
    assert first.outcome == "success"


def test_wilson_interval():
    lo, hi = wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-3) and hi == pytest.approx(0.7634, abs=1e-3)
    assert wilson(10, 10)[1] == pytest.approx(1.0) and wilson(0, 10)[0] == pytest.approx(0.0)
    assert wilson(10, 10)[0] == pytest.approx(0.7225, abs=1e-3)


def test_heldout_variants_are_reproducible_and_different():
    base = recon_env.load_scenario("scenario3")
    v1, v1b, v2 = scenario_variant(base, 1), scenario_variant(base, 1), scenario_variant(base, 2)
    assert v1 == v1b and v1 != v2
    assert v1.search_area != base.search_area
    assert all(g1.east != g0.east for g1, g0 in zip(v1.ground_threats, base.ground_threats,
                                                    strict=False))
    env = gym.make("Recon-v0", scenario=v1)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    # by name: NAME~K is variant K, so a GE config can train on a family of variants
    assert recon_env.load_scenario("scenario3~1") == v1
    assert gym.make("Recon-v0", scenario="scenario3~2").unwrapped.scenario.search_area == \
        v2.search_area
    with pytest.raises(recon_env.ScenarioError, match="whole number"):
        recon_env.load_scenario("scenario3~x")


def test_compare_same_seeds_serial_and_pool():
    entries = [Entry("baseline", load_tree("baseline")),
               Entry("b", load_tree("variant_b_root_reset"))]
    scenarios = scenario_list(["scenario2"], heldout=2)
    serial = compare(entries, scenarios, [0, 1, 2], ["kinematic"], workers=1)
    pooled = compare(entries, scenarios, [0, 1, 2], ["kinematic"], workers=2)
    assert serial == pooled
    assert [r["scenario"] for r in serial] == ["scenario2", "scenario2 held-out (x2)"] * 2
    assert serial[1]["episodes"] == 6
    for r in serial:
        assert sum(r[f"n_{k}"] for k in ("success", "shot_down", "crashed", "fuel_out",
                                         "timeout", "other")) == r["episodes"]


def test_rows_count_episodes_with_a_guarded_target():
    # Variant 100 of scenario1 adds a SAM site; on seed 100 the target lies in its engagement
    # ring (the baseline runs dry there), on seeds 101-103 it does not.
    rows = compare([Entry("baseline", load_tree("baseline"))],
                   [("v", recon_env.load_scenario("scenario1~100"), None)], [100, 101, 102, 103],
                   ["kinematic"])
    assert (rows[0]["n_guarded"], rows[0]["n_guarded_success"]) == (1, 0)
    assert rows[0]["n_success"] == 3


def test_held_out_variants_can_play_their_own_seeds():
    entries = [Entry("baseline", load_tree("baseline"))]
    rows = compare(entries, scenario_list(["scenario1"], heldout=3, heldout_seeds=[0]), [0, 1],
                   ["kinematic"])
    assert [(r["scenario"], r["episodes"]) for r in rows] == [
        ("scenario1", 2), ("scenario1 held-out (x3)", 3)]
    same = compare(entries, scenario_list(["scenario1"], heldout=3), [0], ["kinematic"])
    assert same[1] == rows[1]  # seed 0 of each variant either way
    with pytest.raises(SystemExit):
        main(["--trees", "baseline", "--heldout", "1", "--heldout-seeds", "0"])


def test_cli_writes_tables_and_reads_run_folders(tmp_path, capsys):
    run = tmp_path / "run1"
    run.mkdir()
    (run / "summary.json").write_text(json.dumps({
        "best_phenotype": "follow_route", "tree": {"pruned": "sequence(follow_route, climb)"}}))
    assert load_entry(str(run)).text == "sequence(follow_route, climb)"
    trimmed = tmp_path / "run2"
    trimmed.mkdir()
    (trimmed / "summary.json").write_text(json.dumps({
        "best_phenotype": "follow_route", "tree": {"pruned": "sequence(follow_route, climb)",
                                                   "trimmed": "climb"}}))
    assert load_entry(str(trimmed)).text == "climb"
    evolved = load_entry(f"{trimmed}@evolved")  # the tree as evolved, beside the shipped one
    assert (evolved.name, evolved.text) == ("run2 (as evolved)", "follow_route")
    with pytest.raises(FileNotFoundError, match="@evolved follows a ge run folder"):
        load_entry("baseline@evolved")
    main(["--trees", "baseline", str(run), "--scenarios", "scenario1", "--seeds", "2",
          "--workers", "1", "--out", str(tmp_path / "out")])
    md = (tmp_path / "out" / "compare.md").read_text()
    assert "run1 (evolved)" in md and "| baseline | scenario1 |" in md
    assert (tmp_path / "out" / "compare.csv").read_text().startswith("tree,scenario")
    assert "written:" in capsys.readouterr().out


def test_run_folders_of_the_same_name_are_named_apart(tmp_path, capsys):
    specs = []
    for arm, tree in (("lexicase", "climb"), ("kind_mean", "follow_route")):
        run = tmp_path / arm / "gen:default~all" / "seed1"
        run.mkdir(parents=True)
        (run / "summary.json").write_text(json.dumps({"best_phenotype": tree}))
        specs.append(str(run))
    entries = load_entries(["baseline", *specs])
    assert [e.name for e in entries] == ["baseline", "lexicase/gen:default~all/seed1 (evolved)",
                                         "kind_mean/gen:default~all/seed1 (evolved)"]
    assert [e.text for e in entries[1:]] == ["climb", "follow_route"]
    assert [e.name for e in load_entries([specs[0], f"{specs[0]}@evolved", f"{specs[1]}@evolved"])
            ] == ["seed1 (evolved)", "lexicase/gen:default~all/seed1 (as evolved)",
                  "kind_mean/gen:default~all/seed1 (as evolved)"]
    files = []
    for arm in ("a", "b"):
        (tmp_path / arm).mkdir()
        files.append(tmp_path / arm / "pick.bt")
        files[-1].write_text("climb\n")
    assert [e.name for e in load_entries([str(f) for f in files])] == ["a/pick.bt", "b/pick.bt"]
    assert main(["--trees", specs[0], "baseline", specs[0], "--scenarios", "scenario1"]) == 2
    assert capsys.readouterr().err.strip() == f"error: {specs[0]}: given twice in --trees"
    same = str(tmp_path / "lexicase" / "." / "gen:default~all" / "seed1")
    assert main(["--trees", specs[0], same, "--scenarios", "scenario1"]) == 2
    assert capsys.readouterr().err.strip() == f"error: {same}: given twice in --trees"


def test_unknown_tree_is_a_clear_error():
    with pytest.raises(FileNotFoundError, match="not a shipped baseline"):
        load_entry("no_such_tree")


def test_chosen_baseline_flies_like_variant_b():
    """The chosen baseline is variant B (reset at the root) written with reactive nodes."""
    env = gym.make("Recon-v0", scenario="scenario3")
    vocab = env.unwrapped.vocabulary
    chosen = bt.BTPolicy(load_tree("baseline"), vocab)
    variant = bt.BTPolicy(load_tree("variant_b_root_reset"), vocab)
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        chosen.reset()
        variant.reset()
        done = False
        while not done:
            a = chosen(obs)
            assert list(a) == list(variant(obs))
            obs, _, term, trunc, _ = env.step(a)
            done = term or trunc
    assert bt.complexity(bt.parse(load_tree("baseline"))) < bt.complexity(
        bt.parse(load_tree("variant_b_root_reset")))


@pytest.mark.parametrize(("flag", "folder"), [("--suite", "suite"),
                                              ("--validation-set", "validation")])
def test_compare_flies_a_handwritten_set_with_a_pooled_row(tmp_path, flag, folder):
    import csv

    from recon_env.handwritten import SUITE, VALIDATION

    scenarios = {"suite": SUITE, "validation": VALIDATION}[folder].load()
    assert main(["--trees", "baseline", flag, "--seeds", "1", "--first-seed", "1000000",
                 "--workers", "1", "--quiet", "--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "compare.csv").open()))
    assert [r["scenario"] for r in rows] == [sc.name for sc in scenarios] + [
        f"{folder} v1 (all {len(scenarios)})"]
    assert int(rows[-1]["episodes"]) == len(scenarios)
    assert sum(int(r["n_success"]) for r in rows[:-1]) == int(rows[-1]["n_success"])
    episodes = list(csv.DictReader((tmp_path / "episodes.csv").open()))
    assert {r["kind"] for r in episodes} == {sc.kind for sc in scenarios}
    assert {r["seed"] for r in episodes} == {"1000000"}


def test_compare_flies_the_validation_set_only_on_its_own_seeds(tmp_path, capsys):
    assert main(["--trees", "baseline", "--validation-set", "--suite", "--seeds", "50",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(
        "error: --validation-set flies episode seeds 1000000-1999999 (recon_env.seeds")
    assert "not 0-49: set --first-seed (a designation: 1100000)" in err
    assert not (tmp_path / "compare.csv").exists()


def test_the_gym_loop_and_the_compiled_runner_write_the_same_episodes(tmp_path):
    from baselines.compare import _RUNNERS

    argv = ["--trees", "baseline", "classify_first", "--suite", "--seeds", "3", "--workers",
            "1", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "fast")]) == 0
    assert any(runner is not None for _, runner in _RUNNERS.values())  # the runner flew
    assert main([*argv, "--gym-loop", "--out", str(tmp_path / "gym")]) == 0
    fast, gym = ((tmp_path / d / "episodes.csv").read_text() for d in ("fast", "gym"))
    assert fast == gym and fast.count("\n") == 1 + 2 * 15 * 3


def test_generated_draws_fly_draw_k_on_seed_k_in_one_pooled_row(tmp_path):
    import csv

    assert main(["--trees", "baseline", "--generated", "hard:1000000:6", "--workers", "1",
                 "--quiet", "--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "compare.csv").open()))
    assert [(r["scenario"], r["episodes"]) for r in rows] == [("gen:hard 1000000-1000005", "6")]
    episodes = list(csv.DictReader((tmp_path / "episodes.csv").open()))
    assert [(e["scenario"], e["seed"]) for e in episodes] == [
        (f"gen:hard~{k}", str(k)) for k in range(1000000, 1000006)]


def test_several_generated_sets_get_a_row_pooling_them_all(tmp_path):
    import csv

    assert main(["--trees", "baseline", "--generated", "hard:1000000:3", "easy:1000000:2",
                 "--workers", "1", "--quiet", "--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader((tmp_path / "compare.csv").open()))
    assert [(r["scenario"], r["episodes"]) for r in rows] == [
        ("gen:hard 1000000-1000002", "3"), ("gen:easy 1000000-1000001", "2"),
        ("gen: all 2 sets", "5")]
    assert int(rows[-1]["n_success"]) == sum(int(r["n_success"]) for r in rows[:-1])


@pytest.mark.parametrize("spec", ["hard", "hard:10", "hard:x:5", "hard:10:0"])
def test_a_bad_draw_spec_is_a_usage_error(spec):
    with pytest.raises(SystemExit) as info:
        main(["--generated", spec])
    assert info.value.code == 2


def test_pivot_has_a_column_per_tree_and_a_row_per_scenario_and_model():
    from baselines.compare import to_pivot

    rows = compare([load_entry("baseline"), load_entry("classify_first")],
                   scenario_list(["scenario1"], 0), [0, 1], ["kinematic"])
    lines = to_pivot(rows).splitlines()
    assert lines[0] == "| scenario | model | n | baseline | classify_first |"
    assert lines[2].startswith("| scenario1 | kinematic | 2 | 1.00 (0.34-1.00) | ")
    assert len(lines) == 3


@pytest.mark.parametrize("argv,needle", [
    (["--trees", "nosuchtree"], "nosuchtree: no such tree file"),
    (["--scenarios", "nosuch"], "nosuch: no such scenario file"),
    (["--scenarios", "gen:nosuch~1"], "nosuch"),
])
def test_compare_names_a_users_mistake_in_one_line(argv, needle, capsys, tmp_path):
    assert main([*argv, "--seeds", "1", "--workers", "1", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_compare_reports_a_tree_syntax_error_with_file_line_and_column(capsys, tmp_path):
    bad = tmp_path / "bad.bt"
    bad.write_text("reactive_sequence(follow_route,\n  oops(")
    assert main(["--trees", str(bad), "--scenarios", "scenario1", "--seeds", "1",
                 "--workers", "2", "--out", str(tmp_path)]) == 2
    assert f"{bad}:2:3: expected a node kind" in capsys.readouterr().err


@pytest.mark.parametrize("flag,value", [("--seeds", "0"), ("--first-seed", "-1"),
                                        ("--heldout", "-2"), ("--workers", "-1"),
                                        ("--heldout-seeds", "0")])
def test_compare_refuses_bad_counts_at_the_command_line(flag, value, capsys):
    with pytest.raises(SystemExit) as info:
        main([flag, value])
    assert info.value.code == 2 and f"argument {flag}: expected at least" in capsys.readouterr().err
