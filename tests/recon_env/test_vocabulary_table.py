"""The recon vocabularies publish every leaf as a table row (bt.vocabulary.FlatConditionSpec,
FlatActionSpec), and their Python tests and checks mean what the rows say: a tree ticked by
bt.engine on the observation and by bt.flat on its flags does the same."""

from __future__ import annotations

import numpy as np
import pytest

import bt
import bt.flat
import recon_env
from bt.program import compile_program
from recon_env.vocabulary import CHANNELS, FLAG_INDEX, RED_FLAG_INDEX

DOC_TREE = """reactive_fallback(
  reactive_sequence(threat_engaged, evade_threat),
  reactive_sequence(near_threat_zone, avoid_threat_zone),
  reactive_sequence(reactive_fallback(fuel_low, target_reported), return_to_base),
  reactive_sequence(target_classified, in_comms_range, report_target),
  reactive_sequence(target_detected, sensor_narrow, orbit_target),
  reactive_sequence(in_search_area, search_area),
  reactive_sequence(route_complete, goto_search_area),
  follow_route)"""


@pytest.mark.parametrize("make,index", [(recon_env.vocabulary, FLAG_INDEX),
                                        (recon_env.red_vocabulary, RED_FLAG_INDEX)])
def test_every_leaf_is_a_table_row(make, index):
    vocab = make()
    assert {name: c.slot for name, c in vocab.conditions.items()} == index
    for a in vocab.actions.values():
        assert vocab.channels[a.channel_index] == a.channel
        assert all(0 <= s < len(index) for s in (*a.applicable_slots, a.done_slot) if s != -1)


def test_rows_of_actions_with_conditions():
    a = recon_env.vocabulary().actions
    row = {name: (a[name].done_slot, a[name].applicable_slots) for name in a}
    assert row["orbit_target"] == (FLAG_INDEX["target_classified"],
                                   (FLAG_INDEX["target_detected"],))
    assert row["evade_threat"] == (-1, (FLAG_INDEX["threat_detected"],
                                        FLAG_INDEX["airborne_threat_near"]))
    assert row["climb"] == (-1, ())
    red = recon_env.red_vocabulary().actions
    assert (red["intercept"].done_slot, red["intercept"].applicable_slots) == (
        -1, (RED_FLAG_INDEX["blue_detected"],))


@pytest.mark.parametrize("make", [recon_env.vocabulary, recon_env.red_vocabulary])
def test_each_leaf_ticks_alike_on_the_observation_and_on_its_flags(make):
    vocab = make()
    n_flags = len(vocab.conditions)
    rng = np.random.default_rng(5)
    flags = rng.integers(0, 2, (300, n_flags)).astype(np.int8)
    default = np.atleast_1d(vocab.default_action())
    for name in (*vocab.conditions, *vocab.actions):
        check_alike(vocab, bt.leaf(name), flags, default)


def test_a_recon_tree_ticks_alike_on_the_observation_and_on_its_flags():
    vocab = recon_env.vocabulary()
    rng = np.random.default_rng(6)
    flags = (rng.random((2000, len(FLAG_INDEX))) < 0.3).astype(np.int8)
    check_alike(vocab, bt.parse(DOC_TREE, vocab), flags, vocab.default_action())


def check_alike(vocab, tree: bt.Node, flags: np.ndarray, default: np.ndarray) -> None:
    policy = bt.BTPolicy(tree, vocab)
    flat = bt.flat.FlatTree(compile_program(tree, vocab))
    assert flat.program.n_channels == len(vocab.channels) <= len(CHANNELS)
    for row in flags:
        action = np.atleast_1d(policy({"flags": row}))
        assert flat.tick(row) == policy.status, bt.to_text(tree)
        assert np.where(flat.out >= 0, flat.out, default).tolist() == action.tolist()
