"""Behaviour-preserving simplification and trace-based pruning.

``simplify`` rewrites a tree bottom-up until nothing changes. Every rule keeps, on every
possible sequence of observations, both the root status and the actions requested per tick
(which action leaves are ticked, in which order) -- ``tests/bt/test_simplify.py`` checks that
with random trees and leaf outcomes. Rules that depend on what a subtree *can* return use a
small static analysis (``possible``); with a vocabulary it knows conditions and instant
actions never return RUNNING, without one every leaf may return anything.

Rules:
  * ``sequence(a, sequence(b, c))`` -> ``sequence(a, b, c)`` (same for each of the four
    sequence/fallback kinds, never across kinds);
  * a sequence drops the children after one that can never SUCCEED, a fallback after one that
    can never FAIL (they are never ticked);
  * a memoryless subtree (e.g. a leaf) repeated right after itself in a sequence or fallback is
    dropped: leaves are functions of the observation (``test(obs)``, ``check(obs)``), so the
    copy would return what the first did, and its requests would lose to the first's;
  * a composite with one child -> the child (parallel only when its thresholds are 1 and 1);
  * ``inverter(inverter(x))`` -> x; ``inverter(force_success(x))`` -> ``force_failure(x)`` and
    back; ``force_*(force_*(x))`` and ``force_*(inverter(x))`` -> ``force_*(x)`` (outer wins);
  * ``force_success(x)`` -> x if x can never fail (``force_failure`` likewise);
  * ``repeat(n=1, x)``, ``retry(n=1, x)`` -> x; ``repeat`` of a child that can never succeed
    and ``retry`` of one that can never fail -> the child;
  * ``timeout(x)`` -> x if x can never be RUNNING;
  * ``run_once(run_once(x))`` -> ``run_once(x)``; ``reset_on_tick(x)`` -> x if x has no memory
    (only leaves, reactive composites and status decorators, or it can never be RUNNING and
    holds no run_once); ``reset_on_tick(reset_on_tick(x))`` -> ``reset_on_tick(x)``.

``prune`` drops the subtrees a trace never ticked: on the traced episodes the pruned tree
behaves exactly as the original; elsewhere it may not (that is its point).

``reductions`` lists the trees one edit smaller (a node replaced by one of its children, or one
child of a sequence or fallback dropped). They may behave differently: a caller that can score
trees (the GE recon fitness's trim) keeps those that score no worse.
"""

from __future__ import annotations

from collections.abc import Sequence

from bt.engine import Trace
from bt.nodes import Node, resolve_threshold
from bt.vocabulary import Vocabulary, leaf_kind

__all__ = ["possible", "prune", "reductions", "simplify"]

R, S, F = 1, 2, 4  # bit sets of statuses a subtree can return
ANY = R | S | F
_SEQUENCES = frozenset({"sequence", "reactive_sequence"})
_FALLBACKS = frozenset({"fallback", "reactive_fallback"})
_FORCES = {"force_success": S, "force_failure": F}
_MEMORYLESS = frozenset({"reactive_sequence", "reactive_fallback", "inverter",
                         "force_success", "force_failure"})


def _leaf_bits(name: str, vocabulary: Vocabulary | None) -> int:
    if vocabulary is None:
        return ANY
    if leaf_kind(vocabulary, name) == "condition":
        return S | F
    return S | F if vocabulary.actions[name].instant else ANY


def possible(tree: Node, vocabulary: Vocabulary | None = None) -> int:
    """Bit set (R=1, S=2, F=4) of statuses ``tree`` may return; an over-approximation."""
    if tree.is_leaf:
        return _leaf_bits(tree.name, vocabulary)
    kids = [possible(c, vocabulary) for c in tree.children]
    kind = tree.kind
    if kind in _SEQUENCES or kind in _FALLBACKS:
        cont, stop = (S, F) if kind in _SEQUENCES else (F, S)
        out = 0
        for bits in kids:  # child i is reached only if all before can return `cont`
            out |= bits & (R | stop)
            if not bits & cont:
                return out
        return out | cont
    if kind == "parallel":
        n = len(kids)
        need = resolve_threshold(tree.param("success"), n)
        fail_at = resolve_threshold(tree.param("failure"), n)
        out = R if any(b & R for b in kids) else 0
        if sum(1 for b in kids if b & S) >= need:
            out |= S
        if sum(1 for b in kids if b & F) >= min(fail_at, n - need + 1):
            out |= F
        return out
    (c,) = kids
    done = c & (S | F)
    if kind == "inverter":
        return (c & R) | (S if c & F else 0) | (F if c & S else 0)
    if kind in _FORCES:
        return (c & R) | (_FORCES[kind] if done else 0)
    if kind == "repeat":
        return c | (R if c & S and tree.param("n") > 1 else 0)
    if kind == "retry":
        return c | (R if c & F and tree.param("n") > 1 else 0)
    if kind == "timeout":
        return c | (F if c & R else 0)
    return c  # run_once, reset_on_tick


def _memoryless(n: Node) -> bool:
    return n.is_leaf or (n.kind in _MEMORYLESS and all(_memoryless(c) for c in n.children))


def _rewrite(n: Node, vocabulary: Vocabulary | None) -> Node:
    """One bottom-up pass; children first, then the rules at this node."""
    if n.is_leaf:
        return n
    kids = tuple(_rewrite(c, vocabulary) for c in n.children)
    kind = n.kind
    if kind in _SEQUENCES or kind in _FALLBACKS:
        flat: list[Node] = []
        for c in kids:
            for d in c.children if c.kind == kind else (c,):
                if not (flat and flat[-1] == d and _memoryless(d)):
                    flat.append(d)
        cont = S if kind in _SEQUENCES else F
        for i, c in enumerate(flat):
            if not possible(c, vocabulary) & cont:
                del flat[i + 1:]
                break
        return flat[0] if len(flat) == 1 else Node(kind, "", n.params, tuple(flat))
    if kind == "parallel":
        if len(kids) == 1:
            return kids[0]  # only valid thresholds for one child are 1 and 1
        return Node(kind, "", n.params, kids)
    (c,) = kids
    bits = possible(c, vocabulary)
    if kind == "inverter":
        if c.kind == "inverter":
            return c.children[0]
        if c.kind in _FORCES:
            flipped = "force_failure" if c.kind == "force_success" else "force_success"
            return Node(flipped, "", (), c.children)
    elif kind in _FORCES:
        if c.kind in _FORCES or c.kind == "inverter":
            c = c.children[0]
            bits = possible(c, vocabulary)
        if not bits & (F if kind == "force_success" else S):
            return c
    elif kind in ("repeat", "retry"):
        counted = S if kind == "repeat" else F
        if n.param("n") == 1 or not bits & counted:
            return c
    elif kind == "timeout":
        if not bits & R:
            return c
    elif kind == "run_once":
        if c.kind == "run_once":
            return c
    elif kind == "reset_on_tick":
        if c.kind == "reset_on_tick":
            return c
        has_run_once = any(d.kind == "run_once" for d in c.walk())
        if _memoryless(c) or (not bits & R and not has_run_once):
            return c
    return Node(kind, "", n.params, (c,))


def simplify(tree: Node, vocabulary: Vocabulary | None = None) -> Node:
    """The smallest tree the rules reach; behaves exactly like ``tree`` tick by tick."""
    while True:
        smaller = _rewrite(tree, vocabulary)
        if smaller == tree:
            return tree
        tree = smaller


def prune(tree: Node, trace: Trace | Sequence[int]) -> Node:
    """Drop the children of sequences, fallbacks and decorators that were never ticked in
    ``trace`` (a Trace of this tree, or its per-node tick counts in preorder). A parallel keeps
    all its children (its thresholds count them)."""
    counts = trace.counts if isinstance(trace, Trace) else list(trace)
    if isinstance(trace, Trace) and trace.tree != tree:
        raise ValueError("prune: the trace was recorded for a different tree")
    if len(counts) != sum(1 for _ in tree.walk()):
        raise ValueError(f"prune: {len(counts)} counts for a tree of "
                         f"{sum(1 for _ in tree.walk())} nodes")
    if counts[0] == 0:
        raise ValueError("prune: the trace never ticked the root")
    index = 0

    def keep(n: Node) -> Node | None:
        nonlocal index
        ticked = counts[index] > 0
        index += 1
        kids = [keep(c) for c in n.children]
        if not ticked:
            return None
        if n.is_leaf:
            return n
        if n.kind == "parallel":
            alive = tuple(k if k is not None else c for k, c in zip(kids, n.children,
                                                                    strict=True))
        else:
            alive = tuple(k for k in kids if k is not None)
            if not alive:
                raise ValueError(f"prune: {n.kind} was ticked but none of its children was")
        return Node(n.kind, "", n.params, alive)

    pruned = keep(tree)
    assert pruned is not None
    return pruned


def reductions(tree: Node) -> list[Node]:
    """Every distinct tree one edit smaller than ``tree``, smallest first: a composite or
    decorator replaced by one of its children, or one child dropped from a sequence or fallback
    that has several (never from a parallel, whose thresholds count its children)."""

    def smaller(n: Node) -> list[Node]:
        out = list(n.children)
        kids = n.children
        if (n.kind in _SEQUENCES or n.kind in _FALLBACKS) and len(kids) > 1:
            out += [Node(n.kind, "", n.params, kids[:i] + kids[i + 1:]) for i in range(len(kids))]
        for i, c in enumerate(kids):
            out += [Node(n.kind, "", n.params, kids[:i] + (v,) + kids[i + 1:]) for v in smaller(c)]
        return out

    unique = dict.fromkeys(smaller(tree))
    return sorted(unique, key=lambda t: sum(1 for _ in t.walk()))
