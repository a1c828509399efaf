"""The executor: step semantics, action lifecycles, interrupts cleaning up, hierarchy, contexts,
conditions, traces; the C++ path gives the same traces as the Python stepping."""
from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from knowbot.errors import KnowbotError
from knowbot.pnp import (Action, ActionRegistry, DictConditions, Executor, PlanBuilder, PlanLibrary, Status,
                         compile_plan, read_pnml, replay)

HERE = Path(__file__).parent / "data" / "pnp"


class Recorder(Action):
    """Runs for ``steps`` steps, then finishes (or fails); records its lifecycle calls."""

    def __init__(self, log: list, name: str, steps: int = 1, result: Status = Status.FINISHED) -> None:
        self.log, self.name, self.left, self.result = log, name, steps, result

    def start(self, ctx):
        super().start(ctx)
        self.log.append(("start", self.name, sorted(ctx.contexts())))

    def step(self):
        self.left -= 1
        return self.result if self.left <= 0 else Status.RUNNING

    def end(self):
        self.log.append(("end", self.name))

    def interrupt(self):
        self.log.append(("interrupt", self.name))

    def fail(self):
        self.log.append(("fail", self.name))


def registry(log: list, **steps: int) -> ActionRegistry:
    return ActionRegistry({n: (lambda call, n=n, k=k: Recorder(log, call.name, k)) for n, k in steps.items()})


def test_durative_actions_lifecycle():
    log: list = []
    p = compile_plan("a; b", "seq")
    r = Executor(p, registry=registry(log, a=3, b=1)).run(100)
    assert r.status == "goal"
    assert log == [("start", "a", []), ("end", "a"), ("start", "b", []), ("end", "b")]
    # a: started at step 1, stepped at 2, 3, 4 (finished), end fires at 4; b: start 5, end 6
    assert r.steps == 6


def test_interrupt_cleans_up_the_action():
    log: list = []
    b = PlanBuilder("intr")
    go = b.action("goto", b.init)
    after = b.place("")
    b.interrupt(go, "obstacle", after)
    b.goal(b.action("say", after).output)
    b.goal(go.output)
    conds = DictConditions({"obstacle": False})
    ex = Executor(b.build(), registry=registry(log, goto=1000, say=1), conditions=conds)
    for _ in range(5):
        ex.step()
    assert ex.running() == {"goto.exec": "goto"}
    conds.set("obstacle", True)
    assert ex.run(100).status == "goal"
    assert log == [("start", "goto", []), ("interrupt", "goto"), ("start", "say", []), ("end", "say")]
    assert ex.running() == {}


def test_place_emptied_without_end_interrupts_and_stop_cleans_up():
    log: list = []
    b = PlanBuilder("steal")
    h = b.action("work", b.init)
    b.connect(h.exec, b.place("elsewhere"), guard="grab")  # a plain transition takes the token
    ex = Executor(b.build(), registry=registry(log, work=1000), conditions={"grab": False})
    ex.step()
    ex.step()
    ex._shared.checker.set("grab", True)
    ex.step()
    assert log == [("start", "work", []), ("interrupt", "work")]
    log.clear()
    ex2 = Executor(compile_plan("work", "w"), registry=registry(log, work=1000))
    assert ex2.run(10).status == "limit"
    assert log == [("start", "work", []), ("interrupt", "work")]  # the run ended: nothing left running


def test_conflict_lower_index_wins_and_each_transition_fires_once_per_step():
    b = PlanBuilder("conflict")
    a = b.place("a")
    c = b.place("c")
    b.connect(b.init, a)  # t1
    b.connect(b.init, c)  # t2: same input, loses
    b.goal(a)
    ex = Executor(b.build(), fast=False)
    assert ex.step() == 1
    assert ex.marking() == {"a goal": 1}


def test_unknown_atom_error_or_false():
    p = compile_plan("a; <x ? b : (not x) ? c>", "u")
    with pytest.raises(KnowbotError, match="guard atom 'x' of transition '\\[x\\]' is answered by no condition"):
        Executor(p).run(10)
    assert Executor(p, unknown="false").run(10).status == "goal"
    with pytest.raises(KnowbotError):
        Executor(p, unknown="maybe")


def test_action_conditions_and_failures():
    log: list = []
    b = PlanBuilder("f")
    h = b.action("try", b.init)
    failed = b.fail(b.place("broken"))
    b.failure(h, failed)
    b.goal(h.output)
    reg = ActionRegistry({"try": lambda c: Recorder(log, "try", 1, Status.FAILED)})
    r = Executor(b.build(), registry=reg).run(10)
    assert r.status == "fail" and r.reached == ["broken fail"]
    assert log[-1] == ("fail", "try")


def test_action_raising_becomes_failed_not_a_crash():
    class Boom(Action):
        def step(self):
            raise ValueError("motor stalled")
    ex = Executor(compile_plan("boom", "b"), registry=ActionRegistry({"boom": lambda c: Boom()}))
    r = ex.run(10)
    assert r.status == "blocked"
    assert ex.errors and "motor stalled" in ex.errors[0]


def test_hierarchy_contexts_and_interrupt_of_a_subplan():
    log: list = []
    lib = PlanLibrary([HERE])
    ex = Executor(read_pnml(HERE / "deliver.pnml"), library=lib, registry=registry(log, find=2, grasp=2, say=1),
                  conditions={"lost": False})
    seen = set()
    while ex.status is None:
        ex.step()
        seen |= ex.contexts()
    assert ex.status == "goal"
    assert "dialogue" in seen
    # actions in the sub-plan see the parent's context
    assert ("start", "find", ["dialogue"]) in log and ("start", "grasp", ["dialogue"]) in log
    assert log[-2:] == [("start", "say_done", []), ("end", "say_done")]
    # The object is lost while fetching: the sub-plan and its running action are interrupted.
    log.clear()
    conds = DictConditions({"lost": False})
    ex = Executor(read_pnml(HERE / "deliver.pnml"), library=lib, registry=registry(log, find=100), conditions=conds)
    for _ in range(4):
        ex.step()
    assert ex.running() == {"fetch.exec": "fetch"}
    conds.set("lost", True)
    ex.step()
    assert ("interrupt", "find") in log
    conds.set("lost", False)
    ex.stop()


def test_subplan_cycle_and_missing_subplan():
    with pytest.raises(KnowbotError, match="cycle of sub-plans: ping -> pong -> ping"):
        Executor(read_pnml(HERE / "ping.pnml"), library=PlanLibrary([HERE]))
    b = PlanBuilder("needs")
    b.goal(b.subplan("nowhere", b.init).output)
    with pytest.raises(KnowbotError, match="no sub-plan 'nowhere'"):
        Executor(b.build(), library=PlanLibrary([HERE]))
    with pytest.raises(KnowbotError, match="no sub-plan 'nowhere'"):
        Executor(b.build())
    with pytest.raises(KnowbotError, match="strict"):
        Executor(compile_plan("nothing_here", "s"), strict=True)


def test_subplan_steps_and_counts():
    lib = PlanLibrary([HERE])
    for fast in (True, False):
        b = PlanBuilder("top")
        b.goal(b.action("fetch", b.init).output)
        ex = Executor(b.build(), library=lib, fast=fast)
        assert ex.fast is fast
        r = ex.run(100)
        # top: start (1); fetch: find.start 2, find.end 3, grasp.start 4, grasp.end 5 (goal), top end 5
        assert (r.status, r.steps, r.fired) == ("goal", 5, 6)


def trace_of(plan, **kw) -> list[dict]:
    buf = io.StringIO()
    Executor(plan, trace=buf, **kw).run(200)
    return [json.loads(line) for line in buf.getvalue().splitlines()]


def test_fast_and_python_stepping_give_the_same_trace():
    lib = PlanLibrary([HERE])
    plans = [compile_plan("a; {b; c} || {d}; LABEL_x; e", "p1"), read_pnml(HERE / "choice.pnml")]
    b = PlanBuilder("withsub")
    b.goal(b.sequence(["x", "fetch", "y"], b.init))
    plans.append(b.build())
    for p in plans:
        fast = trace_of(p, library=lib)
        slow = trace_of(p, library=lib, fast=False)
        assert _same(fast, slow)


def _same(a: list[dict], b: list[dict]) -> bool:
    strip = lambda evs: [{k: v for k, v in e.items() if k not in ("place",)} for e in evs]  # noqa: E731
    assert strip(a) == strip(b)
    return True


def test_trace_replays_to_the_same_marking(tmp_path: Path):
    p = compile_plan("a; <c ? b : (not c) ? d>; e", "r")
    t = tmp_path / "t.jsonl"
    r = Executor(p, conditions={"c": True}, trace=t).run(100)
    events = [json.loads(line) for line in t.read_text().splitlines()]
    assert events[0]["event"] == "begin" and events[-1]["event"] == "stop"
    assert {"fire", "start", "end"} <= {e["event"] for e in events}
    assert replay(p, events) == r.marking == events[-1]["marking"]
    events[3]["id"] = events[1]["id"]  # fire the first transition twice: not enabled any more
    with pytest.raises(KnowbotError, match="not enabled"):
        replay(p, events)


def test_run_statuses():
    choice = read_pnml(HERE / "choice.pnml")
    assert Executor(choice).run(100).status == "goal"  # a (lower index) wins the choice
    b = PlanBuilder("dead")
    b.action("a", b.init)
    assert Executor(b.build()).run(100).status == "deadlock"
    assert Executor(b.build(), fast=False).run(100).status == "deadlock"
    w = Executor(compile_plan("LABEL_l; a; GOTO LABEL_l", "loop")).run(37)
    assert (w.status, w.steps) == ("limit", 37)
