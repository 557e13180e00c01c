# cython: boundscheck=False, wraparound=False, initializedcheck=False
# (indices come from a checked Program; tick and run check the length of the flags)
"""The flat tree interpreter: a ``bt.program.Program`` ticked with ``bt.engine``'s semantics.

Why our own compiled code: an episode ticks its tree once per step, and a compiled episode
runner (the world's step in C) must not fall back into Python for the tree. ``bt.engine``'s
closures take ~80 ns per node tick in CPython; this interpreter, compiled by ``setup.py``
(Cython, pure-Python mode, declarations in ``flat.pxd``), takes ~5 ns and no Python: 200 M
node ticks per second on ``benchmarks/bt_speed.py``'s reactive tree, 17x bt.engine per tree
tick (docs/bt.md, "Flat programs"). The ``.py`` file also runs interpreted, with the same
results; ``is_compiled()`` says which one is loaded, and a compiled module built from another
version of the source warns on import (``stale_build()``).

``FlatTree`` is a transliteration of ``bt.engine`` node kind by node kind: each closure's state
is an entry of a per-node array, each ``tick``/``halt`` closure a branch of ``_tick``/``_halt``,
with the same order of ticks and halts. Leaves are table rows: a condition reads
``flags[slot]``; an action is done if ``flags[done slot]``, not applicable unless one of its
applicable slots is set, and otherwise requests its channel (first request of a tick wins).
"""

from __future__ import annotations

import hashlib
import json
import warnings
from pathlib import Path

import cython
import numpy as np

from bt.program import KIND_CODE, Program
from bt.status import FAILURE, RUNNING, SUCCESS

__all__ = ["FlatTree", "is_compiled", "stale_build"]

_RUNNING = cython.declare(cython.int, RUNNING)
_SUCCESS = cython.declare(cython.int, SUCCESS)
_FAILURE = cython.declare(cython.int, FAILURE)
_CONDITION = cython.declare(cython.int, KIND_CODE["condition"])
_ACTION = cython.declare(cython.int, KIND_CODE["action"])
_SEQUENCE = cython.declare(cython.int, KIND_CODE["sequence"])
_REACTIVE_SEQUENCE = cython.declare(cython.int, KIND_CODE["reactive_sequence"])
_FALLBACK = cython.declare(cython.int, KIND_CODE["fallback"])
_REACTIVE_FALLBACK = cython.declare(cython.int, KIND_CODE["reactive_fallback"])
_PARALLEL = cython.declare(cython.int, KIND_CODE["parallel"])
_INVERTER = cython.declare(cython.int, KIND_CODE["inverter"])
_FORCE_SUCCESS = cython.declare(cython.int, KIND_CODE["force_success"])
_FORCE_FAILURE = cython.declare(cython.int, KIND_CODE["force_failure"])
_REPEAT = cython.declare(cython.int, KIND_CODE["repeat"])
_RETRY = cython.declare(cython.int, KIND_CODE["retry"])
_RUN_ONCE = cython.declare(cython.int, KIND_CODE["run_once"])
_TIMEOUT = cython.declare(cython.int, KIND_CODE["timeout"])
_RESET_ON_TICK = cython.declare(cython.int, KIND_CODE["reset_on_tick"])


def is_compiled() -> bool:
    """Whether this module runs compiled (else it is the interpreted ``.py``)."""
    return cython.compiled


class FlatTree:
    """A program (from ``compile_program``) with its per-node state: ``tick(flags) -> status``
    runs one tree tick.

    After a tick, ``out[channel]`` holds the value of the action that won the channel, or -1;
    composing with a vocabulary's defaults is the caller's job. ``counts[i]`` counts the ticks
    of node ``i`` (preorder) over the tree's life, as ``bt.Trace.counts`` does (counting costs
    under 5% of a tick, so it is always on). ``reset()`` between episodes, as
    ``BoundTree.reset``.
    """

    def __init__(self, program: Program) -> None:
        self.program = program
        self.out = np.full(program.n_channels, -1, dtype=np.int64)
        self.counts = np.zeros(program.n_nodes, dtype=np.int64)
        self.out_c = self.out
        self.counts_c = self.counts
        p = program
        self._kind, self._first, self._n_children = p.kind, p.first, p.n_children
        self._children, self._end, self._param = p.children, p.end, p.param
        self._failure, self._slot, self._channel = p.failure_threshold, p.slot, p.channel
        self._value, self._instant = p.value, p.instant
        self._app_first, self._app_count = p.applicable_first, p.applicable_count
        self._applicable = p.applicable
        self._n_slots = p.n_slots
        n = p.n_nodes
        self._running = np.full(n, -1, dtype=np.int32)
        (self._index, self._succ, self._fail, self._count, self._active, self._elapsed,
         self._result, self._dirty) = [np.zeros(n, dtype=np.int32) for _ in range(8)]
        self._done = np.zeros(len(p.children), dtype=np.int32)

    def tick(self, flags: np.ndarray) -> int:
        """One tree tick on ``flags`` (int8, at least ``program.n_slots`` long): the root status;
        fills ``out`` and ``counts``."""
        if len(flags) < self._n_slots:
            raise ValueError(f"FlatTree.tick: {len(flags)} flags, the program reads "
                             f"{self._n_slots}")
        return int(self.tick_c(flags))

    def run(self, stream: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tick once per row of ``stream`` (int8, rows x >= n_slots), from the current state:
        the root statuses (int8) and ``out`` after each tick (int64, rows x channels)."""
        if stream.ndim != 2 or stream.shape[1] < self._n_slots:
            raise ValueError(f"FlatTree.run: a stream of rows of >= {self._n_slots} flags, "
                             f"found shape {stream.shape}")
        rows: cython.Py_ssize_t = stream.shape[0]
        n_channels: cython.Py_ssize_t = self.out_c.shape[0]
        statuses = np.empty(rows, dtype=np.int8)
        actions = np.empty((rows, n_channels), dtype=np.int64)
        view: cython.const_schar[:, ::1] = stream
        status_view: cython.schar[::1] = statuses
        action_view: cython.longlong[:, ::1] = actions
        r: cython.Py_ssize_t
        c: cython.Py_ssize_t
        for r in range(rows):
            status_view[r] = self.tick_c(view[r])
            for c in range(n_channels):
                action_view[r, c] = self.out_c[c]
        return statuses, actions

    def reset(self) -> None:
        """Halt whatever runs, forget every run_once result, clear ``out`` (as
        ``BoundTree.reset``: reset_on_tick's dirty flag stays, as the engine's does)."""
        self._halt(0)
        self._result[:] = 0
        self.out_c[:] = -1

    def tick_c(self, flags):
        self._flags = flags
        self.out_c[:] = -1
        return self._tick(0)

    def _tick(self, i):
        k: cython.int = self._kind[i]
        s: cython.int
        if k == _CONDITION:
            s = _SUCCESS if self._flags[self._slot[i]] else _FAILURE
        elif k == _ACTION:
            s = self._action(i)
        elif k == _REACTIVE_SEQUENCE:
            s = self._reactive(i, _SUCCESS)
        elif k == _REACTIVE_FALLBACK:
            s = self._reactive(i, _FAILURE)
        elif k == _SEQUENCE:
            s = self._memory(i, _SUCCESS)
        elif k == _FALLBACK:
            s = self._memory(i, _FAILURE)
        elif k == _INVERTER:
            s = self._tick(self._children[self._first[i]])
            if s == _SUCCESS:
                s = _FAILURE
            elif s == _FAILURE:
                s = _SUCCESS
        elif k == _FORCE_SUCCESS:
            s = self._tick(self._children[self._first[i]])
            if s == _FAILURE:
                s = _SUCCESS
        elif k == _FORCE_FAILURE:
            s = self._tick(self._children[self._first[i]])
            if s == _SUCCESS:
                s = _FAILURE
        elif k == _PARALLEL:
            s = self._parallel(i)
        elif k == _REPEAT:
            s = self._loop(i, _SUCCESS)
        elif k == _RETRY:
            s = self._loop(i, _FAILURE)
        elif k == _TIMEOUT:
            s = self._timeout(i)
        elif k == _RUN_ONCE:
            s = self._run_once(i)
        else:
            s = self._reset_on_tick(i)
        self.counts_c[i] += 1
        return s

    def _action(self, i):
        done: cython.int = self._slot[i]
        if done >= 0 and self._flags[done]:
            return _SUCCESS
        first: cython.int = self._app_first[i]
        n: cython.int = self._app_count[i]
        j: cython.int
        if n:
            for j in range(first, first + n):
                if self._flags[self._applicable[j]]:
                    break
            else:
                return _FAILURE
        c: cython.int = self._channel[i]
        if self.out_c[c] < 0:
            self.out_c[c] = self._value[i]
        return _SUCCESS if self._instant[i] else _RUNNING

    def _memory(self, i, cont):
        """Sequence (cont SUCCESS) / Fallback (cont FAILURE): resume at the RUNNING child."""
        first: cython.int = self._first[i]
        n: cython.int = self._n_children[i]
        j: cython.int = self._index[i]
        s: cython.int
        while j < n:
            s = self._tick(self._children[first + j])
            if s != cont:
                self._index[i] = j if s == _RUNNING else 0
                return s
            j += 1
        self._index[i] = 0
        return cont

    def _reactive(self, i, cont):
        """ReactiveSequence / ReactiveFallback: from the first child on every tick; a child
        that was RUNNING and is no longer reached (or is overtaken) is halted."""
        first: cython.int = self._first[i]
        n: cython.int = self._n_children[i]
        j: cython.int
        s: cython.int
        running: cython.int
        for j in range(n):
            s = self._tick(self._children[first + j])
            if s != cont:
                running = self._running[i]
                if running >= 0 and running != j:
                    self._halt(self._children[first + running])
                self._running[i] = j if s == _RUNNING else -1
                return s
        self._running[i] = -1
        return cont

    def _parallel(self, i):
        """Tick every unfinished child; decide after each child."""
        first: cython.int = self._first[i]
        n: cython.int = self._n_children[i]
        need: cython.int = self._param[i]
        fail_at: cython.int = self._failure[i]
        j: cython.int
        s: cython.int
        for j in range(n):
            if not self._done[first + j]:
                s = self._tick(self._children[first + j])
                if s == _SUCCESS:
                    self._done[first + j] = 1
                    self._succ[i] += 1
                elif s == _FAILURE:
                    self._done[first + j] = 1
                    self._fail[i] += 1
            if self._succ[i] >= need:
                self._finish(i)
                return _SUCCESS
            if n - self._fail[i] < need or self._fail[i] >= fail_at:
                self._finish(i)
                return _FAILURE
        return _RUNNING

    def _finish(self, i):
        """A parallel's end (and its halt): halt the unfinished children, forget the rest."""
        first: cython.int = self._first[i]
        j: cython.int
        for j in range(first, first + self._n_children[i]):
            if self._done[j]:
                self._done[j] = 0
            else:
                self._halt(self._children[j])
        self._succ[i] = 0
        self._fail[i] = 0

    def _loop(self, i, cont):
        """Repeat (cont SUCCESS) / RetryUntilSuccessful (cont FAILURE); a child that completes
        in the tick it started yields RUNNING before the next round (BT.CPP 4.x)."""
        child: cython.int = self._children[self._first[i]]
        was_active: cython.int
        s: cython.int
        while True:
            was_active = self._active[i]
            s = self._tick(child)
            if s == _RUNNING:
                self._active[i] = 1
                return _RUNNING
            self._active[i] = 0
            if s != cont:
                self._count[i] = 0
                return s
            self._count[i] += 1
            if self._count[i] >= self._param[i]:
                self._count[i] = 0
                return s
            if not was_active:
                return _RUNNING

    def _timeout(self, i):
        """The child may be RUNNING ``param`` ticks in a row; the next tick halts it: FAILURE."""
        child: cython.int = self._children[self._first[i]]
        if self._elapsed[i] >= self._param[i]:
            self._elapsed[i] = 0
            self._halt(child)
            return _FAILURE
        self._elapsed[i] += 1
        s: cython.int = self._tick(child)
        if s != _RUNNING:
            self._elapsed[i] = 0
        return s

    def _run_once(self, i):
        """The first completed status, forever (until reset)."""
        if self._result[i]:
            return self._result[i]
        s: cython.int = self._tick(self._children[self._first[i]])
        if s != _RUNNING:
            self._result[i] = s
        return s

    def _reset_on_tick(self, i):
        """Halt the child and forget the run_once results below before every tick (once the
        child has memory to lose: it ran, or a run_once lies below)."""
        child: cython.int = self._children[self._first[i]]
        j: cython.int
        if self._dirty[i]:
            self._halt(child)
            for j in range(i + 1, self._end[i]):
                self._result[j] = 0
        s: cython.int = self._tick(child)
        self._dirty[i] = self._param[i] or s == _RUNNING
        return s

    def _halt(self, i):
        """Stop node ``i`` (a no-op unless it is RUNNING), clearing its memory below."""
        k: cython.int = self._kind[i]
        j: cython.int
        if k == _CONDITION or k == _ACTION:
            return
        first: cython.int = self._first[i]
        if k == _SEQUENCE or k == _FALLBACK:
            j = self._index[i]
            self._index[i] = 0
            self._halt(self._children[first + j])
        elif k == _REACTIVE_SEQUENCE or k == _REACTIVE_FALLBACK:
            j = self._running[i]
            if j >= 0:
                self._running[i] = -1
                self._halt(self._children[first + j])
        elif k == _PARALLEL:
            self._finish(i)
        elif k == _REPEAT or k == _RETRY:
            self._count[i] = 0
            self._active[i] = 0
            self._halt(self._children[first])
        elif k == _TIMEOUT:
            self._elapsed[i] = 0
            self._halt(self._children[first])
        elif k == _RUN_ONCE:
            if not self._result[i]:
                self._halt(self._children[first])
        else:  # inverter, force_success, force_failure, reset_on_tick
            self._halt(self._children[first])


def stale_build(manifest: Path | None = None) -> bool:
    """Whether this module runs compiled from another version of the ``flat.py`` beside it
    (``setup.py`` records the source's hash in ``_compiled.json``; no record: not stale)."""
    if not cython.compiled:
        return False
    here = Path(__file__)
    try:
        built = json.loads((manifest or here.with_name("_compiled.json")).read_text())[__name__]
    except (OSError, ValueError, KeyError):
        return False
    return built != hashlib.sha256(here.with_name("flat.py").read_bytes()).hexdigest()


if stale_build():
    warnings.warn("bt.flat: compiled from another version of flat.py, which it does not run "
                  "(rebuild: python setup.py build_ext --inplace)", RuntimeWarning, stacklevel=2)
