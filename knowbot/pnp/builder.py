"""Building Petri Net Plans from PNP structures: actions, sensing actions, sequence, interrupts, fork and
join, goal and fail places, contexts and sub-plans (thesis §3.4.2).

Example: go to the kitchen, then look for a person; if seen, greet, else go home; an obstacle during the
first action interrupts it and restarts it::

    b = PlanBuilder("demo")
    go = b.action("goto_kitchen", b.init)
    look, seen, unseen = b.sensing("look", go.output, "personhere")
    b.goal(b.action("say_hello", seen).output)
    b.goal(b.action("goto_home", unseen).output)
    b.interrupt(go, "obstacle", go.input)
    plan = b.build()
"""
from __future__ import annotations

from dataclasses import dataclass

from knowbot.errors import KnowbotError
from knowbot.pnp.conditions import Condition, negate, parse_condition
from knowbot.pnp.plan import Arc, Place, Plan, Transition

X0, Y0, DX, DY = 40.0, 40.0, 70.0, 80.0


@dataclass(frozen=True)
class ActionHandle:
    """The nodes of one ordinary action: input place, start transition, execution place, end transition,
    output place (ids)."""
    name: str
    input: str
    start: str
    exec: str
    end: str
    output: str


def _cond_text(c: str | Condition) -> str:
    if isinstance(c, Condition):
        return c.text()
    parsed = parse_condition(c)
    if parsed is None:
        raise KnowbotError("empty condition")
    return parsed.text()


class PlanBuilder:
    """Makes a :class:`Plan` node by node or structure by structure. Node ids are ``p1, p2, ...`` and
    ``t1, t2, ...`` in creation order, which is also the order that resolves conflicts.

    Args:
        name: the plan's name.
        init: create the initial place ``init`` with one token (default True).
    """

    def __init__(self, name: str, *, init: bool = True) -> None:
        if not name or any(c.isspace() for c in name):
            raise KnowbotError(f"plan name {name!r} must be one word")
        self.name = name
        self._places: list[Place] = []
        self._transitions: list[Transition] = []
        self._arcs: list[Arc] = []
        self._grid: dict[str, tuple[int, int]] = {}
        self._subplans: list[str] = []
        self._ids: set[str] = set()
        self.init = self.place("init", marking=1, at=(0, 0)) if init else ""

    # ---- nodes ------------------------------------------------------------------------------------
    def _pos(self, at: tuple[int, int]) -> tuple[float, float]:
        return X0 + at[0] * DX, Y0 + at[1] * DY

    def _next_col(self, after: str | None, row: int | None = None) -> tuple[int, int]:
        c, r = self._grid.get(after, (-1, 0)) if after else (-1, 0)
        return c + 1, r if row is None else row

    def place(self, label: str = "", marking: int = 0, *, at: tuple[int, int] | None = None,
              after: str | None = None) -> str:
        """A new place; returns its id."""
        pid = f"p{len(self._places) + 1}"
        g = at if at is not None else self._next_col(after)
        self._grid[pid] = g
        self._places.append(Place(pid, label, marking, self._pos(g)))
        return pid

    def transition(self, label: str = "", *, after: str | None = None, row: int | None = None) -> str:
        """A new transition; returns its id."""
        tid = f"t{len(self._transitions) + 1}"
        g = self._next_col(after, row)
        self._grid[tid] = g
        self._transitions.append(Transition(tid, label, self._pos(g)))
        return tid

    def arc(self, source: str, target: str, weight: int = 1, *, inhibitor: bool = False) -> str:
        """A new arc (place -> transition, transition -> place, or an inhibitor place -o transition)."""
        aid = f"a{len(self._arcs) + 1}"
        self._arcs.append(Arc(aid, source, target, weight, inhibitor))
        return aid

    def label(self, node: str, label: str) -> None:
        """Relabels a place or transition."""
        for n in self._places + self._transitions:  # type: ignore[operator]
            if n.id == node:
                n.label = label
                return
        raise KnowbotError(f"no node {node!r}")

    def label_of(self, node: str) -> str:
        for n in self._places + self._transitions:  # type: ignore[operator]
            if n.id == node:
                return n.label
        raise KnowbotError(f"no node {node!r}")

    def _add_token(self, place: str, token: str) -> None:
        lab = self.label_of(place).strip()
        if token not in lab.split():
            self.label(place, f"{lab} {token}".strip())

    # ---- PNP structures -----------------------------------------------------------------------------
    def action(self, name: str, at: str, *, row: int | None = None) -> ActionHandle:
        """An ordinary action from place ``at``: ``at -> name.start -> name.exec -> name.end -> output``."""
        if not name or any(c.isspace() or c in "[]()" for c in name):
            raise KnowbotError(f"action name {name!r} must be one word without brackets")
        r = self._grid.get(at, (0, 0))[1] if row is None else row
        ts = self.transition(f"{name}.start", after=at, row=r)
        pe = self.place(f"{name}.exec", after=ts)
        te = self.transition(f"{name}.end", after=pe)
        po = self.place("", after=te)
        self.arc(at, ts)
        self.arc(ts, pe)
        self.arc(pe, te)
        self.arc(te, po)
        return ActionHandle(name, at, ts, pe, te, po)

    def sequence(self, names: list[str], at: str) -> str:
        """Ordinary actions one after the other from ``at``; returns the last output place."""
        p = at
        for n in names:
            p = self.action(n, p).output
        return p

    def sensing(self, name: str, at: str, condition: str | Condition) -> tuple[ActionHandle, str, str]:
        """A sensing action: when it finishes, the true end fires if ``condition`` holds, the false end if
        not. Returns the handle (its ``end``/``output`` are the true ones), the true and the false place."""
        c = _cond_text(condition)
        nc = negate(parse_condition(c)).text()  # type: ignore[arg-type]
        r = self._grid.get(at, (0, 0))[1]
        ts = self.transition(f"{name}.start", after=at, row=r)
        pe = self.place(f"{name}.exec", after=ts)
        tt = self.transition(f"[(and {name}.finished {c})] {name}.end", after=pe)
        pt = self.place("", after=tt)
        tf = self.transition(f"[(and {name}.finished {nc})] {name}.end", after=pe, row=r + 1)
        pf = self.place("", after=tf)
        for s, d in ((at, ts), (ts, pe), (pe, tt), (tt, pt), (pe, tf), (tf, pf)):
            self.arc(s, d)
        return ActionHandle(name, at, ts, pe, tt, pt), pt, pf

    def branch(self, at: str, conditions: list[str | Condition]) -> list[str]:
        """Guarded choice from ``at``: one transition ``[c]`` and one place per condition."""
        out = []
        r = self._grid.get(at, (0, 0))[1]
        for k, c in enumerate(conditions):
            t = self.transition(f"[{_cond_text(c)}]", after=at, row=r + k)
            p = self.place("", after=t)
            self.arc(at, t)
            self.arc(t, p)
            out.append(p)
        return out

    def connect(self, source: str, target: str, guard: str | Condition | None = None) -> str:
        """A transition from place ``source`` to place ``target`` (with an optional guard)."""
        t = self.transition(f"[{_cond_text(guard)}]" if guard is not None else "", after=source)
        self.arc(source, t)
        self.arc(t, target)
        return t

    def interrupt(self, action: ActionHandle, condition: str | Condition, to: str) -> str:
        """Interrupt: from the action's execution place to ``to`` when ``condition`` holds (loops are made
        this way). Returns the transition."""
        r = self._grid.get(action.exec, (0, 0))[1] - 1
        t = self.transition(f"{action.name}.interrupt [{_cond_text(condition)}]", after=action.exec, row=r)
        self.arc(action.exec, t)
        self.arc(t, to)
        return t

    def failure(self, action: ActionHandle, to: str) -> str:
        """A fail transition ``A.fail`` (fires when the action reports FAILED) to place ``to``."""
        r = self._grid.get(action.exec, (0, 0))[1] + 1
        t = self.transition(f"{action.name}.fail", after=action.exec, row=r)
        self.arc(action.exec, t)
        self.arc(t, to)
        return t

    def fork(self, at: str, branches: int) -> list[str]:
        """Fork: one transition from ``at`` to ``branches`` new places (one token each)."""
        if branches < 1:
            raise KnowbotError("a fork needs at least one branch")
        t = self.transition("", after=at)
        c, r = self._grid[t]
        out = []
        for k in range(branches):
            p = self.place("", at=(c + 1, r + k))
            self.arc(t, p)
            out.append(p)
        self.arc(at, t)
        return out

    def join(self, places: list[str]) -> str:
        """Join: one transition from all ``places`` to one new place."""
        if not places:
            raise KnowbotError("a join needs at least one place")
        col = max(self._grid.get(p, (0, 0))[0] for p in places)
        row = min(self._grid.get(p, (0, 0))[1] for p in places)
        t = self.transition("", row=row)
        self._grid[t] = (col + 1, row)
        self._transitions[-1].position = self._pos((col + 1, row))
        for p in places:
            self.arc(p, t)
        out = self.place("", at=(col + 2, row))
        self.arc(t, out)
        return out

    def goal(self, place: str) -> str:
        """Makes ``place`` a goal place."""
        self._add_token(place, "goal")
        return place

    def fail(self, place: str) -> str:
        """Makes ``place`` a fail place."""
        self._add_token(place, "fail")
        return place

    def context(self, name: str, *, enter: str, leave: str | None = None) -> str:
        """A context place ``ctx.NAME``: transition ``enter`` puts a token in it, transition ``leave``
        (if given) takes it away, so the context is visible to actions running in between."""
        p = self.place(f"ctx.{name}", after=enter)
        self.arc(enter, p)
        if leave is not None:
            self.arc(p, leave)
        return p

    def subplan(self, name: str, at: str) -> ActionHandle:
        """An action that must be the sub-plan ``name`` (an error at execution when the library lacks it)."""
        h = self.action(name, at)
        if name not in self._subplans:
            self._subplans.append(name)
        return h

    def build(self) -> Plan:
        """The plan (checked). \\raises KnowbotError on a bad net."""
        plan = Plan(self.name, list(self._places), list(self._transitions), list(self._arcs), title=self.name,
                    subplans=list(self._subplans))
        plan.structure()
        return plan
