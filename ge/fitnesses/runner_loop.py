"""The compiled loop of the episode runner (:mod:`ge.fitnesses.runner`): flags -> tick ->
compose -> step in C, on the compiled world and the compiled tree interpreter.

Compiled by ``setup.py`` (Cython, pure-Python mode; ``runner_loop.pxd`` cimports
:class:`bt.flat.FlatTree` and :class:`recon_env.world.World`). Compiled, importing it checks the
layout of those two types, so :mod:`ge.fitnesses.runner` imports it only once it knows both run
compiled (and never uses it interpreted).
"""

from __future__ import annotations

import cython

from bt.flat import FlatTree
from recon_env.world import Blue, World


def is_compiled() -> bool:
    """Whether this module runs compiled."""
    return cython.compiled


def fly(world: World, flat: FlatTree, default_m: cython.int, default_s: cython.int,
         default_c: cython.int, time_limit: cython.Py_ssize_t,
         max_steps: cython.Py_ssize_t) -> tuple[int, float, bool]:
    """Tick and step until the world ends or a step limit truncates: (steps, return,
    truncated by a limit). ``time_limit`` is the TimeLimit wrapper's (truncates even a
    terminating step); ``max_steps`` is ``bt.play``'s (truncates only a running one)."""
    blue: Blue = world.blues[0]
    flags: cython.schar[::1] = blue.flags
    out: cython.longlong[::1] = flat.out
    steps: cython.Py_ssize_t = 0
    total: cython.double = 0.0
    truncated: cython.bint = False
    m: cython.int
    s: cython.int
    c: cython.int
    while True:
        flat.tick_c(flags)
        m = default_m if out[0] < 0 else out[0]
        s = default_s if out[1] < 0 else out[1]
        c = default_c if out[2] < 0 else out[2]
        total += world.step_behaviour(m, s, c)
        steps += 1
        ended: cython.bint = world.outcome is not None
        if time_limit and steps >= time_limit:
            truncated = True
        if max_steps and steps >= max_steps and not (ended and world.outcome != "timeout"):
            truncated = True
        if ended or truncated:
            return steps, total, truncated
