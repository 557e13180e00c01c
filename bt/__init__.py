"""bt: a behaviour-tree engine with BehaviorTree.CPP v4 semantics, a GE-friendly text form,
BT.CPP XML interchange, rendering, metrics and simplification. Knows nothing of recon or GE.

    tree = bt.parse("fallback(sequence(target_detected, orbit_target), follow_route)")
    policy = bt.BTPolicy(tree, env.unwrapped.vocabulary)
    policy.reset(); action = policy(obs)
    episode = bt.play(env, tree, seed=0)   # one whole episode: return, steps, last info

Over a vocabulary that publishes its leaves as a table, ``bt.compile_program(tree, vocab)``
gives the tree as flat arrays, which ``bt.flat.FlatTree`` ticks compiled (docs/bt.md).
"""

from bt.btcpp_xml import TreeXmlError, from_xml, to_xml
from bt.engine import BoundTree, Trace, bind
from bt.episode import Episode, Policy, play
from bt.functions import FunctionVocabulary
from bt.metrics import complexity, depth
from bt.nodes import KINDS, Node, Tree, TreeStructureError, leaf, node
from bt.policy import BTPolicy
from bt.program import NotFlatError, Program, compile_program
from bt.render import GraphvizError, render_ascii, statuses_at, to_dot, write_picture
from bt.scripted import ScriptedVocabulary
from bt.simplify import possible, prune, reductions, simplify
from bt.slots import SlotVocabulary
from bt.status import FAILURE, RUNNING, SUCCESS, Status
from bt.team import TeamPolicy
from bt.text import TreeSyntaxError, parse, parse_file, to_pretty, to_text
from bt.vocabulary import (
    ActionSpec,
    BindError,
    ConditionSpec,
    FlatActionSpec,
    FlatConditionSpec,
    Vocabulary,
)

__all__ = [
    "FAILURE",
    "KINDS",
    "RUNNING",
    "SUCCESS",
    "ActionSpec",
    "BTPolicy",
    "TeamPolicy",
    "ScriptedVocabulary",
    "SlotVocabulary",
    "FunctionVocabulary",
    "BindError",
    "BoundTree",
    "ConditionSpec",
    "FlatActionSpec",
    "FlatConditionSpec",
    "NotFlatError",
    "Program",
    "Episode",
    "Policy",
    "Node",
    "Status",
    "Trace",
    "Tree",
    "TreeStructureError",
    "TreeSyntaxError",
    "TreeXmlError",
    "Vocabulary",
    "bind",
    "compile_program",
    "complexity",
    "depth",
    "from_xml",
    "leaf",
    "node",
    "parse",
    "parse_file",
    "play",
    "possible",
    "prune",
    "reductions",
    "render_ascii",
    "write_picture",
    "GraphvizError",
    "simplify",
    "statuses_at",
    "to_dot",
    "to_pretty",
    "to_text",
    "to_xml",
]
