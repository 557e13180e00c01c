"""The Santa Fe artificial ant (Koza 1992): a classic GE benchmark independent of recon.

A fitness plugin (``[fitness] kind = "santafe"``, keys ``trail`` and ``steps``), outside ge's
core, which reaches it only through :mod:`ge.plugins`.

The trail is a wrapping grid of '#' food, '.' empty and one 'S' start; the ant starts there
facing east. A program is a sequence of ``left``, ``right``, ``move`` and
``if_food_ahead(<code>, <code>)`` (the branches may be sequences too); it is run over and over
until all food is eaten or ``steps`` operations (left/right/move, one time step each; the
test itself is free) have been spent. Fitness is the number of pellets eaten.

The simulator compiles a program to a flat instruction list (with jumps) and runs it in one
loop; it is ours because it is tiny and speed matters (30 runs x 25,000 evaluations).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ge.config import RunConfig, build_section, check, resolve_path
from ge.errors import ConfigError, GEError
from ge.fitness import Fitness

DEFAULT_TRAIL = Path(__file__).parent.parent / "data" / "santafe_trail.txt"
LEFT, RIGHT, MOVE, IF, JUMP = range(5)
_TOKEN = re.compile(r"\s*(if_food_ahead|left|right|move|\(|\)|,)")
_STEP = ((1, 0), (0, 1), (-1, 0), (0, -1))  # east, south, west, north (rows grow downwards)


class TrailError(GEError):
    """A trail file is malformed."""


class AntProgramError(GEError):
    """An ant program's text is malformed."""


@dataclass(frozen=True)
class Trail:
    """A food grid (row-major bytes, 1 = food), its size and the start cell."""

    food: bytes
    width: int
    height: int
    start: tuple[int, int]

    @property
    def pellets(self) -> int:
        """Number of food cells."""
        return sum(self.food)


def load_trail(path: str | Path = DEFAULT_TRAIL) -> Trail:
    """Read a trail file; every row must have the same width, with exactly one 'S'."""
    path = Path(path)
    try:
        rows = [r.strip() for r in path.read_text(encoding="utf-8").splitlines() if r.strip()]
    except OSError as exc:
        raise TrailError(f"{path}: cannot read trail ({exc.strerror})") from exc
    if not rows:
        raise TrailError(f"{path}: empty trail")
    food, start = bytearray(), None
    for y, row in enumerate(rows):
        if len(row) != len(rows[0]):
            raise TrailError(f"{path}:{y + 1}: row has {len(row)} cells, expected {len(rows[0])}")
        for x, ch in enumerate(row):
            if ch not in "#.S":
                raise TrailError(f"{path}:{y + 1}: unexpected {ch!r}, expected '#', '.' or 'S'")
            if ch == "S":
                if start is not None:
                    raise TrailError(f"{path}:{y + 1}: second start 'S'")
                start = (x, y)
            food.append(ch == "#")
    if start is None:
        raise TrailError(f"{path}: no start 'S'")
    return Trail(bytes(food), len(rows[0]), len(rows), start)


def parse_program(text: str) -> list:
    """Parse program text into a nested list: ops are strings, ifs are ``("if", a, b)``."""
    tokens, pos = [], 0
    text = text.rstrip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match:
            raise AntProgramError(f"ant program: unexpected text at column {pos + 1}: "
                                  f"{text[pos:pos + 20]!r}")
        tokens.append(match.group(1))
        pos = match.end()
    tokens.append("<end>")
    at = 0

    def code(stop: tuple[str, ...]) -> list:
        nonlocal at
        seq = []
        while tokens[at] not in stop:
            tok = tokens[at]
            at += 1
            if tok in ("left", "right", "move"):
                seq.append(tok)
            elif tok == "if_food_ahead" and tokens[at] == "(":
                at += 1
                then = code((",",))
                at += 1
                other = code((")",))
                at += 1
                seq.append(("if", then, other))
            else:
                raise AntProgramError(f"ant program: unexpected {tok!r} (token {at})")
        if not seq:
            raise AntProgramError(f"ant program: empty block before {tokens[at]!r} (token {at})")
        return seq

    program = code(("<end>",))
    return program


def compile_program(program: list) -> list[tuple[int, int]]:
    """Flatten a parsed program into ``(opcode, jump target)`` instructions."""
    out: list[tuple[int, int]] = []

    def emit(seq: list) -> None:
        for item in seq:
            if isinstance(item, str):
                out.append(({"left": LEFT, "right": RIGHT, "move": MOVE}[item], 0))
                continue
            test = len(out)
            out.append((IF, 0))
            emit(item[1])
            jump = len(out)
            out.append((JUMP, 0))
            out[test] = (IF, len(out))
            emit(item[2])
            out[jump] = (JUMP, len(out))

    emit(program)
    return out


def measure(program: list) -> tuple[int, int]:
    """(node count, nesting depth) of a parsed program: ops and ifs count one node each."""
    nodes, depth = 0, 0
    stack = [(program, 1)]
    while stack:
        seq, level = stack.pop()
        depth = max(depth, level)
        for item in seq:
            nodes += 1
            if not isinstance(item, str):
                stack.extend([(item[1], level + 1), (item[2], level + 1)])
    return nodes, depth


@dataclass(frozen=True)
class AntResult:
    """Pellets eaten, time steps spent, and the step at which the last pellet was eaten."""

    eaten: int
    steps: int
    last_food_step: int


def simulate(program_text: str, trail: Trail, steps: int = 615) -> AntResult:
    """Run an ant program on ``trail`` for at most ``steps`` operations."""
    code = compile_program(parse_program(program_text))
    food = bytearray(trail.food)
    w, h = trail.width, trail.height
    (x, y), d = trail.start, 0
    total = sum(food)
    food[y * w + x] = 0
    eaten = t = last = pc = 0
    n = len(code)
    while t < steps and eaten < total:
        op, target = code[pc]
        pc += 1
        if op == MOVE:
            dx, dy = _STEP[d]
            x, y = (x + dx) % w, (y + dy) % h
            t += 1
            if food[y * w + x]:
                food[y * w + x] = 0
                eaten += 1
                last = t
        elif op == LEFT:
            d = (d - 1) % 4
            t += 1
        elif op == RIGHT:
            d = (d + 1) % 4
            t += 1
        elif op == IF:
            dx, dy = _STEP[d]
            if not food[(y + dy) % h * w + (x + dx) % w]:
                pc = target
        else:
            pc = target
        if pc >= n:
            pc = 0
    return AntResult(eaten, t, last)


class SantaFeFitness:
    """Fitness = pellets eaten; extra: success_rate (all eaten), steps, complexity, depth."""

    def __init__(self, trail: str | Path = "", steps: int = 615) -> None:
        self.trail = load_trail(trail or DEFAULT_TRAIL)
        self.steps = steps

    def __call__(self, phenotype: str, seeds: tuple[int, ...] = ()) -> Fitness:
        """Evaluate one program (``seeds`` are ignored: the ant is deterministic)."""
        result = simulate(phenotype, self.trail, self.steps)
        nodes, depth = measure(parse_program(phenotype))
        return Fitness(float(result.eaten), {
            "success_rate": float(result.eaten == self.trail.pellets),
            "steps": result.last_food_step,
            "complexity": nodes,
            "depth": depth,
        })


@dataclass(frozen=True)
class SantaFeSettings:
    """The ``[fitness]`` keys of ``kind = "santafe"``."""

    trail: str = ""  # empty: the shipped ge/data/santafe_trail.txt; else relative to the config
    steps: int = 615


class SantaFePlugin:
    def settings(self, cfg: RunConfig) -> SantaFeSettings:
        s = build_section(SantaFeSettings, cfg.fitness.settings, cfg.path, "fitness")
        trail = resolve_path(s.trail, Path(cfg.fitness.base or "."), "data", ".txt")
        return SantaFeSettings(trail, s.steps)

    def check(self, cfg: RunConfig) -> None:
        s = self.settings(cfg)
        check(s.steps >= 1, cfg.path, "[fitness] steps", ">= 1", s.steps)

    def build(self, cfg: RunConfig) -> SantaFeFitness:
        s = self.settings(cfg)
        try:
            return SantaFeFitness(s.trail, s.steps)
        except TrailError as exc:
            raise ConfigError(f"{cfg.path}: [fitness] trail: {exc}") from exc


PLUGIN = SantaFePlugin()
