"""The task commands: teach-ig with piped input, knowbot tasks ..., and the table-4.3 experiment."""
from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from knowbot.experiments import REGISTRY
from knowbot.tasks import Catalogue, TaskBuilder, TaskLibrary, load_task_set
from knowbot.tasks.teaching import TeachingDialogue, parse_step

DATA = Path(__file__).resolve().parents[2] / "knowbot" / "tasks" / "data"


def greeting_library(path: Path) -> Path:
    cat = Catalogue.load()
    lib = TaskLibrary(cat)
    for k, (a, b, n) in enumerate([(30, 90, 2), (45, 120, 3)]):
        t = TaskBuilder(f"greet{k}", "baxter")
        t.step("display_message", {"text": f"Hi {k}"})
        t.step("set_arm_angle", {"arm": "left", "angle": a})
        t.step("set_arm_angle", {"arm": "right", "angle": b})
        t.step("wave", {"arm": "right", "times": n})
        lib.add(t.finish())
    return lib.save(path)


def test_parse_step() -> None:
    cat = Catalogue.load()
    c = parse_step("set arm angle left to 80 degrees", cat)
    assert (c.op, c.action, dict(c.params)) == ("do", "set_arm_angle", {"arm": "left", "angle": 80})
    c = parse_step('display_message "Hello there"', cat)
    assert dict(c.params) == {"text": "Hello there"}
    c = parse_step("display message Hello there", cat)
    assert dict(c.params) == {"text": "Hello there"}
    c = parse_step("if detect_landmark 3", cat)
    assert (c.op, dict(c.params)) == ("if", {"landmark": 3})
    assert parse_step("end", cat).op == "end"
    assert dict(parse_step("pick_up location=C arm=right", cat).params) == {"arm": "right", "location": "C"}
    for bad, match in [("fly away", "do not know"), ("set_arm_angle left", "needs angle"),
                       ("set_arm_angle up 80", "not a Arm"), ("if wave left 2", "sensing"),
                       ("detect_landmark 3", "use it with 'if'"), ("wave left 2 3", "extra"),
                       ('display_message "oops', "quotes")]:
        with pytest.raises(Exception, match=match):
            parse_step(bad, cat)


def test_teach_ig_with_piped_input(knowbot_exe, tmp_path) -> None:
    lib = greeting_library(tmp_path / "lib.json")
    script = "\n".join(["open gripper left", "fly to the moon", 'display message "Hello"',
                        "set arm angle left to 80 degrees", "yes", "yes", "", "", "done", "hello arms"]) + "\n"
    r = subprocess.run([str(knowbot_exe), "teach-ig", "--library", str(lib), "--out", str(tmp_path / "t.json")],
                       input=script, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    out = r.stdout
    assert "R: I will open my left gripper. What should I do next?" in out
    assert "Sorry, I do not know how to" in out
    assert "I think you are teaching me something similar to: GIG_" in out
    assert "Now I will set my right arm to" in out and "(open)" in out
    assert "I have learned hello_arms" in out
    saved = json.loads(lib.read_text())
    assert [t["name"] for t in saved["tasks"]] == ["greet0", "greet1", "hello_arms"]
    learned = saved["tasks"][-1]
    assert [v["action"] for v in learned["vertices"]] == ["open_gripper", "display_message", "set_arm_angle",
                                                          "set_arm_angle", "wave"]
    taught = json.loads((tmp_path / "t.json").read_text())
    assert [v["type"] for v in taught["vertices"]] == ["Do", "Reference"]


def test_teach_ig_declined_proposal_and_structures(run_cli, monkeypatch, tmp_path) -> None:
    lib = greeting_library(tmp_path / "lib.json")
    lines = ["display message Hi", "set_arm_angle left 10", "no", "if detect_landmark 2", "point right 2",
             "else", "display message no", "end", "show", "done"]
    monkeypatch.setattr(sys, "stdin", io.StringIO("\n".join(lines) + "\n"))
    rc, out, err = run_cli("teach-ig", "--library", lib, "--name", "checked")
    assert rc == 0, err
    assert "Can I demonstrate it to you?" in out and "U: no" in out
    assert "If I look for landmark 2 successfully, what should I do?" in out and "Ok, and otherwise?" in out
    doc = json.loads(lib.read_text())
    t = doc["tasks"][-1]
    assert t["name"] == "checked" and [v["type"] for v in t["vertices"]].count("NoOp") == 1
    monkeypatch.setattr(sys, "stdin", io.StringIO("quit\n"))
    rc, out, _ = run_cli("teach-ig", "--library", lib)
    assert rc == 1 and "forget" in out


def test_dialogue_without_proposals_learns_the_steps() -> None:
    lib = TaskLibrary(Catalogue.load())
    lines = iter(["wave left 3", "done"])
    out = []
    task = TeachingDialogue(lib, read=lambda p: next(lines, None), write=out.append, name="w").run()
    assert task is not None and len(task) == 1 and lib.tasks_[0].name == "w"
    assert any("I have learned w: 1 steps" in o for o in out)


def test_tasks_commands(run_cli, tmp_path) -> None:
    s_d = DATA / "s_d.json"
    rc, out, _ = run_cli("tasks", "validate", s_d, "--json")
    assert rc == 0 and len(json.loads(out)["tasks"]) == 15
    rc, out, _ = run_cli("tasks", "tree", s_d, "--zaki", tmp_path / "f.txt")
    assert rc == 0 and out.startswith("wave_at_person: Do:display_message")
    rc, out, _ = run_cli("mine-trees", tmp_path / "f.txt", "--support", "3", "--induced")
    assert rc == 0 and " - " in out
    rc, out, _ = run_cli("tasks", "run", s_d, "--task", "place_if_free", "--landmarks", "3", "--json")
    doc = json.loads(out)
    assert rc == 0 and doc["status"] == "done" and doc["final"]["blocks"]["D"] is not None
    rc, out, _ = run_cli("tasks", "generalize", DATA / "s_r.json", "-o", tmp_path / "lib.json", "--json")
    doc = json.loads(out)
    assert rc == 0 and doc["tasks"] == 30 and 15 <= doc["gigs"] < doc["patterns"]  # closed patterns only
    rc, out, _ = run_cli("tasks", "generalize", DATA / "s_r.json", "--all-patterns", "--json")
    assert rc == 0 and json.loads(out)["gigs"] == doc["patterns"] > 30
    rc, out, _ = run_cli("tasks", "render", tmp_path / "lib.json", "--gig", "GIG_1", "-o", tmp_path / "g.dot")
    assert rc == 0 and (tmp_path / "g.dot").read_text().startswith('digraph "GIG_1"')
    rc, out, _ = run_cli("tasks", "render", s_d, "--task", "stack_blocks", "-o", tmp_path / "s.dot")
    assert rc == 0 and "pick_up" in (tmp_path / "s.dot").read_text()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"vertices": [{"id": 1, "type": "Do", "action": "wave", "params": {"arm": "up",
                                                                                              "times": 1}}]}))
    rc, _, err = run_cli("tasks", "validate", bad)
    assert rc == 2 and "not a Arm" in err and "bad.json" in err
    rc, _, err = run_cli("tasks", "run", s_d, "--task", "nope")
    assert rc == 2 and "no task 'nope'" in err


def test_table_4_3_experiment_runs_with_a_few_orderings(tmp_path) -> None:
    assert "table-4.3" in REGISTRY
    from knowbot.experiments.tasks import table_4_3

    res = table_4_3(tmp_path, tmp_path, orderings=20, oracle_orderings=5)
    rows = {row["measure"]: row for row in res.rows}
    avg_d = float(rows["Avg. steps saved (%)"]["S_d"].split(" ± ")[0])
    avg_r = float(rows["Avg. steps saved (%)"]["S_r"].split(" ± ")[0])
    assert -100 <= avg_d <= 100 and 0 < avg_r <= 100 and avg_r > avg_d  # the repeated set gains more
    assert rows["Max. steps saved (%)"]["S_r"] >= avg_r
    assert rows["Compl. autocompleted (tasks)"]["S_d"] == "0.00 ± 0.00"  # no task is taught twice in S_d
    assert 5 <= float(rows["Compl. autocompleted (tasks)"]["S_r"].split(" ± ")[0]) <= 15
    assert rows["OPT bound (steps)"]["S_d"] == 92 and rows["OPT bound (steps)"]["S_r"] == 184
    assert rows["Library size (GIGs)"]["S_r"] >= rows["Library size (GIGs)"]["S_d"] > 15
    perfect = float(rows["Avg. steps saved, perfect proposer (%)"]["S_d"].split(" ± ")[0])
    assert perfect > avg_d
    assert (tmp_path / "table-4.3_by_position.png").exists()
    assert "S_d thesis" in res.text()
    assert len(load_task_set("s_d")) == 15
