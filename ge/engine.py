"""The evolution loop: initialise, evaluate, select, vary, replace, log.

:class:`Evolution` wires a :class:`~ge.config.RunConfig` to a fitness function and an
executor. Everything a run needs to go on lives in one :class:`RunState` (population, RNG,
phenotype cache, log history and how much of it was written), a plain picklable object, so a
checkpoint is ``pickle.dump(state)`` and a resume sets ``evolution.state``.

Generational replacement (default): the ``elitism`` best survive, the rest of the next
population are offspring of selected parents. Steady state: offspring are made and evaluated
two at a time and each replaces the current worst individual when it ranks better; one
generation is ``population`` offspring. Offspring that map invalid are re-drawn from the same
parents up to ``max_retries`` times, then kept as invalid (worst fitness); the draws are logged.
Islands (``[selection] islands``) breed apart, each as a small generational population, and
swap their best in a ring every ``migration_interval`` generations; the whole population is
still evaluated as one batch on the generation's seeds.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ge import operators as ops
from ge.config import RunConfig
from ge.evaluation import EvalStats, Evaluator, Executor, Measure, SerialExecutor, Task
from ge.fitness import Fitness, FitnessFunction, case_scores
from ge.grammar import Grammar, load_grammar
from ge.initialisation import Initialiser
from ge.mapper import Mapper
from ge.selection import SELECTIONS, rank_order
from ge.stats import generation_record


@dataclass(slots=True)
class Individual:
    """A genome with its mapping result and (once evaluated) its fitness."""

    genome: list[int]
    phenotype: str | None
    used_codons: int
    fitness: Fitness | None = None

    @property
    def valid(self) -> bool:
        """True when the genome mapped to a phenotype."""
        return self.phenotype is not None

    @property
    def effective(self) -> int:
        """Length of the genome region the mapping read."""
        return min(self.used_codons, len(self.genome))


@dataclass
class RunState:
    """The whole state of a run; serialisable with pickle."""

    generation: int
    population: list[Individual]
    rng: np.random.Generator
    cache: dict[Task, Fitness] = field(default_factory=dict)
    history: list[dict[str, Any]] = field(default_factory=list)
    logged: int = 0  # history records already written to the run log
    best: Individual | None = None  # best individual seen so far
    refined: dict[Task, Fitness] = field(default_factory=dict)  # cache of the refine fidelity
    champions: list[Individual] = field(default_factory=list)  # each generation's best


class Evolution:
    """One GE run; call :meth:`start` then :meth:`step` (or :meth:`run`)."""

    def __init__(
        self,
        config: RunConfig,
        fitness: FitnessFunction,
        executor: Executor | None = None,
        measure: Measure | None = None,
        grammar: Grammar | None = None,
        refiner: Executor | None = None,
        fidelities: tuple[str, str] = ("screen", "refine"),
    ) -> None:
        self.config = config
        g = config.grammar
        self.grammar = grammar or load_grammar(g.file)
        self.mapper = Mapper(self.grammar, g.wraps, g.max_depth, g.consume_single)
        self.initialiser = Initialiser(self.mapper, g.codon_size, config.init)
        self.subtree = ops.SubtreeOperators(self.initialiser)
        self._crossover_op = ops.CROSSOVERS[config.variation.crossover]
        self._selection = SELECTIONS[config.selection.method]
        self.executor = executor or SerialExecutor(fitness)
        self.evaluator = Evaluator(self.executor, measure, config.evaluation.cache)
        self.refiner = Evaluator(refiner, measure, config.evaluation.cache) if refiner else None
        self.fidelities = fidelities
        self.state: RunState | None = None
        self._draws = self._invalid_draws = 0
        self._refined: EvalStats | None = None

    # -- individuals ------------------------------------------------------------------------
    def individual(self, genome: list[int]) -> Individual:
        """Map ``genome`` into an (unevaluated) individual."""
        result = self.mapper(genome)
        return Individual(genome, result.phenotype, result.used_codons)

    def _evaluate(self, inds: list[Individual], generation: int) -> EvalStats:
        seeds = self.config.evaluation.seeds(generation)
        assert self.state is not None
        fits, stats = self.evaluator.evaluate([i.phenotype for i in inds], seeds, self.state.cache)
        for ind, fit in zip(inds, fits, strict=True):
            ind.fitness = fit if fit is not None else Fitness.worst("invalid genome")
        return stats

    def _best_distinct(self, inds: list[Individual], k: int) -> list[str]:
        """The phenotypes of the ``k`` best valid, scored individuals, without repeats."""
        top: dict[str, None] = {}
        for i in rank_order([i.fitness for i in inds], self.config.selection.tie_break):
            if len(top) == k:
                break
            if inds[i].valid and not inds[i].fitness.failed:
                top[inds[i].phenotype] = None
        return list(top)

    def _race(self, inds: list[Individual], generation: int) -> EvalStats:
        """The racing round: the best ``top_fraction`` (distinct phenotypes, by their fitness
        on the generation's seeds) flown on ``top_episodes`` seeds; that fitness replaces
        theirs."""
        e = self.config.evaluation
        if not e.top_episodes:
            return EvalStats()
        assert self.state is not None
        top = self._best_distinct(inds, math.ceil(e.top_fraction * len(inds)))
        fits, stats = self.evaluator.evaluate(top, e.top_seeds(generation), self.state.cache)
        raced = {p: f for p, f in zip(top, fits, strict=True) if f is not None}
        for ind in inds:
            if ind.phenotype in raced:
                ind.fitness = raced[ind.phenotype]
        return stats

    def _refine(self, inds: list[Individual], generation: int) -> None:
        """Multi-fidelity: re-evaluate the ``refine_top`` best distinct phenotypes with the
        refiner (e.g. JSBSim after a kinematic screen); every fitness notes its fidelity."""
        k = self.config.evaluation.refine_top
        if self.refiner is None or k == 0:
            return
        assert self.state is not None
        top = self._best_distinct(inds, k)
        seeds = self.config.evaluation.top_seeds(generation) if \
            self.config.evaluation.top_episodes else self.config.evaluation.seeds(generation)
        fits, self._refined = self.refiner.evaluate(top, seeds, self.state.refined)
        better = dict(zip(top, fits, strict=True))
        screen, refine = self.fidelities
        for ind in inds:
            fit, fidelity = (better[ind.phenotype], refine) if ind.phenotype in better else (
                ind.fitness, screen)
            ind.fitness = Fitness(fit.value, {**fit.extra, "fidelity": fidelity})

    # -- variation --------------------------------------------------------------------------
    def _crossover(self, a: Individual, b: Individual, rng: np.random.Generator):
        v = self.config.variation
        if rng.random() >= v.crossover_prob:
            return a.genome, b.genome
        return self._crossover_op(a.genome, b.genome, a.effective, b.effective, rng,
                                  v.crossover_points, self.subtree)

    def _mutate(self, genome: list[int], rng: np.random.Generator) -> Individual:
        v = self.config.variation
        if v.mutation == "subtree":
            if rng.random() < v.mutation_prob:
                genome = self.subtree.mutate(genome, rng)
            return self.individual(genome)
        effective = self.individual(genome).effective
        return self.individual(ops.int_flip(genome, effective, v.mutation_prob,
                                            self.config.grammar.codon_size, rng,
                                            not v.mutate_whole_genome))

    def _offspring(self, a: Individual, b: Individual, rng: np.random.Generator):
        """Two children of ``a`` and ``b``; invalid ones are re-drawn a bounded number of times."""
        retries = self.config.variation.max_retries
        kids: list[Individual | None] = [None, None]
        for attempt in range(retries + 1):
            drawn = [self._mutate(g, rng) for g in self._crossover(a, b, rng)]
            for k in (0, 1):
                if kids[k] is None:
                    self._draws += 1
                    if not drawn[k].valid:
                        self._invalid_draws += 1
                    if drawn[k].valid or attempt == retries:
                        kids[k] = drawn[k]
            if kids[0] is not None and kids[1] is not None:
                break
        return kids

    def _select(self, pop: list[Individual], n: int, rng: np.random.Generator) -> np.ndarray:
        return self._selection([i.fitness for i in pop], n, rng, self.config.selection)

    # -- the loop ---------------------------------------------------------------------------
    def start(self) -> RunState:
        """Initialise and evaluate generation 0."""
        t0 = time.perf_counter()
        rng = np.random.default_rng(self.config.run.seed)
        genomes = self.initialiser.population(self.config.run.population, rng)
        self.state = RunState(0, [self.individual(g) for g in genomes], rng)
        stats = self._evaluate(self.state.population, 0)
        stats += self._race(self.state.population, 0)
        self._refine(self.state.population, 0)
        self._record(stats, t0)
        return self.state

    def step(self) -> dict[str, Any]:
        """Breed, evaluate and log one generation; returns its log record."""
        state = self.state
        if state is None:
            raise RuntimeError("call start() before step()")
        t0 = time.perf_counter()
        state.generation += 1
        if self.config.selection.replacement == "steady_state":
            stats = self._steady_state_generation(state)
        else:
            stats = self._generational(state)
        return self._record(stats, t0)

    def _generational(self, state: RunState) -> EvalStats:
        sel = self.config.selection
        islands = split_islands(state.population, sel.islands)
        bred = [self._breed(island, state.rng) for island in islands]
        size = len(islands[0])
        if sel.islands > 1 and sel.migrants and state.generation % sel.migration_interval == 0:
            for k, island in enumerate(islands):
                best = rank_order([i.fitness for i in island], sel.tie_break)[: sel.migrants]
                bred[(k + 1) % sel.islands][size - sel.migrants:] = [_fresh(island[i])
                                                                     for i in best]
        state.population = [ind for island in bred for ind in island]
        stats = self._evaluate(state.population, state.generation)
        stats += self._race(state.population, state.generation)
        self._refine(state.population, state.generation)
        return stats

    def _breed(self, pop: list[Individual], rng: np.random.Generator) -> list[Individual]:
        """The next generation of ``pop`` (the population or one island): its elites, then
        offspring of parents selected from it."""
        sel = self.config.selection
        order = rank_order([i.fitness for i in pop], sel.tie_break)
        elites = [_fresh(pop[i]) for i in order[: sel.elitism]]
        n_kids = len(pop) - len(elites)
        parents = self._select(pop, 2 * math.ceil(n_kids / 2), rng)
        kids: list[Individual] = []
        for i in range(0, len(parents), 2):
            kids.extend(self._offspring(pop[parents[i]], pop[parents[i + 1]], rng))
        return elites + kids[:n_kids]

    def _steady_state_generation(self, state: RunState) -> EvalStats:
        total = EvalStats()
        tie_break = self.config.selection.tie_break
        for _ in range(math.ceil(self.config.run.population / 2)):
            pop = state.population
            idx = self._select(pop, 2, state.rng)
            kids = self._offspring(pop[idx[0]], pop[idx[1]], state.rng)
            total += self._evaluate(kids, state.generation)
            for kid in kids:
                worst = int(rank_order([i.fitness for i in pop], tie_break)[-1])
                if _better(kid.fitness, pop[worst].fitness, tie_break):
                    pop[worst] = kid
        return total

    def _record(self, stats: EvalStats, t0: float) -> dict[str, Any]:
        state = self.state
        assert state is not None
        pop = state.population
        fits = [i.fitness for i in pop]
        best_index = int(rank_order(fits, self.config.selection.tie_break)[0])
        champion = pop[best_index]
        if state.best is None or _better(champion.fitness, state.best.fitness,
                                         self.config.selection.tie_break):
            state.best = champion
        state.champions.append(champion)
        record = generation_record(
            state.generation, fits, [i.phenotype for i in pop], best_index, state.history,
            stats, self._draws, self._invalid_draws, time.perf_counter() - t0,
        )
        self._draws = self._invalid_draws = 0
        if self._refined is not None:
            record["refined"] = sum(i.fitness.extra.get("fidelity") == self.fidelities[1]
                                    for i in pop)
            record["refine_evaluations"] = self._refined.evaluations
            record["fidelity_best"] = champion.fitness.extra.get("fidelity")
            self._refined = None
        state.history.append(record)
        return record

    def run(self, on_generation: Callable[[dict[str, Any]], None] | None = None) -> RunState:
        """Start (unless resumed) and step to ``generations``; calls back after each one."""
        if self.state is None:
            self.start()
            if on_generation:
                on_generation(self.state.history[-1])
        while self.state.generation < self.config.run.generations:
            record = self.step()
            if on_generation:
                on_generation(record)
        return self.state


    def validate(self, executor: Executor | None = None) -> list[Individual]:
        """The final pick on the validation seeds (:class:`~ge.config.EvaluationSection`).

        Candidates: every generation's champion and the ``validation_top`` best of the last
        population (of each island), one per phenotype. Each is evaluated on the validation
        seeds; the best of them there (``validation_rule = "best"``), or the simplest within one
        standard error of that best (``"one_se"``), becomes ``state.best`` (carrying its
        validation fitness). Returns the candidates with their validation fitness, the pick
        first (empty without validation). ``executor`` (default: the run's) evaluates them, e.g.
        on another flight model.
        """
        state, e = self.state, self.config.evaluation
        seeds, tie_break = e.validation_seeds(), self.config.selection.tie_break
        if state is None or not seeds:
            return []
        candidates: dict[str, Individual] = {}
        for ind in reversed(state.champions):
            if ind.valid:
                candidates.setdefault(ind.phenotype, ind)
        for pop in split_islands(state.population, self.config.selection.islands):
            best_of_last: set[str] = set()
            for i in rank_order([i.fitness for i in pop], tie_break):
                if len(best_of_last) == e.validation_top:
                    break
                if pop[i].valid:
                    best_of_last.add(pop[i].phenotype)
                    candidates.setdefault(pop[i].phenotype, pop[i])
        evaluator = Evaluator(executor or self.executor, self.evaluator.measure, False)
        fits, _ = evaluator.evaluate(list(candidates), seeds, {})
        checked = [Individual(ind.genome, ind.phenotype, ind.used_codons, fit)
                   for ind, fit in zip(candidates.values(), fits, strict=True)]
        order = final_order([i.fitness for i in checked], e.validation_rule, tie_break)
        checked = [checked[i] for i in order]
        state.best = checked[0]
        return checked


def final_order(fitnesses: Sequence[Fitness], rule: str, tie_break: Sequence[str]
                ) -> list[int]:
    """Indices of validated candidates, the pick first: ranked by value, then the tie-breaks.
    ``rule = "one_se"`` (Breiman's one-standard-error rule) moves the simplest candidate (by the
    tie-breaks) whose value lies within one standard error of the best's to the front; the
    standard error comes from the best's per-episode scores (:func:`~ge.fitness.case_scores`;
    none: 0)."""
    order = [int(i) for i in rank_order(fitnesses, tie_break)]
    if rule == "one_se" and order:
        best = fitnesses[order[0]]
        scores = case_scores(best)
        se = statistics.stdev(scores) / math.sqrt(len(scores)) if len(scores) > 1 else 0.0
        near = [i for i in order if fitnesses[i].value >= best.value - se]
        pick = min(near, key=lambda i: tuple(fitnesses[i].get(name) for name in tie_break))
        order = [pick, *(i for i in order if i != pick)]
    return order


def split_islands(population: list[Individual], islands: int) -> list[list[Individual]]:
    """The population's islands: island ``k`` is the ``k``-th of ``islands`` equal slices."""
    size = len(population) // islands
    return [population[k * size:(k + 1) * size] for k in range(islands)]


def _fresh(ind: Individual) -> Individual:
    """A copy of ``ind`` to be evaluated again (an elite or a migrant)."""
    return Individual(ind.genome, ind.phenotype, ind.used_codons)


def _better(a: Fitness, b: Fitness, tie_break: tuple[str, ...]) -> bool:
    """True when ``a`` ranks strictly before ``b``."""
    return rank_order([b, a], tie_break)[0] == 1
