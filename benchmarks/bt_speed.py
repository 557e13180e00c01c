"""Tick speed of the bt engine against py_trees and BehaviorTree.CPP, side by side in one run,
and of the flat tree interpreter beside them.

The same ~30-node tree (mixed composites and decorators over dict-reading leaves) is ticked on
the same pre-drawn observation stream by
  * ours:    bt.bind(tree, vocab).tick(obs)
  * py_trees: bt.pytrees_bridge.PyTreesTree (py_trees' root.tick_once, leaves call the vocab)
  * BT.CPP:  bt.btcpp.BtcppTree (behaviortreepy tick_exactly_once, leaves are Python callbacks)
once with reactive composites (memory=False, the target: ours >= 20x py_trees) and once with
memory composites. All three must agree on the root status and requested actions every tick.

The flat interpreter (bt.flat.FlatTree, compiled by setup.py) ticks the same tree as a flat
program over the same leaves as table rows (bt.SlotVocabulary: a condition reads its flag, an
action a done flag and an applicable flag) on the same stream as int8 flag rows; it must agree
with ours on statuses, actions and node tick counts. It is timed ticked from C (FlatTree.run
over all rows, as a compiled episode runner calls tick_c) and from Python (FlatTree.tick per
row). Goal: >= 10 million node ticks per second from C.

    python benchmarks/bt_speed.py [--ticks 2000] [--seed 0]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

import bt
import bt.flat
from bt.btcpp import BtcppTree
from bt.pytrees_bridge import PyTreesTree

# 32 nodes: 10 composites, 5 decorators, 17 leaves (conditions k*, actions m* / s* / r*)
REACTIVE_TREE = """
reactive_fallback(
  reactive_sequence(k0, inverter(k1), force_success(reactive_fallback(m0, m1)), r0),
  reactive_sequence(k2, reactive_fallback(k3, m2)),
  reactive_sequence(k4, reactive_fallback(inverter(k5), reactive_sequence(s0, m3))),
  reactive_sequence(inverter(k6), force_success(s1), reactive_fallback(k7, m4)),
  m5)
"""
CONDITIONS = [f"k{i}" for i in range(8)]
ACTIONS = {**{f"m{i}": ("move", False) for i in range(6)},
           "s0": ("sensor", True), "s1": ("sensor", True), "r0": ("comms", True)}


def dict_vocab() -> bt.ScriptedVocabulary:
    """Leaves read their outcome from the observation dict."""
    return bt.ScriptedVocabulary(CONDITIONS, ACTIONS)


def slot_vocab() -> bt.SlotVocabulary:
    """The same leaves as table rows: a condition reads its flag, an action a done flag and an
    applicable flag (done: SUCCESS, not applicable: FAILURE, else it requests)."""
    n = len(CONDITIONS)
    return bt.SlotVocabulary(
        {k: i for i, k in enumerate(CONDITIONS)},
        {a: (ch, instant, n + 2 * j, (n + 2 * j + 1,))
         for j, (a, (ch, instant)) in enumerate(ACTIONS.items())})


def observations(n: int, seed: int) -> list[dict]:
    """A stream in which each leaf keeps its outcome for a while (as in an episode)."""
    rng = np.random.default_rng(seed)
    names = CONDITIONS + list(ACTIONS)
    state = {k: bool(rng.random() < 0.3) for k in CONDITIONS}
    state.update({a: None for a in ACTIONS})
    out = []
    for _ in range(n):
        for k in names:
            if rng.random() < 0.1:
                if k in ACTIONS:
                    state[k] = (None, True, False)[rng.choice(3, p=[0.7, 0.15, 0.15])]
                else:
                    state[k] = bool(rng.random() < 0.3)
        out.append(dict(state))
    return out


def flag_rows(obs: list[dict], vocab: bt.SlotVocabulary) -> np.ndarray:
    """The observation stream as int8 flag rows of ``slot_vocab()``."""
    rows = np.zeros((len(obs), vocab.n_slots), dtype=np.int8)
    for r, o in enumerate(obs):
        for k, c in vocab.conditions.items():
            rows[r, c.slot] = o[k]
        for a, spec in vocab.actions.items():
            rows[r, spec.done_slot] = o[a] is True
            rows[r, spec.applicable_slots[0]] = o[a] is None
    return rows


def rate(tick: Callable[[dict], object], obs: list, min_seconds: float) -> float:
    """Best ticks/second over repeated passes through ``obs`` lasting >= min_seconds."""
    def run(stream: list) -> None:
        for o in stream:
            tick(o)

    return stream_rate(run, obs, min_seconds)


def stream_rate(run: Callable[[list], object], stream, min_seconds: float) -> float:
    """Best ticks/second of ``run(stream)``, which ticks once per item, over repeated calls
    lasting >= min_seconds."""
    best, spent = 0.0, 0.0
    while spent < min_seconds:
        t0 = time.perf_counter()
        run(stream)
        dt = time.perf_counter() - t0
        spent += dt
        best = max(best, len(stream) / dt)
    return best


def names(requests) -> dict:
    return {ch: s.name for ch, s in requests.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=2000, help="length of the observation stream")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seconds", type=float, default=1.0, help="min timing per engine")
    args = ap.parse_args()
    vocab, slots = dict_vocab(), slot_vocab()
    obs = observations(args.ticks, args.seed)
    rows = flag_rows(obs, slots)
    reactive = bt.parse(REACTIVE_TREE, vocab)
    memory = bt.parse(REACTIVE_TREE.replace("reactive_", ""), vocab)
    print(f"tree: {bt.complexity(reactive)} nodes, depth {bt.depth(reactive)}; "
          f"{args.ticks} observations, seed {args.seed}; bt.flat "
          f"{'compiled' if bt.flat.is_compiled() else 'NOT compiled (interpreted)'}")
    for label, tree in (("reactive (memory=False)", reactive), ("memory (memory=True)", memory)):
        agree(tree, vocab, obs)
        trace = bt.Trace(tree, record=False)
        traced = bt.bind(tree, vocab, trace)
        for o in obs:
            traced.tick(o)
        program = bt.compile_program(tree, slots)
        agree_flat(tree, vocab, obs, program, rows, trace.counts)
        engines = {"ours": bt.bind(tree, vocab), "py_trees": PyTreesTree(tree, vocab),
                   "BT.CPP": BtcppTree(tree, vocab)}
        rates = {name: rate(eng.tick, obs, args.seconds) for name, eng in engines.items()}
        flat = bt.flat.FlatTree(program)
        rates["flat, C"] = stream_rate(flat.run, rows, args.seconds)
        rates["flat, tick()"] = rate(flat.tick, list(rows), args.seconds)
        per_tick = sum(trace.counts) / len(obs)
        print(f"\n{label}: statuses and requests agree on all {len(obs)} ticks (the flat "
              f"program's node tick counts too); {per_tick:.1f} node ticks per tree tick")
        for name, r in rates.items():
            print(f"  {name:12s} {r:12,.0f} ticks/s  {1e6 / r:9.3f} us/tick  "
                  f"{r * per_tick / 1e6:8.2f} M node ticks/s")
        print(f"  ours / py_trees = {rates['ours'] / rates['py_trees']:.1f}x   "
              f"ours / BT.CPP = {rates['ours'] / rates['BT.CPP']:.1f}x")
        print(f"  flat, C / ours = {rates['flat, C'] / rates['ours']:.0f}x   "
              f"flat, tick() / ours = {rates['flat, tick()'] / rates['ours']:.1f}x   "
              f"flat, C = {rates['flat, C'] * per_tick / 1e6:.1f} M node ticks/s "
              f"(goal >= 10)")


def agree(tree: bt.Node, vocab: bt.ScriptedVocabulary, obs: list[dict]) -> None:
    """Exit unless py_trees and BT.CPP match ours (status, requests) on every tick."""
    for name, other in (("py_trees", PyTreesTree(tree, vocab)),
                        ("BT.CPP", BtcppTree(tree, vocab))):
        ours = bt.bind(tree, vocab)
        for k, o in enumerate(obs):
            a, b = (ours.tick(o), names(ours.requests)), (other.tick(o), names(other.requests))
            if a != b:
                raise SystemExit(f"{name} disagrees with ours at tick {k}: {a} vs {b}")


def agree_flat(tree: bt.Node, vocab: bt.ScriptedVocabulary, obs: list[dict],
               program: bt.Program, rows: np.ndarray, counts: list[int]) -> None:
    """Exit unless the flat program, ticked from C on ``rows``, matches ours on ``obs``: the
    status and the requested actions every tick, and the node tick counts ``counts`` of ours."""
    ours, flat = bt.bind(tree, vocab), bt.flat.FlatTree(program)
    statuses, actions = flat.run(rows)
    slots = slot_vocab()
    action_of = {(s.channel_index, s.value): a for a, s in slots.actions.items()}
    for k, o in enumerate(obs):
        a = (ours.tick(o), names(ours.requests))
        b = (statuses[k], {slots.channels[c]: action_of[c, v]
                           for c, v in enumerate(actions[k].tolist()) if v >= 0})
        if a != b:
            raise SystemExit(f"the flat program disagrees with ours at tick {k}: {a} vs {b}")
    if flat.counts.tolist() != counts:
        raise SystemExit(f"node tick counts: flat {flat.counts.tolist()}, ours {counts}")


if __name__ == "__main__":
    main()
