"""Analysis: each operator on a small net with its known reachability graph; deadlocks, dead
transitions, boundedness and goal reachability; unbounded nets stop at the limit; rendering."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from knowbot.errors import KnowbotError
from knowbot.pnp import PlanBuilder, analyze, read_pnml, render, to_dot

HERE = Path(__file__).parent / "data" / "pnp"


def graph(plan):
    a = analyze(plan, keep_graph=True)
    return a, {frozenset(m.items()) for m in a.markings}


def M(**kw):
    return frozenset(kw.items())


def test_sequence_reachability():
    b = PlanBuilder("seq")
    b.goal(b.sequence(["a"], b.init))
    a, ms = graph(b.build())
    assert ms == {M(init=1), M(**{"a.exec": 1}), M(goal=1)}
    assert [e[1] for e in a.graph] == ["a.start", "a.end"]
    assert a.goal_reachable and a.bounded and a.deadlock_count == 0 and a.complete


def test_fork_join_reachability():
    b = PlanBuilder("fj")
    x, y = b.fork(b.init, 2)
    b.label(x, "x")
    b.label(y, "y")
    b.goal(b.join([x, y]))
    a, ms = graph(b.build())
    assert ms == {M(init=1), M(x=1, y=1), M(goal=1)}
    fj = PlanBuilder("fj2")
    x, y = fj.fork(fj.init, 2)
    ha, hb = fj.action("a", x), fj.action("b", y)
    fj.goal(fj.join([ha.output, hb.output]))
    a2, _ = graph(fj.build())
    # fork, then the 3 x 3 interleavings of two 2-transition actions, then the join
    assert a2.states == 1 + 9 + 1 and a2.edges == 1 + 12 + 1


def test_sensing_action_reachability():
    b = PlanBuilder("sense")
    h, yes, no = b.sensing("look", b.init, "seen")
    b.label(yes, "yes")
    b.label(no, "no")
    b.goal(yes)
    a, ms = graph(b.build())
    assert ms == {M(init=1), M(**{"look.exec": 1}), M(**{"yes goal": 1}), M(no=1)}
    assert a.deadlocks == [{"no": 1}]  # guards are not evaluated: the false branch ends in a dead place
    assert a.goal_reachable


def test_interrupt_loop_reachability():
    b = PlanBuilder("loop")
    h = b.action("go", b.init)
    b.interrupt(h, "obstacle", b.init)
    b.goal(h.output)
    a, ms = graph(b.build())
    assert ms == {M(init=1), M(**{"go.exec": 1}), M(goal=1)}
    assert sorted(e[1] for e in a.graph) == ["go.end", "go.interrupt [obstacle]", "go.start"]


def test_known_deadlock_and_dead_transition():
    a = analyze(read_pnml(HERE / "choice.pnml"))
    assert a.deadlocks == [{"stuck": 1}] and a.deadlock_count == 1
    assert a.dead_transitions == ["c@t5"]
    assert a.goal_reachable is True and a.bounded is True
    d = a.to_dict()
    assert {"states", "bounded", "deadlocks", "dead_transitions", "goal_reachable"} <= set(d)


def test_weighted_and_inhibitor():
    a = analyze(read_pnml(HERE / "weighted.pnml"), keep_graph=True)
    assert a.markings == [{"batch": 3}, {"batch": 1, "goal(1)": 1}]
    assert a.goal_reachable


def unbounded():
    b = PlanBuilder("grow")
    t = b.transition("produce")
    b.arc(b.init, t)
    b.arc(t, b.init)
    b.arc(t, b.place("heap"))
    return b.build()


def test_unbounded_net_is_reported():
    a = analyze(unbounded())
    assert a.bounded is False and a.unbounded_places == ["heap"] and a.bounds["heap"] == "inf"
    assert a.complete
    lim = analyze(unbounded(), coverability=False, max_states=500)
    assert not lim.complete and lim.stopped == "states" and lim.states == 500 and lim.bounded is None
    assert lim.goal_reachable is None
    with pytest.raises(KnowbotError):
        analyze(unbounded(), max_states=0)


def test_fixtures_analyse(shared_data: Path):
    d = shared_data / "plans" / "pnp-original"
    if not d.is_dir():
        pytest.skip(f"../shared/data/plans/pnp-original not found: {d}")
    for f in sorted(d.glob("*.pnml")):
        a = analyze(read_pnml(f))
        assert a.complete and a.bounded, f.name
    assert analyze(read_pnml(d / "superplan.pnml")).goal_reachable is False  # it has no goal place


def test_render_dot_with_marking(tmp_path: Path):
    p = read_pnml(HERE / "choice.pnml")
    dot = to_dot(p, {"a.exec": 1})
    assert '"p2" [shape=circle' in dot and "●" in dot and "doublecircle" in dot
    assert render(p, tmp_path / "c.dot").read_text() == to_dot(p)
    with pytest.raises(KnowbotError, match="names no place"):
        to_dot(p, {"nowhere": 1})
    with pytest.raises(KnowbotError, match="unknown output format"):
        render(p, tmp_path / "c.jpg")
    if shutil.which("dot") is None:
        with pytest.raises(KnowbotError, match="Graphviz"):
            render(p, tmp_path / "c.png")
    else:
        assert render(p, tmp_path / "c.svg").read_text().lstrip().startswith("<?xml")
        assert (render(p, tmp_path / "c.png").read_bytes()[:4]) == b"\x89PNG"


def test_render_without_dot(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    p = read_pnml(HERE / "choice.pnml")
    assert render(p, tmp_path / "c.dot").exists()
    with pytest.raises(KnowbotError, match="'dot' is not installed"):
        render(p, tmp_path / "c.svg")
