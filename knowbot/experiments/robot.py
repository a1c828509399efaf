"""The simulated-robot experiments: Table 3.6 (commands grounded as the users meant) and Table 3.7 (the
error of the positions learned on tours by expert and non-expert users)."""
from __future__ import annotations

import math
import random
from collections import Counter
from pathlib import Path

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress

RELATIONS = {"near": "near", "next_to": "next to", "front": "in front of", "behind": "behind",
             "left": "on the left of", "right": "on the right of"}
OFFSET = {"front": 0.0, "left": -math.pi / 2, "behind": math.pi, "right": math.pi / 2}


def _holds(rel: str, t: tuple, r: tuple, *, vicinity: float, next_to: float, frame: str,
           viewer: tuple[float, float]) -> bool:
    """A user's reading of a relation between object t and reference r (x, y, theta): their own
    vicinity, and their frame of reference (intrinsic: r's front; deictic: r's side facing them)."""
    d = math.hypot(t[0] - r[0], t[1] - r[1])
    if rel == "near":
        return d < vicinity
    if rel == "next_to":
        return d < next_to
    if d > vicinity + 0.5 or d < 1e-9:
        return False
    front = r[2] if frame == "intrinsic" else math.atan2(viewer[1] - r[1], viewer[0] - r[0])
    phi = math.atan2(t[1] - r[1], t[0] - r[0]) - (front + OFFSET[rel])
    return abs(math.atan2(math.sin(phi), math.cos(phi))) <= math.pi / 4


@register("table-3.6", "Table 3.6: commands grounded as the users meant (10 simulated users x 10 commands)")
def table_3_6(data: Path, out: Path | None, *, users: int = 10, commands: int = 10, objects: int = 23,
              seed: int = 0, repeats: int = 10) -> ExperimentResult:
    """``repeats`` repetitions of the thesis's experiment (a new draw of the 23 tagged objects and of the
    10 users each); the table shows the first, the summary all of them."""
    import statistics

    prog = Progress("table-3.6", total=repeats, delay=0.5)
    shares, reasons, first, given = [], Counter(), None, 0
    for k in range(repeats):
        rows, why = _table_3_6_once(users, commands, objects, seed + k)
        n = sum(r["correct"] + r["wrong"] for r in rows)
        given += n
        shares.append(sum(r["correct"] for r in rows) / max(1, n))
        reasons.update(why)
        first = rows if first is None else first
        prog.step(f"repetition {k + 1}")
    rows = first + [{"user": "thesis", "correct": 81, "wrong": 19}]
    mean = statistics.mean(shares)
    sd = statistics.stdev(shares) if len(shares) > 1 else 0.0
    return ExperimentResult(
        "table-3.6", "Table 3.6: commands grounded as the users meant",
        ["user", "vicinity (m)", "frame", "correct", "wrong"], rows,
        summary={"grounded as meant": mean, "sd over repetitions": sd, "first repetition": shares[0],
                 "repetitions": repeats, "commands": given, "thesis": 0.81,
                 "reasons for the misses": dict(reasons.most_common())},
        reference="thesis Table 3.6: 10 users x 10 commands, about 80 % correct",
        notes=["simulated users: each picks a target among 23 tagged office objects, a relation and a reference "
               "object that, with their own vicinity (1.5-3.5 m) and frame of reference (3 of 10 deictic), singles "
               "the target out among its kind; as with the thesis's interface the reference object is chosen, "
               "so the command names it by its label (\"go to the plug behind desk3\"); the robot grounds the "
               "command with its own thresholds (near 2.5 m, next to 1 m)",
               f"the table is the first of {repeats} repetitions (seeds {seed}..{seed + repeats - 1}); "
               "'grounded as meant' is the mean over all of them"])


def _table_3_6_once(users: int, commands: int, objects: int, seed: int) -> tuple[list[dict], Counter]:
    from knowbot.kb import KnowledgeBase
    from knowbot.sim import world_path
    from knowbot.sim.users import OWN_WORDS
    from knowbot.world import World

    rng = random.Random(seed)
    world = World.load(world_path("office"))
    # 23 tagged objects, repeated categories among them (as in the thesis's office)
    pool = [o for o in world.objects if o.concept != "Chair"]
    tagged = rng.sample(pool, min(objects, len(pool)))
    rows, reasons = [], Counter()
    with KnowledgeBase() as kb:
        for o in tagged:
            kb.add_instance(o.label, o.concept, x=o.x, y=o.y, theta=o.theta)
        for u in range(users):
            vicinity = rng.uniform(1.5, 3.5)
            next_to = rng.uniform(0.7, 1.3)
            frame = "deictic" if u % 10 in (3, 7, 9) else "intrinsic"
            correct = wrong = 0
            given = 0
            attempts = 0
            while given < commands and attempts < 500:
                attempts += 1
                t = rng.choice(tagged)
                rel = rng.choice(list(RELATIONS))
                viewer = (t.x + 2.0 * math.cos(t.theta), t.y + 2.0 * math.sin(t.theta))
                same = [o for o in tagged if o.concept == t.concept]
                # the user picks a reference that, to them, singles the target out among its kind
                refs = [r for r in tagged if r is not t and _holds(rel, (t.x, t.y), (r.x, r.y, r.theta),
                        vicinity=vicinity, next_to=next_to, frame=frame, viewer=viewer)
                        and not any(_holds(rel, (s.x, s.y), (r.x, r.y, r.theta), vicinity=vicinity,
                                           next_to=next_to, frame=frame, viewer=viewer)
                                    for s in same if s is not t and s is not r)]
                if len(same) > 1 and not refs:
                    continue
                if len(same) == 1 and not refs:
                    refs = [r for r in tagged if r is not t and _holds(rel, (t.x, t.y), (r.x, r.y, r.theta),
                            vicinity=vicinity, next_to=next_to, frame=frame, viewer=viewer)]
                    if not refs:
                        continue
                r = rng.choice(refs)
                words = OWN_WORDS.get(t.concept, [t.concept.lower()])
                # as with the thesis's interface, the user chooses the reference object itself (not a
                # description of it): the command names it by its label
                text = f"go to the {rng.choice(words)} {RELATIONS[rel]} {r.label}"
                g = kb.ground(text, robot=viewer)
                given += 1
                if g.status == "OK" and g.entities == [t.label]:
                    correct += 1
                    continue
                wrong += 1
                if g.status == "MULTI":
                    reasons["ambiguous: for the robot several objects of the kind fit the relation"] += 1
                elif rel in OFFSET and frame == "deictic":
                    reasons["the user took another frame of reference (deictic)"] += 1
                elif rel in ("near", "next_to"):
                    reasons["the user's vicinity differs from the robot's thresholds"] += 1
                else:
                    reasons["other (cone borders, the robot's cells)"] += 1
            rows.append({"user": f"{u + 1}", "vicinity (m)": round(vicinity, 2), "frame": frame,
                         "correct": correct, "wrong": wrong})
    return rows, reasons


@register("table-3.7", "Table 3.7: error of the positions learned on tours (16 users, experts and non-experts)")
def table_3_7(data: Path, out: Path | None, *, users: int = 16, per_user: int = 5, seed: int = 0,
              world: str | tuple[str, ...] = ("office", "home")) -> ExperimentResult:
    """The experiment in each world (the office, as the thesis's, and the home); the summary's shares are
    over every object tagged, and per world."""
    worlds = (world,) if isinstance(world, str) else tuple(world)
    parts = [_table_3_7_world(w, users, per_user, seed) for w in worlds]
    bins = (0.1, 0.2, 0.3, 0.4, 0.5)
    errors = [e for p in parts for e in p[1]]
    summary = {f"<= {b} m": (sum(e <= b for e in errors) / len(errors) if errors else 0.0) for b in bins}
    for w, (_, errs, failed) in zip(worlds, parts):
        summary[f"{w}: <= 0.2 m"] = sum(e <= 0.2 for e in errs) / len(errs) if errs else 0.0
        summary[f"{w}: tagged / not tagged"] = f"{len(errs)} / {failed}"
    summary.update({"objects tagged": len(errors), "not tagged": sum(p[2] for p in parts),
                    "thesis <= 0.2 m": 0.42, "target <= 0.2 m": 0.90})
    return ExperimentResult(
        "table-3.7", "Table 3.7: error of the learned positions (share of objects within each bound)",
        ["world", "user", "kind", "tagged"] + [f"<= {b} m" for b in bins], [r for p in parts for r in p[0]],
        summary=summary, reference="thesis Table 3.7: 42 % of the positions within 0.2 m",
        notes=[f"worlds {', '.join(worlds)}; each user tags {per_user} objects on a tour with the real perception "
               "pipeline (rendered RGB-D, laser dot, segmentation); experts point with 2 cm of error, "
               "non-experts 8 cm",
               "an object the robot did not see the dot on after three tries counts as not tagged"])


def _table_3_7_world(world: str, users: int, per_user: int, seed: int) -> tuple[list[dict], list[float], int]:
    from knowbot.sim import world_path
    from knowbot.sim.tour import Tour
    from knowbot.sim.users import UserProfile

    rng = random.Random(seed)
    bins = (0.1, 0.2, 0.3, 0.4, 0.5)
    rows = []
    all_errors: list[float] = []
    failed = 0
    prog = Progress(f"table-3.7 {world}", total=users, delay=0.5)
    for u in range(users):
        expert = u % 2 == 0
        profile = UserProfile(f"user{u + 1}", pointing_error=0.02 if expert else 0.08, expert=expert)
        tour = Tour(world_path(world), seed=seed + u, profile=profile)
        labels = [o.label for o in tour.sim.world.objects if o.concept not in ("Socket",)]
        errors = []
        for label in rng.sample(labels, min(per_user, len(labels))):
            o = tour.sim.object(label)
            try:
                tour.walk(label)
                tour.tag(label, tour.user.words_for(o.concept), answer="yes")
            except KnowbotError:  # a user who cannot reach the object skips it
                failed += 1
                continue
            best = None
            for inst in tour.kb.instances("Object"):
                d = math.hypot(inst["x"] - o.x, inst["y"] - o.y)
                if tour.kb.is_a(inst["concept"], "Person"):
                    continue
                best = d if best is None or d < best else best
            if best is None or best > 1.0:
                failed += 1
            else:
                errors.append(best)
        tour.kb.close()
        all_errors += errors
        row = {"world": world, "user": profile.name, "kind": "expert" if expert else "non-expert",
               "tagged": len(errors)}
        for b in bins:
            row[f"<= {b} m"] = sum(e <= b for e in errors) / len(errors) if errors else None
        rows.append(row)
        prog.step(profile.name)
    return rows, all_errors, failed
