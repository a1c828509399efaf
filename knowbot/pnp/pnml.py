"""PNML read and write, compatible with the original PNP library and its JARP editor.

Reading keeps every element of the file (graphics, colours, comments, unknown tool data) so that
writing a plan that was read gives the same document back; only the parts the plan changed (labels,
markings, weights, positions, added or removed nodes) are rewritten. Initial markings and arc weights
are read as ``N`` or ``Default,N`` (the form is kept); an arc ``<type value="inhibitor"/>`` is an
inhibitor arc. Errors name the file, the element and its line.

Example::

    plan = read_pnml("sequence_loop.pnml")
    write_pnml(plan, "copy.pnml")
"""
from __future__ import annotations

import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

from knowbot.errors import KnowbotError
from knowbot.pnp.plan import Arc, Place, Plan, Transition


@dataclass
class XmlElement:
    """A minimal DOM node with its line; ``tag == '#comment'`` holds an XML comment in ``text``."""
    tag: str
    attrib: dict[str, str] = field(default_factory=dict)
    children: list["XmlElement"] = field(default_factory=list)
    text: str = ""
    tail: str = ""
    line: int = 0

    def find(self, tag: str) -> "XmlElement | None":
        for c in self.children:
            if c.tag == tag:
                return c
        return None

    def iter(self, tag: str) -> Iterator["XmlElement"]:
        for c in self.children:
            if c.tag == tag:
                yield c

    def copy(self) -> "XmlElement":
        return XmlElement(self.tag, dict(self.attrib), [c.copy() for c in self.children], self.text, self.tail,
                          self.line)


@dataclass
class XmlDocument:
    root: XmlElement
    encoding: str = "UTF-8"
    declaration: str = ""  # the XML declaration as written in the file
    head: str = "\n\n"  # blanks between the declaration and the first node
    prolog: list[XmlElement] = field(default_factory=list)  # comments before the root
    trailer: str = "\n"  # blanks after the root


def parse_xml(data: bytes, path: str | None = None) -> XmlDocument:
    """Parses XML with line numbers. \\raises KnowbotError naming the line and column of a syntax error."""
    p = xml.parsers.expat.ParserCreate()
    stack: list[XmlElement] = []
    doc = XmlDocument(XmlElement("#none"))
    prolog: list[XmlElement] = []
    last: list[XmlElement | None] = [None]  # the last closed element at the current depth (for tails)

    def start(tag: str, attrs: dict[str, str]) -> None:
        el = XmlElement(tag, dict(attrs), line=p.CurrentLineNumber)
        if stack:
            stack[-1].children.append(el)
        else:
            doc.root = el
        stack.append(el)
        last[0] = None

    def end(tag: str) -> None:
        last[0] = stack.pop()

    def chars(data: str) -> None:
        if last[0] is not None:
            last[0].tail += data
        elif stack:
            stack[-1].text += data

    def comment(data: str) -> None:
        el = XmlElement("#comment", text=data, line=p.CurrentLineNumber)
        if stack:
            stack[-1].children.append(el)
            last[0] = el
        else:
            el.tail = "\n"
            prolog.append(el)

    def decl(version: str | None, encoding: str | None, standalone: int) -> None:
        if encoding:
            doc.encoding = encoding

    p.StartElementHandler = start
    p.EndElementHandler = end
    p.CharacterDataHandler = chars
    p.CommentHandler = comment
    p.XmlDeclHandler = decl
    try:
        p.Parse(data, True)
    except xml.parsers.expat.ExpatError as e:
        raise KnowbotError(f"not well-formed XML: {xml.parsers.expat.ErrorString(e.code)} at line {e.lineno}, "
                           f"column {e.offset + 1}", path=path) from None
    doc.prolog = prolog
    stripped = data.rstrip()
    doc.trailer = data[len(stripped):].decode("ascii", errors="replace")
    if data.lstrip().startswith(b"<?xml") and b"?>" in data:
        lead = len(data) - len(data.lstrip())
        end = data.index(b"?>") + 2
        doc.declaration = data[lead:end].decode("ascii", errors="replace")
        rest = data[end:]
        doc.head = rest[:len(rest) - len(rest.lstrip())].decode("ascii", errors="replace")
    return doc


def _esc(s: str, attr: bool = False) -> str:
    s = s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    if attr:
        s = s.replace('"', "&quot;").replace("\n", "&#10;")
    return s


def _write_el(el: XmlElement, out: list[str]) -> None:
    if el.tag == "#comment":
        out.append(f"<!--{el.text}-->")
    else:
        attrs = "".join(f' {k}="{_esc(v, True)}"' for k, v in el.attrib.items())
        if not el.children and not el.text:
            out.append(f"<{el.tag}{attrs} />")
        else:
            out.append(f"<{el.tag}{attrs}>{_esc(el.text)}")
            for c in el.children:
                _write_el(c, out)
            out.append(f"</{el.tag}>")
    out.append(_esc(el.tail))


def serialize(doc: XmlDocument) -> bytes:
    """The document as bytes in its declared encoding (characters it cannot hold as references)."""
    out = [doc.declaration or f'<?xml version="1.0" encoding="{doc.encoding}"?>', doc.head]
    for c in doc.prolog:
        _write_el(c, out)
    _write_el(doc.root, out)
    out.append(doc.trailer)
    text = "".join(out)
    try:
        return text.encode(doc.encoding, errors="xmlcharrefreplace")
    except LookupError:
        return text.encode("utf-8")


# ---- PNML -> Plan -----------------------------------------------------------------------------------
def _value(el: XmlElement | None) -> str | None:
    """The text of ``<value>`` (JARP) or ``<text>`` (PNML standard) under el."""
    if el is None:
        return None
    for tag in ("value", "text"):
        v = el.find(tag)
        if v is not None:
            return v.text
    return None


def _count(raw: str, what: str, path: str | None, where: str, minimum: int) -> int:
    s = raw.strip()
    if "," in s:  # "Default,N"
        s = s.rsplit(",", 1)[1].strip()
    try:
        n = int(s)
    except ValueError:
        raise KnowbotError(f"{what} {raw.strip()!r} is not a whole number (write N or Default,N)",
                           path=path, field=where) from None
    if n < minimum:
        raise KnowbotError(f"{what} {n} is below {minimum}", path=path, field=where)
    return n


def _position(el: XmlElement, path: str | None, where: str) -> tuple[float, float] | None:
    g = el.find("graphics")
    pos = g.find("position") if g is not None else None
    if pos is None:
        return None
    try:
        return float(pos.attrib.get("x", "0")), float(pos.attrib.get("y", "0"))
    except ValueError:
        raise KnowbotError(f"position {pos.attrib} is not numeric", path=path, field=where) from None


def plan_name_from_path(path: str | Path) -> str:
    """The plan name of a file: its name up to the first dot (as the original library does)."""
    return Path(path).name.split(".")[0]


def read_pnml(path: str | Path, data: bytes | None = None) -> Plan:
    """Reads a PNML file (or ``data`` with ``path`` for messages). \\raises KnowbotError."""
    spath = str(path)
    if data is None:
        try:
            data = Path(path).read_bytes()
        except OSError as e:
            raise KnowbotError(f"cannot read the plan: {e.strerror or e}", path=spath) from None
    doc = parse_xml(data, spath)
    root = doc.root
    if root.tag != "pnml":
        raise KnowbotError(f"the root element is <{root.tag}> (line {root.line}), not <pnml>", path=spath)
    net = root.find("net")
    if net is None:
        raise KnowbotError(f"<pnml> (line {root.line}) has no <net> element", path=spath)
    plan = Plan(name=plan_name_from_path(path), path=spath, net_id=net.attrib.get("id", "n1"),
                net_type=net.attrib.get("type", "PTNet"))
    plan.xml = doc
    plan.title = (_value(net.find("name")) or "").strip()
    for el in net.children:
        where = f"<{el.tag} id={el.attrib.get('id', '?')!r}> (line {el.line})"
        if el.tag in ("place", "transition", "arc") and "id" not in el.attrib:
            raise KnowbotError(f"<{el.tag}> has no id attribute", path=spath, field=f"<{el.tag}> (line {el.line})")
        if el.tag == "place":
            label = _value(el.find("name")) or ""
            raw = _value(el.find("initialMarking"))
            marking = _count(raw, "initial marking", spath, where, 0) if raw is not None and raw.strip() else 0
            plan.places.append(Place(el.attrib["id"], label, marking, _position(el, spath, where), xml=el,
                                     line=el.line))
        elif el.tag == "transition":
            label = _value(el.find("name")) or ""
            plan.transitions.append(Transition(el.attrib["id"], label, _position(el, spath, where), xml=el,
                                               line=el.line))
        elif el.tag == "arc":
            for a in ("source", "target"):
                if a not in el.attrib:
                    raise KnowbotError(f"arc has no {a} attribute", path=spath, field=where)
            raw = _value(el.find("inscription"))
            weight = _count(raw, "arc weight", spath, where, 1) if raw is not None and raw.strip() else 1
            t = el.find("type")
            kind = (t.attrib.get("value") or _value(t) or "").strip().lower() if t is not None else ""
            if kind not in ("", "normal", "inhibitor"):
                raise KnowbotError(f"unknown arc type {kind!r} (normal or inhibitor)", path=spath, field=where)
            plan.arcs.append(Arc(el.attrib["id"], el.attrib["source"], el.attrib["target"], weight,
                                 kind == "inhibitor", xml=el, line=el.line))
        elif el.tag == "comment":
            text = _value(el.find("text")) or ""
            plan.comments.append(text)
            if text.strip().upper().startswith("PLAN NAME:"):
                plan.name = text.strip()[len("PLAN NAME:"):].strip() or plan.name
        elif el.tag == "toolspecific" and el.attrib.get("tool") == "knowbot":
            for s in el.iter("subplan"):
                if s.text.strip():
                    plan.subplans.append(s.text.strip())
    plan.structure()  # check the net now, so errors name the file and line
    return plan


# ---- Plan -> PNML -----------------------------------------------------------------------------------
def _child(el: XmlElement, tag: str, indent: str) -> XmlElement:
    c = el.find(tag)
    if c is None:
        c = XmlElement(tag, tail=indent[:-2] if not el.children else el.children[-1].tail)
        if el.children:
            el.children[-1].tail = indent
        else:
            el.text = indent
        el.children.append(c)
    return c


def _set_value(el: XmlElement, tag: str, text: str, indent: str) -> None:
    holder = _child(el, tag, indent)
    v = holder.find("value") or holder.find("text")
    if v is None:
        v = _child(holder, "value", indent + "  ")
    v.text = text


def _fmt_count(n: int, old: str | None) -> str:
    """N in the form of the old value: "Default,N" stays "Default,N"."""
    if old is not None and _count_or_none(old) == n:
        return old.strip()
    if old is not None and "," in old:
        return old.strip().rsplit(",", 1)[0] + f",{n}"
    return str(n)


def _count_or_none(raw: str) -> int | None:
    s = raw.strip().rsplit(",", 1)[-1].strip()
    try:
        return int(s)
    except ValueError:
        return None


def _fmt_num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(float(v))


def _node_xml(kind: str, node: Place | Transition | Arc) -> XmlElement:
    i1, i2, i3 = "\n      ", "\n        ", "\n          "
    if isinstance(node, Arc):
        el = XmlElement("arc", {"id": node.id, "source": node.source, "target": node.target}, text=i1, tail="\n    ")
        ins = XmlElement("inscription", text=i2, tail=i1 if node.inhibitor else "\n    ")
        ins.children.append(XmlElement("value", text=str(node.weight), tail=i1))
        el.children.append(ins)
        if node.inhibitor:
            el.children.append(XmlElement("type", {"value": "inhibitor"}, tail="\n    "))
        return el
    el = XmlElement(kind, {"id": node.id}, text=i1, tail="\n    ")
    if node.position is not None:
        g = XmlElement("graphics", text=i2, tail=i1)
        g.children.append(XmlElement("position", {"x": _fmt_num(node.position[0]), "y": _fmt_num(node.position[1])},
                                     tail=i2))
        w, h = ("32", "32") if kind == "place" else ("48", "8")
        g.children.append(XmlElement("size", {"width": w, "height": h}, tail=i1))
        el.children.append(g)
    name = XmlElement("name", text=i2, tail=i1 if isinstance(node, Place) else "\n    ")
    name.children.append(XmlElement("value", text=node.label, tail=i1))
    el.children.append(name)
    if isinstance(node, Place):
        im = XmlElement("initialMarking", text=i2, tail="\n    ")
        im.children.append(XmlElement("value", text=str(node.marking), tail=i1))
        el.children.append(im)
    del i3
    return el


def _updated(kind: str, node: Place | Transition | Arc) -> XmlElement:
    if node.xml is None:
        return _node_xml(kind, node)
    el = node.xml.copy()
    ind = "\n      "
    if isinstance(node, (Place, Transition)):
        old = _value(el.find("name"))
        if old != node.label:
            _set_value(el, "name", node.label, ind + "  ")
        if node.position is not None:
            g = _child(el, "graphics", ind + "  ")
            pos = _child(g, "position", ind + "    ")
            old_pos = _position(el, None, "")
            if old_pos != node.position:
                pos.attrib["x"], pos.attrib["y"] = _fmt_num(node.position[0]), _fmt_num(node.position[1])
    if isinstance(node, Place):
        old = _value(el.find("initialMarking"))
        if old is None and node.marking == 0:
            pass
        elif old is None or _count_or_none(old) != node.marking:
            _set_value(el, "initialMarking", _fmt_count(node.marking, old), ind + "  ")
    if isinstance(node, Arc):
        el.attrib["source"], el.attrib["target"] = node.source, node.target
        old = _value(el.find("inscription"))
        if (old is None and node.weight != 1) or (old is not None and _count_or_none(old) != node.weight):
            _set_value(el, "inscription", _fmt_count(node.weight, old), ind + "  ")
        t = el.find("type")
        is_inh = t is not None and (t.attrib.get("value") or _value(t) or "").strip().lower() == "inhibitor"
        if node.inhibitor and not is_inh:
            if t is None:
                t = _child(el, "type", ind)
            t.attrib["value"] = "inhibitor"
            t.children = []
            t.text = ""
        elif not node.inhibitor and is_inh and t is not None:
            el.children.remove(t)
    return el


def plan_to_xml(plan: Plan) -> XmlDocument:
    """The plan as a PNML document: the one it was read from, updated, or a new one."""
    src: XmlDocument | None = plan.xml if isinstance(plan.xml, XmlDocument) else None
    nodes: dict[str, tuple[str, Place | Transition | Arc]] = {}
    for p in plan.places:
        nodes[p.id] = ("place", p)
    for t in plan.transitions:
        nodes[t.id] = ("transition", t)
    for a in plan.arcs:
        nodes["arc:" + a.id] = ("arc", a)
    if src is not None:
        root = src.root.copy()
        net = root.find("net")
        assert net is not None
        doc = XmlDocument(root, src.encoding, src.declaration, src.head, [c.copy() for c in src.prolog],
                          src.trailer)
    else:
        root = XmlElement("pnml", text="\n  ")
        net = XmlElement("net", {"id": plan.net_id, "type": plan.net_type}, text="\n    ", tail="\n")
        root.children.append(net)
        nm = XmlElement("name", text="\n      ", tail="\n    ")
        nm.children.append(XmlElement("value", text=plan.title or plan.name, tail="\n    "))
        net.children.append(nm)
        doc = XmlDocument(root, "UTF-8", prolog=[])
        root.children.insert(0, XmlElement("#comment", text="generator: knowbot.pnp", tail="\n  "))
        for text in ([f"PLAN NAME: {plan.name}"] if not any(
                c.strip().upper().startswith("PLAN NAME:") for c in plan.comments) else []) + plan.comments:
            c = XmlElement("comment", {"id": f"c{len(list(net.iter('comment'))) + 1}"}, text="\n      ",
                           tail="\n    ")
            tx = XmlElement("text", text="\n        ", tail="\n    ")
            tx.children.append(XmlElement("value", text=text, tail="\n      "))
            c.children.append(tx)
            net.children.append(c)
    # Rebuild the net's children: keep order of what exists, drop what was removed, append what is new.
    done: set[str] = set()
    out: list[XmlElement] = []
    for el in net.children:
        if el.tag in ("place", "transition", "arc"):
            key = ("arc:" if el.tag == "arc" else "") + el.attrib.get("id", "")
            if key in nodes and nodes[key][0] == el.tag and key not in done:
                done.add(key)
                new = _updated(el.tag, nodes[key][1])
                new.tail = el.tail
                out.append(new)
            continue
        if el.tag == "toolspecific" and el.attrib.get("tool") == "knowbot":
            continue
        out.append(el)
    order = [("place", p.id) for p in plan.places] + [("transition", t.id) for t in plan.transitions] + \
            [("arc", "arc:" + a.id) for a in plan.arcs]
    for kind, key in order:
        if key in done:
            continue
        new = _updated(kind, nodes[key][1])
        # insert after the last element of the same kind, else at the end
        idx = max((i for i, e in enumerate(out) if e.tag == kind), default=len(out) - 1)
        prev_tail = out[idx].tail if out else "\n    "
        new.tail = prev_tail if prev_tail.strip() == "" and prev_tail else "\n    "
        out.insert(idx + 1, new)
        done.add(key)
    if plan.subplans:
        ts = XmlElement("toolspecific", {"tool": "knowbot", "version": "1"}, text="\n      ", tail="\n  ")
        for i, s in enumerate(plan.subplans):
            ts.children.append(XmlElement("subplan", text=s, tail="\n      " if i + 1 < len(plan.subplans) else "\n    "))
        if out:
            out[-1].tail = "\n    "
        out.append(ts)
    if out:
        out[-1].tail = "\n  "
    net.children = out
    return doc


def write_pnml(plan: Plan, path: str | Path) -> Path:
    """Writes the plan as PNML. \\raises KnowbotError when the file cannot be written."""
    plan.structure()
    p = Path(path)
    try:
        p.write_bytes(serialize(plan_to_xml(plan)))
    except OSError as e:
        raise KnowbotError(f"cannot write the plan: {e.strerror or e}", path=str(p)) from None
    return p


def pnml_bytes(plan: Plan) -> bytes:
    """The plan as PNML bytes."""
    return serialize(plan_to_xml(plan))
