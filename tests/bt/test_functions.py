"""bt.FunctionVocabulary: conditions as functions of the observation, actions as env actions."""

import pytest

import bt

VOCAB = bt.FunctionVocabulary({"high": lambda obs: obs > 5, "low": lambda obs: obs < -5},
                              {"left": 0, "stay": 1, "right": 2})


@pytest.mark.parametrize(("obs", "action"), [(9, 2), (-9, 0), (0, 1)])
def test_the_first_action_a_tick_reaches_is_the_env_action(obs, action):
    policy = bt.BTPolicy("fallback(sequence(high, right), sequence(low, left), stay)", VOCAB)
    policy.reset()
    assert policy(obs) == action and policy.status == bt.SUCCESS


def test_a_tick_without_an_action_takes_the_default():
    assert bt.BTPolicy("high", VOCAB)(0) == 0  # the first action's
    other = bt.FunctionVocabulary({"high": abs}, {"left": 0, "right": 2}, default=2)
    assert bt.BTPolicy("inverter(high)", other)(0) == 2
    assert bt.BTPolicy("inverter(left)", other)(0) == 0  # left was ticked: it asked


def test_actions_are_instant_unless_asked():
    assert bt.BTPolicy("sequence(right, left)", VOCAB)(0) == 2  # first request wins
    slow = bt.FunctionVocabulary({}, {"go": 1}, instant=False)
    policy = bt.BTPolicy("go", slow)
    assert policy(0) == 1 and policy.status == bt.RUNNING


def test_unknown_leaves_and_bad_names_are_errors():
    with pytest.raises(bt.BindError, match="known conditions: high, low"):
        bt.BTPolicy("fly", VOCAB)
    for conditions, actions in [({"sequence": abs}, {"a": 0}), ({"a b": abs}, {"a": 0}),
                                ({"a": abs}, {"a": 0}), ({"a": 3}, {"b": 0}), ({}, {})]:
        with pytest.raises((ValueError, TypeError)):
            bt.FunctionVocabulary(conditions, actions)
