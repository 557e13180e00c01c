"""Derivation trees: what initialisation builds, subtree operators cut, and seeding parses.

A :class:`Node` is one non-terminal expansion (rule index, chosen alternative, children that
are nodes or terminal strings). ``codon``/``end`` are filled in by :meth:`ge.mapper.Mapper.derive`:
the genome index of the codon that chose this node's alternative and one past the last codon its
subtree consumed (depth-first leftmost order makes each subtree a contiguous codon range).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ge.errors import PhenotypeParseError
from ge.grammar import Grammar


@dataclass(slots=True, eq=False)
class Node:
    """One non-terminal expansion of a derivation tree."""

    rule: int
    choice: int
    children: list[Node | str] = field(default_factory=list)
    depth: int = 1
    codon: int | None = None
    end: int = 0

    def walk(self) -> list[Node]:
        """All nodes of this subtree in depth-first leftmost (= codon) order."""
        out, stack = [], [self]
        while stack:
            node = stack.pop()
            out.append(node)
            stack.extend(c for c in reversed(node.children) if isinstance(c, Node))
        return out

    def size(self) -> int:
        """Number of non-terminal expansions in this subtree."""
        return len(self.walk())

    def height(self) -> int:
        """Derivation depth of this subtree (a terminal-only expansion has height 1)."""
        return max(n.depth for n in self.walk()) - self.depth + 1


def phenotype(node: Node) -> str:
    """The terminal string a derivation tree yields."""
    out, stack = [], [node]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
        else:
            stack.extend(reversed(item.children))
    return "".join(out)


def to_codons(
    node: Node,
    grammar: Grammar,
    rng: np.random.Generator,
    codon_size: int,
    consume_single: bool = False,
) -> list[int]:
    """Reverse-map a tree: each choice c of an n-way rule becomes ``c + k * n`` (random k)."""
    nodes = [n for n in node.walk() if consume_single or grammar.n_choices[n.rule] > 1]
    if not nodes:
        return []
    arity = np.array([grammar.n_choices[n.rule] for n in nodes])
    choice = np.array([n.choice for n in nodes])
    k = rng.integers(0, np.maximum(1, (codon_size - choice) // arity))
    return (choice + k * arity).tolist()


def fill(grammar: Grammar, node: Node) -> None:
    """Append ``node``'s children for its chosen alternative.

    Terminals become strings; each non-terminal becomes an unexpanded ``Node`` (choice -1)
    one level deeper, for the caller to expand.
    """
    for sym in grammar.rule_list[node.rule].productions[node.choice].symbols:
        node.children.append(
            sym.text if sym.terminal
            else Node(grammar.rules[sym.text].index, -1, depth=node.depth + 1)
        )


def parse_phenotype(grammar: Grammar, text: str, max_depth: int) -> Node:
    """Find a derivation of ``text`` (whitespace-insensitive) within ``max_depth`` levels.

    Used to seed a population with known trees. A depth-bounded search with memoisation on
    (rule, position, depth left) handles left recursion and ambiguity; raises
    :class:`PhenotypeParseError` when ``text`` is not in the grammar's language.
    """
    target = "".join(text.split())
    prods = [
        [tuple(("".join(s.text.split()) if s.terminal else None, s) for s in p.symbols)
         for p in r.productions]
        for r in grammar.rule_list
    ]
    memo: dict[tuple[int, int, int], dict[int, tuple[int, list]]] = {}

    def parse_rule(rule: int, pos: int, left: int) -> dict[int, tuple[int, list]]:
        """End position -> (choice, children) for one derivation of ``rule`` from ``pos``."""
        key = (rule, pos, left)
        if key not in memo:
            found: dict[int, tuple[int, list]] = {}
            if left > 0:
                for choice, symbols in enumerate(prods[rule]):
                    for end, kids in parse_seq(symbols, 0, pos, left - 1).items():
                        found.setdefault(end, (choice, kids))
            memo[key] = found
        return memo[key]

    def parse_seq(symbols: tuple, i: int, pos: int, left: int) -> dict[int, list]:
        if i == len(symbols):
            return {pos: []}
        squashed, sym = symbols[i]
        results: dict[int, list] = {}
        if squashed is not None:
            if target.startswith(squashed, pos):
                for end, rest in parse_seq(symbols, i + 1, pos + len(squashed), left).items():
                    results.setdefault(end, [sym.text, *rest])
            return results
        child = grammar.rules[sym.text].index
        for mid, (choice, kids) in parse_rule(child, pos, left).items():
            for end, rest in parse_seq(symbols, i + 1, mid, left).items():
                results.setdefault(end, [(child, choice, kids), *rest])
        return results

    full = parse_rule(grammar.start.index, 0, max_depth).get(len(target))
    if full is not None:
        return _build(grammar.start.index, *full, 1)
    raise PhenotypeParseError(
        f"{grammar.source}: seed phenotype {target[:60]!r} cannot be derived from the grammar "
        f"within depth {max_depth}"
    )


def _build(rule: int, choice: int, kids: list, depth: int) -> Node:
    node = Node(rule, choice, depth=depth)
    for kid in kids:
        node.children.append(kid if isinstance(kid, str) else _build(*kid, depth + 1))
    return node
