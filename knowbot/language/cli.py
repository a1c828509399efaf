"""``knowbot parse``: utterances to frames."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    p = sub.add_parser(
        "parse", help="parse an utterance into frames with their elements (text)",
        description="Parses an utterance (or a file of them, one a line) into FrameNet frames with typed frame "
                    "elements and their token spans, with the command grammar plus the grammars of the given "
                    "PNP context places.")
    p.add_argument("utterance", nargs="?", help="the utterance")
    p.add_argument("--batch", help="a file with one utterance per line; one JSON document per line")
    p.add_argument("--context", action="append", default=[],
                   help="an active context place: CCategorize, CConfirm, CWhichPlace (repeatable)")
    p.add_argument("--world", help="a world file (or office, home) whose labels join the lexicon")
    p.add_argument("--ranked", action="store_true", help="every frame found for each clause, best first")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_parse)


def _parser(args: argparse.Namespace):
    from knowbot.language.lexicon import Lexicon
    from knowbot.language.parse import Parser, default_parser

    if not args.world:
        return default_parser()
    from pathlib import Path

    from knowbot.kb import KnowledgeBase
    from knowbot.sim import WORLDS, world_path

    world = world_path(args.world) if args.world in WORLDS and not Path(args.world).exists() else args.world
    with KnowledgeBase.from_world(world) as kb:
        return Parser(Lexicon.from_kb(kb))


def document(parser: Any, text: str, grammars: list[str], ranked: bool) -> dict[str, Any]:
    from knowbot.language.parse import tokenize

    toks = tokenize(text)
    if ranked:
        clauses = parser.parse_ranked(toks, grammars)
        return {"text": text, "tokens": toks, "clauses": [[f.to_dict() for f in c] for c in clauses]}
    return {"text": text, "tokens": toks, "frames": [f.to_dict() for f in parser.parse(toks, grammars)]}


def _parse(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.language.grammar import active_grammars

    if (args.utterance is None) == (args.batch is None):
        raise KnowbotError("give either an utterance or --batch FILE", field="utterance")
    grammars = active_grammars(args.context)
    unknown = [c for c in args.context if active_grammars([c]) == ["command"]]
    if unknown:
        raise KnowbotError(f"unknown context place {unknown[0]!r} (known: CCategorize, CConfirm, CWhichPlace)",
                           field="--context")
    parser = _parser(args)
    if args.utterance is not None:
        doc = document(parser, args.utterance, grammars, args.ranked)
        emit(doc, args.json, _text(doc))
        return 0
    try:
        lines = open(args.batch, encoding="utf-8").read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the batch file ({e})", path=args.batch) from None
    failed = 0
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            doc = document(parser, line.strip(), grammars, args.ranked)
        except KnowbotError as e:
            failed += 1
            doc = {"text": line.strip(), "line": n, "error": str(e)}
        print(json.dumps(doc, ensure_ascii=False) if args.json else f"{n}: " + (doc.get("error") or _text(doc)))
        sys.stdout.flush()
    return 2 if failed else 0


def _text(doc: dict[str, Any]) -> str:
    frames = doc.get("frames") or [f for c in doc.get("clauses", []) for f in c]
    if not frames:
        return "no frame (the grammar does not cover this utterance)"
    out = []
    for f in frames:
        els = ", ".join(f"{e['type']}=\"{e['text']}\"" for e in f["elements"])
        out.append(f"{f['name']}({f['lexical_unit']}{': ' + els if els else ''})")
    return "; ".join(out)
