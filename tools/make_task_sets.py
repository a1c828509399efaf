"""Writes the Baxter task sets of thesis §4.2.3 (Table 4.3) to knowbot/tasks/data/:

- ``s_d.json``: 15 distinct tasks (waving, pointing at landmarks, placing blocks, semaphore messages),
  140 vertices (9.33 on average, OPT = 92 as in the thesis). Five small tasks each lie whole inside one
  larger task, as when a user reuses what was taught (a pick-and-place inside a stacking, one wave
  inside a wave with both arms, one pointing inside a pointing at two landmarks, a hand-over inside a
  hand-over and wave, the two-letter semaphore shape inside the three-letter one); the rest share small
  fragments (a wave, a conditional pointing, semaphore letters, a rest pose). No task lies inside two
  others, so no task of S_d can be completed whole (the thesis's 0 complete autocompletions);
- ``s_r.json``: S_d and a second instance of every task with other parameters (30 tasks);
- ``s_d_fragments.json`` / ``s_r_fragments.json``: the previous sets, 15 tasks of 140 vertices that share
  only small fragments (no task inside another), kept as a second measurement.

Why the first design: the thesis's Table 4.3 has 4.72 tasks of S_d partially autocompleted saving 33.44 %
of OPT_d = 92 steps, i.e. 6.5 steps each, with a library of only 21 GIGs (15 full tasks and 6 patterns):
few shared patterns, each large, which is what whole smaller tasks inside larger ones give.

Each task is a function of its parameters; the first instance uses ``A``, the second ``B``. Run from the
repository root: ``python tools/make_task_sets.py`` (the files are committed; this documents them).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Callable

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from knowbot.tasks.builder import TaskBuilder  # noqa: E402
from knowbot.tasks.catalogue import Catalogue  # noqa: E402

OUT = ROOT / "knowbot" / "tasks" / "data"


# ---- fragments ------------------------------------------------------------------------------------------
def say(b: TaskBuilder, text: str) -> None:
    b.step("display_message", {"text": text})


def arm(b: TaskBuilder, side: str, angle: float) -> None:
    b.step("set_arm_angle", {"arm": side, "angle": angle})


def wave(b: TaskBuilder, side: str, raise_to: float, times: int) -> None:
    """Raise an arm, wave it, lower it."""
    arm(b, side, raise_to)
    b.step("wave", {"arm": side, "times": times})
    arm(b, side, 0)


def move_block(b: TaskBuilder, side: str, src: str, dst: str) -> None:
    """Open, pick up, close, drop, open."""
    b.step("open_gripper", {"arm": side})
    b.step("pick_up", {"arm": side, "location": src})
    b.step("close_gripper", {"arm": side})
    b.step("drop", {"arm": side, "location": dst})
    b.step("open_gripper", {"arm": side})


def point_if_seen(b: TaskBuilder, side: str, landmark: int) -> None:
    """If the landmark is visible, point at it and lower the arm; else say so."""
    b.begin_if("detect_landmark", {"landmark": landmark})
    b.step("point", {"arm": side, "landmark": landmark})
    arm(b, side, 0)
    b.else_()
    say(b, f"I cannot see landmark {landmark}")
    b.end()


def letter(b: TaskBuilder, left: float, right: float) -> None:
    """A semaphore letter: both arms' angles."""
    arm(b, "left", left)
    arm(b, "right", right)


def rest(b: TaskBuilder) -> None:
    arm(b, "left", 0)
    arm(b, "right", 0)


# semaphore letters as (left, right) arm angles
SEMAPHORE = {"A": (0, 45), "D": (0, 180), "E": (0, 135), "H": (90, 45), "I": (45, 90), "K": (180, 45),
             "L": (135, 45), "N": (45, 135), "O": (90, 135), "S": (135, 90), "T": (180, 90), "Y": (90, 90)}


def semaphore(b: TaskBuilder, word: str) -> None:
    for ch in word:
        letter(b, *SEMAPHORE[ch])


# ---- the 15 composed tasks (s_d.json, s_r.json) -----------------------------------------------------------
# Five base tasks, and larger tasks that contain one of them whole (as a user who reuses what was taught:
# the thesis's Fig. 4.8 pick-and-drop, or GIG_14 of Fig. 4.10 proposed on a 3-step prefix).
def wave_at_person(b: TaskBuilder, p: dict) -> None:
    say(b, p["hello"])
    b.step("open_gripper", {"arm": "right"})
    wave(b, "right", p["angle"], p["times"])
    b.step("close_gripper", {"arm": "right"})


def wave_both_arms(b: TaskBuilder, p: dict) -> None:
    wave_at_person(b, p)
    wave(b, "left", p["left_angle"], p["times"])


def wave_while_seen(b: TaskBuilder, p: dict) -> None:
    arm(b, "left", 0)
    say(b, p["text"])
    b.step("open_gripper", {"arm": "right"})
    b.begin_while("detect_landmark", {"landmark": p["landmark"]})
    wave(b, "right", p["angle"], p["times"])
    b.end()
    b.step("close_gripper", {"arm": "right"})
    say(b, p["after"])


def point_at_landmark(b: TaskBuilder, p: dict) -> None:
    arm(b, "right", 0)
    say(b, p["text"])
    point_if_seen(b, "right", p["landmark"])


def point_two_landmarks(b: TaskBuilder, p: dict) -> None:
    point_at_landmark(b, p)
    point_if_seen(b, "left", p["second"])


def point_while_seen(b: TaskBuilder, p: dict) -> None:
    arm(b, "right", p["angle"])
    say(b, "Searching")
    b.begin_while("detect_landmark", {"landmark": p["landmark"]})
    b.step("point", {"arm": "left", "landmark": p["landmark"]})
    say(b, p["text"])
    arm(b, "left", 0)
    b.end()
    say(b, "It is gone")
    arm(b, "right", 0)


def greet_and_point(b: TaskBuilder, p: dict) -> None:
    say(b, p["hello"])
    wave(b, "right", p["angle"], p["times"])
    point_if_seen(b, "right", p["landmark"])


def place_block(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("open_gripper", {"arm": "right"})
    b.step("pick_up", {"arm": "right", "location": p["src"]})
    b.step("close_gripper", {"arm": "right"})
    b.step("drop", {"arm": "right", "location": p["dst"]})
    b.step("open_gripper", {"arm": "right"})
    say(b, "Done")


def place_if_free(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("open_gripper", {"arm": "left"})
    b.step("pick_up", {"arm": "left", "location": p["src"]})
    b.step("close_gripper", {"arm": "left"})
    b.begin_if("detect_landmark", {"landmark": p["landmark"]})
    b.step("drop", {"arm": "left", "location": p["dst"]})
    b.else_()
    b.step("drop", {"arm": "left", "location": p["src"]})
    b.end()
    b.step("open_gripper", {"arm": "left"})
    say(b, "Done")


def stack_blocks(b: TaskBuilder, p: dict) -> None:
    place_block(b, {"text": p["text"], "src": p["first"], "dst": p["base"]})
    place_block(b, {"text": p["then"], "src": p["second"], "dst": p["base"]})


def show_and_place(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("open_gripper", {"arm": "right"})
    b.step("pick_up", {"arm": "right", "location": p["src"]})
    b.step("close_gripper", {"arm": "right"})
    b.step("point", {"arm": "left", "landmark": p["landmark"]})
    b.step("drop", {"arm": "right", "location": p["dst"]})
    b.step("open_gripper", {"arm": "right"})
    arm(b, "left", 0)
    say(b, "Done")


def hand_over(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("open_gripper", {"arm": "right"})
    b.step("pick_up", {"arm": "right", "location": p["src"]})
    b.step("close_gripper", {"arm": "right"})
    arm(b, "right", p["angle"])
    say(b, "Take it")
    b.step("open_gripper", {"arm": "right"})
    arm(b, "right", 0)
    say(b, "Done")


def semaphore_word(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    semaphore(b, p["word"])
    rest(b)


def give_and_wave(b: TaskBuilder, p: dict) -> None:
    hand_over(b, p)
    wave(b, "right", p["angle"], p["times"])
    say(b, p["bye"])


# name -> (builder, first instance's parameters, second instance's parameters)
TASKS: dict[str, tuple[Callable[[TaskBuilder, dict], None], dict[str, Any], dict[str, Any]]] = {
    "wave_at_person": (wave_at_person, {"hello": "Hello!", "angle": 90, "times": 3},
                       {"hello": "Hi there", "angle": 120, "times": 2}),
    "wave_both_arms": (wave_both_arms, {"hello": "Goodbye!", "angle": 120, "times": 5, "left_angle": 110},
                       {"hello": "Bye bye", "angle": 100, "times": 4, "left_angle": 90}),
    "wave_while_seen": (wave_while_seen, {"text": "I wave while I see you", "landmark": 5, "angle": 90, "times": 2,
                                          "after": "Bye"},
                        {"text": "Waving at landmark 7", "landmark": 7, "angle": 135, "times": 1, "after": "Gone"}),
    "point_at_landmark": (point_at_landmark, {"text": "Let me show you", "landmark": 1},
                          {"text": "Look over there", "landmark": 6}),
    "point_two_landmarks": (point_two_landmarks, {"text": "Two landmarks", "landmark": 2, "second": 4},
                            {"text": "Pointing at both", "landmark": 3, "second": 8}),
    "point_while_seen": (point_while_seen, {"text": "I can see landmark 6", "landmark": 6, "angle": 45},
                         {"text": "There it is", "landmark": 2, "angle": 30}),
    "greet_and_point": (greet_and_point, {"hello": "Hello", "angle": 90, "times": 3, "landmark": 1},
                        {"hello": "Good morning", "angle": 110, "times": 2, "landmark": 5}),
    "place_block": (place_block, {"text": "Placing the block", "src": "A", "dst": "C"},
                    {"text": "Moving a block", "src": "E", "dst": "B"}),
    "place_if_free": (place_if_free, {"text": "Moving the block if the place is free", "src": "B", "dst": "D",
                                      "landmark": 3},
                      {"text": "Is the spot free?", "src": "F", "dst": "A", "landmark": 4}),
    "stack_blocks": (stack_blocks, {"text": "First block", "then": "Second block", "first": "A", "second": "C",
                                    "base": "B"},
                     {"text": "Stacking", "then": "One more", "first": "D", "second": "F", "base": "E"}),
    "show_and_place": (show_and_place, {"landmark": 2, "text": "Watch me", "src": "D", "dst": "F"},
                       {"landmark": 7, "text": "Look at this", "src": "A", "dst": "E"}),
    "hand_over": (hand_over, {"text": "Here you are", "src": "C", "angle": 60},
                  {"text": "This is for you", "src": "F", "angle": 75}),
    "semaphore_hi": (semaphore_word, {"text": "Semaphore: HI", "word": "HI"},
                     {"text": "Semaphore: NO", "word": "NO"}),
    "semaphore_sos": (semaphore_word, {"text": "SOS", "word": "SOS"},
                      {"text": "Semaphore: YES", "word": "YES"}),
    "give_and_wave": (give_and_wave, {"text": "A present", "src": "B", "angle": 45, "times": 2, "bye": "Enjoy"},
                      {"text": "For you", "src": "D", "angle": 80, "times": 3, "bye": "Bye"}),
}


# ---- the previous 15 tasks, sharing small fragments (s_d_fragments.json, s_r_fragments.json) ---------------------------------------------------------------------------------------
def fragments_wave_hello(b: TaskBuilder, p: dict) -> None:
    say(b, p["hello"])
    wave(b, "right", p["angle"], p["times"])
    wave(b, "left", p["angle"], p["times"])
    say(b, p["bye"])


def fragments_wave_goodbye(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    wave(b, p["arm"], p["angle"], p["times"])
    b.step("open_gripper", {"arm": p["arm"]})
    b.step("close_gripper", {"arm": p["arm"]})
    say(b, p["after"])


def fragments_wave_while_seen(b: TaskBuilder, p: dict) -> None:
    arm(b, "left", 0)
    say(b, p["text"])
    b.begin_while("detect_landmark", {"landmark": p["landmark"]})
    wave(b, "right", p["angle"], p["times"])
    b.end()
    say(b, p["after"])


def fragments_point_at_landmark(b: TaskBuilder, p: dict) -> None:
    arm(b, p["arm"], 0)
    say(b, p["text"])
    point_if_seen(b, p["arm"], p["landmark"])
    say(b, "Done")


def fragments_point_two_landmarks(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    point_if_seen(b, "left", p["first"])
    point_if_seen(b, "right", p["second"])


def fragments_place_block(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("open_gripper", {"arm": "right"})
    b.step("pick_up", {"arm": "right", "location": p["src"]})
    b.step("close_gripper", {"arm": "right"})
    arm(b, "right", p["angle"])
    b.step("drop", {"arm": "right", "location": p["dst"]})
    b.step("open_gripper", {"arm": "right"})
    arm(b, "right", 0)
    say(b, "Done")


def fragments_swap_blocks(b: TaskBuilder, p: dict) -> None:
    move_block(b, "right", p["x"], p["spare"])
    move_block(b, "left", p["y"], p["x"])
    move_block(b, "right", p["spare"], p["y"])


def fragments_stack_blocks(b: TaskBuilder, p: dict) -> None:
    move_block(b, p["arm"], p["first"], p["base"])
    move_block(b, p["arm"], p["second"], p["base"])


def fragments_semaphore_twice(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    semaphore(b, p["word"])
    semaphore(b, p["word"])
    rest(b)


def fragments_show_and_place(b: TaskBuilder, p: dict) -> None:
    say(b, p["text"])
    b.step("point", {"arm": "left", "landmark": p["landmark"]})
    move_block(b, "right", p["src"], p["dst"])
    arm(b, "left", 0)
    say(b, "Done")


# name -> (builder, first instance's parameters, second instance's parameters)
FRAGMENT_TASKS: dict[str, tuple[Callable[[TaskBuilder, dict], None], dict[str, Any], dict[str, Any]]] = {
    "wave_hello": (fragments_wave_hello, {"hello": "Hello!", "angle": 90, "times": 3, "bye": "Nice to meet you"},
                   {"hello": "Hi there", "angle": 120, "times": 2, "bye": "Welcome"}),
    "wave_goodbye": (fragments_wave_goodbye, {"text": "Goodbye!", "arm": "left", "angle": 120, "times": 5, "after": "See you soon"},
                     {"text": "Bye bye", "arm": "right", "angle": 100, "times": 4, "after": "Take care"}),
    "wave_while_seen": (fragments_wave_while_seen, {"text": "I wave while I see you", "landmark": 5, "angle": 90, "times": 2,
                                          "after": "Bye"},
                        {"text": "Waving at landmark 7", "landmark": 7, "angle": 135, "times": 1, "after": "Gone"}),
    "point_at_landmark": (fragments_point_at_landmark, {"text": "Let me show you", "arm": "right", "landmark": 1},
                          {"text": "Look over there", "arm": "left", "landmark": 6}),
    "point_two_landmarks": (fragments_point_two_landmarks, {"text": "Two landmarks", "first": 2, "second": 4},
                            {"text": "Pointing at both", "first": 3, "second": 8}),
    "point_while_seen": (point_while_seen, {"text": "I can see landmark 6", "landmark": 6, "angle": 45},
                         {"text": "There it is", "landmark": 2, "angle": 30}),
    "place_block": (fragments_place_block, {"text": "Placing the block", "src": "A", "dst": "C", "angle": 60},
                    {"text": "Moving a block", "src": "E", "dst": "B", "angle": 75}),
    "place_if_free": (place_if_free, {"text": "Moving the block if the place is free", "src": "B", "dst": "D",
                                      "landmark": 3},
                      {"text": "Is the spot free?", "src": "F", "dst": "A", "landmark": 4}),
    "swap_blocks": (fragments_swap_blocks, {"x": "A", "y": "B", "spare": "E"},
                    {"x": "C", "y": "D", "spare": "F"}),
    "stack_blocks": (fragments_stack_blocks, {"arm": "right", "first": "A", "second": "C", "base": "B"},
                     {"arm": "left", "first": "D", "second": "F", "base": "E"}),
    "semaphore_hi": (semaphore_word, {"text": "Semaphore: HI", "word": "HI"},
                     {"text": "Semaphore: NO", "word": "NO"}),
    "semaphore_sos": (semaphore_word, {"text": "SOS", "word": "SOS"},
                      {"text": "Semaphore: YES", "word": "YES"}),
    "semaphore_ok_twice": (fragments_semaphore_twice, {"text": "OK, twice", "word": "OK"},
                           {"text": "AT, twice", "word": "AT"}),
    "greet_and_point": (greet_and_point, {"hello": "Hello", "angle": 90, "times": 3, "landmark": 1},
                        {"hello": "Good morning", "angle": 110, "times": 2, "landmark": 5}),
    "show_and_place": (fragments_show_and_place, {"text": "Watch me", "landmark": 2, "src": "D", "dst": "F"},
                       {"text": "Look at this", "landmark": 7, "src": "A", "dst": "E"}),
}


def build(name: str, fn: Callable[[TaskBuilder, dict], None], params: dict) -> dict:
    b = TaskBuilder(name, robot="baxter")
    fn(b, params)
    return b.finish().to_dict()


def dump_tasks(desc: str, docs: list[dict]) -> str:
    """JSON with one line per vertex and the edges of a task on one line."""
    out = ["{", f' "description": {json.dumps(desc)},', ' "tasks": [']
    for k, d in enumerate(docs):
        out.append(f'  {{"name": {json.dumps(d["name"])}, "robot": {json.dumps(d["robot"])}, "initial": {d["initial"]},')
        out.append('   "vertices": [')
        out += [f"    {json.dumps(v)}" + ("," if i < len(d["vertices"]) - 1 else "") for i, v in enumerate(d["vertices"])]
        out.append("   ],")
        out.append(f'   "edges": {json.dumps(d["edges"])}}}' + ("," if k < len(docs) - 1 else ""))
    out += [" ]", "}", ""]
    return "\n".join(out)


def write_sets(tasks: dict, suffix: str, what: str) -> None:
    """Writes ``s_d{suffix}.json`` (the first instances) and ``s_r{suffix}.json`` (and the second ones)."""
    from knowbot.tasks.graph import InstructionGraph, validate_tasks

    cat = Catalogue.load()
    s_d = [build(n, fn, a) for n, (fn, a, _b) in tasks.items()]
    s_r = s_d + [build(f"{n}_2", fn, bb) for n, (fn, _a, bb) in tasks.items()]
    for docs in (s_d, s_r):  # validate before writing
        validate_tasks([InstructionGraph.from_dict(d) for d in docs], cat)
    for fname, docs, desc in (
            (f"s_d{suffix}.json", s_d, f"S_d{suffix}: 15 distinct Baxter tasks (thesis 4.2.3), {what}; "
                                       "written by tools/make_task_sets.py"),
            (f"s_r{suffix}.json", s_r, f"S_r{suffix}: S_d{suffix} and a second instance of each task with other "
                                       "parameters (30 tasks)")):
        (OUT / fname).write_text(dump_tasks(desc, docs))
    sizes = [len(d["vertices"]) for d in s_d]
    each = ", ".join(f"{d['name']} {len(d['vertices'])}" for d in s_d)
    print(f"S_d{suffix}: {len(s_d)} tasks, {sum(sizes)} vertices, {sum(sizes) / len(sizes):.2f} on average "
          f"({each}); S_r{suffix}: {len(s_r)} tasks")


def main() -> None:
    write_sets(TASKS, "", "larger tasks containing smaller ones whole")
    write_sets(FRAGMENT_TASKS, "_fragments", "sharing small fragments")


if __name__ == "__main__":
    main()
