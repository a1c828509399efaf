"""Instruction Graphs: validation errors, JSON, toTree determinism, the builder, execution, rendering."""
from __future__ import annotations

import json
import random
import shutil

import pytest

from knowbot.errors import KnowbotError
from knowbot.tasks import (Catalogue, Edge, InstructionGraph, InstructionType, SimulatedRobot, TaskBuilder, Vertex,
                           check_reference_cycles, execute, load_task_set, load_tasks, render, teaching_script,
                           to_dot, to_tree, validate_tasks)

DO, COND, LOOP, NOOP, REF = (InstructionType.DO, InstructionType.CONDITIONAL, InstructionType.LOOP,
                             InstructionType.NOOP, InstructionType.REFERENCE)


@pytest.fixture(scope="module")
def cat() -> Catalogue:
    return Catalogue.load()


def place_if_free(name: str = "t", src: str = "B", dst: str = "E", landmark: int = 3) -> InstructionGraph:
    b = TaskBuilder(name, "baxter")
    b.step("open_gripper", {"arm": "left"})
    b.step("pick_up", {"arm": "left", "location": src})
    b.begin_if("detect_landmark", {"landmark": landmark})
    b.step("drop", {"arm": "left", "location": dst})
    b.else_()
    b.step("drop", {"arm": "left", "location": src})
    b.end()
    b.step("display_message", {"text": "Done"})
    return b.finish()


def doc_of(ig: InstructionGraph) -> dict:
    return json.loads(json.dumps(ig.to_dict()))


def check_error(doc: dict, match: str, cat: Catalogue, tmp_path) -> KnowbotError:
    p = tmp_path / "task.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(KnowbotError, match=match) as e:
        InstructionGraph.load(p, cat)
    assert e.value.path == str(p)
    return e.value


# ---- validation -------------------------------------------------------------------------------------------
def test_valid_graph_round_trips(cat, tmp_path) -> None:
    ig = place_if_free()
    ig.validate(cat)
    p = ig.save(tmp_path / "t.json")
    again = InstructionGraph.load(p, cat)
    assert again.canonical() == ig.canonical()


def test_dangling_edge(cat, tmp_path) -> None:
    d = doc_of(place_if_free())
    d["edges"].append([3, 99])
    e = check_error(d, "dangling edge: there is no vertex 99", cat, tmp_path)
    assert "edges[" in e.field


def test_conditional_needs_two_successors(cat, tmp_path) -> None:
    d = doc_of(place_if_free())
    d["edges"] = [e for e in d["edges"] if not (len(e) == 3 and e[2] == "false")]
    e = check_error(d, "Conditional needs two successors", cat, tmp_path)
    assert e.field == "vertex 3"


def test_loop_needs_an_exit_and_a_returning_body(cat, tmp_path) -> None:
    b = TaskBuilder("loop", "baxter")
    b.begin_while("detect_landmark", {"landmark": 2})
    b.step("wave", {"arm": "right", "times": 2})
    b.end()
    b.step("display_message", {"text": "Bye"})
    d = doc_of(b.finish())
    no_exit = json.loads(json.dumps(d))
    no_exit["edges"] = [e for e in no_exit["edges"] if not (len(e) == 3 and e[2] == "exit")]
    check_error(no_exit, "Loop needs an exit", cat, tmp_path)
    no_return = json.loads(json.dumps(d))
    no_return["edges"] = [e for e in no_return["edges"] if e != [3, 1]]
    check_error(no_return, "never returns", cat, tmp_path)


def test_other_structural_errors(cat, tmp_path) -> None:
    d = doc_of(place_if_free())
    two = json.loads(json.dumps(d))
    two["edges"].append([1, 4])
    check_error(two, "two 'next' edges", cat, tmp_path)
    kind = json.loads(json.dumps(d))
    kind["edges"].append([1, 4, "true"])
    check_error(kind, "a Do has no 'true' edge", cat, tmp_path)
    unreachable = json.loads(json.dumps(d))
    unreachable["vertices"].append({"id": 50, "type": "NoOp"})
    check_error(unreachable, "cannot be reached", cat, tmp_path)
    dup = json.loads(json.dumps(d))
    dup["vertices"].append(dict(dup["vertices"][0]))
    check_error(dup, "used twice", cat, tmp_path)
    check_error({"vertices": []}, "non-empty list", cat, tmp_path)
    check_error({"vertices": [{"id": 1, "type": "Jump"}]}, "unknown instruction type", cat, tmp_path)
    check_error({"vertices": [{"id": "a", "type": "Do"}]}, "integer", cat, tmp_path)
    check_error({"vertices": [{"id": 1, "type": "Do", "action": "wave", "params": {"arm": "left", "times": 1}}],
                 "bogus": 1}, "unknown keys", cat, tmp_path)


def test_parameters_outside_their_type(cat, tmp_path) -> None:
    for params, match in [({"arm": "middle", "angle": 10}, "not a Arm"),
                          ({"arm": "left", "angle": 400}, "outside Angle's range"),
                          ({"arm": "left", "angle": "ten"}, "not a Angle"),
                          ({"arm": "left"}, "needs angle"),
                          ({"arm": "left", "angle": 10, "speed": 3}, "no parameter 'speed'")]:
        d = {"vertices": [{"id": 1, "type": "Do", "action": "set_arm_angle", "params": params}]}
        e = check_error(d, match, cat, tmp_path)
        assert e.field.startswith("vertices[0]")
    check_error({"vertices": [{"id": 1, "type": "Do", "action": "fly", "params": {}}]}, "no primitive 'fly'",
                cat, tmp_path)
    check_error({"vertices": [{"id": 1, "type": "Do", "action": "detect_landmark", "params": {"landmark": 1}}]},
                "sensing primitive", cat, tmp_path)
    d = {"vertices": [{"id": 1, "type": "Conditional", "action": "wave", "params": {"arm": "left", "times": 1}},
                      {"id": 2, "type": "NoOp"}], "edges": [[1, 2, "true"], [1, 2, "false"]]}
    check_error(d, "needs a sensing one", cat, tmp_path)
    d = {"vertices": [{"id": 1, "type": "Do", "action": "wave", "params": {"arm": "left", "times": 2.5}}]}
    check_error(d, "integer", cat, tmp_path)


def test_reference_cycles_and_unknown_references(cat, tmp_path) -> None:
    def ref_task(name: str, to: str) -> dict:
        return {"name": name, "vertices": [{"id": 1, "type": "Reference", "action": to},
                                           {"id": 2, "type": "Do", "action": "wave",
                                            "params": {"arm": "left", "times": 1}}], "edges": [[1, 2]]}

    p = tmp_path / "tasks.json"
    p.write_text(json.dumps({"tasks": [ref_task("a", "b"), ref_task("b", "c"), ref_task("c", "a")]}))
    with pytest.raises(KnowbotError, match="References form a cycle: a -> b -> c -> a"):
        load_tasks(p, cat)
    p.write_text(json.dumps({"tasks": [ref_task("a", "a")]}))
    with pytest.raises(KnowbotError, match="cycle: a -> a"):
        load_tasks(p, cat)
    p.write_text(json.dumps({"tasks": [ref_task("a", "nowhere")]}))
    with pytest.raises(KnowbotError, match="unknown task 'nowhere'"):
        load_tasks(p, cat)
    p.write_text(json.dumps({"tasks": [ref_task("a", "b"), doc_of(place_if_free("b"))]}))
    a, b = load_tasks(p, cat)
    assert a.references() == {"b"}
    bound = ref_task("a", "b")
    bound["vertices"][0]["params"] = {"1.arm": "left"}
    p.write_text(json.dumps({"tasks": [bound, doc_of(place_if_free("b"))]}))
    with pytest.raises(KnowbotError, match="no open parameters"):
        load_tasks(p, cat)
    check_reference_cycles({})  # nothing to check


# ---- toTree -----------------------------------------------------------------------------------------------
def shuffled(ig: InstructionGraph, rng: random.Random) -> InstructionGraph:
    """The same task with other vertex ids and the vertices and edges listed in another order."""
    ids = [v.id for v in ig.vertices]
    new = dict(zip(ids, rng.sample(range(100, 200), len(ids))))
    verts = [Vertex(new[v.id], v.type, v.action, dict(v.params)) for v in ig.vertices]
    edges = [Edge(new[e.src], new[e.dst], e.kind) for e in ig.edges]
    rng.shuffle(verts)
    rng.shuffle(edges)
    return InstructionGraph(ig.name, verts, edges, new[ig.initial], ig.robot)


def test_to_tree_is_deterministic_and_ignores_parameters(cat) -> None:
    rng = random.Random(0)
    for task in load_task_set("s_d", cat):
        t = to_tree(task)
        for _ in range(3):
            assert to_tree(shuffled(task, rng)).labels == t.labels
            assert to_tree(shuffled(task, rng)).parents == t.parents
        assert t.parents[0] == -1 and len(t) == len(task)
    a, b = to_tree(place_if_free(src="B", dst="E")), to_tree(place_if_free(src="F", dst="A", landmark=7))
    assert a.text() == b.text()  # instances of one general task: the same tree
    assert a.labels[2] == "Conditional:detect_landmark"


def test_to_tree_orders_branches_as_taught_and_drops_back_edges(cat) -> None:
    t = to_tree(place_if_free())
    # condition, then-branch, else-branch, join, what follows (the teaching order)
    assert t.labels[2:] == ("Conditional:detect_landmark", "Do:drop", "Do:drop", "NoOp", "Do:display_message")
    assert t.kinds[3:5] == ("true", "false") and t.parents[5] == 4
    b = TaskBuilder("loop")
    b.begin_while("detect_landmark", {"landmark": 2})
    b.step("wave", {"arm": "right", "times": 2})
    b.end()
    b.step("display_message", {"text": "Bye"})
    lt = to_tree(b.finish())
    assert lt.text() == "Loop:detect_landmark Do:wave NoOp -1 -1 Do:display_message"
    assert lt.kinds == ("", "body", "next", "exit")


def test_teaching_script_rebuilds_every_shipped_task(cat) -> None:
    for task in load_task_set("s_r", cat):
        b = TaskBuilder(task.name, task.robot)
        for c in teaching_script(task):
            c.apply(b)
        assert b.finish().canonical() == task.canonical()
        assert list(to_tree(task).vertices) == sorted(v.id for v in task.vertices)  # built in preorder


def test_builder_errors() -> None:
    b = TaskBuilder()
    with pytest.raises(KnowbotError, match="'else' needs an open 'if'"):
        b.else_()
    with pytest.raises(KnowbotError, match="'end' needs"):
        b.end()
    with pytest.raises(KnowbotError, match="no steps"):
        b.finish()


def test_shipped_sets_match_the_thesis_sizes(cat) -> None:
    s_d, s_r = load_task_set("s_d", cat), load_task_set("s_r", cat)
    assert len(s_d) == 15 and len(s_r) == 30
    assert sum(len(t) for t in s_d) == 140  # 9.33 vertices on average
    names = {t.name for t in s_d}
    for t in s_r[15:]:
        twin = next(u for u in s_d if t.name == u.name + "_2")
        assert to_tree(twin).text() == to_tree(t).text() and twin.canonical() != t.canonical()
    assert names < {t.name for t in s_r}
    validate_tasks(s_r, cat)


# ---- execution and rendering ------------------------------------------------------------------------------
def test_execution_follows_conditionals_and_moves_blocks(cat) -> None:
    ig = place_if_free()
    seen = SimulatedRobot(cat, landmarks={3})
    r = execute(ig, seen)
    assert r.status == "done"
    assert seen.blocks["E"] == "green" and seen.blocks["B"] is None and seen.display == "Done"
    unseen = SimulatedRobot(cat)
    execute(ig, unseen)
    assert unseen.blocks["B"] == "green" and unseen.blocks.get("E") is None
    assert [s.action for s in r.steps][:3] == ["open_gripper", "pick_up", "detect_landmark"]
    assert r.steps[1].text == "pick up the block at B with my left arm"


def test_loops_run_while_true_and_stop_at_the_step_limit(cat) -> None:
    b = TaskBuilder("loop", "baxter")
    b.begin_while("detect_landmark", {"landmark": 2})
    b.step("wave", {"arm": "right", "times": 2})
    b.end()
    b.step("display_message", {"text": "Bye"})
    ig = b.finish()
    robot = SimulatedRobot(cat, sensing={"detect_landmark(2)": [True, True, False]})
    r = execute(ig, robot)
    assert [s.action for s in r.steps].count("wave") == 2 and r.status == "done"
    forever = execute(ig, SimulatedRobot(cat, landmarks={2}), max_steps=50)
    assert forever.status == "step_limit" and len(forever.steps) == 50


def test_references_run_the_referenced_task(cat) -> None:
    inner = place_if_free("inner")
    outer = InstructionGraph("outer", [Vertex(1, REF, "inner"), Vertex(2, DO, "display_message", {"text": "After"})],
                             [Edge(1, 2)], 1)
    r = execute(outer, SimulatedRobot(cat), targets={"inner": inner})
    assert r.steps[0].action == "inner" and r.steps[-1].params["text"] == "After"
    assert max(s.depth for s in r.steps) == 1
    with pytest.raises(KnowbotError, match="unknown task"):
        execute(outer, SimulatedRobot(cat), targets={})


def test_rendering(cat, tmp_path, monkeypatch) -> None:
    ig = place_if_free()
    dot = to_dot(ig)
    assert "diamond" in dot and '[label="true"]' in dot and "v1 -> v2" in dot
    p = render(ig, tmp_path / "t.dot")
    assert p.read_text() == dot
    with pytest.raises(KnowbotError, match="unknown output format"):
        render(ig, tmp_path / "t.jpeg")
    if shutil.which("dot"):
        png = render(ig, tmp_path / "t.png")
        assert png.read_bytes()[:4] == b"\x89PNG"
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(KnowbotError, match="Graphviz 'dot' is not installed"):
        render(ig, tmp_path / "t.svg")
