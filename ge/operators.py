"""Variation operators on genomes (lists of ints) and their effective regions.

Crossover: ``fixed_onepoint`` (the thesis's choice: one point, the same in both parents, inside
both effective regions), ``variable_onepoint`` (a point per parent, each inside its own
effective region), ``npoint`` (n shared points inside both effective regions) and ``subtree``
(swap derivation subtrees of the same non-terminal; on the genome this swaps codon spans).
Mutation: ``int_flip`` (each codon of the effective region, or of the whole genome, is
redrawn with probability ``rate``) and ``subtree`` (replace one derivation subtree by a newly
grown one). Points are chosen so each side keeps at least one codon of its effective region.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ge.derivation import Node
from ge.initialisation import Initialiser
from ge.mapper import Mapper

MUTATIONS = ("int_flip", "subtree")

Genome = list[int]


def _point(rng: np.random.Generator, effective: int) -> int:
    """A cut in ``[1, effective - 1]`` (1 when the region is a single codon)."""
    return int(rng.integers(1, effective)) if effective > 1 else 1


def fixed_onepoint(
    a: Genome, b: Genome, eff_a: int, eff_b: int, rng: np.random.Generator
) -> tuple[Genome, Genome]:
    """One cut at the same index in both parents, inside both effective regions."""
    pt = _point(rng, min(eff_a, eff_b))
    return a[:pt] + b[pt:], b[:pt] + a[pt:]


def variable_onepoint(
    a: Genome, b: Genome, eff_a: int, eff_b: int, rng: np.random.Generator
) -> tuple[Genome, Genome]:
    """One cut per parent, each inside its own effective region."""
    pa, pb = _point(rng, eff_a), _point(rng, eff_b)
    return a[:pa] + b[pb:], b[:pb] + a[pa:]


def npoint(
    a: Genome, b: Genome, eff_a: int, eff_b: int, rng: np.random.Generator, n: int = 2
) -> tuple[Genome, Genome]:
    """``n`` shared cuts inside both effective regions; segments alternate between parents."""
    eff = min(eff_a, eff_b)
    k = min(n, max(1, eff - 1))
    cuts = np.sort(rng.choice(np.arange(1, eff), size=k, replace=False)) if eff > 1 else [1]
    c1, c2, start, swap = [], [], 0, False
    for cut in [*map(int, cuts), max(len(a), len(b))]:
        x, y = (b, a) if swap else (a, b)
        c1 += x[start:cut]
        c2 += y[start:cut]
        start, swap = cut, not swap
    return c1, c2


def int_flip(
    genome: Genome,
    effective: int,
    rate: float,
    codon_size: int,
    rng: np.random.Generator,
    within_used: bool = True,
) -> Genome:
    """Redraw each codon with probability ``rate`` (only the effective region by default)."""
    span = min(effective, len(genome)) if within_used else len(genome)
    hits = np.flatnonzero(rng.random(span) < rate)
    if hits.size == 0:
        return genome
    child = list(genome)
    for i, value in zip(hits.tolist(), rng.integers(0, codon_size, hits.size).tolist(),
                        strict=True):
        child[i] = value
    return child


def _spans(mapper: Mapper, genome: Genome) -> list[Node]:
    """Codon-consuming derivation nodes whose subtree lies inside the unwrapped genome."""
    tree, _ = mapper.derive(genome)
    if tree is None:
        return []
    return [n for n in tree.walk() if n.codon is not None and n.end <= len(genome)]


@dataclass
class SubtreeOperators:
    """Subtree crossover and mutation; they need the mapper (for spans) and an initialiser."""

    initialiser: Initialiser

    def crossover(
        self, a: Genome, b: Genome, rng: np.random.Generator
    ) -> tuple[Genome, Genome] | None:
        """Swap the codon spans of two same-rule subtrees; None if no common rule exists."""
        mapper = self.initialiser.mapper
        nodes_a, nodes_b = _spans(mapper, a), _spans(mapper, b)
        by_rule: dict[int, list[Node]] = {}
        for node in nodes_b:
            by_rule.setdefault(node.rule, []).append(node)
        candidates = [n for n in nodes_a if n.rule in by_rule]
        if not candidates:
            return None
        na = candidates[int(rng.integers(len(candidates)))]
        options = by_rule[na.rule]
        nb = options[int(rng.integers(len(options)))]
        return (
            a[: na.codon] + b[nb.codon : nb.end] + a[na.end :],
            b[: nb.codon] + a[na.codon : na.end] + b[nb.end :],
        )

    def mutate(self, genome: Genome, rng: np.random.Generator) -> Genome:
        """Replace a random subtree by a grown one of the same rule within the depth limit."""
        nodes = _spans(self.initialiser.mapper, genome)
        if not nodes:
            return genome
        node = nodes[int(rng.integers(len(nodes)))]
        ini = self.initialiser
        low = ini.grammar.rule_list[node.rule].min_depth
        high = max(low, min(ini.mapper.max_depth - node.depth + 1, ini.spec.max_depth))
        depth = int(rng.integers(low, high + 1))
        fresh = ini.grow_tree(rng, depth, full=False, rule=node.rule)
        codons = ini.genome_of(fresh, rng, tail=False)
        return genome[: node.codon] + codons + genome[node.end :]


def _subtree_crossover(a: Genome, b: Genome, eff_a: int, eff_b: int,
                       rng: np.random.Generator, points: int,
                       subtree: SubtreeOperators) -> tuple[Genome, Genome]:
    """Swap subtrees of one non-terminal; ``fixed_onepoint`` when the parents share none."""
    kids = subtree.crossover(a, b, rng)
    return kids if kids is not None else fixed_onepoint(a, b, eff_a, eff_b, rng)


Crossover = Callable[[Genome, Genome, int, int, np.random.Generator, int, SubtreeOperators],
                     tuple[Genome, Genome]]
# ``[variation] crossover`` -> operator (genomes, effective lengths, rng, crossover_points, the
# subtree operators): the engine resolves it once, config validation reads the names
CROSSOVERS: dict[str, Crossover] = {
    "fixed_onepoint": lambda a, b, ea, eb, rng, points, sub: fixed_onepoint(a, b, ea, eb, rng),
    "variable_onepoint": lambda a, b, ea, eb, rng, points, sub: variable_onepoint(
        a, b, ea, eb, rng),
    "npoint": lambda a, b, ea, eb, rng, points, sub: npoint(a, b, ea, eb, rng, points),
    "subtree": _subtree_crossover,
}
