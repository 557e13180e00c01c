"""Fitness functions that misbehave on purpose, for the fault tests (imported by name so that
spawned workers and Ray actors can unpickle them: the tests put this folder on sys.path)."""

from __future__ import annotations

import os
import signal
import time
import zlib
from pathlib import Path

from ge.fitness import Fitness
from ge.fitnesses.santafe import SantaFeFitness


class Faulty:
    """The Santa Fe ant fitness, except on phenotypes ``trigger`` picks, where it ``does``:

    ``"kill"`` (SIGKILL itself), ``"segfault"`` (SIGSEGV itself), ``"hang"`` (sleep an hour) or
    ``"raise"`` (an exception: the in-process twin of a death). With ``once`` (a folder), it
    misbehaves only the first time for each phenotype (a marker file remembers)."""

    def __init__(self, does: str, trigger: str | int = "left", once: str | None = None) -> None:
        self.does, self.trigger, self.once = does, trigger, once
        self.ant = SantaFeFitness()
        self.scenarios = ("ant",)

    def triggered(self, phenotype: str) -> bool:
        """``trigger`` is a phenotype, or a modulus of the phenotype's CRC-32."""
        if isinstance(self.trigger, int):
            return zlib.crc32(phenotype.encode()) % self.trigger == 0
        return phenotype == self.trigger

    def __call__(self, phenotype: str, seeds: tuple[int, ...]) -> Fitness:
        if self.triggered(phenotype) and self._first_time(phenotype):
            if self.does == "raise":
                raise RuntimeError("fault on purpose")
            if self.does == "hang":
                time.sleep(3600)
            os.kill(os.getpid(), signal.SIGKILL if self.does == "kill" else signal.SIGSEGV)
        return self.ant(phenotype, seeds)

    def _first_time(self, phenotype: str) -> bool:
        if self.once is None:
            return True
        marker = Path(self.once) / f"{zlib.crc32(phenotype.encode())}.done"
        if marker.exists():
            return False
        marker.touch()
        return True
