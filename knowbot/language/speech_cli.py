"""``knowbot listen`` (speech recognition of a WAV file) and ``knowbot say`` (speech synthesis).

Exit statuses of ``listen``: 0 recognised, 1 rejected (out of grammar, silence, too long: the JSON
says why), 2 bad input, as for every command.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    """Adds ``knowbot listen`` and ``knowbot say``."""
    li = sub.add_parser("listen", help="recognise a spoken command in a WAV file (pocketsphinx, offline)",
                        description="Recognise a spoken command in a WAV file (any sample rate, mono or stereo) "
                                    "on the command grammar, or on a JSGF file. Out-of-grammar speech is "
                                    "rejected. Exit status 0 recognised, 1 rejected, 2 bad input.")
    li.add_argument("wav", help="the WAV file")
    li.add_argument("--jsgf", metavar="FILE.jsgf", help="recognise with this JSGF grammar instead of the command grammar")
    li.add_argument("--grammar", metavar="NAME",
                    help="add a context's grammar to the command grammar: categorize, confirm, which_place "
                         "(or the context place CCategorize, CConfirm, CWhichPlace)")
    li.add_argument("--threshold", type=float, default=0.5, help="confidence below which to reject (0..1, default 0.5)")
    li.add_argument("--stream", action="store_true",
                    help="split the recording into utterances and recognise each (one JSON document per line with --json)")
    li.add_argument("--json", action="store_true", help='print {"text", "confidence", "rejected", "frames", ...}')
    li.set_defaults(func=_listen)

    sa = sub.add_parser("say", help="speak text with espeak-ng, to the sound device or a WAV file",
                        description="Speak text with espeak-ng: to the sound device, or with -o to a WAV file.")
    sa.add_argument("text", nargs="?", help="what to say")
    sa.add_argument("-o", "--out", metavar="F.wav", help="write a WAV file instead of playing")
    sa.add_argument("--voice", default="en-us", help="espeak-ng voice (default en-us; e.g. en-gb, en-us+f3)")
    sa.add_argument("--speed", type=int, default=175, help="words per minute, 80..450 (default 175)")
    sa.add_argument("--rate", type=int, default=16000, help="sample rate of the WAV file (default 16000)")
    sa.add_argument("--list-voices", action="store_true", help="list the English voices and variants and exit")
    sa.add_argument("--json", action="store_true")
    sa.set_defaults(func=_say)


def frames_for(text: str) -> list[dict[str, Any]]:
    """The frames of a recognised text from the language package's text parser
    (``knowbot.language.parse.parse``); an empty list until that parser is there."""
    try:
        from knowbot.language.parse import parse  # type: ignore[attr-defined]
    except ImportError:
        return []
    return [f.to_dict() for f in parse(text)]


def _grammar_text(args: argparse.Namespace) -> tuple[str, str]:
    if args.jsgf:
        p = Path(args.jsgf)
        if not p.exists() or p.is_dir():
            raise KnowbotError("no such JSGF file", path=args.jsgf)
        try:
            return p.read_text(encoding="utf-8"), p.stem
        except (OSError, UnicodeDecodeError) as e:
            raise KnowbotError(f"cannot read the grammar: {e}", path=args.jsgf) from None
    try:
        from knowbot.language import jsgf as lead_jsgf  # type: ignore[attr-defined]
        command_grammar = lead_jsgf.command_grammar
    except (ImportError, AttributeError):
        if args.grammar:
            raise KnowbotError("the command grammar is not available in this build: pass --jsgf FILE.jsgf",
                               field="--grammar") from None
        from knowbot.experiments.speech import load_sentences

        print("knowbot: note: no command grammar in this build; using the small sample grammar "
              "(knowbot/experiments/data/speech_rejection.yaml); pass --jsgf FILE.jsgf for another", file=sys.stderr)
        return load_sentences()["grammar"], "commands"  # the sample grammar of the rejection experiment
    if args.grammar:
        from knowbot.language.grammar import CONTEXT_GRAMMARS, GRAMMARS, active_grammars

        if args.grammar not in GRAMMARS and args.grammar not in CONTEXT_GRAMMARS:
            raise KnowbotError(f"no grammar or context {args.grammar!r} (grammars: {', '.join(GRAMMARS)}; "
                               f"contexts: {', '.join(k for k in CONTEXT_GRAMMARS if k[0].isupper())})",
                               field="--grammar")
        sets = active_grammars([] if args.grammar == "command" else [args.grammar])
        return command_grammar(grammars=tuple(sets)), "_".join(sets)
    return command_grammar(), "commands"


def _listen(args: argparse.Namespace) -> int:
    from knowbot.language.speech import Recognizer

    jsgf, name = _grammar_text(args)
    rec = Recognizer({name: jsgf}, threshold=args.threshold)
    results = list(rec.recognize_stream(args.wav)) if args.stream else [rec.recognize(args.wav)]
    docs = []
    for r in results:
        doc = {"text": r.text, "confidence": round(r.confidence, 4), "rejected": r.rejected,
               "frames": [] if r.rejected else frames_for(r.text)}
        doc.update({k: v for k, v in r.to_dict().items() if k not in doc})
        docs.append(doc)
    if args.json:
        if args.stream:
            for d in docs:
                print(json.dumps(d))
        else:
            json.dump(docs[0], sys.stdout, indent=2)
            sys.stdout.write("\n")
    else:
        if args.stream and not docs:
            print("no speech found")
        for d in docs:
            where = f"[{d['start']:.2f} s] " if args.stream else ""
            if d["rejected"]:
                heard = f" (best guess: {d['text']!r})" if d["text"] else ""
                print(f"{where}rejected: {d['reason']}{heard}")
            else:
                print(f"{where}{d['text']}  (confidence {d['confidence']:.2f})")
    if args.stream:
        return 0 if any(not d["rejected"] for d in docs) else 1
    return 1 if docs[0]["rejected"] else 0


def _say(args: argparse.Namespace) -> int:
    from knowbot.language.speech import speak, synthesize, voices

    if args.list_voices:
        vs = voices("en") + voices(variants=True)
        doc = [{"name": v.name, "language": v.language, "gender": v.gender, "description": v.description} for v in vs]
        if args.json:
            json.dump(doc, sys.stdout, indent=2)
            sys.stdout.write("\n")
        else:
            for v in vs:
                print(f"{v.name:18s} {v.gender:7s} {v.description}")
        return 0
    if args.text is None:
        raise KnowbotError("say what? give the text, e.g. knowbot say \"hello\" -o hello.wav", field="text")
    if args.out:
        path = synthesize(args.text, args.out, voice=args.voice, speed=args.speed, sample_rate=args.rate)
        from knowbot.language.speech import load_audio

        seconds = len(load_audio(path)) / 16000
        doc = {"path": str(path), "voice": args.voice, "seconds": round(seconds, 3), "sample_rate": args.rate}
        text = f"wrote {path} ({seconds:.2f} s, {args.rate} Hz, voice {args.voice})"
    else:
        speak(args.text, voice=args.voice, speed=args.speed)
        doc = {"path": None, "voice": args.voice}
        text = "said it"
    if args.json:
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(text)
    return 0
