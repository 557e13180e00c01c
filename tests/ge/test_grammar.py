"""Grammar parsing and analysis: rule properties, format details, errors with line numbers."""

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ge.errors import GrammarError
from ge.grammar import load_grammar, parse_grammar


def test_rule_analysis_of_the_ant_grammar(ant_grammar):
    props = {r.name: (r.arity, r.recursive, r.min_depth, r.min_size)
             for r in ant_grammar.rule_list}
    assert props == {
        "code": (2, True, 3, 3),
        "line": (2, True, 2, 2),
        "condition": (1, True, 3, 5),
        "op": (3, False, 1, 1),
    }
    assert ant_grammar.start.name == "code"


def test_multiline_alternatives_quotes_and_comments():
    g = parse_grammar(
        '# comment\n'
        '<s> ::= <a> "|" <b>\n'
        '      | "  spaced  "\n'
        "\n"
        "  # another comment\n"
        "<a> ::=\n"
        "  | x y\n"
        "  | 'q<r>'\n"
        '<b> ::= ""\n',
        "demo.bnf",
    )
    s = g.rules["s"]
    assert s.arity == 2
    texts = [[(sym.text, sym.terminal) for sym in p.symbols] for p in s.productions]
    assert texts[0] == [("a", False), (" ", True), ("|", True), (" ", True), ("b", False)]
    assert texts[1] == [("  spaced  ", True)]
    assert [p.symbols[0].text for p in g.rules["a"].productions] == ["x y", "q<r>"]
    assert g.rules["b"].productions[0].symbols[0].text == ""
    assert not s.recursive


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("<s> ::= <a>\n<a> ::= <zz>\n", "x.bnf:2: undefined non-terminal <zz>"),
        ("<s> ::= a\n\n<b> ::= b\n", "x.bnf:3: rule <b> is unreachable"),
        ("<s> ::= <a> | s\n<a> ::= a <a>\n", "x.bnf:2: rule <a> never terminates"),
        ("<s> ::= a\n<s> ::= b\n", "x.bnf:2: rule <s> is defined twice"),
        ("<s> ::= a\nb c\n", "x.bnf:2: expected '<rule> ::= ...'"),
        ("<s> ::= a | \n", "x.bnf:1: empty alternative"),
        ("<s> ::= 'a\n", "x.bnf:1: unterminated ' quote"),
        ("<s> ::= a > b\n", "x.bnf:1: stray '>'"),
        ("<s> ::=\n", "x.bnf:1: rule <s> has no alternatives"),
        ("# nothing\n", "x.bnf: no rules found"),
    ],
)
def test_errors_name_the_line(text, needle):
    with pytest.raises(GrammarError) as info:
        parse_grammar(text, "x.bnf")
    assert needle in str(info.value)


def test_load_by_name_and_missing_file(tmp_path):
    assert load_grammar("santafe").start.name == "code"
    with pytest.raises(GrammarError, match="cannot read grammar"):
        load_grammar(tmp_path / "nope.bnf")


def test_max_size_within_depth(ant_grammar):
    assert ant_grammar.max_size(2) == -1  # code needs depth 3
    assert ant_grammar.max_size(3) == 3  # code -> line -> op
    assert ant_grammar.max_size(6) > ant_grammar.max_size(5) > 3


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="<>:=|\"' \nabc#", max_size=60))
def test_arbitrary_text_parses_or_raises_grammar_error(text):
    try:
        g = parse_grammar(text, "fuzz.bnf")
    except GrammarError as exc:
        assert str(exc).startswith("fuzz.bnf")
    else:
        assert g.start.min_depth >= 1


# PonyGE2's own published example grammars are written in this style (a rule's alternatives
# over several lines, each but the last ending with '|', GE_RANGE for integer constants).
PONYGE2_STYLE = """
<e>  ::= <e><o><e> |
         <v> |
         (<e>)
<o>  ::= + | - |
         * | /
<v>  ::= x | <c>
<c>  ::= GE_RANGE:4
"""


def test_pony_ge2_style_continuations_and_ge_range():
    g = parse_grammar(PONYGE2_STYLE, "pony.bnf")
    assert len(g.rules["e"].productions) == 3 and len(g.rules["o"].productions) == 4
    assert [p.symbols[0].text for p in g.rules["c"].productions] == ["0", "1", "2", "3"]
    assert [p.line for p in g.rules["o"].productions] == [5, 5, 6, 6]


@pytest.mark.parametrize("text,needle", [
    ("<e> ::= a |\n<f> ::= b\n", "pony.bnf:2: the line before ends with '|'"),
    ("<e> ::= a\n   b\n", "pony.bnf:2: expected '<rule> ::= ...'"),
    ("<e> ::= GE_RANGE:dataset_n_vars\n", "pony.bnf:1: only GE_RANGE:N"),
    ("<e> ::= a |\n  b |\n", "pony.bnf:2: empty alternative after the last '|'"),
])
def test_pony_ge2_style_errors_point_at_the_wrong_line(text, needle):
    with pytest.raises(GrammarError, match=re.escape(needle)):
        parse_grammar(text, "pony.bnf")
