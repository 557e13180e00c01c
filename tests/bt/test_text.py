"""Text form: round trips, pretty printing, and errors with line, column and expectation."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bt
from bt.nodes import KINDS

ALL_KINDS = sorted(KINDS)


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_parse_inverts_both_printers(data, vocab, strategies):
    tree = data.draw(strategies.tree(vocab, ALL_KINDS, max_depth=5))
    assert bt.parse(bt.to_text(tree)) == tree
    assert bt.parse(bt.to_pretty(tree, width=40)) == tree


def test_free_whitespace_comments_and_defaults():
    text = """
    # a comment line
    fallback(          # trailing comment
        sequence(c1,a1),
      parallel( failure = 1 , a1 , a2 ),
        follow_route)
    """
    tree = bt.parse(text)
    assert bt.to_text(tree) == "fallback(sequence(c1, a1), parallel(a1, a2), follow_route)"
    assert tree.children[1].param("success") == -1
    assert tree.children[0].children[1].pos == (4, 21)


def test_comments_are_free_wherever_whitespace_is():
    plain = bt.parse("sequence(a, repeat(n=2, b))")
    commented = "# head\nsequence( # x\n a #, y)\n , repeat( n = # z\n 2, b) ) # tail"
    assert bt.parse(commented) == bt.parse(commented + "\n") == plain
    assert bt.parse("a#b") == bt.parse("a")  # '#' ends a name: the rest is comment
    assert bt.parse("# c\n  b").pos == (2, 3)


def test_params_print_only_when_needed():
    tree = bt.parse("parallel(success=1, failure=1, a, b)")
    assert bt.to_text(tree) == "parallel(success=1, a, b)"
    assert bt.to_text(bt.parse("repeat(n=+2, a)")) == "repeat(n=2, a)"


def test_pretty_printer_indents_long_trees():
    tree = bt.parse("fallback(sequence(target_detected, orbit_target), follow_route)")
    assert bt.to_pretty(tree, width=44) == (
        "fallback(\n"
        "  sequence(target_detected, orbit_target),\n"
        "  follow_route\n"
        ")\n")


@pytest.mark.parametrize("text,line,column,expected", [
    ("", 1, 1, "a node (leaf name or node kind)"),
    ("sequence", 1, 9, "'(' after node kind 'sequence'"),
    ("seq(a)", 1, 1, "a node kind before '('"),
    ("sequence()", 1, 10, "a node (leaf name or node kind)"),
    ("sequence(a\n  b)", 2, 3, "',' or ')' in sequence(...)"),
    ("sequence(a,)", 1, 12, "a node (leaf name or node kind)"),
    ("repeat(a)", 1, 1, "parameter n= in repeat(...)"),
    ("repeat(n=x, a)", 1, 10, "an integer value for repeat n="),
    ("repeat(a, n=2)", 1, 11, "a child node (repeat parameters come first)"),
    ("repeat(n=1, n=2, a)", 1, 13, "a parameter of repeat (n)"),
    ("sequence(n=1, a)", 1, 10, "a child node (sequence has no parameters)"),
    ("repeat(n=0, a)", 1, 1, "repeat n= at least 1"),
    ("parallel(success=3, a, b)", 1, 1, "parallel success= in 1..2 or -1..-2"),
    ("inverter(a, b)", 1, 1, "exactly one child of inverter"),
    ("a b", 1, 3, "end of input after the root node"),
    ("a\n  $", 2, 3, "a name, number or one of ( ) , ="),
    # comments run to the end of the line and keep the lines and columns after them right
    ("# only a comment", 1, 17, "a node (leaf name or node kind)"),
    ("# header\n# more\nsequence(a b)", 3, 12, "',' or ')' in sequence(...)"),
    ("sequence(a, # $ ( , ) = 1 are comment text\n  b c)", 2, 5, "',' or ')' in sequence(...)"),
    ("sequence(a)  # a comment\n$", 2, 1, "a name, number or one of ( ) , ="),
    ("a #\r\nb", 2, 1, "end of input after the root node"),
    ("repeat(n=# the count\n  x, a)", 2, 3, "an integer value for repeat n="),
])
def test_syntax_errors_name_line_column_and_expectation(text, line, column, expected):
    with pytest.raises(bt.TreeSyntaxError) as info:
        bt.parse(text, source="t.bt")
    err = info.value
    assert (err.line, err.column) == (line, column)
    assert err.expected.startswith(expected)
    assert str(err).startswith(f"t.bt:{line}:{column}: expected ")


def test_too_deep_nesting_is_a_syntax_error():
    text = "inverter(" * (bt.text.MAX_DEPTH + 1) + "a" + ")" * (bt.text.MAX_DEPTH + 1)
    with pytest.raises(bt.TreeSyntaxError, match="nesting at most"):
        bt.parse(text)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="ab(),=1 \n#xsequncfalbkpr_", max_size=40))
def test_arbitrary_text_parses_or_raises_tree_syntax_error(text):
    try:
        tree = bt.parse(text)
    except bt.TreeSyntaxError:
        return
    assert bt.parse(bt.to_text(tree)) == tree


def test_parse_file_names_the_file(tmp_path, vocab):
    path = tmp_path / "x.bt"
    path.write_text("sequence(c1,\n  zz)\n")
    with pytest.raises(bt.BindError, match=r"x\.bt:2:3: unknown leaf 'zz'"):
        bt.parse_file(path, vocab)
    path.write_text("sequence(c1 c2)")
    with pytest.raises(bt.TreeSyntaxError, match=r"x\.bt:1:13"):
        bt.parse_file(path)
