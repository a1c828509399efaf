"""``knowbot pnp``: run with conditions and traces and its exit statuses, render, analyze, convert,
replay, info; bad input is exit status 2 with one message."""
from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).parent / "data" / "pnp"


def _error(rc: int, out: str, err: str, *names: str) -> None:
    assert rc == 2, (rc, out, err)
    line = [ln for ln in err.splitlines() if ln.startswith("knowbot: error:")]
    assert len(line) == 1, err
    for n in names:
        assert n in line[0], (n, line[0])
    assert "Traceback" not in err


def test_run_exit_statuses(run_cli, tmp_path: Path):
    plan = tmp_path / "p.plan"
    plan.write_text("a; <ok ? b : (not ok) ? c>\n")
    (tmp_path / "p.er").write_text("*if* bad *during* a *do* fail_plan\n")
    rc, out, _ = run_cli("pnp", "run", plan, "--json")
    assert rc == 0 and json.loads(out)["status"] == "goal"
    conds = tmp_path / "c.json"
    conds.write_text('{"ok": true}')
    rc, out, _ = run_cli("pnp", "run", plan, "--conditions", conds)
    assert rc == 0 and "goal" in out
    rc, out, _ = run_cli("pnp", "run", HERE / "choice.pnml", "--max-steps", "1", "--json")
    assert rc == 3 and json.loads(out)["status"] == "limit"
    b = tmp_path / "f.plan"
    b.write_text("a; b\n")
    (tmp_path / "f.er").write_text("*if* true *during* b *do* fail_plan\n")
    # instant b ends before the interrupt can fire; a plan whose only way out is a fail place:
    fail = tmp_path / "fail.pnml"
    from knowbot.pnp import PlanBuilder, write_pnml
    pb = PlanBuilder("fail")
    pb.fail(pb.action("a", pb.init).output)
    write_pnml(pb.build(), fail)
    rc, out, _ = run_cli("pnp", "run", fail)
    assert rc == 1 and "fail" in out


def test_run_trace_and_replay(run_cli, tmp_path: Path):
    t = tmp_path / "t.jsonl"
    rc, out, _ = run_cli("pnp", "run", HERE / "deliver.pnml", "--trace", t, "--json")
    assert rc == 0
    events = [json.loads(line) for line in t.read_text().splitlines()]
    assert any(e["event"] == "start" and e["action"] == "find" and e["depth"] == 1 for e in events)
    assert all({"step", "plan", "event"} <= set(e) for e in events)
    rc, out, _ = run_cli("pnp", "replay", HERE / "deliver.pnml", t, "--json")
    assert rc == 0 and json.loads(out)["matches_trace"] is True


def test_analyze_render_convert_info(run_cli, tmp_path: Path):
    rc, out, _ = run_cli("pnp", "analyze", HERE / "choice.pnml", "--json")
    d = json.loads(out)
    assert rc == 0 and d["deadlocks"] == [{"stuck": 1}] and d["goal_reachable"] is True and d["states"] == 5
    rc, out, _ = run_cli("pnp", "analyze", HERE / "choice.pnml")
    assert "deadlocks      1" in out
    rc, out, _ = run_cli("pnp", "render", HERE / "choice.pnml", "-o", tmp_path / "c.dot", "--steps", "1")
    assert rc == 0 and "●" in (tmp_path / "c.dot").read_text()
    plan = tmp_path / "x.plan"
    plan.write_text("a; {b} || {c}")
    rc, out, _ = run_cli("pnp", "convert", plan, "-o", tmp_path / "x.pnml", "--json")
    assert rc == 0 and json.loads(out)["transitions"] == 8
    rc, out, _ = run_cli("pnp", "run", tmp_path / "x.pnml")
    assert rc == 0
    rc, out, _ = run_cli("pnp", "info", "fetch", "--library", HERE, "--json")
    assert rc == 0 and json.loads(out)["actions"] == ["find", "grasp"]


def test_bad_input(run_cli, tmp_path: Path):
    _error(*run_cli("pnp", "run", tmp_path / "none.pnml"), "none.pnml", "no such plan file")
    _error(*run_cli("pnp", "run", HERE / "bad_arc.pnml"), "bad_arc.pnml", "line 139")
    _error(*run_cli("pnp", "run", HERE / "ping.pnml"), "cycle of sub-plans")
    bad = tmp_path / "b.plan"
    bad.write_text("a; <(and x ? b>")
    _error(*run_cli("pnp", "run", bad), "b.plan", "line 1")
    c = tmp_path / "c.json"
    c.write_text('{"x": 1}')
    _error(*run_cli("pnp", "run", HERE / "choice.pnml", "--conditions", c), "c.json", "x", "true or false")
    c.write_text("[1]")
    _error(*run_cli("pnp", "run", HERE / "choice.pnml", "--conditions", c), "JSON object")
    g = tmp_path / "g.plan"
    g.write_text("p; <x ? q : (not x) ? r>")
    _error(*run_cli("pnp", "run", g, "--unknown", "error"), "guard atom 'x'")
    _error(*run_cli("pnp", "analyze", HERE / "choice.pnml", "--max-states", "0"), "max_states")
    _error(*run_cli("pnp", "render", HERE / "choice.pnml", "-o", tmp_path / "x.bmp"), "unknown output format")
    _error(*run_cli("pnp", "run", "nothing", "--library", HERE), "no such plan file")
