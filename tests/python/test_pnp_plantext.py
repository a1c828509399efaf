"""Plan text and execution rules: what they compile to, and their syntax errors with line and column."""
from __future__ import annotations

from pathlib import Path

import pytest

from knowbot.errors import KnowbotError
from knowbot.pnp import Executor, compile_plan, load_plan, parse_rules
from knowbot.pnp.plantext import PlanSyntaxError


def labels(plan):
    return [t.label for t in plan.transitions]


def run(plan, **kw):
    return Executor(plan, unknown="false", **kw).run(1000)


def test_sequence():
    p = compile_plan("a; b;", "seq")
    assert labels(p) == ["a.start", "a.end", "b.start", "b.end"]
    assert [pl.label for pl in p.places] == ["init", "a.exec", "", "b.exec", "goal"]
    r = run(p)
    assert (r.status, r.steps, r.fired) == ("goal", 4, 4)


def test_conditional_branches_follow_the_conditions():
    p = compile_plan("a; <c ? p : (not c) ? q>", "cond")
    assert "[c]" in labels(p) and "[(not c)]" in labels(p)
    for value, ran in ((True, "p"), (False, "q")):
        out = []
        from knowbot.pnp import Action, ActionRegistry

        class Rec(Action):
            def start(self, ctx):
                out.append(ctx.call.name)
        reg = ActionRegistry({"p": lambda c: Rec(), "q": lambda c: Rec()})
        assert Executor(p, conditions={"c": value}, registry=reg).run(100).status == "goal"
        assert out == [ran]


def test_parallel_branches_fork_and_join():
    p = compile_plan("{a; b} || {c} || {d; e; f}", "par")
    r = run(p)
    assert r.status == "goal"
    # fork, then the longest branch (3 actions, 6 steps), then the join
    assert r.steps == 1 + 6 + 1
    assert r.fired == 1 + 2 * 6 + 1


def test_labels_and_goto_make_a_loop():
    p = compile_plan("LABEL_top; a; <done ? b : (not done) ? GOTO LABEL_top>", "loop")
    from knowbot.pnp import DictConditions
    c = DictConditions({"done": False})
    ex = Executor(p, conditions=c)
    for _ in range(20):
        ex.step()
    assert ex.status is None  # still looping
    c.set("done", True)
    assert ex.run(100).status == "goal"


def test_timed_action():
    p = compile_plan("a|5; b", "timed")
    assert "wait_5.start" in labels(p) and "a.interrupt" in labels(p) and "wait_5.interrupt" in labels(p)
    assert run(p).status == "goal"


def long(**steps: int):
    """Registered actions that run for a number of steps (instant actions end before any interrupt:
    the end transition comes first)."""
    from knowbot.pnp import Action, ActionRegistry, Status

    class Slow(Action):
        def __init__(self, n: int) -> None:
            self.n = n

        def step(self):
            self.n -= 1
            return Status.FINISHED if self.n <= 0 else Status.RUNNING
    return ActionRegistry({k: (lambda c, v=v: Slow(v)) for k, v in steps.items()})


def test_execution_rules_compile_to_interrupts():
    rules = parse_rules("# comment\n*if* obstacle *during* goto *do* say_move; restart_action\n"
                        "*if* lowbattery *during* goto *do* goto_dock; fail_plan\n"
                        "*if* (not personhere) *during* say *do* skip_action\n")
    p = compile_plan("goto_printer; say_hello; goto_home", "er", rules=rules)
    ls = labels(p)
    assert ls.count("goto_printer.interrupt [obstacle]") == 1 and ls.count("goto_home.interrupt [obstacle]") == 1
    assert "say_hello.interrupt [(not personhere)]" in ls
    assert any("fail" in pl.label.split() for pl in p.places)
    assert run(p, conditions={"lowbattery": True}, registry=long(goto=3)).status == "fail"
    assert run(p, conditions={"lowbattery": True}).status == "goal"  # instant: the end fires first
    assert run(p, conditions={}).status == "goal"


def test_rule_finals():
    for final, status in (("goal", "goal"), ("fail_plan", "fail"), ("skip_action", "goal")):
        p = compile_plan("a; b", "f", rules=f"*if* x *during* a *do* {final}")
        assert run(p, conditions={"x": True}, registry=long(a=3)).status == status
    p = compile_plan("a; b", "f", rules="*if* x *during* b *do* restart_plan")
    ex = Executor(p, conditions={"x": True}, registry=long(b=3))
    assert ex.run(50).status == "limit"  # b is always interrupted, the plan restarts forever
    p = compile_plan("a; b", "f", rules="*if* action_failed *during* a *do* fail_plan")
    assert "a.fail" in labels(p)


def test_inline_rule_and_goto_in_rule():
    p = compile_plan("LABEL_s; a; !*if* x *do* r; GOTO LABEL_s!; b", "inl")
    assert "a.interrupt [x]" in labels(p)
    assert run(p).status == "goal"


def test_original_plan_files(shared_data: Path):
    d = shared_data / "plans" / "pnp-original"
    if not d.is_dir():
        pytest.skip(f"../shared/data/plans/pnp-original not found: {d}")
    for f in sorted(d.glob("*.plan")):
        p = load_plan(f)  # with NAME.er beside it when there is one
        assert run(p).status == "goal", f.name
    printer = load_plan(d / "PNPgen_test_DIAG_printer.plan")
    ls = labels(printer)
    assert "goto_printer.interrupt [(and personhere closetotarget)]" in ls
    assert "say_hello.interrupt [(not personhere)]" in ls
    t3 = load_plan(d / "PNPnaoqi_plans_test3.plan")
    assert "B.interrupt [timeout_B_3]" in labels(t3)


@pytest.mark.parametrize("text,needle", [
    ("a; b c", "'b c' is not an action"),
    ("a;\n  b c", "(line 2, column 3)"),
    ("a;\n<c ? b", "not closed by '>'"),
    ("a; <? b>", "empty condition"),
    ("a; <(and c ? b>", "expected 'CONDITION ?'"),
    ("a; <(and c) (d) ? b>", "two expressions without an operator"),
    ("{a} || {b} c", "expected ';'"),
    ("{a}", "at least two branches"),
    ("{a} || {b", "'{' is not closed"),
    ("GOTO LABEL_x", "GOTO LABEL_x: no such LABEL"),
    ("a; GOTO LABEL_x; b; LABEL_x", "after a GOTO the next item must be a LABEL"),
    ("", "the plan is empty"),
    ("{a; GOTO LABEL_x} || {b}; LABEL_x", "parallel branch cannot end with GOTO"),
    ("!*if* x *do* skip_action!", "must follow an action"),
])
def test_plan_syntax_errors(text: str, needle: str):
    with pytest.raises(KnowbotError) as e:
        compile_plan(text, "bad", path="bad.plan")
    assert needle in str(e.value)


@pytest.mark.parametrize("line,needle", [
    ("*if* x *during* a *do* jump", "must end with one of"),
    ("*if* x *do* skip_action", "not of the form"),
    ("*if* (and x *during* a *do* skip_action", "line 2"),
    ("*if* x *during* a *do* b c; skip_action", "recovery step 'b c'"),
])
def test_rule_syntax_errors(line: str, needle: str):
    with pytest.raises(PlanSyntaxError) as e:
        parse_rules("# first\n" + line, path="r.er")
    assert needle in str(e.value) and "r.er" in str(e.value)
