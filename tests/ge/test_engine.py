"""The evolution loop: determinism, serial vs pool, resilience, cache, elitism, resume."""

import pickle

import pytest

from ge.config import parse_config
from ge.engine import Evolution, split_islands
from ge.errors import ConfigError
from ge.evaluation import SerialExecutor
from ge.executors.pool import PoolExecutor
from ge.fitness import Fitness
from ge.fitnesses.santafe import SantaFeFitness
from ge.selection import rank_order


def config(**tables):
    data = {
        "run": {"seed": 7, "population": 40, "generations": 6, "progress": False},
        "grammar": {"file": "santafe", "max_depth": 20},
        "fitness": {"kind": "santafe"},
        "init": {"min_size": 5, "max_size": 25, "max_depth": 8},
        "variation": {"crossover": "variable_onepoint", "mutation_prob": 0.05},
        "selection": {"elitism": 2},
    }
    for name, values in tables.items():
        data.setdefault(name, {}).update(values)
    return parse_config(data, "test.toml")


def history(state):
    return [{k: v for k, v in h.items() if k != "wall_time"} for h in state.history]


def test_same_seed_same_log_and_different_seed_differs():
    fit = SantaFeFitness()
    a = Evolution(config(), fit).run()
    b = Evolution(config(), fit).run()
    c = Evolution(config(run={"seed": 8}), fit).run()
    assert history(a) == history(b)
    assert history(a) != history(c)
    assert [i.genome for i in a.population] == [i.genome for i in b.population]


def test_process_pool_gives_the_serial_result():
    fit = SantaFeFitness()
    serial = Evolution(config(), fit, SerialExecutor(fit)).run()
    with PoolExecutor(fit, 2) as pool:
        pooled = Evolution(config(), fit, pool).run()
    assert history(serial) == history(pooled)


class Flaky:
    """Raises for programs that turn left first; counts calls."""

    def __init__(self):
        self.ant = SantaFeFitness()
        self.calls = []

    def __call__(self, phenotype, seeds):
        self.calls.append((phenotype, seeds))
        if phenotype.startswith("left"):
            raise RuntimeError("simulated crash")
        return self.ant(phenotype, seeds)


def test_a_fitness_that_raises_gives_worst_fitness_and_the_run_goes_on(caplog):
    fit = Flaky()
    state = Evolution(config(), fit).run()
    assert state.generation == 6
    errors = sum(h["errors"] for h in state.history)
    assert errors > 0
    assert "simulated crash" in caplog.text
    for ind in state.population:
        if ind.phenotype.startswith("left"):
            assert ind.fitness.failed and "simulated crash" in ind.fitness.extra["error"]
        else:
            assert not ind.fitness.failed


def test_failures_inside_pool_workers_are_contained():
    # "jump" is no ant operation: the ant's parser raises inside the worker process.
    grammar_cfg = config(init={"seeds": ["jump"], "method": "ptc2"})
    from ge.grammar import parse_grammar

    grammar = parse_grammar(
        "<code> ::= <line> | <code> <line>\n<line> ::= <op> | if_food_ahead(<line>, <line>)\n"
        "<op> ::= left | right | move | jump\n"
    )
    fit = SantaFeFitness()
    with PoolExecutor(fit, 2) as pool:
        state = Evolution(grammar_cfg, fit, pool, grammar=grammar).run()
    assert state.history[0]["errors"] >= 1
    assert all(ind.fitness.failed == ("jump" in ind.phenotype) for ind in state.population)


def test_cache_and_dedup_evaluate_each_phenotype_once_with_fixed_seeds():
    fit = Flaky()
    state = Evolution(config(evaluation={"episodes": 2, "seed": 100}), fit).run()
    calls = [c for c in fit.calls if not c[0].startswith("left")]
    assert len(calls) == len(set(calls))  # never the same (phenotype, seeds) twice
    assert {c[1] for c in fit.calls} == {(100, 101)}
    hits = sum(h["cache_hits"] + h["duplicates"] for h in state.history)
    assert hits > 0 and sum(h["evaluations"] for h in state.history) == len(fit.calls)


def test_rotating_seeds_re_evaluate_elites_on_new_seeds():
    fit = Flaky()
    state = Evolution(config(evaluation={"episodes": 1, "seed": 10, "rotate_seeds": True}),
                      fit).run()
    assert {c[1] for c in fit.calls} == {(10 + g,) for g in range(7)}
    elite = state.population[0].phenotype
    assert sum(1 for p, _ in fit.calls if p == elite) >= 2


def test_elitism_keeps_the_best_fitness_monotone():
    state = Evolution(config(run={"generations": 10, "seed": 9}), SantaFeFitness()).run()
    bests = [h["best"] for h in state.history]
    assert bests == sorted(bests) and bests[-1] > bests[0]
    assert state.best.fitness.value == bests[-1]


@pytest.mark.parametrize("method", ["roulette", "tournament"])
def test_steady_state_replacement_improves(method):
    cfg = config(selection={"replacement": "steady_state", "method": method})
    a = Evolution(cfg, SantaFeFitness()).run()
    b = Evolution(cfg, SantaFeFitness()).run()
    assert history(a) == history(b)
    assert a.history[-1]["mean"] > a.history[0]["mean"]


def test_invalid_offspring_are_redrawn_and_logged():
    cfg = config(init={"method": "random", "genome_length": 30},
                 variation={"crossover": "variable_onepoint", "max_retries": 2})
    state = Evolution(cfg, SantaFeFitness()).run()
    draws = [h["invalid_draws"] for h in state.history[1:]]
    assert sum(draws) > 0
    assert all(0 < h["invalid_rate"] < 1 for h in state.history[1:] if h["invalid_draws"])
    assert all(h["invalid"] <= h["invalid_draws"] for h in state.history[1:])


def test_pickled_state_resumes_to_the_same_result():
    fit = SantaFeFitness()
    straight = Evolution(config(), fit).run()
    first = Evolution(config(run={"generations": 3}), fit).run()
    resumed = Evolution(config(), fit)
    resumed.state = pickle.loads(pickle.dumps(first))
    resumed.run()
    assert history(resumed.state) == history(straight)


def test_plain_float_fitness_and_measure_callable():
    def length(phenotype, seeds):
        return float(len(phenotype.split()))

    state = Evolution(config(), length, measure=lambda p: (len(p), 1)).run()
    best = state.best.fitness
    assert isinstance(best, Fitness) and best.extra["complexity"] == len(state.best.phenotype)


class ShortOnValidation:
    """The ant's food on training seeds; on validation seeds (>= 900) shorter programs win."""

    def __init__(self):
        self.ant = SantaFeFitness()
        self.calls = []

    def __call__(self, phenotype, seeds):
        self.calls.append((phenotype, seeds))
        if seeds and seeds[0] >= 900:
            return Fitness(-float(len(phenotype)), {"success_rate": 0.0})
        return self.ant(phenotype, seeds)


def test_validation_picks_the_best_candidate_on_the_validation_seeds():
    fit = ShortOnValidation()
    evolution = Evolution(config(evaluation={"episodes": 1, "validation_episodes": 3,
                                             "validation_top": 5}), fit)
    state = evolution.run()
    checked = evolution.validate()
    validation_calls = [p for p, s in fit.calls if s == (900, 901, 902)]
    champions = {c.phenotype for c in state.champions}
    assert champions <= set(validation_calls) and len(validation_calls) == len(set(
        validation_calls)) == len(checked)
    assert len(set(validation_calls) - champions) <= 5
    shortest = min(validation_calls, key=len)
    assert state.best.phenotype == checked[0].phenotype and len(state.best.phenotype) == len(
        shortest)
    assert state.best.fitness.value == -len(shortest)
    assert [c.fitness.value for c in checked] == sorted((c.fitness.value for c in checked),
                                                        reverse=True)


def test_without_validation_the_training_best_stands():
    fit = ShortOnValidation()
    evolution = Evolution(config(evaluation={"episodes": 1}), fit)
    state = evolution.run()
    best = state.best
    assert evolution.validate() == [] and state.best is best
    assert all(s == (0,) for _, s in fit.calls)


class NoisyValidation:
    """Validation value = 10 + len/1000 (longer is better) with per-episode scores spread by
    +/- 3: every candidate lies within one standard error of the best, so "best" picks the
    longest and "one_se" the shortest."""

    def __init__(self):
        self.ant = SantaFeFitness()

    def __call__(self, phenotype, seeds):
        if seeds and seeds[0] >= 900:
            value = 10.0 + len(phenotype) / 1000.0
            episodes = [{"score": value + d} for d in (-3.0, 3.0, -3.0, 3.0)]
            return Fitness(value, {"episodes": episodes, "complexity": float(len(phenotype))})
        return self.ant(phenotype, seeds)


@pytest.mark.parametrize("rule", ["best", "one_se"])
def test_one_se_rule_picks_the_simplest_candidate_near_the_best(rule):
    evolution = Evolution(config(evaluation={"episodes": 1, "validation_episodes": 4,
                                             "validation_rule": rule}), NoisyValidation())
    evolution.run()
    checked = evolution.validate()
    lengths = [len(c.phenotype) for c in checked]
    assert len(set(lengths)) > 1
    assert lengths[0] == (min(lengths) if rule == "one_se" else max(lengths))
    assert sorted(lengths[1:], reverse=True) == lengths[1:]  # the rest by value
    assert evolution.state.best is checked[0]


def test_validation_runs_on_the_executor_it_is_given():
    training, other = ShortOnValidation(), ShortOnValidation()
    evolution = Evolution(config(evaluation={"episodes": 1, "validation_episodes": 2}), training)
    evolution.run()
    checked = evolution.validate(SerialExecutor(other))
    assert {p for p, _ in other.calls} == {c.phenotype for c in checked}
    assert not [s for _, s in training.calls if s == (900, 901)]


class TwoCaseAnt:
    """Santa Fe with two cases for lexicase selection: pellets eaten in half the steps, and
    in all of them."""

    def __init__(self):
        self.ant, self.half = SantaFeFitness(), SantaFeFitness(steps=300)

    def __call__(self, phenotype, seeds):
        fit, fast = self.ant(phenotype, seeds), self.half(phenotype, seeds)
        return Fitness(fit.value, {**fit.extra, "episodes": [{"score": fast.value},
                                                             {"score": fit.value}]})


@pytest.mark.parametrize("replacement", ["generational", "steady_state"])
def test_lexicase_runs_are_reproducible_and_improve(replacement):
    cfg = config(run={"generations": 10, "seed": 9}, selection={"method": "lexicase",
                                                    "replacement": replacement})
    a = Evolution(cfg, TwoCaseAnt()).run()
    assert history(a) == history(Evolution(cfg, TwoCaseAnt()).run())
    assert a.history[-1]["mean"] > a.history[0]["mean"]
    tournament = config(run={"generations": 10, "seed": 9}, selection={"replacement": replacement})
    assert history(a) != history(Evolution(tournament, TwoCaseAnt()).run())


def test_lexicase_on_a_fitness_without_cases_fails_loudly():
    with pytest.raises(ValueError, match="per-case scores"):
        Evolution(config(selection={"method": "lexicase"}), SantaFeFitness()).run()


class SeedCounter:
    """Santa Fe fitness that notes how many seeds it was flown on (the ant ignores them)."""

    def __init__(self):
        self.ant = SantaFeFitness()
        self.calls = []

    def __call__(self, phenotype, seeds):
        self.calls.append(seeds)
        fit = self.ant(phenotype, seeds)
        return Fitness(fit.value, {**fit.extra, "n_seeds": len(seeds)})


def test_racing_flies_the_best_quarter_on_more_seeds_and_rotates_whole_blocks():
    fit = SeedCounter()
    cfg = config(evaluation={"episodes": 3, "top_episodes": 8, "top_fraction": 0.25,
                             "rotate_seeds": True, "cache": False})
    state = Evolution(cfg, fit).run()
    seen = {tuple(s) for s in fit.calls}
    blocks = [tuple(range(8 * g, 8 * g + 8)) for g in range(cfg.run.generations + 1)]
    assert seen == set(blocks) | {b[:3] for b in blocks}  # the round shares its first seeds
    counts = [i.fitness.extra["n_seeds"] for i in state.population]
    distinct_raced = {i.phenotype for i in state.population if i.fitness.extra["n_seeds"] == 8}
    assert counts.count(8) >= len(distinct_raced) >= 1
    assert len(distinct_raced) <= 10  # ceil(0.25 * 40) distinct phenotypes
    best = max(state.population, key=lambda i: i.fitness.value)
    assert best.fitness.extra["n_seeds"] == 8  # selection's winners carry the long budget
    assert cfg.evaluation.last_seed(cfg.run.generations) == 8 * cfg.run.generations + 7


def island_config(**selection):
    return config(run={"generations": 8, "seed": 3},
                  selection={"islands": 4, "migration_interval": 3, "migrants": 1, **selection})


def test_one_island_never_migrates_and_is_the_plain_population():
    plain = Evolution(config(), SantaFeFitness()).run()
    one = Evolution(config(selection={"islands": 1, "migrants": 3, "migration_interval": 1}),
                    SantaFeFitness()).run()
    assert history(plain) == history(one)


def test_islands_breed_apart_and_migrants_move_along_the_ring():
    fit = SantaFeFitness()
    evolution = Evolution(island_config(), fit)
    evolution.start()
    tie_break = evolution.config.selection.tie_break
    for generation in range(1, 9):
        bests = [island[rank_order([i.fitness for i in island], tie_break)[0]]
                 for island in split_islands(evolution.state.population, 4)]
        evolution.step()
        for k, island in enumerate(split_islands(evolution.state.population, 4)):
            assert len(island) == 10
            genomes = [i.genome for i in island]
            arrived = bests[(k - 1) % 4].genome
            assert genomes[0] == bests[k].genome  # each island keeps its own elite first
            if generation % 3 == 0:
                assert genomes[-1] == arrived  # the previous island's best, last in the ring
    assert history(evolution.state) == history(Evolution(island_config(), fit).run())
    assert history(evolution.state) != history(Evolution(config(run={"generations": 8,
                                                                     "seed": 3}), fit).run())


def test_parents_are_chosen_from_their_own_island_only():
    evolution = Evolution(island_config(), SantaFeFitness())
    evolution.start()
    seen, select = [], evolution._select

    def watched(pop, n, rng):
        seen.append([id(i) for i in pop])
        return select(pop, n, rng)

    evolution._select = watched
    islands = [[id(i) for i in island] for island in split_islands(evolution.state.population, 4)]
    evolution.step()
    assert seen == islands  # one selection per island, over exactly that island


@pytest.mark.parametrize("selection, key", [
    ({"islands": 3}, "islands"),
    ({"islands": 4, "replacement": "steady_state"}, "islands"),
    ({"islands": 4, "elitism": 10}, "elitism"),
    ({"islands": 4, "migrants": 9, "elitism": 2}, "migrants"),
    ({"islands": 4, "migration_interval": 0}, "migration_interval"),
])
def test_bad_island_settings_name_their_key(selection, key):
    with pytest.raises(ConfigError, match=rf"\[selection\] {key}"):
        config(selection=selection)
