"""``knowbot listen`` (speech recognition of a WAV file), ``knowbot say`` (speech synthesis) and
``knowbot adapt`` (the recogniser adapted to one speaker, :mod:`knowbot.language.adapt`).

Exit statuses of ``listen``: 0 recognised, 1 rejected (out of grammar, silence, too long: the JSON
says why), 2 bad input, as for every command.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Any, Iterator

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    """Adds ``knowbot listen``, ``knowbot say`` and ``knowbot adapt``."""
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
    li.add_argument("--model", metavar="DIR",
                    help="recognise with this acoustic model or speaker adaptation (made by knowbot adapt)")
    li.add_argument("--no-denoise", dest="denoise", action="store_false", default=None,
                    help="do not take steady background noise out first (by default it is, with pocketsphinx's "
                         "model; an adapted --model does without)")
    li.add_argument("--accent", metavar="VOICE",
                    help="the speaker's accent as an espeak-ng voice (e.g. en-gb): grammar words also take its "
                         "pronunciations (default: the --model adaptation's accent, none for pocketsphinx's model; "
                         "none: no accent)")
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

    ad = sub.add_parser("adapt", help="adapt the speech recogniser to one speaker (MAP or MLLR, SphinxTrain)",
                        description="Adapt pocketsphinx's acoustic model to one speaker from read enrollment "
                                    "prompts, with SphinxTrain's tools: your recordings (--recordings RDIR: "
                                    "NAME.wav files, each with NAME.txt saying what was said; --prompts-list "
                                    "prints the sentences to read), or a synthetic espeak-ng speaker (--voice). "
                                    "Then: knowbot listen X.wav --model DIR.")
    src = ad.add_mutually_exclusive_group()
    src.add_argument("--voice", metavar="VOICE",
                     help="a synthetic speaker: espeak-ng reads every prompt in this voice (e.g. en-us, en-gb)")
    src.add_argument("--voices", metavar="VOICE", nargs="+",
                     help="several synthetic speakers (e.g. en-029+m2 en-gb-scotland+f2), each reading every prompt "
                          "and aligned with its own accent (the voice without its variant): a model of no one "
                          "speaker, for voices it has not heard")
    src.add_argument("--speaker-independent", action="store_true",
                     help="--voices of the speaker-independent model: espeak-ng's English accents other than "
                          "en-us and en-gb, three variants each (18 speakers; about 5 min, 16 min with "
                          "--noise-db)")
    src.add_argument("--recordings", metavar="RDIR", help="your recordings: RDIR/NAME.wav with RDIR/NAME.txt")
    src.add_argument("--prompts-list", action="store_true",
                     help="print the prompts to read, numbered (the names to record them under), and exit")
    ad.add_argument("-o", "--out", metavar="DIR", help="the model directory to write")
    ad.add_argument("--base", metavar="MODEL",
                    help="the model to adapt (default: pocketsphinx's US English model), e.g. a speaker-independent "
                         "model made with --speaker-independent: your enrollment on top of many speakers")
    ad.add_argument("--method", choices=("map", "mllr"), default="map",
                    help="map: a whole adapted model (default); mllr: one transform of the base model's means")
    ad.add_argument("--prompts", metavar="FILE",
                    help="the prompts, one sentence a line (default: the 150 enrollment prompts)")
    ad.add_argument("--noise-db", type=float, metavar="SNR",
                    help="with --voice or --voices: also adapt on noisy copies of every prompt, white noise at "
                         "this SNR (dB)")
    ad.add_argument("--noise-copies", type=int, metavar="N",
                    help="with --noise-db: noisy copies of every prompt, each its own noise (default 6; "
                         "1 with --voices)")
    ad.add_argument("--passes", type=int, metavar="N",
                    help="MAP: alignment and re-estimation passes, 1..5 (default 2 with --noise-db and MAP, else 1); "
                         "each pass after the first aligns again with the model the one before made")
    ad.add_argument("--accent", metavar="VOICE",
                    help="the speaker's accent as an espeak-ng voice (e.g. en-gb), recorded with the model (with "
                         "--recordings it also pronounces the words the dictionary lacks): "
                         "knowbot listen --model DIR then gives grammar words its pronunciations too "
                         "(default: the --voice for a synthetic speaker, none for --recordings and --voices)")
    ad.add_argument("--denoise", action=argparse.BooleanOptionalAction, default=None,
                    help="take steady noise out of the recordings first, and out of what the model hears "
                         "(default: with --noise-db)")
    ad.add_argument("--write-texts", metavar="RDIR",
                    help="with --prompts-list: write RDIR/NNN.txt for every prompt, to record NNN.wav next to it")
    ad.add_argument("--overwrite", action="store_true", help="replace an adaptation already in DIR")
    ad.add_argument("--json", action="store_true", help="print the adaptation's manifest (knowbot-adaptation.json)")
    ad.set_defaults(func=_adapt)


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
    accent = "model" if args.accent is None else None if args.accent == "none" else args.accent
    rec = Recognizer({name: jsgf}, threshold=args.threshold, model=args.model, denoise=args.denoise, accent=accent)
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


# ---------------------------------------------------------------------------------------------------
# knowbot adapt


def _adapt(args: argparse.Namespace) -> int:
    from knowbot.language.adapt import MAX_PASSES, enrollment_prompts

    if args.prompts_list:
        for opt, given in (("-o", args.out), ("--noise-db", args.noise_db is not None),
                           ("--noise-copies", args.noise_copies is not None), ("--passes", args.passes is not None),
                           ("--accent", args.accent is not None), ("--overwrite", args.overwrite),
                           ("--base", args.base is not None),
                           ("--denoise", args.denoise is not None)):
            if given:
                raise KnowbotError(f"{opt} is not for --prompts-list", field=opt)
        return _prompts_list(enrollment_prompts(args.prompts), args)
    if args.write_texts:
        raise KnowbotError("--write-texts goes with --prompts-list", field="--write-texts")
    if args.speaker_independent:
        from knowbot.experiments.speech import speaker_independent_voices

        args.voices = speaker_independent_voices()
    if args.voice is None and args.recordings is None and not args.voices:
        raise KnowbotError("adapt to whom? give --recordings RDIR (your recordings; --prompts-list prints what "
                           "to read), --voice VOICE (a synthetic espeak-ng speaker) or --voices VOICE... "
                           "(several)", field="recordings")
    if not args.out:
        raise KnowbotError("give the model directory to write: -o DIR", field="--out")
    if args.passes is not None and not 1 <= args.passes <= MAX_PASSES:
        raise KnowbotError(f"--passes must be 1..{MAX_PASSES}, not {args.passes}", field="--passes")
    if args.passes is not None and args.passes > 1 and args.method != "map":
        raise KnowbotError("--passes above 1 is for --method map", field="--passes")
    if args.recordings is not None:
        for opt, given in (("--prompts", args.prompts), ("--noise-db", args.noise_db),
                           ("--noise-copies", args.noise_copies)):
            if given is not None:
                raise KnowbotError(f"{opt} is for --voice and --voices (synthetic speakers), not --recordings",
                                   field=opt)
        recordings, names = _recorded(Path(args.recordings))
        voice = args.accent if args.accent not in (None, "none") else "en-us"
    else:
        if args.noise_copies is not None and args.noise_db is None:
            raise KnowbotError("--noise-copies goes with --noise-db", field="--noise-copies")
        recordings, names = _synthetic(enrollment_prompts(args.prompts), args.voices or [args.voice], args.noise_db,
                                       args.noise_copies, several=bool(args.voices))
        voice = args.voice or "en-us"
    model = _run_adapt(recordings, names, args, voice)

    if args.json:
        json.dump(model.to_dict(), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        unaligned = f"; not aligned: {', '.join(_name(u, names) for u in model.ignored)}" if model.ignored else ""
        print(f"adapted ({model.method}) on {model.aligned} of {model.utterances} utterances aligned "
              f"({model.seconds:.1f} s) -> {model.path}{unaligned}; use it: knowbot listen X.wav --model {model.path}")
    return 0


def _name(uid: str, names: list[str]) -> str:
    i = int(uid[1:])
    return names[i] if 0 <= i < len(names) else uid


def _run_adapt(recordings: Any, names: list[str], args: argparse.Namespace, voice: str) -> Any:
    from knowbot.experiments.speech import NOISE_PASSES
    from knowbot.language.adapt import adapt

    noisy = args.noise_db is not None
    passes = args.passes if args.passes is not None else NOISE_PASSES if noisy and args.method == "map" else 1
    try:
        accent = args.accent if args.accent is not None else args.voice  # several voices: no one accent
        if args.voices and args.accent not in (None, "none"):
            raise KnowbotError("--accent is for one speaker: each of --voices is aligned with its own accent, "
                               "and the user gives theirs to the recogniser (knowbot listen --accent)",
                               field="--accent")
        return adapt(recordings, args.out, method=args.method, base=args.base, voice=voice, overwrite=args.overwrite,
                     passes=passes, noise_db=args.noise_db, accent=None if accent == "none" else accent,
                     denoise=args.denoise, progress=f"adapt {Path(args.out).name}")
    except KnowbotError as e:  # adapt() names a recording by its index: say which one it is
        m = re.match(r"recording (\d+)", e.problem)
        if m is None or not int(m.group(1)) < len(names):
            raise
        problem = f"{names[int(m.group(1))]}{e.problem[m.end():]}"
        raise KnowbotError(problem, path=e.path, field=e.field) from None


def _prompts_list(prompts: list[str], args: argparse.Namespace) -> int:
    width = max(3, len(str(len(prompts))))
    items = [(f"{i:0{width}d}", t) for i, t in enumerate(prompts, 1)]
    written = None
    if args.write_texts:
        written = Path(args.write_texts)
        if written.exists() and not written.is_dir():
            raise KnowbotError("not a directory", path=str(written))
        clash = [n for n, t in items if (written / f"{n}.txt").exists()
                 and (written / f"{n}.txt").read_text(encoding="utf-8", errors="replace").strip() != t]
        if clash:
            raise KnowbotError(f"{clash[0]}.txt already says something else: not overwritten (another "
                               "speaker's texts? use an empty directory)", path=str(written))
        written.mkdir(parents=True, exist_ok=True)
        for n, t in items:
            (written / f"{n}.txt").write_text(t + "\n", encoding="utf-8")
    if args.json:
        json.dump({"prompts": [{"name": n, "text": t} for n, t in items],
                   "texts_written": None if written is None else str(written)}, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    for n, t in items:
        print(f"{n}  {t}")
    where = written if written is not None else "RDIR"
    texts = (f"the texts are in {written}/NNN.txt" if written is not None
             else "with NNN.txt holding its sentence (or --write-texts RDIR writes the .txt files)")
    print(f"Read each sentence aloud and record it as {where}/NNN.wav (NNN its number above; a quiet room, "
          f"any WAV format), {texts}; then: knowbot adapt -o DIR --recordings {where}")
    return 0


def _recorded(rdir: Path) -> tuple[list[tuple[Path, str]], list[str]]:
    """The (WAV, text) pairs of a recordings directory, sorted by name, and the WAV names."""
    if not rdir.is_dir():
        raise KnowbotError("no such recordings directory", path=str(rdir))
    wavs = {p.stem: p for p in rdir.iterdir() if p.is_file() and p.suffix.lower() == ".wav"}
    txts = {p.stem: p for p in rdir.iterdir() if p.is_file() and p.suffix.lower() == ".txt"}
    for stem in sorted(wavs):
        if stem not in txts:
            raise KnowbotError(f"{wavs[stem].name} has no {stem}.txt (what was said)", path=str(rdir))
    for stem in sorted(txts):
        if stem not in wavs:
            raise KnowbotError(f"{txts[stem].name} has no recording {stem}.wav", path=str(rdir))
    if not wavs:
        raise KnowbotError("no recordings: NAME.wav files, each with NAME.txt saying what was said "
                           "(knowbot adapt --prompts-list prints sentences to read)", path=str(rdir))
    pairs = []
    for stem in sorted(wavs):
        try:
            text = " ".join(txts[stem].read_text(encoding="utf-8").split())
        except (OSError, UnicodeDecodeError) as e:
            raise KnowbotError(f"cannot read the text: {e}", path=str(txts[stem])) from None
        pairs.append((wavs[stem], text))
    return pairs, [wavs[stem].name for stem in sorted(wavs)]


def _synthetic(prompts: list[str], voices: list[str], noise_db: float | None,
               copies: int | None = None, several: bool = False) -> tuple[Iterator[tuple[Any, ...]], list[str]]:
    """Synthetic speakers' recordings: every prompt spoken by espeak-ng (with 0.25 s of silence either
    side, as the experiments' test utterances), and with ``noise_db`` ``copies`` noisy copies after each
    (:data:`knowbot.experiments.speech.NOISE_COPIES` by default, ``SI_NOISE_COPIES`` for several voices);
    one speaker gives (audio, text) pairs, ``several`` (``--voices``) (audio, text, accent) triples
    (:func:`knowbot.experiments.speech.speaker_independent_recordings`); made as
    :func:`knowbot.language.adapt.adapt` reads them (after it has checked its other arguments)."""
    from knowbot.experiments.speech import NOISE_COPIES, SI_NOISE_COPIES
    from knowbot.language.speech import check_voice, espeak_available, pronounce_many

    field = "--voices" if several else "--voice"
    if not espeak_available():
        raise KnowbotError("a synthetic speaker needs espeak-ng (apt-get install espeak-ng)", field=field)
    for v in voices:
        check_voice(v, field)
        try:  # a voice espeak-ng lacks: an error naming it before the long work
            pronounce_many(["a"], v)
        except KnowbotError as e:
            raise KnowbotError(f"voice {v!r}: {e.problem}", field=field) from None
    if len(set(voices)) < len(voices):
        raise KnowbotError(f"{field}: a voice given twice", field=field)
    if noise_db is not None and not -30 <= noise_db <= 60:
        raise KnowbotError(f"--noise-db must be -30..60 dB, not {noise_db:g}", field="--noise-db")
    copies = (SI_NOISE_COPIES if several else NOISE_COPIES) if copies is None else copies
    if not 1 <= copies <= 20:
        raise KnowbotError(f"--noise-copies must be 1..20, not {copies}", field="--noise-copies")
    names = []
    for voice in voices:
        for i in range(len(prompts)):
            names.append(f"prompt {i + 1} ({voice})")
            if noise_db is not None:
                names += [f"prompt {i + 1} ({voice}, {noise_db:g} dB" + (f", copy {k + 1})" if copies > 1 else ")")
                          for k in range(copies)]

    def recordings() -> Iterator[tuple[Any, ...]]:
        from knowbot.experiments.speech import enrollment_recordings, speaker_independent_recordings
        from knowbot.progress import Progress

        prog = Progress(f"synthesise {voices[0]}" if not several else f"synthesise {len(voices)} voices",
                        total=len(names))
        items = (speaker_independent_recordings(voices, noise_db, copies=copies, prompts=prompts) if several
                 else enrollment_recordings(voices[0], prompts, noise_db, copies=copies))
        for item in items:
            yield item
            prog.step(item[1])
    return recordings(), names
