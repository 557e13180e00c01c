"""Metrics, simplification and pruning; the simplifier must keep behaviour tick by tick,
root status *and* the actions requested."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bt
from bt.nodes import KINDS
from bt.simplify import F, R, S, possible

ALL_KINDS = sorted(KINDS)


def behaviour(tree, vocab, script, names_of):
    bound = bt.bind(tree, vocab)
    return [(bound.tick(obs), names_of(bound.requests)) for obs in script]


def test_complexity_and_depth():
    tree = bt.parse("fallback(sequence(c1, a1), inverter(c2), a2)")
    assert bt.complexity(tree) == 7 and bt.depth(tree) == 3
    assert bt.complexity(bt.parse("c1")) == 1 and bt.depth(bt.parse("c1")) == 1


@pytest.mark.parametrize("text,expected", [
    ("sequence(c1, sequence(c2, a1), a2)", "sequence(c1, c2, a1, a2)"),
    ("reactive_fallback(reactive_fallback(c1, c2), c3)", "reactive_fallback(c1, c2, c3)"),
    ("sequence(c1, reactive_sequence(c2, a1))", "sequence(c1, reactive_sequence(c2, a1))"),
    ("fallback(c1, force_success(a1), a2, a3)", "fallback(c1, force_success(a1))"),
    ("reactive_sequence(c1, force_failure(a1), a2)", "reactive_sequence(c1, force_failure(a1))"),
    ("sequence(a1)", "a1"),
    ("fallback(c1, c1, sequence(c2, c2, a1), a1, a1)", "fallback(c1, sequence(c2, a1), a1)"),
    ("sequence(c1, sequence(c1, c2))", "sequence(c1, c2)"),
    ("sequence(inverter(c1), inverter(c1))", "inverter(c1)"),
    ("fallback(run_once(a1), run_once(a1))", "fallback(run_once(a1), run_once(a1))"),
    ("parallel(sequence(c1))", "c1"),
    ("inverter(inverter(c1))", "c1"),
    ("inverter(force_success(a1))", "force_failure(a1)"),
    ("force_failure(inverter(force_success(a1)))", "force_failure(a1)"),
    ("repeat(n=1, a1)", "a1"),
    ("retry(n=3, force_success(a1))", "force_success(a1)"),
    ("run_once(run_once(a1))", "run_once(a1)"),
    ("reset_on_tick(reactive_sequence(c1, a1))", "reactive_sequence(c1, a1)"),
    ("reset_on_tick(reset_on_tick(sequence(c1, a1)))", "reset_on_tick(sequence(c1, a1))"),
])
def test_rules_without_vocabulary(text, expected):
    assert bt.to_text(bt.simplify(bt.parse(text))) == expected


@pytest.mark.parametrize("text,expected", [
    # conditions and instant actions never run: these rules need the vocabulary
    ("fallback(force_success(c1), a1)", "force_success(c1)"),
    ("timeout(ticks=3, sequence(c1, i1))", "sequence(c1, i1)"),
    ("reset_on_tick(sequence(c1, i2))", "sequence(c1, i2)"),
    ("reset_on_tick(sequence(c1, a1))", "reset_on_tick(sequence(c1, a1))"),
    ("reset_on_tick(run_once(c1))", "reset_on_tick(run_once(c1))"),
    ("sequence(inverter(force_success(c1)), a1)", "force_failure(c1)"),
])
def test_rules_with_vocabulary(text, expected, vocab):
    assert bt.to_text(bt.simplify(bt.parse(text), vocab)) == expected


def test_possible_statuses(vocab):
    assert possible(bt.parse("c1"), vocab) == S | F
    assert possible(bt.parse("a1"), vocab) == R | S | F
    assert possible(bt.parse("parallel(success=2, c1, c2, force_failure(c3))"), vocab) == S | F
    assert possible(bt.parse("parallel(success=3, c1, c2, force_failure(c3))"), vocab) == F
    assert possible(bt.parse("repeat(n=2, c1)"), vocab) == R | S | F


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_simplify_preserves_status_and_requests_tick_by_tick(data, vocab, strategies,
                                                             names_of):
    tree = data.draw(strategies.tree(vocab, ALL_KINDS, max_depth=5), label="tree")
    script = data.draw(strategies.script(vocab, 1, 16), label="script")
    expected = behaviour(tree, vocab, script, names_of)
    for v in (None, vocab):
        small = bt.simplify(tree, v)
        assert bt.complexity(small) <= bt.complexity(tree)
        assert bt.simplify(small, v) == small
        assert behaviour(small, vocab, script, names_of) == expected, bt.to_text(small)


def test_simplify_reduces_typical_generated_trees(vocab):
    tree = bt.parse("fallback(fallback(sequence(sequence(c1, a1)), inverter(inverter(c2))),"
                    " force_success(i1), a3)")
    expected = "fallback(sequence(c1, a1), c2, force_success(i1))"
    assert bt.to_text(bt.simplify(tree, vocab)) == expected


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_prune_keeps_behaviour_on_the_traced_episodes(data, vocab, strategies, names_of):
    tree = data.draw(strategies.tree(vocab, ALL_KINDS, max_depth=5), label="tree")
    episodes = data.draw(st.lists(strategies.script(vocab, 1, 10), min_size=1, max_size=3))
    trace = bt.Trace(tree, record=False)
    bound = bt.bind(tree, vocab, trace)
    for script in episodes:
        bound.reset()
        for obs in script:
            bound.tick(obs)
    pruned = bt.prune(tree, trace)
    assert bt.complexity(pruned) <= bt.complexity(tree)
    for script in episodes:
        assert behaviour(pruned, vocab, script, names_of) == behaviour(tree, vocab, script,
                                                                       names_of)


def test_prune_removes_what_was_never_ticked(vocab):
    tree = bt.parse("fallback(c1, sequence(c2, a1), a2)")
    trace = bt.Trace(tree)
    bound = bt.bind(tree, vocab, trace)
    for c1 in (True, False):
        bound.tick({"c1": c1, "c2": False, "a1": None, "a2": None})
    # c2 failed once, so a2 ran; a1 never did
    assert bt.to_text(bt.prune(tree, trace)) == "fallback(c1, sequence(c2), a2)"
    assert bt.to_text(bt.simplify(bt.prune(tree, trace))) == "fallback(c1, c2, a2)"
    with pytest.raises(ValueError, match="never ticked the root"):
        bt.prune(tree, [0] * 6)
    with pytest.raises(ValueError, match="3 counts for a tree of 6 nodes"):
        bt.prune(tree, [1, 1, 1])


def test_reductions_are_every_tree_one_edit_smaller():
    tree = bt.parse("fallback(sequence(c1, inverter(c2)), a1)")
    got = [bt.to_text(t) for t in bt.reductions(tree)]
    assert got == [
        "a1",                                    # the root replaced by a child
        "fallback(a1)",                          # a child dropped
        "fallback(c1, a1)",                      # a composite replaced by a child
        "sequence(c1, inverter(c2))",
        "fallback(inverter(c2), a1)",
        "fallback(sequence(c1), a1)",
        "fallback(sequence(c1, inverter(c2)))",
        "fallback(sequence(inverter(c2)), a1)",
        "fallback(sequence(c1, c2), a1)",        # a decorator replaced by its child
    ]
    assert bt.reductions(bt.parse("c1")) == []


def test_reductions_never_drop_a_child_of_a_parallel():
    tree = bt.parse("parallel(success=2, failure=1, a1, a2)")
    assert [bt.to_text(t) for t in bt.reductions(tree)] == ["a1", "a2"]


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_reductions_are_distinct_valid_smaller_trees_smallest_first(data, vocab, strategies):
    tree = data.draw(strategies.tree(vocab, ALL_KINDS, max_depth=5), label="tree")
    smaller = bt.reductions(tree)
    sizes = [bt.complexity(t) for t in smaller]
    assert sizes == sorted(sizes) and all(s < bt.complexity(tree) for s in sizes)
    assert len(set(smaller)) == len(smaller) and tree not in smaller
    for t in smaller:
        bt.bind(bt.parse(bt.to_text(t)), vocab)  # prints, parses and binds
    if not tree.is_leaf:
        assert set(tree.children) <= set(smaller)
