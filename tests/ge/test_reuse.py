"""Reusing a finished run: the evolution is kept, the final pick follows the current config."""

import dataclasses
import json

import pytest

import ge.run
from ge.checkpoint import latest_checkpoint
from ge.config import load_config
from ge.run import first_difference, reuse_run, run_evolution
from ge.runfolder import RunFolderError

QUICK = ("run.population=12", "run.generations=2", "run.workers=1", "run.progress=false",
         "evaluation.validation_episodes=2", "evaluation.validation_top=4")


def config(out, *more):
    return load_config("ge/configs/quickstart.toml", QUICK + more).with_overrides(out=str(out))


def no_evolution(*_, **__):
    raise AssertionError("the run must not be evolved or picked again")


def copy_run(run, out):
    for path in run.rglob("*"):
        if path.is_file():
            target = out / path.relative_to(run)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(path.read_bytes())
    return out


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    run_evolution(config(out))
    return out


def test_the_same_config_reads_the_summary(finished, monkeypatch):
    monkeypatch.setattr(ge.run, "run_evolution", no_evolution)
    assert reuse_run(config(finished)) == json.loads((finished / "summary.json").read_text())


def test_a_new_pick_keeps_the_evolution_and_matches_a_run_made_with_it(tmp_path, finished):
    out = copy_run(finished, tmp_path / "copy")
    before = json.loads((out / "summary.json").read_text())
    picked_again = reuse_run(config(out, "evaluation.validation_episodes=5"))
    assert picked_again["selected_on"] == "validation seeds 900-904"
    assert picked_again["wall_time"] == before["wall_time"]  # the generations' own: not evolved

    fresh = run_evolution(config(tmp_path / "fresh", "evaluation.validation_episodes=5"))
    timing = {"wall_time"}  # measured, so never the same twice
    assert ({k: v for k, v in picked_again.items() if k not in timing}
            == {k: v for k, v in fresh.summary.items() if k not in timing})  # same seed, same pick
    assert latest_checkpoint(out).config.evaluation.validation_episodes == 5


def test_reusing_again_after_a_new_pick_reads_it(tmp_path, finished, monkeypatch):
    out = copy_run(finished, tmp_path / "copy")
    cfg = config(out, "evaluation.validation_rule=\"one_se\"")
    reuse_run(cfg)
    monkeypatch.setattr(ge.run, "run_evolution", no_evolution)
    assert reuse_run(cfg) == json.loads((out / "summary.json").read_text())


def test_another_evolution_is_refused_naming_the_field(finished):
    with pytest.raises(RunFolderError, match="evolved from another config .*"
                                             "variation.mutation_prob: 0.05 in the run, 0.1 here"):
        reuse_run(config(finished, "variation.mutation_prob=0.1"))


def test_first_difference_walks_sections_and_settings():
    cfg = load_config("ge/configs/quickstart.toml")
    other = cfg.with_overrides(seed=cfg.run.seed + 1)
    assert first_difference(cfg, cfg) == ""
    seed = cfg.run.seed
    assert first_difference(cfg, other) == f"run.seed: {seed} in the run, {seed + 1} here"
    wider = dataclasses.replace(cfg, fitness=dataclasses.replace(
        cfg.fitness, settings={**cfg.fitness.settings, "episodes_extra": 1}))
    assert (first_difference(cfg, wider)
            == "fitness.settings.episodes_extra: None in the run, 1 here")


def test_an_unfinished_run_is_refused(tmp_path, finished):
    out = tmp_path / "unfinished"
    (out / "checkpoints").mkdir(parents=True)
    first = sorted((finished / "checkpoints").glob("gen-*.ckpt"))[0]
    (out / "checkpoints" / first.name).write_bytes(first.read_bytes())
    with pytest.raises(RunFolderError, match="stopped at generation 1 of 2"):
        reuse_run(config(out))


def test_the_grammar_counts_by_its_text_not_its_place(tmp_path, finished, monkeypatch):
    recon = load_config("ge/configs/quickstart.toml").grammar.file
    moved = tmp_path / "recon.bnf"
    moved.write_text(open(recon).read())
    monkeypatch.setattr(ge.run, "run_evolution", no_evolution)
    assert reuse_run(config(finished, f'grammar.file="{moved}"'))["seed"] == 1
    moved.write_text(open(recon).read() + "\n<unused> ::= sensor_wide\n")
    with pytest.raises(RunFolderError, match="evolved from another config") as refused:
        reuse_run(config(finished, f'grammar.file="{moved}"'))
    assert "grammar.file: " in str(refused.value) and len(str(refused.value)) < 400


def test_new_validation_scenarios_pick_again_without_evolving(tmp_path, finished):
    out = copy_run(finished, tmp_path / "copy")
    wider = 'fitness.validation_scenarios=["scenario1", "scenario2"]'
    picked_again = reuse_run(config(out, wider))
    assert picked_again["selected_on"] == "validation seeds 900-901 (scenario1, scenario2)"
    fresh = run_evolution(config(tmp_path / "fresh", wider))
    timing = {"wall_time"}
    assert ({k: v for k, v in picked_again.items() if k not in timing}
            == {k: v for k, v in fresh.summary.items() if k not in timing})
    assert fresh.summary["validation"] != json.loads(
        (finished / "summary.json").read_text())["validation"]  # flown on both scenarios
    pick = fresh.summary["validation"][0]["fitness"]  # the trim flies the pick's episodes
    assert fresh.summary["tree"]["pruned_fitness"].startswith(f"{pick:.4f} ")
    assert fresh.summary["tree"]["success on unseen seeds"].endswith("of 40")  # 20 per scenario


def test_the_same_pick_spelled_otherwise_reads_the_summary(tmp_path, monkeypatch):
    from recon_env.handwritten import VALIDATION

    def spelled(*names):
        return config(tmp_path / "run", "evaluation.validation_seed=1000000",
                      "evaluation.validation_episodes=1",
                      "fitness.validation_scenarios=[" + ", ".join(f'"{n}"' for n in names) + "]")

    run_evolution(spelled(*VALIDATION.names("v2")))
    monkeypatch.setattr(ge.run, "run_evolution", no_evolution)
    assert reuse_run(spelled("validation:v2/*"))["seed"] == 1  # the same twenty files
    with pytest.raises(AssertionError, match="must not be evolved"):  # one file fewer: pick again
        reuse_run(spelled(*VALIDATION.names("v2")[1:]))


def test_a_run_hashed_by_the_versions_that_counted_every_field_resumes(tmp_path, finished):
    out = copy_run(finished, tmp_path / "copy")
    cfg = config(out, "evaluation.validation_episodes=3")
    old = ge.run.config_hash(cfg, canonical=False)
    assert old != ge.run.config_hash(cfg)  # the islands keys at their defaults count there
    run_id = json.loads((out / "run.json").read_text())["run_id"]
    (out / "run.json").write_text(json.dumps({"run_id": run_id, "config_hash": old}))
    checkpoint = latest_checkpoint(out)
    checkpoint.config_hash = old
    ge.run.run_evolution(cfg, resume=checkpoint)  # not refused
    assert json.loads((out / "run.json").read_text())["config_hash"] == ge.run.config_hash(cfg)
    checkpoint.config_hash = old  # run.json rewritten, then killed before a new checkpoint
    ge.run.run_evolution(cfg, resume=checkpoint)  # still not refused


def test_fields_added_later_count_in_the_hash_only_away_from_their_defaults():
    cfg = config("out")
    part = ge.run._evolution_part(cfg)
    plain = repr(part).replace(", islands=1, migration_interval=10, migrants=1", "")
    assert "islands" not in plain and ge.run._canonical(part) == plain  # the old versions' text
    islands = config("out", "selection.islands=2")
    assert "tie_break=('complexity', 'depth'), islands=2)" in ge.run._canonical(
        ge.run._evolution_part(islands))  # the other added fields are at their defaults
    assert ge.run.config_hash(islands) != ge.run.config_hash(cfg)
