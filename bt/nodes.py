"""Tree structure: immutable ``Node`` values and the table of node kinds.

A tree *is* its root ``Node`` (``Tree`` is an alias). Nodes are frozen, hashable and compare
by structure, so ``parse(to_text(t)) == t`` is a plain equality and trees can be set members
or dict keys (GE caches fitness by phenotype). A node remembers where the parser found it
(``pos``), which does not take part in equality.

Node kinds (the names the text form uses) and their BehaviorTree.CPP v4 twins:

======================  ==========================  ===========================================
kind                    BT.CPP v4 ID                parameters (text form / XML attribute)
======================  ==========================  ===========================================
sequence                Sequence                    -
reactive_sequence       ReactiveSequence            -
fallback                Fallback                    -
reactive_fallback       ReactiveFallback            -
parallel                Parallel                    success / success_count (default -1 = all),
                                                    failure / failure_count (default 1)
inverter                Inverter                    -
force_success           ForceSuccess                -
force_failure           ForceFailure                -
repeat                  Repeat                      n / num_cycles (>= 1)
retry                   RetryUntilSuccessful        n / num_attempts (>= 1)
run_once                RunOnce then_skip="false"   -
timeout                 (TickTimeout, ours)         ticks / ticks (>= 1)
reset_on_tick           (ResetOnTick, ours)         -
======================  ==========================  ===========================================

Leaves have kind ``"leaf"`` and a ``name`` that a vocabulary binds (see ``bt.vocabulary``).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

__all__ = [
    "COMPOSITES",
    "DECORATORS",
    "KINDS",
    "LEAF",
    "KindSpec",
    "Node",
    "ParamSpec",
    "Tree",
    "TreeStructureError",
    "leaf",
    "node",
    "resolve_threshold",
]

LEAF = "leaf"


class TreeStructureError(ValueError):
    """A node was built with a wrong kind, child count or parameter."""

    def __init__(self, expected: str, found: str) -> None:
        self.expected, self.found = expected, found
        super().__init__(f"expected {expected}, found {found}")

    def __reduce__(self) -> tuple:
        """Pickles with its fields (it crosses process pools)."""
        return type(self), (self.expected, self.found)


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """An integer parameter of a node kind."""

    name: str
    xml: str  # the BT.CPP port name
    default: int | None  # None: required
    minimum: int | None  # None: any int (parallel thresholds are checked against arity)


@dataclass(frozen=True, slots=True)
class KindSpec:
    """What a node kind looks like: composite (1+ children) or decorator (exactly 1)."""

    name: str
    composite: bool
    btcpp: str  # XML tag (a BT.CPP builtin, or one of our custom decorators)
    twin: bool  # True: a BT.CPP builtin with the same tick semantics
    params: tuple[ParamSpec, ...] = ()
    summary: str = ""


def _kinds() -> dict[str, KindSpec]:
    thr_s = ParamSpec("success", "success_count", -1, None)
    thr_f = ParamSpec("failure", "failure_count", 1, None)
    specs = [
        KindSpec("sequence", True, "Sequence", True, (),
                 "children in order; resumes at a RUNNING child (memory)"),
        KindSpec("reactive_sequence", True, "ReactiveSequence", True, (),
                 "children in order from the first on every tick (no memory)"),
        KindSpec("fallback", True, "Fallback", True, (),
                 "first child that does not fail; resumes at a RUNNING child (memory)"),
        KindSpec("reactive_fallback", True, "ReactiveFallback", True, (),
                 "first child that does not fail, from the first on every tick"),
        KindSpec("parallel", True, "Parallel", True, (thr_s, thr_f),
                 "ticks all unfinished children; success/failure thresholds"),
        KindSpec("inverter", False, "Inverter", True, (), "swaps SUCCESS and FAILURE"),
        KindSpec("force_success", False, "ForceSuccess", True, (), "FAILURE becomes SUCCESS"),
        KindSpec("force_failure", False, "ForceFailure", True, (), "SUCCESS becomes FAILURE"),
        KindSpec("repeat", False, "Repeat", True, (ParamSpec("n", "num_cycles", None, 1),),
                 "child must succeed n times"),
        KindSpec("retry", False, "RetryUntilSuccessful", True,
                 (ParamSpec("n", "num_attempts", None, 1),), "child gets n attempts to succeed"),
        KindSpec("run_once", False, "RunOnce", True, (),
                 "ticks child until it completes once, then returns that status forever"),
        KindSpec("timeout", False, "TickTimeout", False, (ParamSpec("ticks", "ticks", None, 1),),
                 "FAILURE (child halted) if child still RUNNING after `ticks` ticks"),
        KindSpec("reset_on_tick", False, "ResetOnTick", False, (),
                 "clears the child's memory before every tick"),
    ]
    return {s.name: s for s in specs}


KINDS: dict[str, KindSpec] = _kinds()
COMPOSITES: frozenset[str] = frozenset(k for k, s in KINDS.items() if s.composite)
DECORATORS: frozenset[str] = frozenset(k for k, s in KINDS.items() if not s.composite)


def resolve_threshold(value: int, n_children: int) -> int:
    """BT.CPP's reading of a parallel threshold: negative counts from the end (-1 = all)."""
    return value if value >= 0 else max(n_children + value + 1, 0)


@dataclass(frozen=True, slots=True)
class Node:
    """One node of a behaviour tree; the root node stands for the whole tree.

    kind: ``"leaf"`` or a key of ``KINDS``; name: the leaf name ("" otherwise); params:
    ``(name, value)`` pairs, every parameter of the kind in ``KINDS`` order; children: the
    subtrees; pos: (line, column) in the source text, ignored by ``==``.
    """

    kind: str
    name: str = ""
    params: tuple[tuple[str, int], ...] = ()
    children: tuple[Node, ...] = ()
    pos: tuple[int, int] | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.kind == LEAF:
            if not self.name.isidentifier() or self.name in KINDS:
                raise TreeStructureError("a leaf name (an identifier that is not a node kind)",
                                         repr(self.name))
            if self.params or self.children:
                raise TreeStructureError(f"leaf {self.name!r} without params or children",
                                         f"{self.params} {self.children}")
            return
        spec = KINDS.get(self.kind)
        if spec is None:
            raise TreeStructureError(f"a node kind ({', '.join(KINDS)})", repr(self.kind))
        if self.name:
            raise TreeStructureError(f"no name on a {self.kind} node", repr(self.name))
        n = len(self.children)
        if spec.composite and n < 1:
            raise TreeStructureError(f"at least one child of {self.kind}", "none")
        if not spec.composite and n != 1:
            raise TreeStructureError(f"exactly one child of {self.kind}", f"{n} children")
        expected = tuple(p.name for p in spec.params)
        if tuple(k for k, _ in self.params) != expected:
            raise TreeStructureError(f"{self.kind} params {expected}", repr(self.params))
        for p, (_, value) in zip(spec.params, self.params, strict=True):
            if type(value) is not int:
                raise TreeStructureError(f"an int for {self.kind} {p.name}=", repr(value))
            if p.minimum is not None and value < p.minimum:
                raise TreeStructureError(f"{self.kind} {p.name}= at least {p.minimum}",
                                         f"{p.name}={value}")
        if self.kind == "parallel":
            for pname, value in self.params:
                r = resolve_threshold(value, n)
                if not 1 <= r <= n:
                    raise TreeStructureError(
                        f"parallel {pname}= in 1..{n} or -1..-{n} (from the end) for {n} "
                        f"children", f"{pname}={value}")

    def param(self, name: str) -> int:
        """The value of parameter ``name`` (KeyError if the kind has no such parameter)."""
        for k, v in self.params:
            if k == name:
                return v
        raise KeyError(f"{self.kind} has no parameter {name!r}")

    @property
    def is_leaf(self) -> bool:
        return self.kind == LEAF

    def walk(self) -> Iterator[Node]:
        """All nodes in preorder (the numbering traces and tick counts use)."""
        stack = [self]
        while stack:
            n = stack.pop()
            yield n
            stack.extend(reversed(n.children))

    def leaf_names(self) -> list[str]:
        """Distinct leaf names in preorder of first appearance."""
        return list(dict.fromkeys(n.name for n in self.walk() if n.kind == LEAF))


Tree = Node


def leaf(name: str) -> Node:
    """A leaf node bound later, by name, to a condition or action of a vocabulary."""
    return Node(LEAF, name)


def node(kind: str, *children: Node, **params: int) -> Node:
    """A composite or decorator; omitted params take their defaults (``node("repeat", x, n=3)``)."""
    spec = KINDS.get(kind)
    if spec is None:
        raise TreeStructureError(f"a node kind ({', '.join(KINDS)})", repr(kind))
    unknown = set(params) - {p.name for p in spec.params}
    if unknown:
        raise TreeStructureError(f"parameters of {kind} {[p.name for p in spec.params]}",
                                 str(sorted(unknown)))
    values = []
    for p in spec.params:
        value = params.get(p.name, p.default)
        if value is None:
            raise TreeStructureError(f"parameter {p.name}= of {kind}", "none")
        values.append((p.name, value))
    return Node(kind, "", tuple(values), tuple(children))
