"""Flat programs (bt.program) and their interpreter (bt.flat) against the reference, bt.engine:
the same root status, the same winning action per channel and the same node tick counts on
every tick, for random trees over every node kind and for hand-made edge cases, on the
compiled module and on the interpreted .py source."""

from __future__ import annotations

import importlib.util
import pickle
from pathlib import Path
from types import ModuleType, SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bt
import bt.flat
from bt.nodes import KINDS
from bt.program import KIND_NAMES, NotFlatError, compile_program
from bt.slots import SlotVocabulary

# conditions c1-c3; actions on three channels, with a done slot and an applicable slot each,
# plus two of other shapes: a3 (never done, applicable while slot 4 or c1's slot is set) and
# i2 (done when c2 is set, always applicable)
VOCAB = SlotVocabulary(
    conditions={"c1": 0, "c2": 1, "c3": 2},
    actions={"a1": ("move", False, 3, (4,)), "a2": ("move", False, 5, (6,)),
             "i1": ("sensor", True, 7, (8,)), "r1": ("comms", False, 9, (10,)),
             "a3": ("move", False, -1, (4, 0)), "i2": ("sensor", True, 1, ())})


def _source_module() -> ModuleType:
    """bt/flat.py run by the interpreter, whether or not the compiled module is built."""
    path = Path(bt.flat.__file__).with_name("flat.py")
    spec = importlib.util.spec_from_file_location("bt_flat_source", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module", params=["compiled", "interpreted"])
def flat(request) -> ModuleType:
    if request.param == "interpreted":
        module = _source_module()
        assert not module.is_compiled()
        return module
    if not bt.flat.is_compiled():
        pytest.skip("bt.flat not built (python setup.py build_ext --inplace)")
    return bt.flat


def flags_of(**letters: str) -> np.ndarray:
    """Flags from letters: conditions S/F; a1, a2, i1, r1 S (done), F (not applicable) or R
    (proceed); leaves not named fail."""
    flags = np.zeros(VOCAB.n_slots, dtype=np.int8)
    for name, letter in letters.items():
        if name in VOCAB.conditions:
            flags[VOCAB.conditions[name].slot] = letter == "S"
        else:
            spec = VOCAB.actions[name]
            flags[spec.done_slot] = letter == "S"
            flags[spec.applicable_slots[0]] = letter == "R"
    return flags


def crosscheck(flat: ModuleType, tree: bt.Node, episodes: list[list[np.ndarray]]) -> tuple[
        list[str], list[int]]:
    """Tick the engine and the flat tree side by side (reset() between episodes), asserting
    the same status, actions and counts every tick; the status letters and the counts."""
    trace = bt.Trace(tree, record=False)
    bound = bt.bind(tree, VOCAB, trace)
    ours = flat.FlatTree(compile_program(tree, VOCAB))
    letters = []
    for episode in episodes:
        bound.reset()
        ours.reset()
        out = ""
        for k, flags in enumerate(episode):
            status = bound.tick(flags)
            assert ours.tick(flags) == status, f"tick {k} of {bt.to_text(tree)}"
            assert ours.out.tolist() == VOCAB.compose(bound.requests).tolist(), f"tick {k}"
            assert ours.counts.tolist() == trace.counts, f"tick {k}"
            out += status.name[0]
        letters.append(out)
    return letters, trace.counts


def leaf_counts(tree: bt.Node, counts: list[int]) -> dict[str, int]:
    return {n.name: c for n, c in zip(tree.walk(), counts, strict=True) if n.is_leaf}


def run(flat: ModuleType, text: str, *rows: dict[str, str]) -> tuple[str, dict[str, int]]:
    """One episode of letter rows: the statuses and the tick count of each leaf."""
    tree = bt.parse(text, VOCAB)
    (letters,), counts = crosscheck(flat, tree, [[flags_of(**row) for row in rows]])
    return letters, leaf_counts(tree, counts)


ROW = st.integers(0, 2 ** VOCAB.n_slots - 1).map(
    lambda bits: np.array([(bits >> s) & 1 for s in range(VOCAB.n_slots)], dtype=np.int8))


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), episodes=st.lists(st.lists(ROW, min_size=1, max_size=10), min_size=1,
                                         max_size=3))
def test_random_trees_tick_as_the_engine_does(flat, strategies, data, episodes):
    tree = data.draw(strategies.tree(VOCAB, KINDS))
    crosscheck(flat, tree, episodes)
    # run() ticks the rows from C: the same as tick by tick
    ours, again = (flat.FlatTree(compile_program(tree, VOCAB)) for _ in range(2))
    statuses, actions = ours.run(np.array(episodes[0]))
    for k, flags in enumerate(episodes[0]):
        assert (statuses[k], actions[k].tolist()) == (again.tick(flags), again.out.tolist())


def test_a_reactive_composite_halts_the_child_it_leaves(flat):
    # tick 2: c1 wins, the running sequence is halted; tick 3: it restarts at a1
    assert run(flat, "reactive_fallback(c1, inverter(sequence(a1, a2)))",
               {"a1": "S", "a2": "R"}, {"c1": "S"}, {"a1": "R"}) == (
        "RSR", {"c1": 3, "a1": 2, "a2": 1})
    # a higher-priority child that starts running halts the lower one
    assert run(flat, "reactive_fallback(a1, sequence(a2, r1))",
               {"a2": "S", "r1": "R"}, {"a1": "R"}, {"a2": "R"}) == (
        "RRR", {"a1": 3, "a2": 2, "r1": 1})
    # a memory sequence is not halted: it resumes
    assert run(flat, "sequence(c1, sequence(a1, a2))",
               {"c1": "S", "a1": "S", "a2": "R"}, {"a2": "R"}) == (
        "RR", {"c1": 1, "a1": 1, "a2": 2})


def test_parallel_thresholds_and_halting(flat):
    # done children are not ticked again; on success the running one is halted, and the
    # next activation starts afresh
    assert run(flat, "parallel(success=2, a1, sequence(a2, c1), r1)",
               {"a1": "S", "a2": "R", "r1": "R"}, {"a1": "F", "a2": "R", "r1": "S"},
               {"a1": "S", "a2": "S", "c1": "S", "r1": "R"}) == (
        "RSS", {"a1": 2, "a2": 3, "c1": 1, "r1": 2})
    # success can no longer be reached: decided after the first child
    assert run(flat, "parallel(success=3, failure=3, a1, a2, r1)", {"a2": "R"}) == (
        "F", {"a1": 1, "a2": 0, "r1": 0})
    assert run(flat, "parallel(success=1, failure=-2, a1, a2, r1)",
               {"a1": "R", "r1": "R"}, {"a1": "F", "r1": "R"}) == (
        "RF", {"a1": 2, "a2": 1, "r1": 1})


def test_timeout_halts_its_child(flat):
    assert run(flat, "timeout(ticks=2, sequence(a1, a2))", *[{"a1": "S", "a2": "R"}] * 4) == (
        "RRFR", {"a1": 2, "a2": 3})
    # a timed-out parallel forgets its finished children: a2 is ticked again
    assert run(flat, "timeout(ticks=1, parallel(a1, a2))",
               {"a1": "R", "a2": "S"}, {"a1": "R", "a2": "S"}, {"a1": "R", "a2": "S"}) == (
        "RFR", {"a1": 2, "a2": 2})


def test_counted_loops_yield_before_the_next_round(flat):
    assert run(flat, "repeat(n=3, c1)", *[{"c1": "S"}] * 4) == ("RRSR", {"c1": 4})
    assert run(flat, "repeat(n=2, a1)", {"a1": "R"}, {"a1": "S"}) == ("RS", {"a1": 3})
    assert run(flat, "retry(n=2, a1)", {"a1": "R"}, {"a1": "F"}) == ("RF", {"a1": 3})


def test_run_once_and_reset_on_tick(flat):
    assert run(flat, "run_once(a1)", {"a1": "R"}, {"a1": "F"}, {"a1": "S"}) == (
        "RFF", {"a1": 2})
    assert run(flat, "reset_on_tick(sequence(c1, a1))", {"c1": "S", "a1": "R"},
               {"a1": "R"}) == ("RF", {"c1": 2, "a1": 1})
    assert run(flat, "reset_on_tick(run_once(c1))", {"c1": "S"}, {}) == ("SF", {"c1": 2})
    # reset() forgets run_once results (and halts the running sequence)
    tree = bt.parse("parallel(success=1, failure=2, run_once(a1), sequence(c1, a2))", VOCAB)
    rows = [flags_of(a1="F", c1="S", a2="R"), flags_of(a1="S", a2="R")]
    letters, counts = crosscheck(flat, tree, [rows, rows])
    assert letters == ["RR", "RR"] and leaf_counts(tree, counts) == {"a1": 2, "c1": 2, "a2": 4}


def test_first_request_of_a_channel_wins_and_unrequested_channels_are_minus_one(flat):
    ours = flat.FlatTree(compile_program(bt.parse("parallel(i1, i2, a2, a1)", VOCAB), VOCAB))
    value = {name: spec.value for name, spec in VOCAB.actions.items()}
    assert ours.tick(flags_of(i1="R", a1="R", a2="R")) == bt.RUNNING  # i2 proceeds too
    assert ours.out.tolist() == [value["a2"], value["i1"], -1]
    ours.reset()
    assert ours.out.tolist() == [-1, -1, -1]
    # done (i1; i2 while c2 is set) and not applicable (a2) request nothing
    assert ours.tick(flags_of(i1="S", c2="S", a2="F", a1="R")) == bt.FAILURE
    assert ours.out.tolist() == [-1, -1, -1]
    ours.reset()
    assert ours.tick(flags_of(i1="S", c2="S", a2="S", a1="R")) == bt.RUNNING
    assert ours.out.tolist() == [value["a1"], -1, -1]


def test_program_is_flat_arrays_in_preorder():
    tree = bt.parse("reactive_fallback(parallel(success=-1, failure=-1, c1, a3),"
                    " repeat(n=3, i2), reset_on_tick(run_once(c2)), timeout(ticks=4, a1))",
                    VOCAB)
    p = compile_program(tree, VOCAB)
    nodes = list(tree.walk())
    kinds = [KIND_NAMES[k] for k in p.kind]
    assert kinds == [("condition" if n.name in VOCAB.conditions else "action") if n.is_leaf
                     else n.kind for n in nodes]
    for i, n in enumerate(nodes):
        kids = p.children[p.first[i]:p.first[i] + p.n_children[i]].tolist()
        assert [nodes[j] for j in kids] == list(n.children)
        assert p.end[i] - i == len(list(n.walk()))
    assert p.param.tolist() == [0, 2, 0, 0, 3, 0, 1, 0, 0, 4, 0]  # parallel 2 = all children
    assert p.failure_threshold.tolist()[1] == 2
    a3 = kinds.index("action")
    assert (p.slot[a3], p.channel[a3], p.instant[a3]) == (-1, 0, 0)
    first, count = p.applicable_first[a3], p.applicable_count[a3]
    assert p.applicable[first:first + count].tolist() == [4, 0]
    assert (p.n_channels, p.n_slots, p.n_nodes) == (3, 5, 11)
    with pytest.raises(ValueError):
        p.kind[0] = 0  # read-only


def test_tick_and_run_check_the_length_of_the_flags(flat):
    ours = flat.FlatTree(compile_program(bt.parse("r1", VOCAB), VOCAB))
    with pytest.raises(ValueError, match="10 flags, the program reads 11"):
        ours.tick(np.zeros(10, dtype=np.int8))
    with pytest.raises(ValueError, match="stream of rows"):
        ours.run(np.zeros(11, dtype=np.int8))


def test_a_vocabulary_without_the_table_is_not_flat(vocab):
    tree = bt.parse("sequence(c1, a1)", vocab)  # the dict-reading ScriptedVocabulary
    with pytest.raises(NotFlatError, match="leaf 'c1': its _Condition has no table field 'slot'"):
        compile_program(tree, vocab)
    error = pickle.loads(pickle.dumps(NotFlatError("x")))
    assert isinstance(error, ValueError) and str(error) == "x"
    with pytest.raises(bt.BindError):
        compile_program(bt.parse("nope"), VOCAB)


@pytest.mark.parametrize("field,value,message", [
    ("channel_index", 1, "channel_index 1 is not its channel 'move'"),
    ("value", -1, "'value' must be >= 0, found -1"),
    ("done_slot", 2.0, "'done_slot' must be an int, found 2.0"),
    ("applicable_slots", (1, -2), "'applicable_slots' must be >= 0, found -2"),
    ("applicable_slots", 3, "'applicable_slots' must be a tuple of ints, found 3"),
])
def test_a_broken_table_row_is_not_flat(field, value, message):
    row = {"name": "go", "channel": "move", "channel_index": 0, "value": 0, "instant": False,
           "done_slot": -1, "applicable_slots": (), field: value}
    vocabulary = SimpleNamespace(conditions={}, actions={"go": SimpleNamespace(**row)},
                                 channels=("move", "sensor"))
    with pytest.raises(NotFlatError, match=message.replace("(", r"\(").replace(")", r"\)")):
        compile_program(bt.leaf("go"), vocabulary)


def test_stale_build_is_told_from_the_recorded_hash(flat, tmp_path):
    manifest = tmp_path / "_compiled.json"
    manifest.write_text('{"bt.flat": "0"}')
    assert flat.stale_build(manifest) == flat.is_compiled()
    assert not flat.stale_build(tmp_path / "missing.json")
    assert not flat.stale_build()  # the build in use is the one of this source
