"""BT.CPP v4 XML: round trips, what the export contains, and import errors."""

import xml.etree.ElementTree as ET

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bt
from bt.btcpp_xml import TreeXmlError, from_xml, to_xml
from bt.nodes import KINDS


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_from_xml_inverts_to_xml(data, vocab, strategies):
    tree = data.draw(strategies.tree(vocab, sorted(KINDS), max_depth=5))
    assert from_xml(to_xml(tree, vocab)) == tree


def test_export_has_format_main_tree_and_nodes_model(vocab):
    tree = bt.parse("reactive_sequence(c1, timeout(ticks=5, a1), run_once(i1))")
    root = ET.fromstring(to_xml(tree, vocab))
    assert root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == "MainTree"
    body = root.find("BehaviorTree[@ID='MainTree']/ReactiveSequence")
    assert [c.tag for c in body] == ["c1", "TickTimeout", "RunOnce"]
    assert body[1].get("ticks") == "5" and body[2].get("then_skip") == "false"
    model = {(e.tag, e.get("ID")) for e in root.find("TreeNodesModel")}
    assert model == {("Condition", "c1"), ("Action", "a1"), ("Action", "i1"),
                     ("Decorator", "TickTimeout")}


def test_import_reads_explicit_forms_and_names():
    text = """<?xml version="1.0"?>
    <root BTCPP_format="4">
      <BehaviorTree ID="Only">
        <Control ID="Fallback" name="top">
          <Condition ID="c1" name="check"/>
          <Decorator ID="RetryUntilSuccessful" num_attempts="3"><Action ID="a1"/></Decorator>
          <Parallel failure_count="2"><a1/><a2/></Parallel>
        </Control>
      </BehaviorTree>
    </root>"""
    assert from_xml(text) == bt.parse("fallback(c1, retry(n=3, a1), parallel(failure=2, a1, a2))")


@pytest.mark.parametrize("text,match", [
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><Sequence><a/></BehaviorTree></root>",
     r"<xml>:1:\d+: malformed XML"),
    ("<root><BehaviorTree ID='M'><a/></BehaviorTree></root>", r"BTCPP_format=\"4\""),
    ("<root BTCPP_format='4' main_tree_to_execute='X'><BehaviorTree ID='M'><a/></BehaviorTree>"
     "</root>", r"main_tree_to_execute"),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'>\n<SubTree ID='x'/></BehaviorTree></root>",
     r"<xml>:2:1: <SubTree>: no <BehaviorTree ID='x'> in this file"),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><Repeat num_cycles='{n}'><a/></Repeat>"
     "</BehaviorTree></root>", r"integer literal for num_cycles"),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><RunOnce><a/></RunOnce></BehaviorTree></root>",
     r"then_skip=\"false\""),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><Inverter><a/><b/></Inverter></BehaviorTree>"
     "</root>", r"exactly one child of inverter"),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><Sequence foo='1'><a/></Sequence>"
     "</BehaviorTree></root>", r"unexpected port\(s\) \['foo'\]"),
    ("<root BTCPP_format='4'><BehaviorTree ID='M'><a msg='hi'/></BehaviorTree></root>",
     r"plain leaf"),
])
def test_import_errors_name_line_and_problem(text, match):
    with pytest.raises(TreeXmlError, match=match):
        from_xml(text)


def test_export_rejects_unknown_leaves(vocab):
    with pytest.raises(bt.BindError, match="unknown leaf 'zz'"):
        to_xml(bt.parse("sequence(c1, zz)"), vocab)


def _doc(body: str, extra: str = "") -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="MainTree">'
            f'<BehaviorTree ID="MainTree">{body}</BehaviorTree>{extra}</root>')


def test_xml_nesting_is_limited_like_the_text_form():
    from bt.text import MAX_DEPTH

    deep = "<Inverter>" * (MAX_DEPTH + 5) + "<a/>" + "</Inverter>" * (MAX_DEPTH + 5)
    with pytest.raises(TreeXmlError, match=f"nesting at most {MAX_DEPTH} deep"):
        from_xml(_doc(deep), "deep.xml")
    very_deep = "<Inverter>" * 1200 + "<a/>" + "</Inverter>" * 1200
    with pytest.raises(TreeXmlError, match="nesting"):  # not RecursionError
        from_xml(_doc(very_deep), "deeper.xml")


def test_xml_refuses_a_second_tree_of_one_id_and_loose_integers_and_scripts():
    with pytest.raises(TreeXmlError, match="a second <BehaviorTree> with ID 'MainTree'"):
        from_xml(_doc("<a/>", '<BehaviorTree ID="MainTree"><b/></BehaviorTree>'), "two.xml")
    for raw in ("1_000", "\u0661\u0662"):
        with pytest.raises(TreeXmlError, match="expected an integer literal"):
            from_xml(_doc(f'<Repeat num_cycles="{raw}"><a/></Repeat>'), "n.xml")
    with pytest.raises(TreeXmlError, match="_skipIf are not supported"):
        from_xml(_doc('<Sequence _skipIf="x == 1"><a/></Sequence>'), "s.xml")


def test_a_subtree_without_ports_is_inlined_and_a_remapping_one_refused():
    parts = '<BehaviorTree ID="Inner"><Sequence><a/><b/></Sequence></BehaviorTree>'
    tree = from_xml(_doc('<Fallback><SubTree ID="Inner"/><c/></Fallback>', parts), "sub.xml")
    assert bt.to_text(tree) == "fallback(sequence(a, b), c)"
    with pytest.raises(TreeXmlError, match="sub.xml:1:.*port remapping \\(goal\\)"):
        from_xml(_doc('<SubTree ID="Inner" goal="{x}"/>', parts), "sub.xml")
    with pytest.raises(TreeXmlError, match="includes itself \\(Loop -> Loop\\)"):
        from_xml(_doc('<SubTree ID="Loop"/>',
                      '<BehaviorTree ID="Loop"><SubTree ID="Loop"/></BehaviorTree>'), "loop.xml")
    with pytest.raises(TreeXmlError, match="no <BehaviorTree ID='Nope'>"):
        from_xml(_doc('<SubTree ID="Nope"/>'), "none.xml")
