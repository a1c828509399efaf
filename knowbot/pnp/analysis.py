"""Analysis of a plan's net: reachability (coverability where unbounded), deadlocks, dead transitions,
boundedness, goal reachability.

Guards are not evaluated (every enabled transition may fire), so the results hold for every way the
conditions may turn out. A marking where nothing is enabled is a deadlock unless a goal or fail place is
marked (then the plan has ended). Karp-Miller acceleration puts omega (reported as "inf") in the places
that grow without bound, so unbounded nets give a finite graph; with ``coverability=False`` the
exploration stops at ``max_states`` instead. Limits on states and seconds always apply.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from knowbot.errors import KnowbotError
from knowbot.pnp.plan import Plan


@dataclass
class Analysis:
    """Result of :func:`analyze`; ``to_dict()`` gives the JSON of ``knowbot pnp analyze --json``."""
    plan: str
    places: int
    transitions: int
    states: int
    edges: int
    complete: bool
    stopped: str | None
    bounded: bool | None
    bounds: dict[str, int | str]
    unbounded_places: list[str]
    deadlock_count: int
    deadlocks: list[dict[str, int | str]]
    dead_transitions: list[str]
    goal_reachable: bool | None
    fail_reachable: bool | None
    goal_places: list[str]
    fail_places: list[str]
    seconds: float
    markings: list[dict[str, int | str]] = field(default_factory=list)
    graph: list[tuple[int, str, int]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        if not self.markings:
            d.pop("markings")
            d.pop("graph")
        return d

    def text(self) -> str:
        lim = "" if self.complete else f" (stopped at the {self.stopped} limit: results are partial)"
        lines = [f"plan           {self.plan}: {self.places} places, {self.transitions} transitions",
                 f"states         {self.states:,} markings, {self.edges:,} firings{lim}",
                 "bounded        " + ("yes" if self.bounded else "no" if self.bounded is False else "unknown")
                 + (f" (unbounded: {', '.join(self.unbounded_places)})" if self.unbounded_places else ""),
                 f"goal reachable {_yn(self.goal_reachable)}" + (f" ({', '.join(self.goal_places)})" if self.goal_places
                                                               else " (no goal place)"),
                 f"fail reachable {_yn(self.fail_reachable)}",
                 f"deadlocks      {self.deadlock_count}"]
        for d in self.deadlocks[:10]:
            lines.append("  " + ", ".join(f"{k}: {v}" for k, v in d.items()) if d else "  (all places empty)")
        lines.append("dead           " + (", ".join(self.dead_transitions) if self.dead_transitions else "none"))
        lines.append(f"seconds        {self.seconds:.3f}")
        return "\n".join(lines)


def _yn(v: bool | None) -> str:
    return "yes" if v else "no" if v is False else "unknown"


def analyze(plan: Plan, *, max_states: int = 100000, max_seconds: float = 10.0, coverability: bool = True,
            keep_graph: bool = False, max_deadlocks: int = 100) -> Analysis:
    """Explores the plan's markings from its initial marking.

    Args:
        plan: the plan.
        max_states: stop after this many markings (>= 1).
        max_seconds: stop after this long (> 0).
        coverability: accelerate growing places to omega (Karp-Miller) instead of enumerating them.
        keep_graph: also return every marking and edge (small nets).
        max_deadlocks: how many deadlock markings to list (all are counted).

    Returns:
        An :class:`Analysis`; ``goal_reachable`` is None when the limit was hit before a goal was found.

    Raises:
        KnowbotError: bad limits, or a bad net.
    """
    from knowbot._core import petri as core

    if max_states < 1:
        raise KnowbotError(f"max_states must be at least 1, not {max_states}")
    if not max_seconds > 0:
        raise KnowbotError(f"max_seconds must be positive, not {max_seconds}")
    s = plan.structure()
    r = core._explore(s.net(), s.initial, max_states, float(max_seconds), coverability, keep_graph, max_deadlocks,
                      [p for p, _ in s.goals], [p for p, _ in s.fails])
    keys = s.place_keys

    def tok(v: int) -> int | str:
        return "inf" if v < 0 else int(v)

    def sparse(m: list[tuple[int, int]]) -> dict[str, int | str]:
        return {keys[p]: tok(v) for p, v in m}

    bounds = {keys[p]: tok(v) for p, v in enumerate(r["bounds"])}
    unbounded = [keys[p] for p, v in enumerate(r["bounds"]) if v < 0]
    complete = bool(r["complete"])
    bounded: bool | None = False if unbounded else (True if complete else None)
    goal = True if r["goal_states"] else (False if complete else None)
    fail = True if r["fail_states"] else (False if complete else None)
    return Analysis(
        plan=plan.name, places=len(plan.places), transitions=len(plan.transitions), states=int(r["states"]),
        edges=int(r["edges"]), complete=complete, stopped=r["stopped"] or None, bounded=bounded, bounds=bounds,
        unbounded_places=unbounded, deadlock_count=int(r["deadlock_count"]),
        deadlocks=[sparse(m) for m in r["deadlocks"]],
        dead_transitions=[f"{s.transition_key(t)}@{plan.transitions[t].id}" for t in r["dead_transitions"]],
        goal_reachable=goal, fail_reachable=fail, goal_places=[keys[p] for p, _ in s.goals],
        fail_places=[keys[p] for p, _ in s.fails], seconds=float(r["seconds"]),
        markings=[{keys[p]: tok(v) for p, v in enumerate(m) if v} for m in r["markings"]],
        graph=[(int(a), s.transition_key(int(t)), int(b)) for a, t, b in r["graph"]])
