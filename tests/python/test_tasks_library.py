"""GeneralizeTasks (the task library) and Autocomplete (proposals while teaching)."""
from __future__ import annotations

import json

import pytest

from knowbot.errors import KnowbotError
from knowbot.tasks import (Autocompleter, Catalogue, InstructionGraph, TaskBuilder, TaskLibrary, expand_references,
                           generalize_tasks, load_task_set, to_tree)
from knowbot.tasks.generalize import fragment
from knowbot.tasks.simulate import teach, teach_all


@pytest.fixture(scope="module")
def cat() -> Catalogue:
    return Catalogue.load()


def greet(name: str, text: str, left: float, right: float, times: int = 2) -> InstructionGraph:
    b = TaskBuilder(name, "baxter")
    b.step("display_message", {"text": text})
    b.step("set_arm_angle", {"arm": "left", "angle": left})
    b.step("set_arm_angle", {"arm": "right", "angle": right})
    b.step("wave", {"arm": "right", "times": times})
    return b.finish()


def checked(name: str, landmark: int, then: str, other: str) -> InstructionGraph:
    b = TaskBuilder(name, "baxter")
    b.step("close_gripper", {"arm": "left"})
    b.begin_if("detect_landmark", {"landmark": landmark})
    b.step("drop", {"arm": "left", "location": then})
    b.else_()
    b.step("drop", {"arm": "left", "location": other})
    b.end()
    b.step("open_gripper", {"arm": "left"})
    return b.finish()


def by_pattern(lib: TaskLibrary) -> dict[str, object]:
    return {g.pattern: g for g in lib.gigs_}


# ---- GeneralizeTasks --------------------------------------------------------------------------------------
def test_parameters_grounded_when_one_value_dominates(cat) -> None:
    lib = TaskLibrary(cat, support=2, min_length=2).fit(
        [greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90), greet("c", "Hey", 60, 90, times=3)])
    g = by_pattern(lib)["Do:display_message Do:set_arm_angle Do:set_arm_angle Do:wave"]
    grounded = {p.key: p.value for p in g.params if p.grounded}
    assert grounded == {"2.arm": "left", "3.arm": "right", "3.angle": 90, "4.arm": "right"}
    opened = {p.key: dict(zip(p.distribution.values, p.distribution.probs)) for p in g.open_params}
    assert set(opened) == {"1.text", "2.angle", "4.times"}
    assert opened["4.times"] == pytest.approx({2: 2 / 3, 3: 1 / 3})
    assert g.support == 3 and g.occurrences == 3
    # a stricter threshold leaves the right arm's angle open too (3 of 3 is still >= 1.0)
    strict = TaskLibrary(cat, ground_threshold=1.0).fit(
        [greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90), greet("c", "Hey", 60, 80)])
    g2 = by_pattern(strict)["Do:display_message Do:set_arm_angle Do:set_arm_angle Do:wave"]
    assert "3.angle" in {p.key for p in g2.open_params}


def test_one_task_grounds_nothing_and_full_tasks_are_kept(cat) -> None:
    lib = TaskLibrary(cat).fit([greet("a", "Hello", 30, 90)])
    (g,) = lib.gigs_
    assert g.full and g.size == 4 and len(g.open_params) == len(g.params)  # min_observations = 2
    # full tasks stay even when shorter than L and with support 1
    short = TaskBuilder("short", "baxter")
    short.step("wave", {"arm": "left", "times": 1})
    lib2 = TaskLibrary(cat, min_length=3).fit([short.finish(), greet("a", "Hello", 30, 90)])
    assert {g.size for g in lib2.gigs_} == {1, 4}


def test_minimum_length_and_support_filter_patterns(cat) -> None:
    tasks = [greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90)]
    sizes = sorted(g.size for g in TaskLibrary(cat, min_length=2, closed=False).fit(tasks).gigs_ if not g.full)
    assert sizes == [2, 2, 2, 3, 3]  # every connected fragment of 2 or 3 of the 4 steps
    assert sorted(g.size for g in TaskLibrary(cat, min_length=3, closed=False).fit(tasks).gigs_ if not g.full) == [3, 3]
    assert all(g.full for g in TaskLibrary(cat, support=3, closed=False).fit(tasks).gigs_)
    # closed: in the same two tasks as the whole task, every fragment is inside it
    assert all(g.full for g in TaskLibrary(cat).fit(tasks).gigs_)


def test_fragments_with_incomplete_conditionals_are_not_generalised(cat) -> None:
    a, b = checked("a", 3, "D", "B"), checked("b", 4, "E", "A")
    lib = TaskLibrary(cat, closed=False).fit([a, b])
    pats = set(by_pattern(lib))
    # the conditional with one branch is not executable; with both it is (up to the join or beyond)
    assert "Conditional:detect_landmark Do:drop" not in pats
    assert "Conditional:detect_landmark Do:drop -1 Do:drop" in pats
    assert "Do:close_gripper Conditional:detect_landmark" not in pats
    frag = fragment(a, [2, 3])  # the Conditional and its true branch only: two ways out
    assert not frag.executable
    assert fragment(a, [2, 3, 4]).executable


def test_incremental_updates_equal_batch_generalisation(cat) -> None:
    tasks = load_task_set("s_r", cat)
    batch = TaskLibrary(cat).fit(tasks)
    inc = TaskLibrary(cat)
    for t in tasks:
        inc.add(t)
    key = lambda lib: {g.pattern: (g.size, g.support, g.occurrences, g.full,  # noqa: E731
                                   tuple((p.key, p.grounded, p.value) for p in g.params)) for g in lib.gigs_}
    assert key(batch) == key(inc)
    assert len(generalize_tasks(tasks[:15], cat)) == len(TaskLibrary(cat).fit(tasks[:15]))


def test_library_save_and_load_keep_names(cat, tmp_path) -> None:
    tasks = load_task_set("s_d", cat)[:6]
    lib = TaskLibrary(cat)
    for t in reversed(tasks):  # another order: other names than a fresh fit would give
        lib.add(t)
    p = lib.save(tmp_path / "lib.json")
    again = TaskLibrary.load(p, cat)
    assert {g.pattern: g.name for g in again.gigs_} == {g.pattern: g.name for g in lib.gigs_}
    assert [t.name for t in again.tasks_] == [t.name for t in lib.tasks_]
    new = again.add(tasks[0].__class__("extra", tasks[0].vertices, tasks[0].edges, tasks[0].initial))
    assert all(n not in {g.name for g in lib.gigs_} or again.gig(n).pattern == lib.gig(n).pattern for n in new)
    doc = json.loads(p.read_text())
    doc["settings"]["bogus"] = 1
    p.write_text(json.dumps(doc))
    with pytest.raises(KnowbotError, match="unknown settings"):
        TaskLibrary.load(p, cat)
    with pytest.raises(KnowbotError, match="already has a task"):
        lib.add(tasks[0])


def test_closed_filter_drops_fragments_inside_a_larger_gig_of_the_same_tasks(cat) -> None:
    c = TaskBuilder("c", "baxter")
    c.step("display_message", {"text": "Hey"})
    c.step("set_arm_angle", {"arm": "left", "angle": 10})
    c.step("open_gripper", {"arm": "left"})
    tasks = [greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90), c.finish()]
    every = TaskLibrary(cat, closed=False).fit(tasks)
    lib = TaskLibrary(cat).fit(tasks)
    kept = {g.pattern for g in lib.gigs_}
    # in a, b and c: kept; in a and b only: inside the whole greeting, so dropped
    assert "Do:display_message Do:set_arm_angle" in kept
    assert "Do:set_arm_angle Do:set_arm_angle" not in kept and "Do:set_arm_angle Do:wave" not in kept
    assert sum(g.full for g in lib.gigs_) == 2 and len(lib) == 3 == lib.closed_count()
    assert lib.pattern_count() == len(every) > len(lib)
    inc = TaskLibrary(cat)
    for t in tasks:
        inc.add(t)
    assert {g.pattern for g in inc.gigs_} == kept


# ---- Autocomplete -----------------------------------------------------------------------------------------
def teach_steps(ac: Autocompleter, b: TaskBuilder, steps: list) -> list:
    props = []
    for action, params in steps:
        b.step(action, params)
        props.append(ac.observe(b))
    return props


def test_proposes_once_tau_of_the_largest_candidate_matches(cat) -> None:
    lib = TaskLibrary(cat).fit([greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90)])
    ac = Autocompleter(lib, tau=0.5, random_state=0)
    b = TaskBuilder("new")
    p1, p2 = teach_steps(ac, b, [("display_message", {"text": "Yo"}), ("set_arm_angle", {"arm": "left", "angle": 50})])
    assert p1 is None  # 1 of 4: below τ, and the 4-step GIG holds back the smaller ones
    assert p2 is not None and p2.gig.size == 4 and p2.matched == 2 and p2.similarity == 0.5
    assert p2.suggestion["1.text"] == "Yo" and p2.suggestion["2.angle"] == 50  # what the user gave
    assert p2.remaining == 2


def test_grounded_values_must_agree(cat) -> None:
    lib = TaskLibrary(cat).fit([greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90)])
    ac = Autocompleter(lib, tau=0.5, random_state=0)
    b = TaskBuilder("new")
    _, p = teach_steps(ac, b, [("display_message", {"text": "Yo"}), ("set_arm_angle", {"arm": "right", "angle": 5})])
    assert p is None  # the GIG's second step sets the left arm


def test_rejected_proposals_are_not_repeated_and_ties_are_seeded(cat) -> None:
    tasks = [greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90), checked("c", 3, "D", "B"), checked("d", 4, "E", "A")]
    lib = TaskLibrary(cat, closed=False).fit(tasks)
    ac = Autocompleter(lib, tau=0.5, random_state=0)
    b = TaskBuilder("new")
    _, p = teach_steps(ac, b, [("display_message", {"text": "Yo"}), ("set_arm_angle", {"arm": "left", "angle": 5})])
    ac.reject(p)
    (p3,) = teach_steps(ac, b, [("set_arm_angle", {"arm": "right", "angle": 90})])
    assert p3 is None or p3.gig.name != p.gig.name
    picks = set()
    for seed in range(8):
        lib2 = TaskLibrary(cat, closed=False).fit([greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90)])
        runs = []
        for _ in range(2):
            ac2 = Autocompleter(lib2, tau=0.3, random_state=seed)
            b2 = TaskBuilder("x")
            (q,) = teach_steps(ac2, b2, [("set_arm_angle", {"arm": "left", "angle": 1})])
            runs.append((q.gig.name, q.vertices) if q else None)
        assert runs[0] == runs[1]  # the same seed, the same choice
        picks.add(runs[0])
    assert None not in picks


def test_a_candidate_that_just_started_does_not_hold_back_a_longer_match(cat) -> None:
    arms = TaskBuilder("arms", "baxter")
    for k in range(9):
        arms.step("set_arm_angle", {"arm": "left" if k % 2 else "right", "angle": 10 * k})
    lib = TaskLibrary(cat).fit([greet("a", "Hello", 30, 90), arms.finish()])
    picks = {}
    for hold_back in ("matched", "any"):
        ac = Autocompleter(lib, tau=0.3, random_state=0, hold_back=hold_back)
        b = TaskBuilder("new")
        picks[hold_back] = teach_steps(ac, b, [("display_message", {"text": "Yo"}),
                                               ("set_arm_angle", {"arm": "left", "angle": 50})])
    # after two steps the greeting (4 vertices) is half matched; the 9 arm movements, matched from the
    # second step only, hold it back only when every candidate competes
    assert picks["matched"][1] is not None and picks["matched"][1].gig.size == 4
    assert picks["any"][1] is None
    with pytest.raises(ValueError, match="hold_back"):
        Autocompleter(lib, hold_back="largest")


def test_a_rejected_gig_is_not_proposed_again_in_the_task(cat) -> None:
    t = TaskBuilder("t", "baxter")
    t.step("wave", {"arm": "right", "times": 2})
    t.step("set_arm_angle", {"arm": "right", "angle": 0})
    lib = TaskLibrary(cat).fit([t.finish()])
    again = {}
    for mode in ("task", "steps"):
        ac = Autocompleter(lib, tau=0.3, random_state=0, rejected=mode)
        b = TaskBuilder("new")
        (p,) = teach_steps(ac, b, [("wave", {"arm": "left", "times": 1})])
        assert p is not None and p.matched == 1
        ac.reject(p)
        _, p2 = teach_steps(ac, b, [("open_gripper", {"arm": "left"}), ("wave", {"arm": "left", "times": 3})])
        again[mode] = p2
    assert again["task"] is None and again["steps"] is not None  # from another first step


def test_accepting_replaces_the_matched_steps_by_one_reference(cat) -> None:
    lib = TaskLibrary(cat).fit([greet("a", "Hello", 30, 90), greet("b", "Hi", 45, 90, times=3)])
    ac = Autocompleter(lib, tau=0.5, random_state=0)
    b = TaskBuilder("new")
    b.step("open_gripper", {"arm": "left"})
    assert ac.observe(b) is None
    _, p = teach_steps(ac, b, [("display_message", {"text": "Yo"}), ("set_arm_angle", {"arm": "left", "angle": 50})])
    bindings = dict(p.suggestion)
    bindings["4.times"] = 4
    rid = ac.accept(p, b, bindings)
    b.step("close_gripper", {"arm": "left"})
    ig = b.finish()
    assert [v.type.value for v in ig.vertices] == ["Do", "Reference", "Do"] and ig.vertex(rid).action == p.gig.name
    full = expand_references(ig, lib.targets())
    assert [v.action for v in full.vertices] == ["open_gripper", "display_message", "set_arm_angle", "set_arm_angle",
                                                 "wave", "close_gripper"]
    assert full.vertices[4].params == {"arm": "right", "times": 4}
    with pytest.raises(KnowbotError, match="does not bind"):
        p.gig.check_bindings({}, cat)


def test_second_instances_are_completely_autocompleted(cat) -> None:
    s_r = {t.name: t for t in load_task_set("s_r", cat)}
    for name in ("place_if_free", "wave_while_seen", "point_at_landmark"):
        lib = TaskLibrary(cat)
        ac = Autocompleter(lib, tau=0.3, random_state=0)
        first = teach(s_r[name], lib, ac)
        assert first.accepted == 0 and first.steps == first.vertices  # an empty library proposes nothing
        second = teach(s_r[name + "_2"], lib, ac)
        assert second.complete and second.rejected == 0
        n = second.vertices
        assert second.steps == -(-3 * n // 10)  # taught until τ = 30 % of it matched: ceil(0.3 n) steps
        assert second.length == 1 and second.length_saved == n - 1  # the task is one Reference


def test_teaching_with_autocompletion_gives_back_the_tasks(cat) -> None:
    tasks = load_task_set("s_r", cat)
    lib = TaskLibrary(cat)
    out = teach_all(tasks[::-1], lib, Autocompleter(lib, tau=0.3, random_state=1))
    assert [o.name for o in out] == [t.name for t in tasks[::-1]]
    assert sum(o.complete for o in out) >= 8 and all(o.steps <= o.vertices + o.rejected for o in out)
    assert sum(o.accepted for o in out) > sum(o.complete for o in out)
    assert len(lib.tasks_) == 30 and to_tree(lib.tasks_[0]).text() == to_tree(tasks[-1]).text()


def test_a_task_taught_before_is_proposed_inside_a_larger_one(cat) -> None:
    s_d = {t.name: t for t in load_task_set("s_d", cat)}
    for base, larger, times in (("place_block", "stack_blocks", 2), ("wave_at_person", "wave_both_arms", 1),
                                ("point_at_landmark", "point_two_landmarks", 1), ("hand_over", "give_and_wave", 1)):
        lib = TaskLibrary(cat)
        ac = Autocompleter(lib, tau=0.3, random_state=0)
        teach(s_d[base], lib, ac)
        out = teach(s_d[larger], lib, ac)
        n = len(s_d[base])
        assert out.accepted == times and not out.complete  # the base, whole, once per copy: partial
        assert out.length_saved == times * (n - 1) - out.rejected


def test_the_small_fragment_sets_are_shipped_too(cat) -> None:
    frag = load_task_set("s_d_fragments", cat)
    assert len(frag) == 15 and sum(len(t) for t in frag) == 140
    assert len(load_task_set("s_r_fragments", cat)) == 30
