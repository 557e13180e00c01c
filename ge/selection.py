"""Parent selection (tournament with a win probability, roulette, epsilon-lexicase) and the
ranking of individuals.

Individuals are ranked by fitness value first, then by the tie-breaks in order (default:
lower ``complexity``, then lower ``depth``, as in the thesis), read from the fitness's extra
fields. Ties after that keep population order, so selection is deterministic for a seed.

Epsilon-lexicase (La Cava, Spector and Danai 2016) selects on the per-case scores instead of
their mean: each selection walks the cases in a fresh random order and keeps only the
individuals within epsilon (the population's median absolute deviation on that case) of the
pool's best there. A tree that solves cases the mean-best trees fail, such as the episodes
with a SAM site on the way, keeps being chosen although its mean is lower, which works against
a population converging on one local maximum (measured in docs/ge.md, "Selection on
scenario1's family": it helped there with 12 episodes a generation, not with 6). Written here
because it is a few lines of numpy over the score matrix and no maintained library offers it
for our fitness objects.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ge.fitness import Fitness, case_scores

TIE_BREAKS = ("complexity", "depth")


def rank_order(fitnesses: Sequence[Fitness], tie_break: Sequence[str] = TIE_BREAKS) -> np.ndarray:
    """Indices from best to worst (value descending, then each tie-break ascending)."""
    keys = [(-f.value, *(f.get(name) for name in tie_break)) for f in fitnesses]
    return np.array(sorted(range(len(keys)), key=keys.__getitem__), dtype=np.int64)


def tournament(
    order: np.ndarray, n: int, size: int, prob: float, rng: np.random.Generator
) -> np.ndarray:
    """``n`` winners of tournaments of ``size`` drawn with replacement.

    The best contestant wins with probability ``prob``, else the second with ``prob``, and so
    on; the last one takes what is left (``prob = 1`` is the deterministic tournament).
    """
    rank_of = np.empty_like(order)
    rank_of[order] = np.arange(len(order))
    contestants = rng.integers(0, len(order), size=(n, size))
    ranks = np.sort(rank_of[contestants], axis=1)
    if prob >= 1.0:
        place = np.zeros(n, dtype=np.int64)
    else:
        place = np.minimum(rng.geometric(prob, size=n) - 1, size - 1)
    return order[ranks[np.arange(n), place]]


def roulette(fitnesses: Sequence[Fitness], n: int, rng: np.random.Generator) -> np.ndarray:
    """Fitness-proportionate selection; values are shifted so the worst valid one weighs least."""
    values = np.array([f.value for f in fitnesses], dtype=float)
    ok = np.isfinite(values)
    if not ok.any():
        return rng.integers(0, len(values), size=n)
    weights = np.where(ok, values - values[ok].min(), 0.0)
    weights[ok] += 1e-9 + 1e-6 * max(1.0, float(np.abs(values[ok]).max()))
    return rng.choice(len(values), size=n, p=weights / weights.sum())


def lexicase(fitnesses: Sequence[Fitness], n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` epsilon-lexicase selections over the per-case scores (:func:`case_scores`).

    Individuals that failed never win unless all did. Several left after the last case: a
    random one of them. (Taking the simplest there instead starved the population: on a
    two-case Santa Fe ant, runs stalled on their first local best.)
    """
    valid = [i for i, f in enumerate(fitnesses) if not f.failed]
    if not valid:
        return rng.integers(0, len(fitnesses), size=n)
    rows = [case_scores(fitnesses[i]) for i in valid]
    if len({len(r) for r in rows}) != 1 or not rows[0]:
        raise ValueError("lexicase selection needs the same number of per-case scores "
                         "(extra['episodes'][k]['score']) for every individual")
    scores = np.array(rows, dtype=float)
    epsilon = np.median(np.abs(scores - np.median(scores, axis=0)), axis=0)
    picks = np.empty(n, dtype=np.int64)
    for k in range(n):
        pool = np.arange(len(valid))
        for case in rng.permutation(scores.shape[1]):
            column = scores[pool, case]
            pool = pool[column >= column.max() - epsilon[case]]
            if len(pool) == 1:
                break
        picks[k] = valid[pool[rng.integers(len(pool))]]
    return picks


def _tournament(fitnesses: Sequence[Fitness], n: int, rng: np.random.Generator,
                s: Any) -> np.ndarray:
    return tournament(rank_order(fitnesses, s.tie_break), n, s.tournament_size,
                      s.tournament_prob, rng)


Selection = Callable[[Sequence[Fitness], int, np.random.Generator, Any], np.ndarray]
# ``[selection] method`` -> selection (fitnesses, n, rng, the [selection] section): the engine
# resolves it once, config validation reads the names
SELECTIONS: dict[str, Selection] = {
    "tournament": _tournament,
    "roulette": lambda fitnesses, n, rng, s: roulette(fitnesses, n, rng),
    "lexicase": lambda fitnesses, n, rng, s: lexicase(fitnesses, n, rng),
}
