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
