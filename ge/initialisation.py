"""Initial populations: PTC2, ramped half-and-half, random genomes, and optional seeding.

PTC2 (Luke 2000, for grammars as in the thesis) draws a target size uniformly from
``[min_size, max_size]`` and grows the derivation tree by expanding a random pending
non-terminal with a recursive alternative until the target is met, then closes every pending
non-terminal with its smallest alternative. It keeps a running lower bound (size so far plus
the minimum sizes of the pending non-terminals), so the finished tree's size (number of
non-terminal expansions) lies inside the requested range whenever the grammar can meet it.

Each tree is reverse-mapped to codons (choice ``c`` of an ``n``-way rule becomes ``c + k*n``
for a random ``k``) followed by a random tail of ``tail_ratio`` times as many codons, so it
maps back to the same phenotype and gives crossover and mutation some unused material.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ge.derivation import Node, fill, parse_phenotype, to_codons
from ge.errors import InitialisationError
from ge.grammar import Grammar
from ge.mapper import Mapper

METHODS = ("ptc2", "ramped", "random")


@dataclass(frozen=True)
class InitSpec:
    """What the initial population should look like (see the ``[init]`` config table)."""

    method: str = "ptc2"
    min_size: int = 5
    max_size: int = 30
    min_depth: int = 0  # ramped half-and-half: 0 means the grammar's own minimum
    max_depth: int = 10
    genome_length: int = 100  # random genomes
    tail_ratio: float = 0.5
    unique: bool = True
    seeds: tuple[str, ...] = ()  # phenotypes placed in the population first (off by default)
    seed_files: tuple[str, ...] = ()  # files whose text ('#' comments cut) is a seed


class Initialiser:
    """Builds initial genomes for one grammar/mapper pair; all randomness from ``rng``."""

    def __init__(self, mapper: Mapper, codon_size: int, spec: InitSpec) -> None:
        self.mapper = mapper
        self.grammar: Grammar = mapper.grammar
        self.codon_size = codon_size
        self.spec = spec
        self._check_feasible()

    def _check_feasible(self) -> None:
        g, s = self.grammar, self.spec
        if s.method not in METHODS:
            raise InitialisationError(f"init method {s.method!r}: expected one of {METHODS}")
        if s.max_depth > self.mapper.max_depth:
            raise InitialisationError(
                f"init max_depth {s.max_depth} exceeds the mapper's max_depth "
                f"{self.mapper.max_depth}; the initial trees would map invalid"
            )
        if s.max_depth < g.start.min_depth:
            raise InitialisationError(
                f"{g.source}: init max_depth {s.max_depth} is below the grammar's minimum "
                f"depth {g.start.min_depth}"
            )
        if s.method == "ptc2":
            if not 1 <= s.min_size <= s.max_size:
                raise InitialisationError(
                    f"PTC2 sizes: need 1 <= min_size <= max_size, got {s.min_size}, {s.max_size}"
                )
            if g.start.min_size > s.max_size:
                raise InitialisationError(
                    f"{g.source}: the smallest tree has {g.start.min_size} expansions, more "
                    f"than PTC2 max_size {s.max_size}"
                )
            reach = g.max_size(s.max_depth)
            if reach < s.min_size:
                raise InitialisationError(
                    f"{g.source}: within depth {s.max_depth} the largest tree has {reach} "
                    f"expansions, fewer than PTC2 min_size {s.min_size}"
                )
        if s.method == "random" and s.genome_length < 1:
            raise InitialisationError(f"genome_length must be >= 1, got {s.genome_length}")

    # -- trees ------------------------------------------------------------------------------
    def ptc2_tree(self, rng: np.random.Generator, max_tries: int = 100) -> Node:
        """One PTC2 tree with size inside ``[min_size, max_size]`` (bounded retries)."""
        s = self.spec
        for _ in range(max_tries):
            tree = self._ptc2_once(rng, int(rng.integers(s.min_size, s.max_size + 1)))
            if s.min_size <= tree.size() <= s.max_size:
                return tree
        raise InitialisationError(
            f"{self.grammar.source}: PTC2 found no tree of size {s.min_size}..{s.max_size} "
            f"within depth {s.max_depth} in {max_tries} tries"
        )

    def _ptc2_once(self, rng: np.random.Generator, target: int) -> Node:
        rules, max_size, max_depth = self.grammar.rule_list, self.spec.max_size, self.spec.max_depth
        root = Node(self.grammar.start.index, -1, depth=1)
        pending = [root]
        bound = rules[root.rule].min_size
        while pending and bound < target:
            i = int(rng.integers(len(pending)))
            pending[i], pending[-1] = pending[-1], pending[i]
            node = pending.pop()
            rule = rules[node.rule]
            fits = [
                p for p in rule.productions
                if node.depth + p.min_depth - 1 <= max_depth
                and bound - rule.min_size + p.min_size <= max_size
            ] or [min(rule.productions, key=lambda p: p.min_depth)]
            grow = [p for p in fits if p.recursive] or fits
            prod = grow[int(rng.integers(len(grow)))]
            bound += prod.min_size - rule.min_size
            node.choice = prod.index
            fill(self.grammar, node)
            pending.extend(c for c in node.children if isinstance(c, Node))
        stack = pending
        while stack:
            node = stack.pop()
            rule = rules[node.rule]
            fits = [p for p in rule.productions if node.depth + p.min_depth - 1 <= max_depth]
            smallest = min(p.min_size for p in fits)
            options = [p for p in fits if p.min_size == smallest]
            node.choice = options[int(rng.integers(len(options)))].index
            fill(self.grammar, node)
            stack.extend(c for c in node.children if isinstance(c, Node))
        return root

    def grow_tree(
        self, rng: np.random.Generator, max_depth: int, full: bool, rule: int | None = None
    ) -> Node:
        """A grow (any alternative that fits) or full (recursive where it fits) tree.

        ``rule`` roots the tree at another non-terminal than the start (subtree mutation).
        """
        root = Node(self.grammar.start.index if rule is None else rule, -1, depth=1)
        stack = [root]
        while stack:
            node = stack.pop()
            left = max_depth - node.depth + 1
            fits = [p for p in self.grammar.rule_list[node.rule].productions
                    if p.min_depth <= left]
            if full:
                fits = [p for p in fits if p.recursive and p.min_depth < left] or fits
            node.choice = fits[int(rng.integers(len(fits)))].index
            fill(self.grammar, node)
            stack.extend(c for c in node.children if isinstance(c, Node))
        return root

    # -- genomes ----------------------------------------------------------------------------
    def genome_of(self, tree: Node, rng: np.random.Generator, tail: bool = True) -> list[int]:
        """Reverse-map ``tree`` to codons and (unless ``tail`` is False) add the random tail."""
        codons = to_codons(tree, self.grammar, rng, self.codon_size, self.mapper.consume_single)
        if not tail:
            return codons
        extra = math.ceil(self.spec.tail_ratio * len(codons))
        return codons + rng.integers(0, self.codon_size, extra).tolist()

    def seed_genomes(self, rng: np.random.Generator, phenotypes: Sequence[str]) -> list[list[int]]:
        """Genomes that map to the given phenotypes (raises PhenotypeParseError if impossible)."""
        return [
            self.genome_of(parse_phenotype(self.grammar, text, self.mapper.max_depth), rng)
            for text in phenotypes
        ]

    def population(self, n: int, rng: np.random.Generator) -> list[list[int]]:
        """``n`` valid genomes; seeds first, then the configured method; unique if possible."""
        s = self.spec
        genomes = self.seed_genomes(rng, s.seeds)[:n]
        seen = {self.mapper(g).phenotype for g in genomes}
        depths = list(range(s.min_depth or self.grammar.start.min_depth, s.max_depth + 1))
        tries = 0
        while len(genomes) < n:
            k = len(genomes)
            if s.method == "ptc2":
                genome = self.genome_of(self.ptc2_tree(rng), rng)
            elif s.method == "ramped":
                tree = self.grow_tree(rng, depths[k // 2 % len(depths)], full=k % 2 == 0)
                genome = self.genome_of(tree, rng)
            else:
                genome = rng.integers(0, self.codon_size, s.genome_length).tolist()
            result = self.mapper(genome)
            tries += 1
            if not result.valid:
                if tries > 50 * n:
                    raise InitialisationError(
                        f"{self.grammar.source}: {tries} random genomes of length "
                        f"{s.genome_length}, too few valid; use a longer genome or ptc2"
                    )
                continue
            if s.unique and result.phenotype in seen and tries <= 20 * n:
                continue
            seen.add(result.phenotype)
            genomes.append(genome)
        return genomes

