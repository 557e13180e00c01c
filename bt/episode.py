"""Playing one episode of a policy on a Gymnasium env: the one generic loop, and its record.

``bt.play(env, policy, seed)`` resets the policy and the env (``reset(seed=seed)``), steps until
the env terminates or truncates, and returns an :class:`Episode`. The policy is anything with
``reset()`` and ``policy(obs) -> action`` (a :class:`bt.BTPolicy`, a trained network's
wrapper); a tree given with a vocabulary is wrapped in a ``BTPolicy``, with ``trace`` counting
its node ticks. Knows nothing of any particular env: domain records (recon's mission record)
are built from ``Episode.info`` by the env's own package.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from bt.engine import Trace
from bt.nodes import Node
from bt.policy import BTPolicy
from bt.vocabulary import Vocabulary

__all__ = ["Episode", "Policy", "play"]


class Policy(Protocol):
    """An ``obs -> action`` decider with a ``reset()`` at the start of every episode."""

    def reset(self) -> None: ...

    def __call__(self, obs: Any) -> Any: ...


@dataclass(frozen=True)
class Episode:
    """One episode: its seed, undiscounted return, steps, how it ended and its last info."""

    seed: int
    total_return: float
    steps: int
    terminated: bool
    truncated: bool
    info: Mapping[str, Any] = field(default_factory=dict)


def play(env: Any, policy: Policy | Node, seed: int, vocabulary: Vocabulary | None = None,
         trace: Trace | None = None, max_steps: int = 0) -> Episode:
    """Fly one episode of ``policy`` (or of a tree bound to ``vocabulary``, default
    ``env.unwrapped.vocabulary``, its ticks counted in ``trace``) on ``env`` from
    ``reset(seed=seed)``; ``max_steps`` > 0 truncates it there."""
    if isinstance(policy, Node):
        policy = BTPolicy(policy, vocabulary or env.unwrapped.vocabulary, trace)
    policy.reset()
    obs, info = env.reset(seed=seed)
    steps, total = 0, 0.0
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        steps += 1
        total += float(reward)
        if max_steps and steps >= max_steps and not terminated:
            truncated = True
    return Episode(seed, total, steps, bool(terminated), bool(truncated), info)
