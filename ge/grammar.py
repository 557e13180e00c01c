"""BNF grammars in the PonyGE2-style text format, analysed and compiled to integer tables.

Format (one rule per definition, the first rule is the start symbol)::

    # a comment line
    <code> ::= <line> | <code> <line>
    <line> ::= <condition>
             | <op>                      # continuation lines start with '|'
    <op>   ::= left | right | "move"     # bare and quoted terminals

Everything outside ``<...>`` is terminal text. Inside one alternative, interior whitespace is
kept, the ends are stripped; quote a terminal ("..." or '...') to keep its spaces or to use
``|`` or ``<`` literally. ``""`` is the empty string.

The analysis gives each rule its arity (number of alternatives), whether it is recursive, the
minimum derivation depth and size needed to terminate it, and rejects undefined, unreachable
and non-terminating rules with the line they are on. Depth counts non-terminal levels: a rule
whose chosen alternative holds only terminals has depth 1; size counts non-terminal expansions.

The compiled tables (``first``, ``n_choices``, ``stack_items``) are what :mod:`ge.mapper`'s
explicit-stack loop reads; they are plain tuples of ints and strings for speed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ge.errors import GrammarError

_RULE_DEF = re.compile(r"^\s*<([^<>\s]+)>\s*::=(.*)$")
_NONTERMINAL = re.compile(r"<([^<>\s]+)>")
_INF = float("inf")

#: Stack marker that closes one non-terminal level in the mapper (see ``stack_items``).
END = -1


@dataclass(frozen=True)
class Symbol:
    """One symbol of a production: terminal text or a non-terminal name."""

    text: str
    terminal: bool


@dataclass
class Production:
    """One alternative of a rule."""

    symbols: tuple[Symbol, ...]
    line: int
    index: int = 0
    min_depth: float = _INF
    min_size: float = _INF
    recursive: bool = False

    @property
    def nonterminals(self) -> tuple[str, ...]:
        """Names of the non-terminals in this alternative, left to right."""
        return tuple(s.text for s in self.symbols if not s.terminal)


@dataclass
class Rule:
    """A non-terminal with its alternatives and the analysis results."""

    name: str
    line: int
    productions: list[Production] = field(default_factory=list)
    index: int = 0
    recursive: bool = False
    min_depth: float = _INF
    min_size: float = _INF

    @property
    def arity(self) -> int:
        """Number of alternatives (the modulus of the mapping rule)."""
        return len(self.productions)


class Grammar:
    """A parsed, analysed and compiled BNF grammar. Build with :func:`parse_grammar`."""

    def __init__(self, rules: dict[str, Rule], source: str) -> None:
        self.source = source
        self.rules = rules
        self.start = next(iter(rules.values()))
        self._analyse()
        self._compile()

    # -- analysis ---------------------------------------------------------------------------
    def _analyse(self) -> None:
        for i, rule in enumerate(self.rules.values()):
            rule.index = i
            for j, prod in enumerate(rule.productions):
                prod.index = j
                for name in prod.nonterminals:
                    if name not in self.rules:
                        raise GrammarError(
                            f"{self.source}:{prod.line}: undefined non-terminal <{name}> "
                            f"in rule <{rule.name}>"
                        )
        self._check_reachable()
        self._fix_point_minima()
        self._find_recursion()

    def _check_reachable(self) -> None:
        seen = {self.start.name}
        todo = [self.start.name]
        while todo:
            for prod in self.rules[todo.pop()].productions:
                for name in prod.nonterminals:
                    if name not in seen:
                        seen.add(name)
                        todo.append(name)
        for rule in self.rules.values():
            if rule.name not in seen:
                raise GrammarError(
                    f"{self.source}:{rule.line}: rule <{rule.name}> is unreachable from the "
                    f"start rule <{self.start.name}>"
                )

    def _fix_point_minima(self) -> None:
        changed = True
        while changed:
            changed = False
            for rule in self.rules.values():
                for prod in rule.productions:
                    kids = [self.rules[n] for n in prod.nonterminals]
                    depth = 1 + max((k.min_depth for k in kids), default=0)
                    size = 1 + sum(k.min_size for k in kids)
                    if depth < prod.min_depth or size < prod.min_size:
                        prod.min_depth = min(prod.min_depth, depth)
                        prod.min_size = min(prod.min_size, size)
                        changed = True
                rule.min_depth = min(p.min_depth for p in rule.productions)
                rule.min_size = min(p.min_size for p in rule.productions)
        for rule in self.rules.values():
            if rule.min_depth == _INF:
                raise GrammarError(
                    f"{self.source}:{rule.line}: rule <{rule.name}> never terminates (every "
                    f"alternative leads back to a non-terminating rule)"
                )
        for rule in self.rules.values():
            rule.min_depth = int(rule.min_depth)
            rule.min_size = int(rule.min_size)
            for prod in rule.productions:
                prod.min_depth = int(prod.min_depth)
                prod.min_size = int(prod.min_size)

    def _find_recursion(self) -> None:
        reach: dict[str, set[str]] = {}
        for name in self.rules:
            seen: set[str] = set()
            todo = [name]
            while todo:
                for prod in self.rules[todo.pop()].productions:
                    for kid in prod.nonterminals:
                        if kid not in seen:
                            seen.add(kid)
                            todo.append(kid)
            reach[name] = seen
        for rule in self.rules.values():
            rule.recursive = rule.name in reach[rule.name]
        for rule in self.rules.values():
            for prod in rule.productions:
                prod.recursive = any(self.rules[n].recursive for n in prod.nonterminals)

    # -- compilation ------------------------------------------------------------------------
    def _compile(self) -> None:
        """Integer tables for the mapper: production p of rule r has global id first[r] + p.

        ``stack_items[pid]`` is what the mapper pushes for that production: a str when the
        production is terminal-only (appended directly), else a tuple read right-to-left that
        starts with ``END`` and holds rule indices (>= 0) and terminal ids (``-2 - t``).
        """
        terminals: list[str] = []
        term_id: dict[str, int] = {}
        first: list[int] = []
        n_choices: list[int] = []
        items: list[str | tuple[int, ...]] = []
        owner: list[int] = []
        for rule in self.rules.values():
            first.append(len(items))
            n_choices.append(rule.arity)
            for prod in rule.productions:
                owner.append(rule.index)
                merged = _merge_terminals(prod.symbols)
                if all(s.terminal for s in merged):
                    items.append("".join(s.text for s in merged))
                    continue
                codes = []
                for sym in merged:
                    if sym.terminal:
                        if sym.text not in term_id:
                            term_id[sym.text] = len(terminals)
                            terminals.append(sym.text)
                        codes.append(-2 - term_id[sym.text])
                    else:
                        codes.append(self.rules[sym.text].index)
                items.append((END, *reversed(codes)))
        self.terminals: tuple[str, ...] = tuple(terminals)
        self.first: tuple[int, ...] = tuple(first)
        self.n_choices: tuple[int, ...] = tuple(n_choices)
        self.stack_items: tuple[str | tuple[int, ...], ...] = tuple(items)
        self.production_rule: tuple[int, ...] = tuple(owner)
        self.rule_list: tuple[Rule, ...] = tuple(self.rules.values())

    # -- queries ----------------------------------------------------------------------------
    def terminal_words(self) -> set[str]:
        """Identifier-like words that occur in terminal text (e.g. leaf names of a BT grammar)."""
        words: set[str] = set()
        for rule in self.rules.values():
            for prod in rule.productions:
                for sym in prod.symbols:
                    if sym.terminal:
                        words.update(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", sym.text))
        return words

    def max_size(self, max_depth: int, cap: int = 10**9) -> int:
        """Largest derivation size of the start rule within ``max_depth`` levels (capped)."""
        best = {r.name: -1 for r in self.rule_list}  # -1: impossible at this depth
        for _ in range(max_depth):
            new = {}
            for rule in self.rule_list:
                size = -1
                for prod in rule.productions:
                    kids = [best[n] for n in prod.nonterminals]
                    if all(k >= 0 for k in kids):
                        size = max(size, min(cap, 1 + sum(kids)))
                new[rule.name] = size
            best = new
        return best[self.start.name]

    def __repr__(self) -> str:
        return f"Grammar({self.source!r}, {len(self.rules)} rules, start <{self.start.name}>)"


def _merge_terminals(symbols: tuple[Symbol, ...]) -> list[Symbol]:
    merged: list[Symbol] = []
    for sym in symbols:
        if sym.terminal and merged and merged[-1].terminal:
            merged[-1] = Symbol(merged[-1].text + sym.text, True)
        else:
            merged.append(sym)
    return merged


def _split_alternatives(text: str, source: str, line: int) -> list[str]:
    """Split on '|' outside quotes and non-terminal brackets."""
    parts, cur, quote, i = [], [], "", 0
    while i < len(text):
        ch = text[i]
        if quote:
            cur.append(ch)
            if ch == quote:
                quote = ""
        elif ch in "\"'":
            quote = ch
            cur.append(ch)
        elif ch == "|":
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
        i += 1
    if quote:
        raise GrammarError(f"{source}:{line}: unterminated {quote} quote")
    parts.append("".join(cur))
    return parts


def _expand_range(text: str, source: str, line: int) -> list[tuple[Symbol, ...]]:
    """PonyGE2's ``GE_RANGE:N`` (the alternatives "0" .. "N-1"), else the one alternative."""
    bare = text.strip()
    if not bare.startswith("GE_RANGE:"):
        return [_parse_alternative(text, source, line)]
    count = bare.removeprefix("GE_RANGE:")
    if not (count.isascii() and count.isdigit() and int(count) >= 1):
        raise GrammarError(f"{source}:{line}: only GE_RANGE:N with N a whole number >= 1 is "
                           f"supported (PonyGE2's GE_RANGE:dataset_* needs its data), got {bare!r}")
    return [(Symbol(str(i), True),) for i in range(int(count))]


def _parse_alternative(text: str, source: str, line: int) -> tuple[Symbol, ...]:
    text = text.strip()
    if not text:
        raise GrammarError(f"{source}:{line}: empty alternative (write \"\" for an empty string)")
    symbols: list[Symbol] = []
    pos = 0
    bare: list[str] = []

    def flush() -> None:
        if bare:
            symbols.append(Symbol("".join(bare), True))
            bare.clear()

    while pos < len(text):
        ch = text[pos]
        if ch in "\"'":
            end = text.index(ch, pos + 1)  # quotes were balanced by _split_alternatives
            flush()
            symbols.append(Symbol(text[pos + 1 : end], True))
            pos = end + 1
            continue
        match = _NONTERMINAL.match(text, pos)
        if match:
            flush()
            symbols.append(Symbol(match.group(1), False))
            pos = match.end()
            continue
        if ch in "<>":
            raise GrammarError(
                f"{source}:{line}: stray {ch!r} in {text!r} (non-terminals are <name>, quote a "
                f"literal {ch!r})"
            )
        bare.append(ch)
        pos += 1
    flush()
    return tuple(symbols)


def parse_grammar(text: str, source: str = "<string>") -> Grammar:
    """Parse BNF ``text`` into a :class:`Grammar`; ``source`` names it in error messages."""
    rules: dict[str, Rule] = {}
    current: Rule | None = None
    continued = False  # the previous line ended with '|': this one goes on with alternatives
    continued_line = 0
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.strip()
        if not stripped or stripped.startswith("#"):
            continue
        match = _RULE_DEF.match(raw)
        if match:
            name, body = match.group(1), match.group(2)
            if continued:
                raise GrammarError(f"{source}:{number}: the line before ends with '|', so an "
                                   f"alternative was expected here, got a new rule <{name}>")
            if name in rules:
                raise GrammarError(
                    f"{source}:{number}: rule <{name}> is defined twice (first on line "
                    f"{rules[name].line}); join the alternatives with '|'"
                )
            current = rules[name] = Rule(name, number)
        elif stripped.startswith("|") and current is not None and not continued:
            body = stripped[1:]
        elif continued and current is not None:
            body = stripped  # PonyGE2's style: '|' at the end of the line before
        else:
            raise GrammarError(
                f"{source}:{number}: expected '<rule> ::= ...' or a continuation line starting "
                f"with '|', got {stripped!r}"
            )
        if match and not body.strip():
            continue  # the alternatives follow on '|' lines
        alternatives = _split_alternatives(body, source, number)
        continued = len(alternatives) > 1 and not alternatives[-1].strip()
        if continued:
            alternatives.pop()
            continued_line = number
        for alt in alternatives:
            for symbols in _expand_range(alt, source, number):
                current.productions.append(Production(symbols, number))
    if continued:
        raise GrammarError(f"{source}:{continued_line}: empty alternative after the last '|' "
                           f"(no line follows it; write \"\" for an empty string)")
    if not rules:
        raise GrammarError(f"{source}: no rules found")
    for rule in rules.values():
        if not rule.productions:
            raise GrammarError(f"{source}:{rule.line}: rule <{rule.name}> has no alternatives")
    return Grammar(rules, source)


def load_grammar(path: str | Path) -> Grammar:
    """Read and parse a ``.bnf`` file; a bare name like ``"recon"`` means ``ge/grammars/``."""
    p = Path(path)
    if not p.suffix and not p.exists():
        p = Path(__file__).parent / "grammars" / f"{p.name}.bnf"
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise GrammarError(f"{p}: cannot read grammar file ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise GrammarError(f"{p}: not UTF-8 text (byte {exc.start}: {exc.reason})") from exc
    return parse_grammar(text, str(p))
