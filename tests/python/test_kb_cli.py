"""``knowbot ground`` and the grounding experiments."""
from __future__ import annotations

import json

import pytest

from conftest import write_world


@pytest.fixture
def world(two_rooms):
    t = two_rooms
    w = t.world(rooms=t.tags(), doors=[t.door_entry(concept="EmergencyDoor")], objects=[
        {"label": "socket1", "concept": "Socket", "pose": [t.kitchen[0] - 1.5, t.kitchen[1], 0.0], "size": [0.1, 0.05]},
        {"label": "socket2", "concept": "Socket", "pose": [t.office[0] - 1.5, t.office[1], 3.14], "size": [0.1, 0.05]}],
        robot={"pose": [t.office[0], t.office[1], 0.0]})
    return write_world(t.folder, w)


def test_ground_json(run_cli, world):
    rc, out, err = run_cli("ground", "--world", world, "go to the socket near the emergency door", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    # centroids of the cells: each room is one cell here and the door's is the office's
    assert doc["status"] == "OK" and doc["entities"] == ["socket2"]
    assert doc["relation"] == "near" and doc["reference"] == ["door1"]
    rc, out, _ = run_cli("ground", "--world", world, "the socket in the office", "--json")
    assert json.loads(out)["entities"] == ["socket2"]
    rc, out, _ = run_cli("ground", "--world", world, "any socket", "--robot", "0.5,2.6", "--json")
    doc = json.loads(out)
    assert doc["status"] == "OK" and doc["entities"] == ["socket1"] and doc["any"] is True
    rc, out, _ = run_cli("ground", "--world", world, "the fridge")
    assert rc == 0 and out.startswith("NONE") and "usually in a Kitchen" in out


def test_ground_batch(run_cli, world, tmp_path):
    b = tmp_path / "batch.txt"
    b.write_text("the socket in the kitchen\n# a comment\n\nthe socket diagonally from the door\nthe socket\n")
    rc, out, _ = run_cli("ground", "--world", world, "--batch", b, "--json")
    lines = [json.loads(line) for line in out.splitlines()]
    assert [d.get("status") for d in lines] == ["OK", None, "MULTI"]
    assert "unknown spatial relation" in lines[1]["error"] and lines[1]["line"] == 4
    assert rc == 2  # a line failed


@pytest.mark.parametrize("args, match", [
    (["the socket", "--robot", "x,y"], "--robot"),
    (["the flux capacitor"], "no known name"),
    ([], "either a description or --batch"),
    (["the socket", "--batch", "missing.txt"], "either a description or --batch"),
])
def test_ground_bad_input(run_cli, world, args, match):
    rc, out, err = run_cli("ground", "--world", world, *args)
    assert rc == 2 and match in err


def test_ground_saved_kb(run_cli, world, tmp_path):
    from knowbot.kb import KnowledgeBase

    with KnowledgeBase.from_world(world) as kb:
        kb.memorize("fridge", x=2.0, y=3.5, on_conflict="keep")
        kb.save(tmp_path / "wk")
    rc, out, err = run_cli("ground", "--kb", tmp_path / "wk", "the fridge", "--json")
    assert rc == 0, err
    assert json.loads(out)["entities"] == ["fridge1"]


def test_huric_grounding_experiment(shared_data):
    if not (shared_data / "nlu" / "huric-dev" / "en").is_dir():
        pytest.skip("../shared/data/nlu/huric-dev not found")
    from knowbot import experiments

    r = experiments.run("huric-grounding", data=shared_data)
    assert r.summary["frame elements evaluated"] >= 150
    assert r.summary["accuracy with QSR"] >= 0.85
    assert r.summary["outcomes with QSR"].get("wrong", 0) <= 3


def test_figure_3_18_full_knowledge_grounds_every_unambiguous_command(tmp_path):
    from knowbot.experiments.grounding import figure_3_18

    r = figure_3_18(tmp_path, tmp_path, repetitions=1)
    assert r.summary["unambiguous"] == 50 and r.summary["ambiguous"] == 28 and r.summary["objects"] >= 23
    assert r.summary["full knowledge, QSR: unambiguous grounded correctly"] == 50
    assert r.summary["unambiguous not grounded at full knowledge"] == []
    # without the reasoner only commands whose category has one member can be grounded
    assert r.summary["full knowledge, no QSR: unambiguous grounded correctly"] < 10
    rows = r.rows
    assert rows[0]["unambiguous (QSR)"] == 0 and len(rows) == r.summary["objects"] + 1
    assert (tmp_path / "figure-3.18.png").stat().st_size > 1000


def test_ground_builtin_office_world(run_cli):
    from knowbot.sim import world_path

    rc, out, err = run_cli("ground", "--world", world_path("office"), "go to the socket near the emergency door", "--json")
    assert rc == 0, err
    assert json.loads(out)["entities"] == ["socket13"]
