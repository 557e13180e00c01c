"""BehaviorTree.CPP v4 XML: export (opens in Groot2, loads in BT.CPP) and import.

Mapping: each node kind's ``KindSpec.btcpp`` is its XML tag and each ``ParamSpec.xml`` its port
(``nodes.py`` has the table). ``run_once`` is written ``<RunOnce then_skip="false">``.
``timeout`` (ticks, not milliseconds) and ``reset_on_tick`` have no BT.CPP twin; they are
written as our own decorators ``<TickTimeout ticks="..">`` and ``<ResetOnTick>``, declared in
``<TreeNodesModel>`` so Groot2 shows them; BT.CPP loads such a file only where they are
registered. Leaves are written in the compact form ``<target_detected/>`` and declared as
``<Condition ID=..>`` / ``<Action ID=..>`` in ``<TreeNodesModel>``, which is why ``to_xml``
needs the vocabulary.

The importer reads compact and explicit (``<Action ID="x"/>``, ``<Control ID="Sequence">``)
forms, and inlines a ``<SubTree ID=...>`` that remaps no ports; anything without a bt twin
(Script, blackboard ports, a remapping SubTree, pre/post-condition scripts, ...) is a
``TreeXmlError`` naming the line.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from xml.parsers import expat

from bt.nodes import KINDS, LEAF, Node, TreeStructureError
from bt.text import MAX_DEPTH
from bt.vocabulary import Vocabulary, leaf_kind

__all__ = ["MAIN_TREE", "TreeXmlError", "from_xml", "to_xml"]

MAIN_TREE = "MainTree"
_TAG_TO_KIND = {spec.btcpp: kind for kind, spec in KINDS.items()}
_FIXED_PORTS = {"run_once": {"then_skip": "false"}}
_CUSTOM_PORT_DOC = {"ticks": "ticks the child may stay RUNNING before it is halted (FAILURE)"}
_NOT_SUPPORTED = frozenset({
    "Script", "ScriptCondition", "SetBlackboard", "Sleep", "Delay", "Timeout",
    "AlwaysSuccess", "AlwaysFailure", "SequenceWithMemory", "ParallelAll", "Precondition",
    "IfThenElse", "WhileDoElse", "KeepRunningUntilFailure", "Switch2", "Switch3", "Switch4",
    "Switch5", "Switch6", "LoopInt", "LoopDouble", "LoopString", "LoopBool", "WasEntryUpdated",
    "SkipUnlessUpdated", "WaitValueUpdate", "EntryUpdated", "AsyncSequence", "AsyncFallback",
    "TryCatch", "ManualSelector", "UnsetBlackboard", "PopFromQueue", "ConsumeQueue",
})


class TreeXmlError(ValueError):
    """Bad or unsupported BT.CPP XML; the message names source and line."""


# BT.CPP v4's pre/post-condition scripts: refused, since dropping them changes behaviour
_SCRIPTED_CONDITIONS = frozenset({"_skipIf", "_successIf", "_failureIf", "_while", "_onSuccess",
                                  "_onFailure", "_onHalted", "_post"})
_INTEGER = re.compile(r"[-+]?[0-9]+")


def to_xml(tree: Node, vocabulary: Vocabulary, tree_id: str = MAIN_TREE) -> str:
    """BT.CPP v4 XML text of ``tree`` with a TreeNodesModel for its leaves (and our
    custom decorators, if used)."""
    root = ET.Element("root", {"BTCPP_format": "4", "main_tree_to_execute": tree_id})
    body = ET.SubElement(root, "BehaviorTree", {"ID": tree_id})

    def emit(n: Node, parent: ET.Element) -> None:
        if n.is_leaf:
            leaf_kind(vocabulary, n.name)
            ET.SubElement(parent, n.name)
            return
        spec = KINDS[n.kind]
        attrs = {p.xml: str(v) for p, (_, v) in zip(spec.params, n.params, strict=True)}
        attrs.update(_FIXED_PORTS.get(n.kind, {}))
        el = ET.SubElement(parent, spec.btcpp, attrs)
        for c in n.children:
            emit(c, el)

    emit(tree, body)
    model = ET.SubElement(root, "TreeNodesModel")
    for name in tree.leaf_names():
        tag = "Condition" if leaf_kind(vocabulary, name) == "condition" else "Action"
        ET.SubElement(model, tag, {"ID": name})
    used = {n.kind for n in tree.walk()}
    for kind, spec in KINDS.items():
        if kind in used and not spec.twin:
            dec = ET.SubElement(model, "Decorator", {"ID": spec.btcpp})
            for p in spec.params:
                port = ET.SubElement(dec, "input_port", {"name": p.xml, "type": "int"})
                port.text = _CUSTOM_PORT_DOC[p.xml]
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


@dataclass
class _El:
    tag: str
    attrs: dict[str, str]
    line: int
    column: int = 1
    children: list[_El] = field(default_factory=list)


def _read(text: str, source: str) -> _El:
    parser = expat.ParserCreate()
    stack: list[_El] = [_El("#document", {}, 0)]

    def start(tag: str, attrs: dict[str, str]) -> None:
        el = _El(tag, attrs, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        if len(stack) - 3 > MAX_DEPTH:  # document, <root>, <BehaviorTree>, then tree nodes
            raise TreeXmlError(f"{source}:{el.line}:{el.column}: <{tag}>: expected nesting at "
                               f"most {MAX_DEPTH} deep (as the text form), found deeper")
        stack[-1].children.append(el)
        stack.append(el)

    def end(tag: str) -> None:
        stack.pop()

    parser.StartElementHandler, parser.EndElementHandler = start, end
    try:
        parser.Parse(text, True)
    except expat.ExpatError as e:
        raise TreeXmlError(f"{source}:{e.lineno}:{e.offset + 1}: malformed XML: "
                           f"{expat.ErrorString(e.code)}") from None
    return stack[0].children[0]


def from_xml(text: str, source: str = "<xml>") -> Node:
    """The tree of a BT.CPP v4 XML document (its main tree)."""
    root = _read(text, source)

    def fail(el: _El, msg: str) -> TreeXmlError:
        return TreeXmlError(f"{source}:{el.line}:{el.column}: <{el.tag}>: {msg}")

    if root.tag != "root":
        raise fail(root, "expected <root> as the document element")
    if root.attrs.get("BTCPP_format") != "4":
        raise fail(root, f"expected BTCPP_format=\"4\", found {root.attrs.get('BTCPP_format')!r}")
    trees: dict[str, _El] = {}
    for t in root.children:
        if t.tag == "BehaviorTree":
            if t.attrs.get("ID", "") in trees:
                raise fail(t, f"a second <BehaviorTree> with ID {t.attrs.get('ID', '')!r}")
            trees[t.attrs.get("ID", "")] = t
    main = root.attrs.get("main_tree_to_execute")
    if main is None and len(trees) == 1:
        main = next(iter(trees))
    if main not in trees:
        raise fail(root, f"expected a <BehaviorTree ID={main!r}> (main_tree_to_execute), found "
                         f"IDs {sorted(trees)}")
    body = trees[main]
    if len(body.children) != 1:
        raise fail(body, f"expected exactly one root node, found {len(body.children)}")

    inlining: list[str] = []  # the SubTree IDs being inlined, outermost first

    def subtree(el: _El) -> Node:
        """A ``<SubTree ID=...>`` without port remapping: the tree it names, inlined."""
        attrs = {k: v for k, v in el.attrs.items() if k not in ("ID", "name", "_autoremap")}
        if attrs:
            raise fail(el, f"port remapping ({', '.join(sorted(attrs))}) is not supported: bt has "
                           f"no blackboard; only a SubTree without ports can be inlined")
        name = el.attrs.get("ID", "")
        if name not in trees:
            raise fail(el, f"no <BehaviorTree ID={name!r}> in this file (IDs {sorted(trees)})")
        if name in inlining:
            raise fail(el, f"SubTree {name!r} includes itself ({' -> '.join([*inlining, name])})")
        body = trees[name]
        if len(body.children) != 1:
            raise fail(body, f"expected exactly one root node, found {len(body.children)}")
        inlining.append(name)
        try:
            return convert(body.children[0])
        finally:
            inlining.pop()

    def convert(el: _El) -> Node:
        if el.tag == "SubTree":
            return subtree(el)
        tag, attrs = el.tag, dict(el.attrs)
        if tag in ("Action", "Condition", "Control", "Decorator"):
            if "ID" not in attrs:
                raise fail(el, "expected an ID attribute")
            tag = attrs.pop("ID")
            if el.tag in ("Action", "Condition") and (tag in _TAG_TO_KIND or el.children):
                raise fail(el, f"expected a leaf ID, found {tag!r}")
        scripted = sorted(set(attrs) & _SCRIPTED_CONDITIONS)
        if scripted:
            raise fail(el, f"pre/post-condition attribute(s) {', '.join(scripted)} are not "
                           f"supported (bt has no scripting language); the tree would behave "
                           f"differently without them")
        attrs = {k: v for k, v in attrs.items() if k != "name" and not k.startswith("_")}
        if tag in _NOT_SUPPORTED:
            raise fail(el, f"BT.CPP node {tag!r} has no bt twin (bt node kinds: "
                           f"{', '.join(sorted(_TAG_TO_KIND))})")
        kind = _TAG_TO_KIND.get(tag)
        if kind is None:
            if el.children or attrs:
                raise fail(el, f"expected a known node or a plain leaf, found {tag!r} with "
                               f"{'children' if el.children else 'ports ' + str(sorted(attrs))}")
            try:
                return Node(LEAF, tag, pos=(el.line, el.column))
            except TreeStructureError as e:
                raise fail(el, str(e)) from None
        spec = KINDS[kind]
        for port, value in _FIXED_PORTS.get(kind, {}).items():
            if attrs.pop(port, None) != value:
                raise fail(el, f"expected {port}=\"{value}\" (bt has no SKIPPED status)")
        params = []
        for p in spec.params:
            raw = attrs.pop(p.xml, None)
            if raw is None:
                if p.default is None:
                    raise fail(el, f"expected port {p.xml}=")
                params.append((p.name, p.default))
                continue
            if not _INTEGER.fullmatch(raw):  # int() would also take 1_000 and non-ASCII digits
                raise fail(el, f"expected an integer literal for {p.xml}, found {raw!r}")
            params.append((p.name, int(raw)))
        if attrs:
            raise fail(el, f"unexpected port(s) {sorted(attrs)}")
        try:
            return Node(kind, "", tuple(params), tuple(convert(c) for c in el.children),
                        pos=(el.line, el.column))
        except TreeStructureError as e:
            raise fail(el, str(e)) from None

    return convert(body.children[0])
