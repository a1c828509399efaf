"""``knowbot ground``: ground descriptions and commands in a world's knowledge."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    g = sub.add_parser(
        "ground", help="ground a description or a command in a world's knowledge (OK / NONE / MULTI)",
        description="Grounds a noun phrase (\"the socket near the emergency door\") or a whole command "
                    "(\"go to the socket near the emergency door\": the noun phrase is extracted) in the "
                    "knowledge of a world file or a saved knowledge base, with qualitative spatial "
                    "reasoning. Prints status OK (one entity), NONE or MULTI (the candidates).")
    src = g.add_mutually_exclusive_group(required=True)
    src.add_argument("--world", help="world file (its map's semantic map is built), or a built-in world: "
                                     "office, home")
    src.add_argument("--kb", help="a knowledge base folder written by KnowledgeBase.save")
    g.add_argument("description", nargs="?", help="the description or command")
    g.add_argument("--batch", help="a file with one description per line; prints one JSON document a line")
    g.add_argument("--robot", help="the robot's position X,Y (metres) for \"any\" and \"the nearest\"")
    g.add_argument("--domain", action="append", default=[], help="an extra domain file (Prolog or YAML)")
    g.add_argument("--no-qsr", action="store_true", help="ignore spatial relations (the baseline)")
    g.add_argument("--t-near", type=float, help="near/far threshold, metres (default 2.5)")
    g.add_argument("--t-next", type=float, help="next to threshold, metres (default 1.0)")
    g.add_argument("--json", action="store_true", help="print one JSON document")
    g.set_defaults(func=_ground)


def _robot(text: str | None) -> list[float] | None:
    if text is None:
        return None
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) not in (2, 3):
        raise KnowbotError(f"must be X,Y in metres, not {text!r}", field="--robot")
    return vals[:2]


def _ground(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.kb import KnowledgeBase, SpatialParams

    if (args.description is None) == (args.batch is None):
        raise KnowbotError("give either a description or --batch FILE", field="description")
    robot = _robot(args.robot)
    params = SpatialParams(**{k: v for k, v in (("t_near", args.t_near), ("t_next", args.t_next)) if v is not None})
    if args.kb:
        kb = KnowledgeBase.load(args.kb)
        kb.params = params if (args.t_near or args.t_next) else kb.params
    else:
        from pathlib import Path

        from knowbot.sim import WORLDS, world_path

        world = world_path(args.world) if args.world in WORLDS and not Path(args.world).exists() else args.world
        kb = KnowledgeBase.from_world(world, domain=args.domain, params=params)
    with kb:
        if args.description is not None:
            g = kb.ground(args.description, robot=robot, qsr=not args.no_qsr)
            doc = _doc(g)
            emit(doc, args.json, _text(doc))
            return 0
        try:
            lines = open(args.batch, encoding="utf-8").read().splitlines()
        except (OSError, UnicodeDecodeError) as e:
            raise KnowbotError(f"cannot read the batch file ({e})", path=args.batch) from None
        failed = 0
        for n, line in enumerate(lines, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                doc = _doc(kb.ground(text, robot=robot, qsr=not args.no_qsr))
            except KnowbotError as e:
                failed += 1
                doc = {"text": text, "line": n, "error": str(e)}
            if args.json:
                print(json.dumps(doc, ensure_ascii=False))
            else:
                print(f"{n}: " + (doc["error"] if "error" in doc else _text(doc)))
            sys.stdout.flush()
        return 2 if failed else 0


def _doc(g: Any) -> dict[str, Any]:
    d = g.to_dict()
    return {"status": d["status"], "entities": d["entities"], "relation": d["relation"],
            "reference": d["reference"], "text": d["text"], "phrase": d["phrase"], "concepts": d["concepts"],
            "any": d["any"], "unknown_words": d["unknown_words"], "usual_location": d["usual_location"]}


def _text(d: dict[str, Any]) -> str:
    s = f"{d['status']:5s} {', '.join(d['entities']) or '-'}   ({d['phrase']}"
    if d["relation"]:
        s += f"; {d['relation']} {', '.join(d['reference'] or []) or 'nothing known'}"
    s += ")"
    if d["usual_location"]:
        u = d["usual_location"]
        s += f"; usually in a {u['concept']}" + (f": {', '.join(u['areas'])}" if u["areas"] else "")
    if d["unknown_words"]:
        s += f"; unknown words: {', '.join(d['unknown_words'])}"
    return s
