"""Ranking with tie-breaks, tournament win probabilities, roulette proportions, lexicase."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ge.fitness import Fitness
from ge.selection import lexicase, rank_order, roulette, tournament


def fit(v, c=0, d=0):
    return Fitness(v, {"complexity": c, "depth": d})


def test_rank_order_uses_fitness_then_complexity_then_depth():
    pop = [fit(1, 5, 1), fit(2, 9, 9), fit(1, 3, 4), fit(1, 3, 2), Fitness.worst("x")]
    assert rank_order(pop).tolist() == [1, 3, 2, 0, 4]
    assert rank_order(pop, ("depth", "complexity")).tolist() == [1, 0, 3, 2, 4]
    assert rank_order(pop, ()).tolist() == [1, 0, 2, 3, 4]  # ties keep population order


def test_deterministic_tournament_picks_the_best_contestant():
    order = rank_order([fit(v) for v in [3, 1, 4, 1, 5, 9, 2, 6]])
    rng = np.random.default_rng(0)
    winners = tournament(order, 2000, 8, 1.0, rng)
    # a tournament of 8 drawn with replacement misses the best (index 5) with (7/8)^8
    share = np.mean(winners == 5)
    assert abs(share - (1 - (7 / 8) ** 8)) < 0.03


def test_tournament_probability_lets_the_second_win():
    order = rank_order([fit(1.0), fit(0.0)])
    rng = np.random.default_rng(1)
    contestants_distinct = 0.5  # a size-2 tournament over 2 individuals holds both half the time
    winners = tournament(order, 20000, 2, 0.7, rng)
    share_best = np.mean(winners == 0)
    expected = (1 - contestants_distinct) * 0.5 + contestants_distinct * 0.7
    assert abs(share_best - expected) < 0.015


def test_roulette_is_proportional_and_skips_failures():
    pop = [fit(1.0), fit(3.0), Fitness.worst("x"), fit(5.0)]
    rng = np.random.default_rng(2)
    picks = np.bincount(roulette(pop, 30000, rng), minlength=4) / 30000
    # shifted by the worst valid value: weights 0+, 2, -, 4
    assert picks[2] == 0
    assert abs(picks[1] - 2 / 6) < 0.015 and abs(picks[3] - 4 / 6) < 0.015


def cases(*scores):
    return Fitness(float(np.mean(scores)), {"episodes": [{"score": s} for s in scores]})


def test_lexicase_keeps_choosing_the_specialist_the_mean_ranks_last():
    # the generalist has the best mean; the specialist alone solves case 0 and is picked
    # whenever case 0 comes first (a quarter of the time); the middling three never
    pop = [cases(5, 5, 5, 5), cases(9, 0, 0, 0)] + [cases(3, 3, 3, 3)] * 3
    picks = np.bincount(lexicase(pop, 8000, np.random.default_rng(3)), minlength=5) / 8000
    assert abs(picks[1] - 0.25) < 0.02 and abs(picks[0] - 0.75) < 0.02
    assert rank_order(pop).tolist()[-1] == 1


def test_lexicase_counts_scores_within_the_median_absolute_deviation_as_ties():
    # every case's scores spread by 1 (MAD 1): 9.5 ties with 10, 8.5 does not
    pop = [cases(10, 10), cases(9.5, 9.5), cases(8.5, 8.5), cases(0, 0)]
    picks = np.bincount(lexicase(pop, 4000, np.random.default_rng(4)), minlength=4) / 4000
    assert abs(picks[0] - 0.5) < 0.03 and picks[2] == picks[3] == 0


def test_lexicase_skips_failures_and_is_deterministic_for_a_seed():
    pop = [Fitness.worst("x"), cases(1, 2, 3), cases(3, 2, 1)]
    a = lexicase(pop, 500, np.random.default_rng(5))
    assert 0 not in a and set(a.tolist()) == {1, 2}
    assert a.tolist() == lexicase(pop, 500, np.random.default_rng(5)).tolist()
    failed = [Fitness.worst("x"), Fitness.worst("y")]
    assert set(lexicase(failed, 50, np.random.default_rng(6)).tolist()) <= {0, 1}


def test_lexicase_without_per_case_scores_says_what_it_needs():
    with pytest.raises(ValueError, match=r"extra\['episodes'\]"):
        lexicase([fit(1.0), fit(2.0)], 3, np.random.default_rng(7))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.integers(-5, 5), min_size=3, max_size=3), min_size=2, max_size=12),
       st.integers(0, 2**32 - 1))
def test_every_lexicase_winner_is_within_epsilon_of_the_best_on_some_case(rows, seed):
    pop = [cases(*row) for row in rows]
    scores = np.array(rows, dtype=float)
    epsilon = np.median(np.abs(scores - np.median(scores, axis=0)), axis=0)
    top = scores.max(axis=0) - epsilon
    for i in lexicase(pop, 20, np.random.default_rng(seed)):
        assert (scores[i] >= top).any()
