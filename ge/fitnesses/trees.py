"""What every behaviour-tree episode fitness shares: scoring, spreading, describing, trimming.

A plugin module, outside ge's core. :class:`EpisodeFitness` is the base of the recon rollout
fitness (:mod:`ge.fitnesses.recon`) and the generic Gymnasium fitness (:mod:`ge.fitnesses.gym`).
A subclass says how to play: ``vocabulary`` (the names a tree may use), ``cases(seeds)`` (the
``(case, episode seed)`` pairs an evaluation plays), ``episode(tree, case, seed, trace)`` (one
JSON-friendly episode record with at least ``score`` and ``outcome``) and ``case_of(record)``
(the pair a record answers). The base turns that into the fitness (mean score; ``success_rate``
is the share of outcomes ``"success"``), :meth:`~EpisodeFitness.spread` (one evaluation over an
executor's workers) and :meth:`~EpisodeFitness.describe` (the run's pick simplified, pruned by
the traces of its episodes and, with ``trim``, trimmed episode by episode).
"""

from __future__ import annotations

import copy
import functools
import statistics
from collections.abc import Callable
from typing import Any

import bt
from ge.config import RunConfig, check
from ge.evaluation import Executor
from ge.fitness import Fitness

CHUNK = 10  # seeds per task when one evaluation is spread over an executor's workers
# What a fitness value is, over an evaluation's episodes: the mean score; the mean over
# mission kinds (a record's "kind") of each kind's mean score, so that no kind of mission
# weighs more for being drawn more often; or the mean of the worst quarter of the scores
# (CVaR at 25 %), so that a tree is judged by the missions it does worst; or, by a record's
# "ground" (the recon plugin's ground threat template; else its "kind"), the mean score of
# the template the tree does worst on ("worst_ground"), or half that plus half the mean
# ("mean_worst_ground"), so that dropping a capability one template needs costs the whole
# fitness and not its share of draws (best with blocks stratified by template, [fitness]
# stratify = "ground" of the recon plugin, so each template's mean is over as many draws).
OBJECTIVES = ("mean", "kind_mean", "cvar25", "worst_ground", "mean_worst_ground")

Score = Callable[[str, tuple[int, ...]], Fitness]


class EpisodeFitness:
    """Mean episode score of a BT phenotype over the cases of the evaluation seeds."""

    trim: bool = True
    objective: str = "mean"  # one of OBJECTIVES
    test_seeds: tuple[int, ...] = ()  # unseen seeds the described tree is played on, last
    verdict_name = "success on unseen seeds"  # the key describe() ends with

    @property
    def vocabulary(self) -> Any:
        """The vocabulary trees are bound to."""
        raise NotImplementedError

    def cases(self, seeds: tuple[int, ...]) -> list[tuple[Any, int]]:
        """The ``(case, episode seed)`` pairs an evaluation on ``seeds`` plays."""
        raise NotImplementedError

    def episode(self, tree: bt.Tree, case: Any, seed: int,
                trace: bt.Trace | None = None) -> dict[str, Any]:
        """Play one episode; its record has at least ``score`` and ``outcome``."""
        raise NotImplementedError

    def case_of(self, record: dict[str, Any]) -> tuple[Any, int]:
        """The ``(case, seed)`` pair an episode record answers."""
        raise NotImplementedError

    def with_trim(self, trim: bool) -> EpisodeFitness:
        """The same fitness, trimming its described tree or not."""
        other = copy.copy(self)
        other.trim = trim
        return other

    def __call__(self, phenotype: str, seeds: tuple[int, ...]) -> Fitness:
        """Fitness of one phenotype on every case; raises on a bad tree."""
        tree = bt.parse(phenotype, self.vocabulary, source="<phenotype>")
        return episodes_fitness(tree, [self.episode(tree, c, s) for c, s in self.cases(seeds)],
                                self.objective)

    def spread(self, executor: Executor, phenotype: str, seeds: tuple[int, ...]) -> Fitness:
        """``self(phenotype, seeds)``, its episodes played by ``executor`` (holding this
        fitness) in tasks of ``CHUNK`` seeds: one long evaluation on every worker at once."""
        if len(seeds) <= CHUNK:
            return self(phenotype, seeds)
        parts = executor.map([(phenotype, seeds[i:i + CHUNK])
                              for i in range(0, len(seeds), CHUNK)])
        for part in parts:
            if part.failed:  # as the call in this process would have raised
                raise RuntimeError(f"{phenotype}: {part.extra.get('error')}")
        played = {self.case_of(e): e for p in parts for e in p.extra["episodes"]}
        tree = bt.parse(phenotype, self.vocabulary, source="<phenotype>")
        return episodes_fitness(tree, [played[case] for case in self.cases(seeds)],
                                self.objective)

    def describe(self, phenotype: str, seeds: tuple[int, ...],
                 executor: Executor | None = None) -> dict[str, Any]:
        """The tree as evolved, simplified, pruned (by traces of its episodes) and, with
        ``trim``, trimmed on the same episodes, with metrics. With ``executor`` (holding this
        fitness) the trim's evaluations are spread over its workers (:meth:`spread`)."""
        score = self if executor is None else functools.partial(self.spread, executor)
        tree = bt.parse(phenotype, self.vocabulary, source="<phenotype>")
        simple = bt.simplify(tree, self.vocabulary)
        trace = bt.Trace(simple, record=False)  # one trace over all the episodes
        for case, seed in self.cases(seeds):
            self.episode(simple, case, seed, trace)
        # pruning can leave single-child composites behind: simplify once more
        pruned = bt.simplify(bt.prune(simple, trace), self.vocabulary)
        check = score(bt.to_text(pruned), seeds)
        stages = {"evolved": tree, "simplified": simple, "pruned": pruned}
        out = {"simplified": bt.to_text(simple), "pruned": bt.to_text(pruned),
               "pruned_fitness": fitness_note(check)}
        if self.trim:
            trimmed, fit, tried = self.trimmed(pruned, seeds, check, score)
            stages["trimmed"] = trimmed
            out |= {"trimmed": bt.to_text(trimmed), "trimmed_fitness": fitness_note(fit),
                    "trim_evaluations": tried}
        out["metrics"] = "complexity/depth " + ", ".join(
            f"{k} {bt.complexity(t)}/{bt.depth(t)}" for k, t in stages.items())
        if self.test_seeds:  # the tree users get, on seeds neither evolution nor pick saw
            final = "trimmed" if "trimmed" in out else "pruned"
            fit = score(out[final], self.test_seeds)
            out["unseen seeds"] = (f"{self.test_seeds[0]}-{self.test_seeds[-1]}, {final} tree, "
                                   f"success rate {fit.extra['success_rate']:.2f}")
            out[self.verdict_name] = self.verdict(fit)
        return out

    def verdict(self, fit: Fitness) -> str:
        """The last word on the unseen seeds: how many episodes succeeded."""
        episodes = fit.extra["episodes"]
        return f"{sum(e['outcome'] == 'success' for e in episodes)} of {len(episodes)}"

    def trimmed(self, tree: bt.Node, seeds: tuple[int, ...], floor: Fitness,
                score: Score | None = None) -> tuple[bt.Node, Fitness, int]:
        """Greedy trim of ``tree``: the smallest reduction that does no worse than ``floor`` on
        any of its episodes (score at least as high, no success lost) replaces it, until none
        does. ``score`` (default: this fitness) evaluates a tree's text. Returns the tree, its
        fitness and the number of trees scored."""
        score = score or self
        seen: set[bt.Node] = {tree}
        best = floor
        while True:
            for smaller in bt.reductions(tree):
                smaller = bt.simplify(smaller, self.vocabulary)
                if smaller in seen:
                    continue
                seen.add(smaller)
                fit = score(bt.to_text(smaller), seeds)
                if no_worse(fit, floor):
                    tree, best = smaller, fit
                    break
            else:
                return tree, best, len(seen) - 1


def objective_value(episodes: list[dict[str, Any]], objective: str = "mean") -> float:
    """The fitness value of an evaluation's episode records under ``objective``."""
    scores = [e["score"] for e in episodes]
    if objective == "mean":
        return statistics.fmean(scores)
    if objective == "kind_mean":
        by_kind: dict[str, list[float]] = {}
        for e in episodes:
            by_kind.setdefault(e.get("kind", ""), []).append(e["score"])
        return statistics.fmean(statistics.fmean(v) for v in by_kind.values())
    if objective == "cvar25":
        return statistics.fmean(sorted(scores)[: max(1, len(scores) // 4)])
    if objective in ("worst_ground", "mean_worst_ground"):
        by_template: dict[str, list[float]] = {}
        for e in episodes:
            by_template.setdefault(e.get("ground", e.get("kind", "")), []).append(e["score"])
        worst = min(statistics.fmean(v) for v in by_template.values())
        return worst if objective == "worst_ground" else 0.5 * (worst + statistics.fmean(scores))
    raise ValueError(f"objective: expected one of {OBJECTIVES}, got {objective!r}")


def episodes_fitness(tree: bt.Node, episodes: list[dict[str, Any]],
                     objective: str = "mean") -> Fitness:
    """The ``objective`` over the episodes (default their mean score), with the mean score,
    success rate, complexity, depth and the episode records."""
    return Fitness(objective_value(episodes, objective), {
        "mean_score": statistics.fmean(e["score"] for e in episodes),
        "success_rate": statistics.fmean(e["outcome"] == "success" for e in episodes),
        "complexity": bt.complexity(tree),
        "depth": bt.depth(tree),
        "episodes": episodes,
    })


def no_worse(fit: Fitness, floor: Fitness) -> bool:
    """Episode by episode: ``fit`` scores at least ``floor`` and succeeds wherever it did."""
    return all(new["score"] >= old["score"]
               and (new["outcome"] == "success" or old["outcome"] != "success")
               for new, old in zip(fit.extra["episodes"], floor.extra["episodes"], strict=True))


def fitness_note(fit: Fitness) -> str:
    """``"MEAN (success rate RATE)"`` for people."""
    return f"{fit.value:.4f} (success rate {fit.extra['success_rate']:.2f})"


def check_test_seeds(cfg: RunConfig, test_seed: int, test_episodes: int) -> tuple[int, ...]:
    """The unseen test seeds ``test_seed`` .. ``+ test_episodes``; a ConfigError naming the key
    when they meet the run's training or validation seeds."""
    e, p = cfg.evaluation, cfg.path
    check(test_episodes >= 0, p, "[fitness] test_episodes", ">= 0", test_episodes)
    check(test_seed >= 0, p, "[fitness] test_seed", ">= 0", test_seed)
    test = range(test_seed, test_seed + test_episodes)
    train = range(e.seed, e.last_seed(cfg.run.generations) + 1)
    valid = range(e.validation_seed, e.validation_seed + e.validation_episodes)
    spans = " and ".join(f"{r.start}-{r.stop - 1}" for r in (train, valid) if r)
    for used in (train, valid):
        check(not (test and used and max(test.start, used.start) < min(test.stop, used.stop)),
              p, "[fitness] test_seed", f"such that the {test_episodes} test seeds miss the "
              f"training and validation seeds ({spans})", test_seed)
    return tuple(test)
