"""The text form of trees: what the GE grammar emits and baseline trees are written in.

Grammar (whitespace, newlines and ``#`` comments are free between tokens)::

    tree     := node EOF
    node     := LEAF | KIND "(" args ")"
    args     := arg ("," arg)*
    arg      := PARAM "=" INT | node          # all params before the first child
    LEAF     := identifier that is not a KIND  (bound by name to a vocabulary later)
    KIND     := sequence | reactive_sequence | fallback | reactive_fallback | parallel
              | inverter | force_success | force_failure | repeat | retry | run_once
              | timeout | reset_on_tick
    INT      := [+-]?[0-9]+

Example: ``fallback(sequence(target_detected, orbit_target), repeat(n=3, climb), follow_route)``.
Parameters: ``parallel(success=S, failure=F, ...)`` (defaults -1 = all, 1), ``repeat(n=N, c)``,
``retry(n=N, c)``, ``timeout(ticks=T, c)``. Omitted parameters take their defaults; the printer
writes only required parameters and those that differ from the default.

The parser is hand-written (one regex tokenizer, recursive descent) so that every error is a
``TreeSyntaxError`` with source, line, column and what was expected.
"""

from __future__ import annotations

import bisect
import re
from pathlib import Path

from bt.nodes import KINDS, LEAF, Node, TreeStructureError
from bt.vocabulary import Vocabulary, check_names

__all__ = [
    "MAX_DEPTH", "TreeSyntaxError", "parse", "parse_file", "shown_params", "to_pretty", "to_text",
]

MAX_DEPTH = 200  # deeper nesting is rejected (and would exhaust the interpreter's stack)

_TOKEN = re.compile(r"(?P<skip>(?:\s+|#[^\n]*)+)|(?P<id>[A-Za-z_][A-Za-z0-9_]*)"
                    r"|(?P<int>[-+]?[0-9]+)|(?P<punct>[(),=])|(?P<bad>.)", re.S)


class TreeSyntaxError(ValueError):
    """Bad tree text. Attributes: source, line, column (1-based), expected, found."""

    def __init__(self, source: str, line: int, column: int, expected: str, found: str) -> None:
        self.source, self.line, self.column = source, line, column
        self.expected, self.found = expected, found
        super().__init__(f"{source}:{line}:{column}: expected {expected}, found {found}")

    def __reduce__(self) -> tuple:
        """Pickles with its fields (it crosses process pools)."""
        return type(self), (self.source, self.line, self.column, self.expected, self.found)


class _Parser:
    def __init__(self, text: str, source: str) -> None:
        self.text, self.source = text, source
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.toks: list[tuple[str, str, int]] = []
        for m in _TOKEN.finditer(text):
            kind = m.lastgroup
            if kind == "skip":
                continue
            if kind == "bad":
                self._fail(m.start(), "a name, number or one of ( ) , =", repr(m.group()))
            self.toks.append((kind, m.group(), m.start()))
        self.toks += [("eof", "", len(text))] * 2  # _peek(1) may look one past the end
        self.i = 0

    def _where(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.line_starts, offset)
        return line, offset - self.line_starts[line - 1] + 1

    def _fail(self, offset: int, expected: str, found: str) -> None:
        line, col = self._where(offset)
        raise TreeSyntaxError(self.source, line, col, expected, found)

    def _found(self) -> str:
        kind, value, _ = self.toks[self.i]
        return "end of input" if kind == "eof" else repr(value)

    def _peek(self, ahead: int = 0) -> str:
        return self.toks[self.i + ahead][1]

    def node(self, depth: int) -> Node:
        kind, value, offset = self.toks[self.i]
        if kind != "id":
            self._fail(offset, "a node (leaf name or node kind)", self._found())
        if depth > MAX_DEPTH:
            self._fail(offset, f"nesting at most {MAX_DEPTH} deep", "deeper nesting")
        pos = self._where(offset)
        self.i += 1
        if self._peek() != "(":
            if value in KINDS:
                self._fail(self.toks[self.i][2], f"'(' after node kind {value!r}", self._found())
            return Node(LEAF, value, pos=pos)
        if value not in KINDS:
            self._fail(offset, f"a node kind before '(' (one of {', '.join(KINDS)})", repr(value))
        return self._interior(value, pos, offset, depth)

    def _interior(self, kind: str, pos: tuple[int, int], offset: int, depth: int) -> Node:
        spec = KINDS[kind]
        names = [p.name for p in spec.params]
        given: dict[str, int] = {}
        children: list[Node] = []
        self.i += 1  # "("
        while True:
            t_kind, t_value, t_off = self.toks[self.i]
            if t_kind == "id" and self._peek(1) == "=":
                if children:
                    self._fail(t_off, f"a child node ({kind} parameters come first)",
                               repr(t_value))
                if t_value not in names or t_value in given:
                    exp = (f"a parameter of {kind} ({', '.join(names)})" if names
                           else f"a child node ({kind} has no parameters)")
                    what = "repeated " + repr(t_value) if t_value in given else repr(t_value)
                    self._fail(t_off, exp, what)
                self.i += 2
                v_kind, v_value, v_off = self.toks[self.i]
                if v_kind != "int":
                    self._fail(v_off, f"an integer value for {kind} {t_value}=", self._found())
                given[t_value] = int(v_value)
                self.i += 1
            else:
                children.append(self.node(depth + 1))
            sep = self._peek()
            if sep == ")":
                self.i += 1
                break
            if sep != ",":
                self._fail(self.toks[self.i][2], f"',' or ')' in {kind}(...)", self._found())
            self.i += 1
        params = []
        for p in spec.params:
            value = given.get(p.name, p.default)
            if value is None:
                self._fail(offset, f"parameter {p.name}= in {kind}(...)", "none")
            params.append((p.name, value))
        try:
            return Node(kind, "", tuple(params), tuple(children), pos=pos)
        except TreeStructureError as e:
            self._fail(offset, e.expected, e.found)
            raise  # unreachable; keeps type checkers calm

    def tree(self) -> Node:
        root = self.node(1)
        if self.toks[self.i][0] != "eof":
            self._fail(self.toks[self.i][2], "end of input after the root node", self._found())
        return root


def parse(text: str, vocabulary: Vocabulary | None = None, source: str = "<text>") -> Node:
    """Parse tree text; with a vocabulary, also reject unknown leaf names (BindError)."""
    tree = _Parser(text, source).tree()
    if vocabulary is not None:
        check_names(tree, vocabulary, source)
    return tree


def parse_file(path: str | Path, vocabulary: Vocabulary | None = None) -> Node:
    """Parse a tree file (errors name the file)."""
    return parse(Path(path).read_text(encoding="utf-8"), vocabulary, source=str(path))


def shown_params(n: Node) -> list[str]:
    """``name=value`` of the params the printer writes: required ones and non-defaults."""
    spec = KINDS[n.kind]
    return [f"{p.name}={v}" for p, (_, v) in zip(spec.params, n.params, strict=True)
            if p.default is None or v != p.default]


def _head(n: Node) -> str:
    return n.kind + "(" + "".join(p + ", " for p in shown_params(n))


def to_text(tree: Node) -> str:
    """The canonical one-line text form; ``parse(to_text(t)) == t``."""
    if tree.is_leaf:
        return tree.name
    return _head(tree) + ", ".join(to_text(c) for c in tree.children) + ")"


def to_pretty(tree: Node, indent: int = 2, width: int = 72) -> str:
    """Indented text for humans (still parseable): subtrees that fit in ``width`` stay inline."""
    lines: list[str] = []

    def emit(n: Node, level: int, suffix: str) -> None:
        pad = " " * (indent * level)
        flat = to_text(n)
        if n.is_leaf or len(pad) + len(flat) + len(suffix) <= width:
            lines.append(pad + flat + suffix)
            return
        lines.append(pad + _head(n).rstrip())
        for k, c in enumerate(n.children):
            emit(c, level + 1, "," if k < len(n.children) - 1 else "")
        lines.append(pad + ")" + suffix)

    emit(tree, 0, "")
    return "\n".join(lines) + "\n"
