"""Execution traces as JSON lines, and their replay on the plan's net.

Every line is one event: ``{"step", "plan", "depth", "event", ...}`` with event ``begin`` (the initial
marking), ``fire`` (``transition`` label, ``id``), ``start`` / ``end`` / ``interrupt`` / ``fail``
(``action``, ``place``; ``"cleanup": true`` when the executor interrupted an action whose place lost its
token without an end, or when the plan stopped), ``error`` (an action raised), ``stop`` (``status``,
``steps``, final ``marking``). ``depth`` is 0 for the plan that was run, 1 for its sub-plans, ...
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import IO, Any, Iterable

from knowbot.errors import KnowbotError
from knowbot.pnp.plan import Plan


class TraceWriter:
    """Writes events as JSON lines to a file (path) or an open text stream."""

    def __init__(self, target: str | Path | IO[str]) -> None:
        if isinstance(target, (str, Path)):
            try:
                self._f: IO[str] = open(target, "w", encoding="utf-8")
            except OSError as e:
                raise KnowbotError(f"cannot write the trace: {e.strerror or e}", path=str(target)) from None
            self._own = True
        else:
            self._f = target
            self._own = False
        self.events = 0

    def write(self, event: dict[str, Any]) -> None:
        self._f.write(json.dumps(event, separators=(",", ":")) + "\n")
        self.events += 1

    def close(self) -> None:
        if self._own:
            self._f.close()
        else:
            self._f.flush()


def read_trace(path: str | Path) -> list[dict[str, Any]]:
    """The events of a trace file. \\raises KnowbotError naming the line that is not JSON."""
    out = []
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the trace: {getattr(e, 'strerror', None) or e}", path=str(path)) from None
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            ev = json.loads(line)
        except json.JSONDecodeError as e:
            raise KnowbotError(f"not JSON: {e.msg}", path=str(path), field=f"line {n}") from None
        if not isinstance(ev, dict) or "event" not in ev:
            raise KnowbotError("not a trace event (an object with 'event')", path=str(path), field=f"line {n}")
        out.append(ev)
    return out


def replay(plan: Plan, events: Iterable[dict[str, Any]]) -> dict[str, int]:
    """Fires the trace's transitions of depth 0 on the plan's net from its initial marking, checking each
    is enabled; returns the final marking ({place key: tokens}, non-empty places).

    Raises:
        KnowbotError: a transition the plan does not have, or one that was not enabled.
    """
    from knowbot._core import petri as core

    s = plan.structure()
    game = core._TokenGame(s.net())
    game.reset(s.initial)
    for n, ev in enumerate(events, 1):
        if ev.get("event") != "fire" or ev.get("depth", 0) != 0:
            continue
        tid = ev.get("id")
        if tid not in s.transition_index:
            raise KnowbotError(f"event {n}: the plan has no transition {tid!r}")
        t = s.transition_index[tid]
        if not game.try_fire(t):
            raise KnowbotError(f"event {n} (step {ev.get('step')}): transition {tid} {s.transition_key(t)!r} "
                               f"is not enabled in the replayed marking")
    m = game.marking
    return {s.place_keys[p]: int(v) for p, v in enumerate(m) if v}
