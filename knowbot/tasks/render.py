"""Instruction Graphs and GIGs as Graphviz: ``to_dot`` (text, no Graphviz needed) and ``render`` (``.dot``,
or ``.svg`` / ``.png`` through the ``dot`` program)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from knowbot.graphviz import quote as _quote
from knowbot.graphviz import write_graph
from knowbot.tasks.generalize import GIG
from knowbot.tasks.graph import InstructionGraph, InstructionType

SHAPES = {InstructionType.DO: "box", InstructionType.DO_UNTIL: "box", InstructionType.CONDITIONAL: "diamond",
          InstructionType.LOOP: "hexagon", InstructionType.NOOP: "circle", InstructionType.REFERENCE: "component"}


def to_dot(graph: InstructionGraph | GIG) -> str:
    """The graph in Graphviz's language: one node per vertex (shape by instruction type, label
    ``id: action(params)``), edges labelled with their kind; a GIG's open parameters show as ``?``."""
    gig = graph if isinstance(graph, GIG) else None
    ig = gig.graph if gig else graph
    open_ = {(p.vertex, p.name) for p in gig.open_params} if gig else set()
    lines = [f"digraph {_quote(gig.name if gig else ig.name)} {{", "  rankdir=TB;",
             '  node [fontname="Helvetica", fontsize=10];', '  edge [fontname="Helvetica", fontsize=9];']
    for v in ig.vertices:
        if v.type is InstructionType.NOOP:
            label = f"{v.id}"
        else:
            names = list(v.params)
            if gig:
                names = sorted(set(names) | {n for (vid, n) in open_ if vid == v.id})
            args = ", ".join(f"{n}={'?' if (v.id, n) in open_ else _show(v.params[n])}" for n in names)
            label = f"{v.id}: {v.action}({args})"
        style = ', style="bold"' if v.id == ig.initial else ""
        lines.append(f"  v{v.id} [shape={SHAPES[v.type]}, label={_quote(label)}{style}];")
    for e in ig.edges:
        lab = "" if e.kind == "next" else f" [label={_quote(e.kind)}]"
        lines.append(f"  v{e.src} -> v{e.dst}{lab};")
    if gig:
        for vid, kind in gig.exits:
            lines.append(f'  exit [shape=point]; v{vid} -> exit [style=dashed{"" if kind == "next" else ", label=" + _quote(kind)}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def _show(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def render(graph: InstructionGraph | GIG, path: str | Path) -> Path:
    """Writes ``path``: ``.dot`` as text; ``.svg``, ``.png`` or ``.pdf`` with Graphviz ``dot``.
    \\raises KnowbotError on another suffix, ``dot`` missing or failing, or a file that cannot be written."""
    return write_graph(to_dot(graph), path)
