"""``knowbot blocks``, ``knowbot refer`` (§5.1: commands with words the robot may not sense, read from
stdin) and ``knowbot cdsr`` (§5.2: preference models in a saved knowledge base)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Iterable

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    b = sub.add_parser(
        "blocks", help="the blocks world of §5.1.2: text commands on stdin, the robot asks about words it cannot sense",
        description="Five blocks on a table (short wide triangular blue, short narrow cubic brown, short wide "
                    "bridge-shaped yellow, tall narrow rectangular green, tall narrow cylindric red; left to right); "
                    "the robot's primitives touch, grab, move, point and push. Each line of stdin is what the user "
                    "says: a command (\"grab the cylindric block\"), another description after the robot asks "
                    "(\"the red one\"), or yes / no after an action. The robot names the words it does not "
                    "understand, learns them (sd_grounding counts) and grounds them later by Bayes' rule.")
    b.add_argument("--known", help="the descriptors the robot senses, comma-separated (colour, shape, block_id, "
                                   "height, width, location; default all)")
    b.add_argument("--user", default="default", help="whose words are learned (default: default)")
    b.add_argument("--pipeline", choices=("descriptors", "two-step"), default="descriptors",
                   help="descriptors (thesis §5.1) or two-step (the baseline: ground directly)")
    b.add_argument("--on-multi", choices=("ask", "random"), default="ask", help="several blocks match: ask or pick one")
    b.add_argument("--unknown-words", choices=("fail", "ignore"), default="fail",
                   help="two-step: a word the robot cannot sense matches nothing (fail, default) or is left out")
    b.add_argument("--seed", type=int, default=0, help="random seed of the picks")
    b.add_argument("--save", help="save the knowledge base (with what was learned) to this folder at the end")
    b.add_argument("--json", action="store_true", help="one JSON document per line of input")
    b.set_defaults(func=_blocks)

    r = sub.add_parser(
        "refer", help="commands on stdin in a world, with sensing descriptors (colour, size, position) and learning",
        description="Algorithm 3 in the office or home world (or a world file, or a saved knowledge base): each "
                    "line of stdin is a command, another description, or yes / no. Words that are no value of the "
                    "robot's descriptors (colour, size, position) are named and learned.")
    src = r.add_mutually_exclusive_group(required=True)
    src.add_argument("--world", help="office, home or a world file")
    src.add_argument("--kb", help="a knowledge base folder (saved back at the end unless --save says elsewhere)")
    r.add_argument("--descriptors", help="the descriptors the robot senses (default colour,size,position)")
    r.add_argument("--user", default="default")
    r.add_argument("--robot", help="the robot's viewpoint X,Y,THETA for the position descriptor")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--save", help="save the knowledge base to this folder at the end")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_refer)

    c = sub.add_parser("cdsr", help="spatial preference models (CDSR, §5.2) in a saved knowledge base")
    csub = c.add_subparsers(dest="cdsr_command", metavar="SUBCOMMAND", parser_class=parser_class)

    def common(p: argparse.ArgumentParser, *, key: bool = True) -> None:
        p.add_argument("--kb", required=True, help="the knowledge base folder (KnowledgeBase.save)")
        if key:
            p.add_argument("--user", required=True)
            p.add_argument("--task", required=True)
            p.add_argument("--param", help="the task's parameter (default: the target's label)")
        p.add_argument("--json", action="store_true")

    n = csub.add_parser("new", help="a model from the relation's default (or transferred with --transfer)")
    common(n)
    n.add_argument("--world", help="create --kb from this world (office, home or a file) when it does not exist")
    n.add_argument("--target", required=True, help="the label of the task's reference (a person, an object)")
    n.add_argument("--relation", default="near", help="near, next_to, far, front, behind, left, right (default near)")
    n.add_argument("--transfer", action="store_true",
                   help="start from the best stored model (same task, same room type, most objects in common)")
    n.add_argument("--replace", action="store_true", help="start the model again if it exists")
    n.add_argument("--seed", type=int, default=0)
    n.set_defaults(func=_cdsr_new)
    s = csub.add_parser("sample", help="goal poses sampled from a model (never in an occupied cell)")
    common(s)
    s.add_argument("-n", type=int, default=1, help="how many poses (default 1)")
    s.add_argument("--seed", type=int, help="random seed")
    s.set_defaults(func=_cdsr_sample)
    f = csub.add_parser("feedback", help="the user's Boolean feedback on a pose reached")
    common(f)
    f.add_argument("--pose", type=float, nargs=2, metavar=("X", "Y"), required=True)
    g = f.add_mutually_exclusive_group(required=True)
    g.add_argument("--good", action="store_true")
    g.add_argument("--bad", action="store_true")
    f.set_defaults(func=_cdsr_feedback)
    ls = csub.add_parser("list", help="the models stored")
    common(ls, key=False)
    ls.set_defaults(func=_cdsr_list)
    rd = csub.add_parser("render", help="the model as a heat map PNG (like Figs. 5.8, 5.9)")
    common(rd)
    rd.add_argument("--out", required=True, help="the PNG file")
    rd.set_defaults(func=_cdsr_render)
    c.set_defaults(func=lambda a: (c.print_help(), 0)[1])


# ---- §5.1 ------------------------------------------------------------------------------------------------
def _lines(stream: Iterable[str]) -> Iterable[str]:
    for line in stream:
        text = line.strip()
        if text and not text.startswith("#"):
            yield text


def _dialogue_loop(say: Any, as_json: bool) -> int:
    from knowbot.cli import emit

    failed = 0
    for text in _lines(sys.stdin):
        try:
            doc = say(text)
        except KnowbotError as e:
            failed += 1
            doc = {"said": text, "error": str(e)}
        if as_json:
            print(json.dumps(doc, ensure_ascii=False, default=str))
        else:
            emit(doc, False, f"> {text}\n" + (f"error: {doc['error']}" if "error" in doc else doc["said"]))
        sys.stdout.flush()
    return 2 if failed else 0


def _counts_text(counts: dict[tuple[str, str], int]) -> str:
    if not counts:
        return "learned: nothing"
    return "learned: " + ", ".join(f"sd_grounding({w}, {e}) = {n}" for (w, e), n in sorted(counts.items()))


def _blocks(args: argparse.Namespace) -> int:
    from knowbot.profile.blocks import BlocksWorld

    known = None if args.known is None else [k for k in args.known.split(",") if k.strip()]
    with BlocksWorld(known, user=args.user, pipeline=args.pipeline, on_multi=args.on_multi,
                     random_state=args.seed, unknown_words=args.unknown_words) as w:
        def say(text: str) -> dict[str, Any]:
            return w.say(text).to_dict()

        rc = _dialogue_loop(say, args.json)
        if not args.json:
            print(_counts_text(w.descriptors.counts(args.user)))
        if args.save:
            w.kb.save(args.save)
    return rc


def _refer(args: argparse.Namespace) -> int:
    from knowbot.kb import KnowledgeBase
    from knowbot.profile.descriptors import DescriptorKB, descriptor_set
    from knowbot.profile.referring import ReferringDialogue

    if args.kb:
        kb = KnowledgeBase.load(args.kb)
    else:
        kb = KnowledgeBase.from_world(_world(args.world))
    with kb:
        names = None if args.descriptors is None else [d for d in args.descriptors.split(",") if d.strip()]
        dkb = DescriptorKB(kb, descriptor_set("office", names))
        robot = None
        if args.robot:
            try:
                robot = [float(v) for v in args.robot.split(",")]
            except ValueError:
                robot = []
            if len(robot) != 3:
                raise KnowbotError(f"must be X,Y,THETA, not {args.robot!r}", field="--robot")
        dkb.sense(robot)
        d = ReferringDialogue(kb, dkb, user=args.user, random_state=args.seed)

        def say(text: str) -> dict[str, Any]:
            o = d.say(text)
            doc = o.to_dict()
            doc["said"] = o.message
            return doc

        rc = _dialogue_loop(say, args.json)
        if not args.json:
            print(_counts_text(dkb.counts(args.user)))
        out = args.save or args.kb
        if out:
            kb.save(out)
    return rc


def _world(name: str) -> Path:
    from knowbot.sim import WORLDS, world_path

    return world_path(name) if name in WORLDS and not Path(name).exists() else Path(name)


# ---- §5.2 ------------------------------------------------------------------------------------------------
def _open_kb(path: str) -> Any:
    from knowbot.kb import KnowledgeBase

    if not (Path(path) / "world.json").is_file():
        raise KnowbotError("no knowledge base here (world.json missing): create it with `knowbot cdsr new --world ...`",
                           path=path)
    return KnowledgeBase.load(path)


def _grid_and_room(kb: Any, target: str) -> tuple[Any, Any, str | None]:
    from knowbot.profile.grid import FloorGrid
    from knowbot.profile.transfer import RoomLayout

    if kb.semantic_map is None:
        raise KnowbotError("the knowledge base has no semantic map: preference models need the map's free space",
                           field="kb")
    area = kb.instance(target).get("area")
    room = RoomLayout.from_kb(kb, area) if area else None
    grid = FloorGrid.from_semantic_map(kb.semantic_map)
    objs = [o for o in kb.instances() if (o.get("props") or {}).get("width") and (o.get("props") or {}).get("depth")
            and kb.concept(o["concept"])["top"] == "Object"]

    class _O:  # the footprint of an instance signature
        def __init__(self, d: dict[str, Any]) -> None:
            self.x, self.y, self.theta = d["x"], d["y"], d.get("theta") or 0.0
            self.width, self.depth = d["props"]["width"], d["props"]["depth"]

    return grid.with_footprints([_O(o) for o in objs]), room, area


def _key(args: argparse.Namespace, target: str | None = None) -> tuple[str, str, str]:
    return args.user, args.task, args.param or target or ""


def _model_key(prefs: Any, args: argparse.Namespace) -> tuple[tuple[str, str, str], Any]:
    """The model's key; without --param, the only model of that user and task."""
    if args.param:
        key = (args.user, args.task, args.param)
        return key, prefs.model(*key)
    ms = [m for m in prefs.models() if m.user == args.user and m.task == args.task]
    if len(ms) != 1:
        names = ", ".join(m.parameter for m in ms) or "none"
        raise KnowbotError(f"user {args.user}, task {args.task}: {len(ms)} models (parameters: {names}); give --param",
                           field="param")
    key = (args.user, args.task, ms[0].parameter)
    return key, prefs.model(*key)


def _cdsr_new(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.kb import KnowledgeBase
    from knowbot.profile.preferences import Preferences

    if args.world and not (Path(args.kb) / "world.json").is_file():
        kb = KnowledgeBase.from_world(_world(args.world))
    else:
        kb = _open_kb(args.kb)
    with kb:
        grid, room, area = _grid_and_room(kb, args.target)
        prefs = Preferences(kb)
        key = _key(args, args.target)
        if args.transfer:
            if room is None:
                raise KnowbotError(f"{args.target} is in no room: nothing to transfer by", field="target")
            rep = prefs.transfer(*key, target=args.target, room=room, grid=grid, relation=args.relation, area=area,
                                 random_state=args.seed, replace=args.replace)
            doc = {"model": list(key), "transfer": rep.to_dict()}
            text = f"model {'/'.join(key)}: " + rep.choice.reason
            if rep.layout is not None:
                text += (f"; {rep.layout.transform} ({rep.layout.identity} / {rep.layout.mirror} of {rep.layout.edges} "
                         f"relations agree as is / mirrored), {len(rep.relations)} relations kept")
        else:
            prefs.create(*key, target=args.target, relation=args.relation, room=room, area=area, replace=args.replace)
            doc = {"model": list(key), "relation": args.relation, "room": area}
            text = f"model {'/'.join(key)}: {args.relation} {args.target}" + (f" in {area}" if area else "")
        kb.save(args.kb)
    emit(doc, args.json, text)
    return 0


def _cdsr_sample(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.profile.preferences import Preferences

    if args.n < 1:
        raise KnowbotError(f"-n must be at least 1, not {args.n}", field="-n")
    with _open_kb(args.kb) as kb:
        prefs = Preferences(kb)
        key, m = _model_key(prefs, args)
        grid, _, _ = _grid_and_room(kb, m.target.label)
        dm = m.density(grid)
        import numpy as np

        poses = dm.sample(np.random.default_rng(args.seed), args.n, m.target)
    doc = {"model": list(key), "status": dm.status, "good": m.n_good, "bad": m.n_bad,
           "poses": [[round(float(v), 3) for v in p] for p in poses]}
    emit(doc, args.json, "\n".join(f"{p[0]:.2f} {p[1]:.2f} {p[2]:.3f}" for p in doc["poses"]))
    return 0


def _cdsr_feedback(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.profile.preferences import Preferences

    with _open_kb(args.kb) as kb:
        prefs = Preferences(kb)
        key, _ = _model_key(prefs, args)
        counts = prefs.feedback(*key, args.pose[0], args.pose[1], good=bool(args.good))
        kb.save(args.kb)
    emit({"model": list(key), **counts}, args.json,
         f"model {'/'.join(key)}: {counts['good']} good, {counts['bad']} bad feedback")
    return 0


def _cdsr_list(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from knowbot.cli import emit
    from knowbot.profile.preferences import Preferences

    with _open_kb(args.kb) as kb:
        ms = Preferences(kb).models()
    doc = [asdict(m) for m in ms]
    lines = [f"{m.user}/{m.task}/{m.parameter}: {m.relation} {m.target}" + (f" in {m.room}" if m.room else "")
             + f", {m.good} good, {m.bad} bad" + (", transferred" if m.transferred else "") for m in ms]
    emit(doc, args.json, "\n".join(lines) or "no preference models")
    return 0


def _cdsr_render(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.profile.preferences import Preferences
    from knowbot.profile.render import heat_map, side_by_side

    with _open_kb(args.kb) as kb:
        prefs = Preferences(kb)
        key, m = _model_key(prefs, args)
        grid, room, _ = _grid_and_room(kb, m.target.label)
        dm = m.density(grid)
        r = m.params.reach(m.relation) or 5.0
        crop = (m.target.x - r - 0.5, m.target.y - r - 0.5, m.target.x + r + 0.5, m.target.y + r + 0.5)
        img = heat_map(grid, dm.full(), crop=crop, objects=room.objects if room else [], feedback=m.feedback,
                       target=m.target, scale=4, title=f"{'/'.join(key)}: {len(m.feedback)} feedback ({dm.status})")
        side_by_side(args.out, [img])
    emit({"model": list(key), "png": args.out, "status": dm.status}, args.json, f"wrote {args.out}")
    return 0
