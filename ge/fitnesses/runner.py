"""The compiled episode runner: a tree's flat program ticked inside the compiled world's loop.

The join of ``bt``'s flat tree interpreter (:class:`bt.flat.FlatTree`) and ``recon_env``'s
C-typed world (:meth:`recon_env.world.World.step_behaviour`). It lives in the bridge layer,
beside the fitness plugins, because it knows both: ``recon_env`` knows no trees and ``bt`` no
env (design.md, "Fast paths"). It takes an env made by ``gymnasium.make("Recon-v0", ...)``,
resets it through its wrappers (Gymnasium's seeding, as the gym loop does), and then loops
flags -> tick -> compose -> step in C on ``env.unwrapped.world``, with no observation, no
wrapper and no Python object per step. It returns the gym loop's own record
(:class:`bt.Episode`: seed, return, steps, terminated, truncated, the final info with
``info["mission"]``), equal to what ``bt.play(env, tree, seed)`` returns, field by field
(``tests/ge/test_runner.py`` flies every shipped tree on built-in and generated scenarios both
ways). It can count node ticks into a :class:`bt.Trace` (pruning and trimming use them).

It serves an env only when :func:`unavailable` finds nothing against it: this module, the
world and the tree interpreter compiled (and not stale), the kinematic flight model, no
``render_mode``, behaviour actions, and a tree over a vocabulary that publishes its leaves as a
table (:func:`bt.compile_program`). Anything else takes the reference path, ``bt.play``.
The loop itself is the compiled :mod:`ge.fitnesses.runner_loop`, imported only once the world
and the interpreter are known to run compiled (a compiled module that cimports a type finds a
Python class instead when ``RECON_PURE_PYTHON=1`` or a stale build runs the source).
"""

from __future__ import annotations

import functools
import importlib
import json
from pathlib import Path
from typing import Any

import bt
import bt.flat
import recon_env.world
from bt.flat import FlatTree
from recon_env import _pure
from recon_env.flight.kinematic import KinematicFlightModel
from recon_env.vocabulary import CHANNELS
from recon_env.world import World

__all__ = ["EpisodeRunner", "unavailable"]


LOOP = "ge.fitnesses.runner_loop"


@functools.cache
def _core_missing() -> str | None:
    """Why the compiled parts are not at hand (None: the world, the tree interpreter and the
    loop run compiled, each from the source beside it)."""
    if not _pure.is_compiled(recon_env.world):
        return "recon_env.world does not run compiled"
    if not bt.flat.is_compiled() or bt.flat.stale_build():
        return "bt.flat does not run compiled from its source"
    loop = importlib.import_module(LOOP)
    source = Path(loop.__file__).with_name("runner_loop.py")
    try:
        built = json.loads(source.parents[1].joinpath("_compiled.json").read_text())[LOOP]
    except (OSError, ValueError, KeyError):
        built = None
    if not loop.is_compiled() or built != _pure.source_hash(source):
        return f"{LOOP} does not run compiled from its source"
    return None


def unavailable(env: Any) -> str | None:
    """Why the runner cannot fly ``env`` (a reason for people), or None when it can."""
    missing = _core_missing()
    if missing is not None:
        return f"{missing} (build it: python setup.py build_ext --inplace)"
    u = env.unwrapped
    world = getattr(u, "world", None)
    if not isinstance(world, World) or len(world.blues) != 1:
        return f"{type(u).__name__} is not a one-aircraft Recon env"
    if not isinstance(world.flight, KinematicFlightModel):
        return "the flight model is not kinematic"
    if getattr(u, "render_mode", None) is not None:
        return f"render_mode is {u.render_mode!r}"
    if getattr(u, "action_mode", "behaviour") != "behaviour":
        return f"action_mode is {u.action_mode!r}"
    if tuple(u.vocabulary.channels) != CHANNELS:
        return f"the vocabulary's channels are {u.vocabulary.channels}, not {CHANNELS}"
    return None


class EpisodeRunner:
    """Flies trees on one Recon-v0 env in compiled code: ``runner.play(tree, seed)`` is
    ``bt.play(env, tree, seed)``, only faster. Raises ``ValueError`` naming the reason when
    :func:`unavailable` finds one, and ``bt.NotFlatError`` for a tree whose leaves are not
    table rows."""

    def __init__(self, env: Any) -> None:
        reason = unavailable(env)
        if reason is not None:
            raise ValueError(f"EpisodeRunner: {reason}")
        self.env = env
        self.vocabulary = env.unwrapped.vocabulary
        self.defaults = [int(v) for v in self.vocabulary.default_action()]
        spec = getattr(env, "spec", None)
        self.time_limit = (spec.max_episode_steps or 0) if spec is not None else 0
        self._last: tuple[bt.Node | None, bt.Program | None] = (None, None)
        self._fly = importlib.import_module(LOOP).fly

    def program(self, tree: bt.Node) -> bt.Program:
        """The tree's flat program (the last tree's is kept: an evaluation flies one tree on
        many seeds in a row)."""
        if self._last[0] is not tree:
            self._last = (tree, bt.compile_program(tree, self.vocabulary))
        return self._last[1]

    def play(self, tree: bt.Node, seed: int, trace: bt.Trace | None = None,
             max_steps: int = 0) -> bt.Episode:
        """One episode of ``tree`` from ``reset(seed=seed)``, as ``bt.play`` flies it (its
        ``max_steps`` included); ``trace`` (``record=False``) gets the node tick counts."""
        if trace is not None and (trace.record or trace.tree != tree):
            raise ValueError("EpisodeRunner.play: a trace of this tree with record=False")
        flat = FlatTree(self.program(tree))  # fresh, as bt.play's BTPolicy is
        self.env.reset(seed=seed)
        world = self.env.unwrapped.world
        m, s, c = self.defaults
        steps, total, truncated = self._fly(world, flat, m, s, c, self.time_limit, max_steps)
        if trace is not None:
            trace.counts = [a + int(b) for a, b in zip(trace.counts, flat.counts, strict=True)]
        terminated = world.outcome is not None and world.outcome != "timeout"
        truncated = truncated or world.outcome == "timeout"
        info: dict[str, Any] = {"sim_time": world.time}
        if world.outcome is not None:
            info["mission"] = world.summary()
        return bt.Episode(seed, total, steps, terminated, truncated, info)
