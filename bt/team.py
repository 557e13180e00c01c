"""TeamPolicy: one behaviour tree per agent of a multi-agent (PettingZoo-style) env.

``actions = team(observations, env.agents)`` ticks the tree of every agent still in play and
returns its action, so it drives ``ParallelEnv.step`` directly. A single tree given for all
agents of a kind is shared as text and bound once per agent (each agent keeps its own node
memory). Like the rest of bt it knows nothing of any particular env: it needs only a function
from agent name to that agent's vocabulary.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

from bt.engine import Trace
from bt.nodes import Node
from bt.policy import BTPolicy
from bt.vocabulary import Vocabulary

__all__ = ["TeamPolicy"]


class TeamPolicy:
    """Map agent name -> BTPolicy; ``trees`` maps agent names to trees, or is one tree (text or
    Node) for every agent in ``agents``."""

    def __init__(self, trees: Node | str | Mapping[str, Node | str], agents: Iterable[str],
                 vocabulary_of: Callable[[str], Vocabulary],
                 trace_of: Callable[[str], Trace | None] | None = None) -> None:
        """``trace_of(agent)`` gives the trace that counts that agent's node ticks (one trace
        may serve several agents sharing a tree), or None."""
        agents = list(agents)
        if isinstance(trees, (str, Node)):
            trees = dict.fromkeys(agents, trees)
        missing = [a for a in agents if a not in trees]
        if missing:
            raise KeyError(f"TeamPolicy: no tree for agent(s) {missing}; trees given for "
                           f"{sorted(trees)}")
        self.policies = {a: BTPolicy(trees[a], vocabulary_of(a), trace_of and trace_of(a))
                         for a in agents}

    def reset(self) -> None:
        """Start of an episode for every agent's tree."""
        for p in self.policies.values():
            p.reset()

    def __call__(self, observations: Mapping[str, Any],
                 agents: Iterable[str] | None = None) -> dict[str, Any]:
        """One tick of the tree of each agent in ``agents`` (default: every observed agent;
        pass ``env.agents``, since a parallel env also returns the last observation of agents
        that have just ended). An agent without a tree is an error."""
        names = observations.keys() if agents is None else agents
        try:
            return {a: self.policies[a](observations[a]) for a in names}
        except KeyError as error:
            raise KeyError(f"TeamPolicy: no tree or observation for agent "
                           f"{error.args[0]!r}") from None
