"""Graphviz rendering of plans: dot text, or SVG/PNG through the ``dot`` program, with a marking.

Places are circles (execution places blue, goal places green, fail places red, context places dashed)
showing their tokens; transitions are boxes with their labels; weights above 1 label the arcs; inhibitor
arcs end in a circle.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

from knowbot.errors import KnowbotError
from knowbot.graphviz import write_graph
from knowbot.pnp.plan import Plan


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def to_dot(plan: Plan, marking: Sequence[int] | Mapping[str, int] | None = None, *, rankdir: str = "LR") -> str:
    """The plan as Graphviz dot text.

    Args:
        plan: the plan.
        marking: tokens per place (a list in place order, or {place key or id: tokens}); default the
            initial marking.
        rankdir: dot's layout direction.
    """
    s = plan.structure()
    if marking is None:
        tokens = list(s.initial)
    elif isinstance(marking, Mapping):
        tokens = [0] * len(plan.places)
        for k, v in marking.items():
            if k in s.place_index:
                tokens[s.place_index[k]] = int(v)
            elif k in s.place_keys:
                tokens[s.place_keys.index(k)] = int(v)
            else:
                raise KnowbotError(f"the marking names no place {k!r} of plan {plan.name}")
    else:
        tokens = [int(v) for v in marking]
        if len(tokens) != len(plan.places):
            raise KnowbotError(f"the marking has {len(tokens)} counts, the plan {len(plan.places)} places")
    out = [f"digraph {_q(plan.name)} {{", f"  rankdir={rankdir};", '  node [fontname="Helvetica", fontsize=10];',
           '  edge [fontname="Helvetica", fontsize=9];']
    for i, p in enumerate(plan.places):
        m = s.places[i]
        n = tokens[i]
        dots = "" if n == 0 else ("●" * n if n <= 3 else f"{n}●")
        label = (p.label.strip() or "") + (("\n" + dots) if dots else "")
        attrs = ["shape=circle", "width=0.4", f"label={_q(label)}"]
        colour = "#1f77b4" if m.action else "#2ca02c" if m.goal is not None else "#d62728" if m.fail is not None else "black"
        attrs.append(f'color="{colour}"')
        if m.goal is not None or m.fail is not None:
            attrs[0] = "shape=doublecircle"
        if m.context:
            attrs.append("style=dashed")
        if n > 0:
            attrs.append('style="filled' + (',dashed"' if m.context else '"'))
            attrs.append('fillcolor="#fff3b0"')
        out.append(f"  {_q(p.id)} [{', '.join(attrs)}];")
    for t in plan.transitions:
        out.append(f'  {_q(t.id)} [shape=box, height=0.15, style=filled, fillcolor="#dddddd", '
                   f"label={_q(t.label.strip())}];")
    for a in plan.arcs:
        attrs = []
        if a.weight != 1:
            attrs.append(f"label={_q(str(a.weight))}")
        if a.inhibitor:
            attrs.append("arrowhead=odot")
        out.append(f"  {_q(a.source)} -> {_q(a.target)}" + (f" [{', '.join(attrs)}]" if attrs else "") + ";")
    out.append("}")
    return "\n".join(out) + "\n"


def render(plan: Plan, path: str | Path, marking: Sequence[int] | Mapping[str, int] | None = None) -> Path:
    """Writes the plan to ``path``: ``.dot`` (text), ``.svg`` or ``.png`` (through Graphviz ``dot``).

    Raises:
        KnowbotError: an unknown suffix, ``dot`` missing or failing, the file not writable.
    """
    return write_graph(to_dot(plan, marking), path)
