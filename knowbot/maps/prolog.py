"""The semantic map as Prolog world facts for the knowledge base (prolog/semantic_map.pl documents them).

Labels and concepts are user text: they are written as quoted atoms (every quote, backslash and
control character escaped), so no label can become Prolog code when the file is consulted.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from knowbot.maps.semantic import SemanticGridMap

_ESCAPES = {"\\": "\\\\", "'": "\\'", "\n": "\\n", "\r": "\\r", "\t": "\\t", "\0": "\\0\\"}


def atom(text: str) -> str:
    """A quoted Prolog atom for any text (``atom("it's") == "'it\\\\'s'"``)."""
    out = []
    for ch in str(text):
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 32 or ord(ch) == 127:
            out.append(f"\\x{ord(ch):x}\\")
        else:
            out.append(ch)
    return "'" + "".join(out) + "'"


def num(x: float | int | None) -> str:
    """A Prolog number (floats always with a decimal point); None is the atom ``none``."""
    if x is None:
        return "none"
    if isinstance(x, int) and not isinstance(x, bool):
        return str(x)
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {x}")
    s = repr(round(x, 6))
    return s if ("." in s or "e" in s) else s + ".0"


def world_facts(m: SemanticGridMap) -> str:
    """Writes the facts: map_info/2, cell/7, cell_occupancy/4, connect/2, area/3, cell_area/2, door/6,
    object/9, object_cell/2, object_ref_cell/2, node/5, node_area/2, edge/4."""
    L: list[str] = [
        ":- encoding(utf8).",
        "% knowbot semantic map: world facts (generated; see prolog/semantic_map.pl for the schema).",
        f"% source: {m.source.replace(chr(10), ' ')}",
        ":- discontiguous map_info/2, cell/7, cell_occupancy/4, connect/2, area/3, cell_area/2, door/6,",
        "   object/9, object_cell/2, object_ref_cell/2, node/5, node_area/2, edge/4.",
        f"map_info(source, {atom(m.source)}).",
        f"map_info(resolution, {num(m.resolution)}).",
        f"map_info(size, size({m.width}, {m.height})).",
        f"map_info(origin, pose({num(m.origin[0])}, {num(m.origin[1])}, {num(m.origin[2])})).",
        f"map_info(grid_theta, {num(m.theta)}).",
    ]
    for c in m.cells:
        L.append(f"cell(c{c.id}, {c.i}, {c.j}, {num(c.x)}, {num(c.y)}, {num(c.width)}, {num(c.height)}).")
    for c in m.cells:
        L.append(f"cell_occupancy(c{c.id}, {num(c.free)}, {num(c.occupied)}, {num(c.unknown)}).")
    for a, b, _w in m.connect:
        L.append(f"connect(c{a}, c{b}).")
        L.append(f"connect(c{b}, c{a}).")
    for a in m.areas:
        L.append(f"area(a{a.id}, {atom(a.label)}, {atom(a.concept)}).")
    for c in m.cells:
        if c.area:
            L.append(f"cell_area(c{c.id}, a{c.area}).")
    for d in m.doors:
        L.append(f"door({atom(d.label)}, {atom(d.concept)}, {num(d.x)}, {num(d.y)}, {num(d.theta)}, {num(d.width)}).")
    for o in m.objects:
        colour = atom(o.colour) if o.colour is not None else "none"
        L.append(f"object({atom(o.label)}, {atom(o.concept)}, {num(o.x)}, {num(o.y)}, {num(o.theta)}, "
                 f"{num(o.width)}, {num(o.height)}, {num(o.depth)}, {colour}).")
        for c in o.cells:
            L.append(f"object_cell({atom(o.label)}, c{c}).")
        if o.centre_cell >= 0:
            L.append(f"object_ref_cell({atom(o.label)}, c{o.centre_cell}).")
    for n in m.graph.nodes:
        cell = f"c{n.cell}" if n.cell >= 0 else "none"
        L.append(f"node(n{n.id}, {atom(n.kind)}, {num(n.x)}, {num(n.y)}, {cell}).")
        for a in n.areas:
            L.append(f"node_area(n{n.id}, a{a}).")
    for e in m.graph.edges:
        L.append(f"edge(n{e.a}, n{e.b}, {atom(e.behaviour)}, {num(e.length)}).")
    return "\n".join(L) + "\n"
