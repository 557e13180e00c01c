"""Config loading: shipped configs validate; bad keys, types and values name file and key."""

import dataclasses
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ge.config import load_config, parse_config
from ge.errors import ConfigError, PhenotypeParseError

CONFIGS = sorted((Path(__file__).resolve().parents[2] / "ge" / "configs").glob("*.toml"))


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_shipped_configs_validate(path):
    cfg = load_config(path)
    assert Path(cfg.grammar.file).exists()
    assert cfg.path == str(path)


def test_every_thesis_control_parameter_is_settable(tmp_path):
    text = """
[run]
seed = 3
population = 60
generations = 12
[grammar]
file = "santafe"
wraps = 2
max_depth = 17
[init]
min_size = 4
max_size = 9
genome_length = 77
[variation]
crossover_prob = 0.6
mutation_prob = 0.02
[selection]
tournament_size = 5
elitism = 4
[fitness]
kind = "santafe"
"""
    path = tmp_path / "c.toml"
    path.write_text(text)
    cfg = load_config(path)
    assert (cfg.run.seed, cfg.run.population, cfg.run.generations) == (3, 60, 12)
    assert (cfg.grammar.wraps, cfg.grammar.max_depth) == (2, 17)
    assert (cfg.init.min_size, cfg.init.max_size, cfg.init.genome_length) == (4, 9, 77)
    assert (cfg.variation.crossover_prob, cfg.variation.mutation_prob) == (0.6, 0.02)
    assert (cfg.selection.tournament_size, cfg.selection.elitism) == (5, 4)
    assert cfg.with_overrides(seed=9, out=None).run.seed == 9


def test_a_generator_family_trains_validates_and_reports_on_its_own_draws():
    from recon_env.seeds import GENERATOR_REPORT, GENERATOR_VALIDATION

    cfg = parse_config({
        "grammar": {"file": "recon"},
        "run": {"generations": 5},
        "evaluation": {"episodes": 4, "rotate_seeds": True,
                       "validation_episodes": 20, "validation_seed": GENERATOR_VALIDATION.start},
        "fitness": {"kind": "rollout", "scenarios": ["gen:default~*", "gen:hard~*"],
                    "test_seed": GENERATOR_REPORT.start, "test_episodes": 10},
    }, "c.toml")
    assert cfg.evaluation.last_seed(5) == 23


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        ({"selection": {"tournamnet_size": 3}}, "c.toml: [selection] unknown key 'tournamnet"),
        ({"bogus": {}}, "c.toml: unknown table [bogus]"),
        ({"run": {"population": "many"}}, "c.toml: [run] population: expected int, got 'many'"),
        ({"run": {"population": True}}, "[run] population: expected int"),
        ({"run": {"population": 1}}, "c.toml: [run] population must be in [2, 1000000]"),
        ({"variation": {"crossover_prob": 1.5}}, "[variation] crossover_prob must be in [0, 1]"),
        ({"variation": {"crossover": "two_point"}}, "[variation] crossover must be one of"),
        ({"selection": {"elitism": 100}}, "[selection] elitism must be in [0, population=100)"),
        ({"selection": {"tie_break": ["size"]}}, "[selection] tie_break entry must be one of"),
        ({"fitness": {"kind": "chess"}}, "c.toml: [fitness] kind: unknown fitness kind 'chess'"),
        ({"fitness": {"kind": "nosuch.module:make"}}, "[fitness] kind: cannot load"),
        ({"fitness": {"kind": 3}}, "[fitness] kind must be a plugin name"),
        ({"fitness": {"kind": "rollout", "scenarios": ["scenario9"]}, "evaluation": {
            "episodes": 1}}, "c.toml: [fitness] scenarios: scenario9: no such scenario file"),
        ({"fitness": {"kind": "rollout", "flight_model": "glider"}, "evaluation": {
            "episodes": 1}}, "[fitness] flight_model must be one of"),
        ({"fitness": {"kind": "rollout"}}, "[evaluation] episodes must be >= 1 for a rollout"),
        ({"fitness": {"kind": "rollout", "scenarios": ["gen:default~*"]}, "evaluation": {
            "episodes": 2, "validation_episodes": 5}},
         "[evaluation] validation_seed must be such that its draws 900-904 lie in the "
         "generator's validation range 1000000-1999999"),
        ({"fitness": {"kind": "rollout", "scenarios": ["gen:hard~*"], "test_episodes": 3},
          "evaluation": {"episodes": 2, "validation_episodes": 5, "validation_seed": 1000000}},
         "[fitness] test_seed must be such that its draws 5000-5002 lie in the generator's "
         "report range"),
        ({"fitness": {"kind": "rollout", "scenarios": ["gen:hard~*", "scenario1~*"]},
          "evaluation": {"episodes": 1}}, "[fitness] scenarios must be variant families"),
        ({"fitness": {"kind": "rollout", "objective": "median"}, "evaluation": {
            "episodes": 1}}, "[fitness] objective must be one of ['mean', 'kind_mean',"),
        ({"fitness": {"kind": "rollout", "episode_loop": "fast"}, "evaluation": {
            "episodes": 1}}, "[fitness] episode_loop must be one of ['auto', 'gym']"),
        ({"fitness": {"kind": "santafe", "steps": -5}}, "[fitness] steps must be >= 1"),
        ({"fitness": {"kind": "santafe", "moves": 3}}, "[fitness] unknown key 'moves'"),
        ({"fitness": {"kind": "rollout", "scenarios": "s1"}}, "[fitness] scenarios: expected"),
        ({"init": {"max_depth": 50}}, "[init] max_depth must be <= [grammar] max_depth (30)"),
        ({"grammar": {"file": ""}}, "[grammar] file must be a .bnf path"),
        ({"run": []}, "c.toml: [run] must be a table"),
        ({"fitness": {"kind": "rollout"}, "evaluation": {"episodes": 10, "seed": 895,
                                                         "validation_episodes": 5}},
         "[evaluation] validation_seed must be above the last training seed (904)"),
        ({"fitness": {"kind": "rollout", "scenarios": ["scenario2~*"]}, "run": {
            "generations": 100}, "evaluation": {"episodes": 10, "rotate_seeds": True}},
         "[evaluation] seeds must be below 1000 with a variant family in [fitness] scenarios"),
        ({"fitness": {"kind": "rollout", "scenarios": ["scenario2", "scenario2~*"]},
          "evaluation": {
            "episodes": 2, "validation_episodes": 200}}, "the highest seed used is, got 1099"),
        ({"evaluation": {"validation_top": 0}}, "[evaluation] validation_top must be >= 1"),
        ({"evaluation": {"episodes": 8, "top_episodes": 8}},
         "[evaluation] top_episodes must be 0 or more than episodes (8)"),
        ({"evaluation": {"episodes": 2, "top_episodes": 30, "top_fraction": 0.0}},
         "[evaluation] top_fraction must be in (0, 1]"),
        ({"run": {"seed": -1}}, "c.toml: [run] seed must be >= 0, got -1"),
        ({"fitness": {"kind": "rollout", "test_seed": 902, "test_episodes": 5}, "evaluation": {
            "episodes": 1, "validation_episodes": 5}},
         "[fitness] test_seed must be such that the 5 test seeds miss the training and "
         "validation seeds (0-0 and 900-904)"),
        ({"run": {"out": ""}}, "[run] out must be a folder path"),
        ({"run": {"generations": 10**9}}, "[run] generations must be in [0, 1000000]"),
        ({"init": {"tail_ratio": float("inf")}}, "[init] tail_ratio must be a number in [0, 100]"),
        ({"grammar": {"file": "santafe", "codon_size": 10**12}},
         "[grammar] codon_size must be in [2, 2147483647]"),
    ],
)
def test_bad_config_names_file_and_key(data, needle):
    data.setdefault("grammar", {}).setdefault("file", "santafe")
    data.setdefault("fitness", {"kind": "santafe"})
    with pytest.raises(ConfigError) as info:
        parse_config(data, "c.toml")
    assert needle in str(info.value)


def test_the_validation_set_picks_on_its_own_seeds_and_is_never_trained_on():
    from recon_env.handwritten import VALIDATION

    name = VALIDATION.names()[0]
    base = {"grammar": {"file": "recon"}, "evaluation": {"episodes": 2}}
    picked = parse_config({**base, "evaluation": {
        "episodes": 2, "validation_episodes": 5, "validation_seed": 1_000_000}, "fitness": {
        "kind": "rollout", "scenarios": ["gen:hard~*"], "validation_scenarios": [name]}},
        "c.toml")
    assert picked.fitness.settings["validation_scenarios"] == [name]
    with pytest.raises(ConfigError, match=r"c\.toml: \[fitness\] scenarios must be free of "
                       "the validation set"):
        parse_config({**base, "fitness": {"kind": "rollout", "scenarios": [name]}}, "c.toml")
    with pytest.raises(ConfigError, match=r"\[evaluation\] validation_seed must be such that its "
                       "seeds 900-904 lie in the validation set's episode range 1000000-1999999"):
        parse_config({**base, "evaluation": {"episodes": 2, "validation_episodes": 5},
                      "fitness": {"kind": "rollout", "scenarios": ["scenario1"],
                                  "validation_scenarios": [name]}}, "c.toml")


def test_a_whole_version_of_the_validation_set_is_named_by_a_wildcard():
    from ge.fitnesses.recon import settings
    from recon_env.handwritten import VALIDATION

    def picked(*names):
        return parse_config({"grammar": {"file": "recon"}, "evaluation": {
            "episodes": 2, "validation_episodes": 5, "validation_seed": 1_000_000}, "fitness": {
            "kind": "rollout", "scenarios": ["gen:hard~*"],
            "validation_scenarios": list(names)}}, "c.toml")

    both = settings(picked("validation:v1/*", "validation:v2/*")).validation_scenarios
    assert both == (*VALIDATION.names("v1"), *VALIDATION.names("v2"))
    assert len(both) == 39 and both[0] == "validation:v1/deep_airborne_start"
    mixed = settings(picked("gen:hard~*", "validation:v2/*")).validation_scenarios
    assert mixed == ("gen:hard~*", *VALIDATION.names("v2"))
    with pytest.raises(ConfigError, match=r"c\.toml: \[fitness\] validation_scenarios: "
                       r"validation 'v9': no such version \(versions: v1, v2\)"):
        picked("validation:v9/*")


def test_the_v12_configs_pick_on_all_of_v1_and_v2():
    from ge.fitnesses.recon import settings
    from recon_env.handwritten import VALIDATION

    everything = (*VALIDATION.names("v1"), *VALIDATION.names("v2"))
    for name in ("allpresets50", "transit50", "stare50", "lethal50", "lessons50",
                 "lexicase50", "lethal_lexicase50"):
        cfg = load_config(f"baselines/configs/ge_generator_{name}_v12.toml")
        assert settings(cfg).validation_scenarios == everything, name


@pytest.mark.parametrize("control, name", [("lessons50", "lexicase50"),  # log 35
                                           ("lethal50", "lethal_lexicase50")])  # log 36
def test_a_lexicase_config_is_its_control_with_lexicase_selection_and_nothing_else(control, name):
    control = load_config(f"baselines/configs/ge_generator_{control}_v12.toml")
    lexicase = load_config(f"baselines/configs/ge_generator_{name}_v12.toml")
    assert (control.selection.method, lexicase.selection.method) == ("tournament", "lexicase")
    assert lexicase == dataclasses.replace(
        control, selection=dataclasses.replace(control.selection, method="lexicase"),
        run=dataclasses.replace(control.run, out=f"results/ge_generator_{name}_v12"),
        path=lexicase.path)


def test_a_config_without_fitness_names_the_missing_table():
    with pytest.raises(ConfigError, match=r"c.toml: missing table \[fitness\]"):
        parse_config({"grammar": {"file": "santafe"}}, "c.toml")


def test_a_fitness_plugin_by_import_path(tmp_path, monkeypatch):
    (tmp_path / "myfit.py").write_text(
        "def make(cfg):\n    return lambda phenotype, seeds: float(len(phenotype))\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    from ge.plugins import build_fitness

    cfg = parse_config({"grammar": {"file": "santafe"}, "fitness": {"kind": "myfit:make"}})
    assert build_fitness(cfg)("move", ()) == 4.0


def test_bad_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[run\nseed = 1\n")
    with pytest.raises(ConfigError, match="bad.toml: invalid TOML"):
        load_config(bad)
    with pytest.raises(ConfigError, match="cannot read config"):
        load_config(tmp_path / "none.toml")


@settings(max_examples=150, deadline=None)
@given(
    section=st.sampled_from(["run", "grammar", "init", "variation", "selection", "evaluation"]),
    key=st.sampled_from(["seed", "population", "wraps", "method", "crossover_prob", "elitism",
                         "episodes", "tie_break", "zzz", "max_depth", "file"]),
    value=st.one_of(st.integers(-5, 500), st.floats(-1, 2), st.text(max_size=5), st.booleans(),
                    st.lists(st.text(max_size=3), max_size=2)),
)
def test_fuzzed_values_load_or_raise_config_error(section, key, value):
    data = {"grammar": {"file": "santafe"}, "fitness": {"kind": "santafe"}}
    data.setdefault(section, {})[key] = value
    try:
        parse_config(data, "f.toml")
    except ConfigError as exc:
        assert str(exc).startswith("f.toml")


def test_set_option_overrides_before_validation():
    cfg = load_config("santafe", ("run.seed=11", 'selection.tie_break=["depth"]'))
    assert cfg.run.seed == 11 and cfg.selection.tie_break == ("depth",)
    with pytest.raises(ConfigError, match="--set: expected section.key=value"):
        load_config("santafe", ("seed=3",))
    with pytest.raises(ConfigError, match="is not TOML"):
        load_config("santafe", ("run.seed=three",))
    with pytest.raises(ConfigError, match=r"\[run\] population must be in \[2, 1000000\]"):
        load_config("santafe", ("run.population=1",))


def test_the_seeded_arm_starts_from_the_hand_coded_baselines(tmp_path):
    """ge_generator_free_seeded.toml reads the baselines from their files (comments cut) and
    puts them first in generation 0; its unseeded twin differs only in that."""
    import numpy as np

    import bt
    from baselines import load_tree
    from ge.grammar import load_grammar
    from ge.initialisation import Initialiser
    from ge.mapper import Mapper

    configs = Path(__file__).resolve().parents[2] / "baselines" / "configs"
    seeded = load_config(configs / "ge_generator_free_seeded.toml")
    twin = load_config(configs / "ge_generator_free.toml")
    assert twin.init.seeds == () and seeded.grammar == twin.grammar
    grammar = load_grammar(seeded.grammar.file)
    ini = Initialiser(Mapper(grammar, max_depth=seeded.grammar.max_depth),
                      seeded.grammar.codon_size, seeded.init)
    pop = ini.population(10, np.random.default_rng(0))
    first = [bt.to_text(bt.parse(ini.mapper(g).phenotype)) for g in pop[:2]]
    assert first == [bt.to_text(bt.parse(load_tree(n))) for n in ("baseline", "classify_first")]
    (tmp_path / "c.toml").write_text((configs / "ge_generator_free_seeded.toml").read_text()
                                     .replace("../trees/baseline.bt", "missing.bt"))
    with pytest.raises(ConfigError, match=r"c.toml: \[init\] seed_files: cannot read .*missing"):
        load_config(tmp_path / "c.toml")
    # the structured recon grammar cannot write the baselines: the error quotes the tree's text
    recon = load_grammar(seeded.grammar.file.replace("recon_free", "recon"))
    with pytest.raises(PhenotypeParseError, match=r"recon.bnf: seed phenotype "
                                                  r"'reactive_sequence\(force_success"):
        Initialiser(Mapper(recon, max_depth=20), seeded.grammar.codon_size,
                    seeded.init).population(10, np.random.default_rng(0))
