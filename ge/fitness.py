"""Fitness results and the fitness-function protocol (the core never imports bt or envs).

A fitness function is any callable ``f(phenotype, seeds) -> Fitness | float``: ``seeds`` are
the evaluation seeds of the current generation (the same for every individual; empty for a
deterministic fitness). Larger values are better. Extra fields travel with the value into the
logs; ``complexity`` and ``depth`` there are the tie-breaks of selection, and
``success_rate`` feeds the population's success rate; ``episodes``, a list of per-case
records with a ``score``, is what lexicase selection and the one-standard-error pick read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

WORST = -math.inf


@dataclass(frozen=True)
class Fitness:
    """A fitness value (maximised) plus JSON-friendly extra fields."""

    value: float
    extra: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def worst(cls, reason: str) -> Fitness:
        """The fitness of an invalid individual or of an evaluation that raised."""
        return cls(WORST, {"error": reason})

    @property
    def failed(self) -> bool:
        """True for the worst fitness (invalid phenotype or evaluation error)."""
        return self.value == WORST

    def get(self, name: str, default: float = 0.0) -> float:
        """An extra numeric field, ``default`` when absent."""
        value = self.extra.get(name, default)
        return default if value is None else value


class FitnessFunction(Protocol):
    """What the engine calls for each distinct phenotype of a generation."""

    def __call__(self, phenotype: str, seeds: tuple[int, ...]) -> Fitness | float: ...


def case_scores(fitness: Fitness) -> tuple[float, ...]:
    """The per-case scores of ``fitness``: ``extra["episodes"][k]["score"]`` (empty if none)."""
    return tuple(float(ep["score"]) for ep in fitness.extra.get("episodes", ()))


def as_fitness(result: Fitness | float) -> Fitness:
    """Normalise a fitness function's return value."""
    if isinstance(result, Fitness):
        return result
    value = float(result)
    if math.isnan(value):
        return Fitness.worst("fitness returned NaN")
    return Fitness(value)
