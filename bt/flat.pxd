# Cython declarations of bt/flat.py (an augmenting .pxd: the .py stays plain Python).
# Compiled callers `from bt.flat cimport FlatTree` and call tick_c without Python in the loop:
# tick_c(flags) ticks the tree once on an int8 flag array (at least program.n_slots long),
# returns the root status (bt.status ints), leaves in out_c[channel] the winning action's
# value or -1, and adds 1 to counts_c[node] for every node tick (node: preorder index).

cimport cython


@cython.final
cdef class FlatTree:
    cdef readonly object program
    cdef readonly object out
    cdef readonly object counts
    cdef long long[::1] out_c
    cdef long long[::1] counts_c

    # the program's columns (bt.program.Program)
    cdef const int[::1] _kind, _first, _n_children, _children, _end, _param, _failure
    cdef const int[::1] _slot, _channel, _instant, _app_first, _app_count, _applicable
    cdef const long long[::1] _value
    cdef int _n_slots
    cdef const signed char[::1] _flags  # those of the tick under way

    # per-node state: memory composite index, reactive running child (-1: none), parallel
    # success/failure counts, loop count and active flag, timeout elapsed, run_once result,
    # reset_on_tick dirty flag; parallel done flags per entry of the children column
    cdef int[::1] _index, _running, _succ, _fail, _count, _active, _elapsed, _result, _dirty
    cdef int[::1] _done

    cpdef void reset(self)
    cdef int tick_c(self, const signed char[::1] flags) noexcept nogil
    cdef int _tick(self, int i) noexcept nogil
    cdef int _action(self, int i) noexcept nogil
    cdef int _memory(self, int i, int cont) noexcept nogil
    cdef int _reactive(self, int i, int cont) noexcept nogil
    cdef int _parallel(self, int i) noexcept nogil
    cdef int _loop(self, int i, int cont) noexcept nogil
    cdef int _timeout(self, int i) noexcept nogil
    cdef int _run_once(self, int i) noexcept nogil
    cdef int _reset_on_tick(self, int i) noexcept nogil
    cdef void _finish(self, int i) noexcept nogil
    cdef void _halt(self, int i) noexcept nogil
