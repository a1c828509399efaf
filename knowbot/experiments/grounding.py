"""The grounding experiments: Fig. 3.18 (grounded commands against the objects known, with and
without the qualitative spatial reasoner) and HuRIC (gold lexical groundings of frame elements)."""
from __future__ import annotations

from collections import Counter
from pathlib import Path

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress

# HuRIC's maps are in grid units where related entities ("the phone on the couch") lie one step
# apart diagonally (sqrt 2): the thresholds are scaled to that grid.
def _huric_params():
    from knowbot.kb import SpatialParams

    return SpatialParams(t_near=3.0, t_next=1.5, t_direction=3.0)


@register("huric-grounding", "HuRIC: grounding the frame elements against the gold lexical groundings")
def huric_grounding(data: Path, out: Path | None) -> ExperimentResult:
    from knowbot.kb import KnowledgeBase
    from knowbot.kb.huric import read_huric

    d = data / "nlu" / "huric-dev" / "en"
    files = sorted(d.glob("*/*.hrc"))
    if not files:
        raise KnowbotError(f"no HuRIC examples (*.hrc) under {d}")
    outcomes: dict[bool, Counter] = {True: Counter(), False: Counter()}
    per_frame: dict[str, Counter] = {}
    failures: list[dict] = []
    prog = Progress("huric-grounding", total=len(files), delay=0.5)
    with KnowledgeBase(params=_huric_params()) as kb:
        for f in files:
            ex = read_huric(f)
            kb.clear_instances()
            # every angle is 0 in these maps: no entity has a known front
            fronts = any(e.angle != 0.0 for e in ex.entities)
            for e in ex.entities:
                words = list(e.words)
                base = e.atom.rsplit("_", 1)[0].replace("_", " ")
                if base and not kb.lookup(base) and base not in words:
                    words.append(base)  # the atom names the entity ("john_1484052373446")
                kb.add_instance(e.atom, e.type, x=e.x, y=e.y, theta=e.angle if fronts else None, words=words)
            for fe in ex.frames:
                gold_atoms = {ex.groundings[t] for t in fe.tokens if t in ex.groundings}
                if not gold_atoms:
                    continue
                gold = ex.groundings.get(fe.head) if fe.head in ex.groundings else None
                text = ex.text(fe.tokens)
                for qsr in (True, False):
                    try:
                        g = kb.ground(text, qsr=qsr)
                        status, ents = g.status, g.entities
                        no_ref = g.relation is not None and g.reference == []
                    except KnowbotError:
                        status, ents, no_ref = "ERROR", [], False
                    ok = status == "OK" and (ents[0] == gold if gold else ents[0] in gold_atoms)
                    kind = "correct" if ok else ("wrong" if status == "OK" else
                                                 "no reference" if status == "NONE" and no_ref else status.lower())
                    outcomes[qsr][kind] += 1
                    if qsr:
                        per_frame.setdefault(fe.type, Counter())[kind] += 1
                        if not ok and len(failures) < 400:
                            failures.append({"file": f"{f.parent.name}/{f.name}", "frame": fe.frame,
                                             "element": fe.type, "text": text, "status": status,
                                             "entities": ents, "gold": gold or sorted(gold_atoms)})
            prog.step(f.name)
    rows = []
    for name, c in sorted(per_frame.items(), key=lambda kv: -sum(kv[1].values())):
        n = sum(c.values())
        rows.append({"frame element": name, "evaluated": n, "correct": c["correct"], "wrong": c["wrong"],
                     "multi": c["multi"], "none": c["none"], "no reference": c["no reference"], "error": c["error"],
                     "accuracy": c["correct"] / n})
    summary = {}
    for qsr, label in ((True, "with QSR"), (False, "without QSR")):
        c = outcomes[qsr]
        n = sum(c.values())
        summary[f"accuracy {label}"] = c["correct"] / n if n else 0.0
        summary[f"outcomes {label}"] = dict(c)
    summary["frame elements evaluated"] = sum(outcomes[True].values())
    summary["commands"] = len(files)
    res = ExperimentResult(
        "huric-grounding", "HuRIC development set: frame elements grounded to the gold entity",
        ["frame element", "evaluated", "correct", "wrong", "multi", "none", "no reference", "error", "accuracy"], rows,
        summary=summary,
        reference="no thesis figure: HuRIC (Bastianelli et al.) is a development set here; "
                  "the gold is the lexical grounding of the frame element's semantic head",
        notes=["thresholds for HuRIC's grid units: t_near 3.0, t_next 1.5, t_direction 3.0",
               "each command's own semantic map is loaded (entities, types, lexical references, x, y)",
               "OK with the gold entity is correct; OK with another is wrong; MULTI and NONE are not grounded",
               "no reference: NONE because the phrase's reference (\"the living room\") is not in that command's map",
               "error: no known name (pronouns, entities missing from the map) or a direction relative to the "
               "robot, whose pose HuRIC does not give"])
    if out:
        import json

        (out / "huric-grounding-failures.json").write_text(json.dumps(failures, indent=1))
    return res


def _office_files() -> tuple[Path, Path]:
    root = Path(__file__).resolve().parents[1]
    return root / "sim" / "worlds" / "office_world.yaml", root / "experiments" / "data" / "office_commands.yaml"


def load_commands(path: Path) -> list[dict]:
    import yaml

    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as e:
        raise KnowbotError(f"cannot read the commands ({e})", path=str(path)) from None
    cmds = doc.get("commands") if isinstance(doc, dict) else None
    if not isinstance(cmds, list):
        raise KnowbotError("a commands file is a mapping with a list 'commands'", path=str(path))
    return cmds


@register("figure-3.18", "Fig. 3.18: grounded commands against the number of objects known, with and without QSR")
def figure_3_18(data: Path, out: Path | None, *, repetitions: int = 5, seed: int = 0) -> ExperimentResult:
    import random

    from knowbot.kb import KnowledgeBase
    from knowbot.maps import MetricMap, build_semantic_map
    from knowbot.world import World

    world_path, cmd_path = _office_files()
    world = World.load(world_path)
    cmds = load_commands(cmd_path)
    unamb = [c for c in cmds if not c["ambiguous"]]
    amb = [c for c in cmds if c["ambiguous"]]
    # the tour gives the map, the rooms and the doors; the objects become known one by one
    sgm = build_semantic_map(MetricMap.load(world.map, resolution=world.resolution), world)
    objects = [o.label for o in world.objects]
    n = len(objects)
    keys = ("unamb_qsr", "unamb_qsr_correct", "unamb_noqsr", "unamb_noqsr_correct", "amb_qsr", "amb_noqsr")
    sums = {k: [0.0] * (n + 1) for k in keys}
    empty = World(path=world.path, map=world.map, resolution=world.resolution, rooms=world.rooms,
                  doors=world.doors, objects=[], people=world.people, robot_pose=world.robot_pose)
    prog = Progress("figure-3.18", total=repetitions * (n + 1), delay=0.5)
    rng = random.Random(seed)
    with KnowledgeBase() as kb:
        kb.load_semantic_map(sgm)
        kb.load_world(empty)
        base = kb._call("dump")
        placed = {o.label: o for o in sgm.objects}
        by_label = {o.label: o for o in world.objects}
        for rep in range(repetitions):
            kb._call("restore", world=base)
            order = objects[:]
            rng.shuffle(order)
            for k in range(n + 1):
                if k:
                    o, p = by_label[order[k - 1]], placed[order[k - 1]]
                    props = {"width": o.width, "depth": o.depth}
                    if o.colour:
                        props["colour"] = o.colour
                    kb._call("add_instances", specs=[{
                        "label": o.label, "concept": o.concept, "x": o.x, "y": o.y, "theta": o.theta,
                        "cells": [f"c{c}" for c in p.cells], "props": props}])
                for qsr, tag in ((True, "qsr"), (False, "noqsr")):
                    for group, cs in (("unamb", unamb), ("amb", amb)):
                        for c in cs:
                            try:
                                g = kb.ground(c["text"], qsr=qsr)
                            except KnowbotError:
                                continue
                            if g.status == "OK":
                                sums[f"{group}_{tag}"][k] += 1
                                if group == "unamb" and g.entities[0] in c["gold"]:
                                    sums[f"unamb_{tag}_correct"][k] += 1
                prog.step(f"repetition {rep + 1}, {k} objects")
    mean = {k: [v / repetitions for v in vals] for k, vals in sums.items()}
    rows = [{"objects known": k, "unambiguous (QSR)": mean["unamb_qsr"][k],
             "of them correct": mean["unamb_qsr_correct"][k], "unambiguous (no QSR)": mean["unamb_noqsr"][k],
             "correct (no QSR)": mean["unamb_noqsr_correct"][k],
             "ambiguous (QSR)": mean["amb_qsr"][k], "ambiguous (no QSR)": mean["amb_noqsr"][k]}
            for k in range(n + 1)]
    # full knowledge, with QSR: which unambiguous commands are not grounded to their gold, and what the
    # ambiguous ones give
    misses, amb_full = [], Counter()
    with KnowledgeBase.from_world(world, semantic_map=sgm) as kb:
        for c in unamb:
            g = kb.ground(c["text"])
            if not (g.status == "OK" and g.entities[0] in c["gold"]):
                misses.append({"text": c["text"], "status": g.status, "entities": g.entities, "gold": c["gold"]})
        for c in amb:
            g = kb.ground(c["text"])
            amb_full["MULTI with the gold candidates" if g.status == "MULTI" and set(c["gold"]) <= set(g.entities)
                     else g.status] += 1
    summary = {
        "objects": n, "commands": len(cmds), "unambiguous": len(unamb), "ambiguous": len(amb),
        "repetitions": repetitions,
        "full knowledge, QSR: unambiguous grounded correctly": rows[-1]["of them correct"],
        "thesis, full knowledge, QSR: unambiguous grounded": 50,
        "full knowledge, no QSR: unambiguous grounded": rows[-1]["unambiguous (no QSR)"],
        "full knowledge, no QSR: unambiguous grounded correctly": rows[-1]["correct (no QSR)"],
        "full knowledge, QSR: ambiguous grounded (to one object)": rows[-1]["ambiguous (QSR)"],
        "ambiguous at full knowledge": dict(amb_full),
        "unambiguous not grounded at full knowledge": misses,
    }
    res = ExperimentResult(
        "figure-3.18", "Fig. 3.18: mean grounded commands vs objects known (office world, 5 random orders)",
        ["objects known", "unambiguous (QSR)", "of them correct", "unambiguous (no QSR)", "correct (no QSR)",
         "ambiguous (QSR)", "ambiguous (no QSR)"], rows, summary=summary,
        reference="thesis Fig. 3.18: with full knowledge and the QSR every one of the 50 unambiguous commands "
                  "is grounded; without the QSR only objects whose category has one member are",
        notes=["grounded = the knowledge base returns one object (OK); 'correct' = that object is the gold; "
               "the plot shows the correct ones for the unambiguous commands (with few objects known, a "
               "command is often grounded to the only socket known, which is not the one meant)",
               "the map, rooms, doors and people are known from the tour; objects are added in random order",
               "commands: knowbot/experiments/data/office_commands.yaml (written for knowbot's office world; "
               "the thesis's 78 student commands are not published)"])
    if out:
        from knowbot.experiments.plot import line_chart

        ks = list(range(n + 1))
        line_chart(out / "figure-3.18.png", {
            "unambiguous correct, QSR": (ks, mean["unamb_qsr_correct"]),
            "unambiguous correct, no QSR": (ks, mean["unamb_noqsr_correct"]),
            "ambiguous, QSR": (ks, mean["amb_qsr"]), "ambiguous, no QSR": (ks, mean["amb_noqsr"])},
            title=f"Fig. 3.18: grounded commands vs objects known (mean of {repetitions} random orders)",
            xlabel="objects known", ylabel="grounded commands", hlines={"50 unambiguous (thesis)": 50})
    return res
