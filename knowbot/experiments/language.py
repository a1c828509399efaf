"""The language experiments: HuRIC frames on text, Table 3.5 (action and full command recognition)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path
from typing import Any, Iterable, Sequence

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress


def prf(tp: int, fp: int, fn: int) -> tuple[float, float, float]:
    p = tp / (tp + fp) if tp + fp else 0.0
    r = tp / (tp + fn) if tp + fn else 0.0
    return p, r, (2 * p * r / (p + r) if p + r else 0.0)


def read_huric_frames(path: Path) -> tuple[list[str], list[dict[str, Any]]]:
    """The tokens (surface, lower case) and gold frames of a HuRIC example: [{name, lu: [first, last],
    elements: [(type, first, last)]}], 0-based token indices."""
    root = ET.parse(path).getroot()
    cmd = root.find("commands/command")
    if cmd is None:
        raise KnowbotError("not a HuRIC example", path=str(path))
    toks = sorted(((int(t.get("id")), t.get("surface", "").lower()) for t in cmd.iterfind("tokens/token")))
    index = {tid: k for k, (tid, _) in enumerate(toks)}
    frames = []
    for fr in cmd.iterfind("semantics/frames/frame"):
        lu = sorted(index[int(t.get("id"))] for t in fr.iterfind("lexicalUnit/token"))
        els = []
        for fe in fr.iterfind("frameElements/frameElement"):
            ids = sorted(index[int(t.get("id"))] for t in fe.iterfind("token"))
            if ids:
                els.append((fe.get("type", ""), ids[0], ids[-1]))
        frames.append({"name": fr.get("name", ""), "lu": [lu[0], lu[-1]] if lu else None, "elements": els})
    return [w for _, w in toks], frames


def score_frames(gold: list[dict], pred: list[Any]) -> dict[str, Counter]:
    """Frame names (as multisets) and frame elements (frame, type, span) of one sentence."""
    c = {"frame": Counter(), "element": Counter()}
    g_names = Counter(f["name"] for f in gold)
    p_names = Counter(f.name for f in pred)
    tp = sum((g_names & p_names).values())
    c["frame"].update(tp=tp, fp=sum(p_names.values()) - tp, fn=sum(g_names.values()) - tp)
    g_els = Counter((f["name"], t, a, b) for f in gold for t, a, b in f["elements"])
    p_els = Counter((f.name, e.type, e.first, e.last) for f in pred for e in f.elements)
    tp = sum((g_els & p_els).values())
    c["element"].update(tp=tp, fp=sum(p_els.values()) - tp, fn=sum(g_els.values()) - tp)
    return c


@register("huric", "HuRIC: frame and frame-element recognition on text")
def huric(data: Path, out: Path | None) -> ExperimentResult:
    from knowbot.language.parse import default_parser

    d = data / "nlu" / "huric-dev" / "en"
    files = sorted(d.glob("*/*.hrc"))
    if not files:
        raise KnowbotError(f"no HuRIC examples (*.hrc) under {d}")
    parser = default_parser()
    total = {"frame": Counter(), "element": Counter()}
    per_frame: dict[str, Counter] = {}
    errors = []
    prog = Progress("huric", total=len(files), delay=0.5)
    for f in files:
        toks, gold = read_huric_frames(f)
        pred = parser.parse(toks)
        c = score_frames(gold, pred)
        for k in total:
            total[k].update(c[k])
        for g in gold:
            pf = per_frame.setdefault(g["name"], Counter())
            pf["gold"] += 1
            pf["found"] += any(p.name == g["name"] for p in pred)
            m = next((p for p in pred if p.name == g["name"]), None)
            pe = {(e.type, e.first, e.last) for e in m.elements} if m else set()
            pf["elements"] += len(g["elements"])
            pf["elements right"] += len(set(g["elements"]) & pe)
        if c["frame"]["fp"] or c["frame"]["fn"] or c["element"]["fp"] or c["element"]["fn"]:
            errors.append({"file": f"{f.parent.name}/{f.name}", "sentence": " ".join(toks),
                           "gold": [{"name": g["name"], "elements": [[t, " ".join(toks[a:b + 1])] for t, a, b in g["elements"]]}
                                    for g in gold],
                           "parsed": [{"name": p.name, "elements": [[e.type, e.text] for e in p.elements]} for p in pred]})
        prog.step(f.name)
    fp, fr, ff = prf(total["frame"]["tp"], total["frame"]["fp"], total["frame"]["fn"])
    ep, er, ef = prf(total["element"]["tp"], total["element"]["fp"], total["element"]["fn"])
    rows = [{"frame": k, "gold": v["gold"], "found": v["found"], "elements": v["elements"],
             "elements right": v["elements right"]} for k, v in sorted(per_frame.items(), key=lambda kv: -kv[1]["gold"])]
    res = ExperimentResult(
        "huric", "HuRIC development set (text): frames and frame elements (span and type)",
        ["frame", "gold", "found", "elements", "elements right"], rows,
        summary={"frame precision": fp, "frame recall": fr, "frame F1": ff,
                 "element precision": ep, "element recall": er, "element F1": ef,
                 "target frame F1": 0.90, "target element F1": 0.80, "commands": len(files),
                 "sentences with an error": len(errors)},
        reference="targets of issue #5; HuRIC (Bastianelli et al.) publishes no figure for this split",
        notes=["an element is right when its frame, type and token span are all right"])
    if out:
        import json

        (out / "huric-errors.json").write_text(json.dumps(errors, indent=1))
    return res


def corpus_path() -> Path:
    return Path(__file__).resolve().parents[1] / "language" / "data" / "commands.yaml"


def load_corpus(path: Path | None = None) -> list[dict]:
    import yaml

    path = path or corpus_path()
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as e:
        raise KnowbotError(f"cannot read the command corpus ({e})", path=str(path)) from None
    cmds = doc.get("commands") if isinstance(doc, dict) else None
    if not isinstance(cmds, list):
        raise KnowbotError("a corpus is a mapping with a list 'commands'", path=str(path))
    return cmds


def corpus_lexicon(commands: Sequence[dict], lexicon: Any = None) -> Any:
    """The parser's lexicon (``lexicon``, default the default parser's) limited to the names made of the
    commands' words, without plural forms: the names of the corpus's world, which table-3.5's speech
    grammars use (a robot's recogniser knows the words of its building; the whole taxonomy is the
    command grammar's)."""
    from knowbot.language.lexicon import Lexicon
    from knowbot.language.parse import default_parser, tokenize

    full = lexicon if lexicon is not None else default_parser().lexicon
    vocab = {w for c in commands for w in tokenize(c["text"])}
    small = Lexicon()
    for t, e in full.entries.items():
        if all(w in vocab for w in t) and t not in full.plural_forms:
            small.entries[t] = e
            small.first[t[0]] = max(small.first.get(t[0], 0), len(t))
    small.relations, small.proper = full.relations, set(full.proper)
    return small


def recognition_scores(items: Iterable[tuple[dict, list[Any]]]) -> dict[str, float]:
    """Action Recognition (the right frame) and Full Command Recognition (the frame and all its
    elements, type and words, right) as precision / recall / F1 over the corpus (thesis Table 3.5)."""
    ar, fc = Counter(), Counter()
    for cmd, frames in items:
        gold = cmd["frames"]
        g_names = Counter(g["name"] for g in gold)
        p_names = Counter(f.name for f in frames)
        tp = sum((g_names & p_names).values())
        ar.update(tp=tp, fp=sum(p_names.values()) - tp, fn=sum(g_names.values()) - tp)
        g_full = Counter((g["name"], tuple(sorted((e["type"], e["text"]) for e in g["elements"]))) for g in gold)
        p_full = Counter((f.name, tuple(sorted((e.type, e.text) for e in f.elements))) for f in frames)
        tp = sum((g_full & p_full).values())
        fc.update(tp=tp, fp=sum(p_full.values()) - tp, fn=sum(g_full.values()) - tp)
    out = {}
    for name, c in (("action", ar), ("full command", fc)):
        p, r, f = prf(c["tp"], c["fp"], c["fn"])
        out.update({f"{name} precision": 100 * p, f"{name} recall": 100 * r, f"{name} F1": 100 * f})
    return out


THESIS_3_5 = {"WER": 0.258, "action F1": 84.82, "full command F1": 71.51}


@register("table-3.5", "Table 3.5: action and full command recognition on text and on speech")
def table_3_5(data: Path, out: Path | None, *, speech: bool = True, limit: int | None = None,
              speech_every: int = 5, adapted: bool = True, speaker_independent: bool = True,
              adapted_from_si: bool = True) -> ExperimentResult:
    """Action and full command recognition (thesis Table 3.5) on the corpus's text and on speech: every
    ``speech_every``-th command synthesised by espeak-ng (en-us, en-gb; clean, 10 dB), recognised with
    pocketsphinx's model, with ``adapted`` with the voice's speaker-adapted model, and with
    ``speaker_independent`` with the speaker-independent model (adapted to espeak-ng's other English
    voices, never to the voice it hears: :func:`knowbot.experiments.speech.speaker_independent_model`),
    and with ``adapted_from_si`` with the speaker-independent model adapted to the voice on its
    enrollment (:func:`knowbot.experiments.speech.experiment_models`, which reuses the models a run
    with the same ``out`` left in ``out/enrolled``)."""
    import tempfile

    from knowbot.language.grammar import active_grammars
    from knowbot.language.parse import default_parser, tokenize

    cmds = load_corpus()[:limit] if limit else load_corpus()
    parser = default_parser()

    def parse_text(text: str, context: str) -> list[Any]:
        return parser.parse(text, active_grammars([context] if context != "command" else []))

    rows = []
    text_items = [(c, parse_text(c["text"], c["context"])) for c in cmds]
    s = recognition_scores(text_items)
    rows.append({"input": "text", "WER": None, **{k: s[k] for k in ("action precision", "action recall",
                 "action F1", "full command precision", "full command recall", "full command F1")}})
    notes = [f"corpus: {len(cmds)} commands (knowbot/language/data/commands.yaml, tools/make_corpus.py)"]
    errors = [{"text": c["text"], "gold": c["frames"], "parsed": [f.to_dict() for f in fs]}
              for c, fs in text_items if recognition_scores([(c, fs)])["full command F1"] < 100]
    misheard: list[dict[str, str]] = []
    if speech:
        try:
            from knowbot.experiments.speech import EXPERIMENT_NOISE_DB, speech_run, wer  # the speech half (issue #5)
        except ImportError:
            speech_run = None
            notes.append("speech: knowbot.experiments.speech is not available in this build")
        if speech_run is not None:
            from knowbot.language.jsgf import to_jsgf
            from knowbot.language.speech import Recognizer

            # the recogniser's grammar: the same rules, with the names of this corpus's world
            small = corpus_lexicon(cmds, parser.lexicon)
            # contextual grammars (thesis §3.4.3): each command is heard on the grammar of its context,
            # the command grammar plus the context's (categorize, confirm, which place)
            contexts = sorted({c["context"] for c in cmds})
            grammars = {ctx: to_jsgf(small, active_grammars([ctx] if ctx != "command" else []), name=ctx)
                        for ctx in contexts}
            spoken = cmds[::speech_every]
            notes.append(f"speech: every {speech_every}th command ({len(spoken)}), espeak-ng voices en-us and en-gb, "
                         "clean and with white noise at 10 dB SNR, recognised by pocketsphinx on the grammar of the "
                         f"command's context restricted to the corpus's names ({len(small.entries)} names), "
                         "with the voice as the speaker's accent (Recognizer(accent=voice): the grammar words also "
                         "take espeak-ng's pronunciations in that voice, where they differ from the dictionary's)")
            noises = (None, EXPERIMENT_NOISE_DB)
            conditions = [(voice, noise, None, "") for noise in noises for voice in ("en-us", "en-gb")]
            from knowbot.language.adapt import tools_missing

            missing = tools_missing()
            tmp = tempfile.TemporaryDirectory(prefix="knowbot-enrolled-")
            where = Path(out) / "enrolled" if out is not None else Path(tmp.name)
            kinds = [k for k, on in (("adapted", adapted), ("speaker-independent", speaker_independent),
                                     ("adapted from speaker-independent", adapted_from_si)) if on]
            if kinds and missing:
                notes.append("adapted rows left out: no " + ", ".join(missing) + " (Debian packages)")
            elif kinds:
                from knowbot.experiments.speech import (NOISE_COPIES, NOISE_PASSES, SI_NOISE_COPIES,
                                                        experiment_models)

                models, si_voices = experiment_models(where, kinds)
                conditions += [(voice, noise, models[kind][(voice, noise)], kind) for kind in kinds
                               for noise in noises for voice in ("en-us", "en-gb")]
                enrollment = ("the 150 enrollment prompts of knowbot/language/data/enrollment.txt (none a corpus "
                              "command), read clean for the clean rows; for the noisy rows each reading also heard "
                              f"with {NOISE_COPIES} draws of noise at 10 dB SNR (other seeds than the tests'), "
                              f"adapted in {NOISE_PASSES} passes (the second aligns with the first's model), the "
                              "noisy readings denoised (knowbot.language.denoise), as is what that model hears; "
                              "each reading aligned with the voice's own pronunciations (the accent's)")
                if adapted:
                    notes.append("adapted: pocketsphinx's model MAP-adapted to the voice (knowbot.language.adapt) on "
                                 + enrollment)
                if si_voices:
                    notes.append("speaker-independent: pocketsphinx's model MAP-adapted (knowbot.language.adapt) on "
                                 f"the 150 enrollment prompts read by {len(si_voices)} other espeak-ng speakers "
                                 f"({', '.join(si_voices)}: espeak-ng's other English accents, each in voice "
                                 "variants; never en-us or en-gb, never the default variant the test voices speak "
                                 "with), each reading aligned with its accent's pronunciations; for the noisy rows "
                                 f"each reading also heard with {SI_NOISE_COPIES} draw(s) of noise at 10 dB, "
                                 f"denoised, in {NOISE_PASSES} passes: a model that has never heard the voice it "
                                 "is tested on" + ("" if speaker_independent else " (the base of the rows below)"))
                if adapted_from_si:
                    notes.append("adapted from speaker-independent: the speaker-independent model (the clean one for "
                                 "the clean rows, the one for noise for the noisy rows) MAP-adapted to the voice on "
                                 + enrollment)
            with tmp:
                for voice, noise, model, kind in conditions:
                    rec = Recognizer(grammars, accent=voice, **({"model": model} if model is not None else {}))
                    hyp_of: dict[int, str] = {}
                    for ctx in contexts:
                        idx = [i for i, c in enumerate(spoken) if c["context"] == ctx]
                        if not idx:
                            continue
                        rec.activate(ctx)
                        res = speech_run([spoken[i]["text"] for i in idx], "", voices=(voice,), noise_db=(noise,),
                                         recognizer=rec, progress=f"table-3.5 speech {voice} {'clean' if noise is None else f'{noise:g} dB'} "
                                                                  f"{kind + ' ' if kind else ''}{ctx}")
                        hyp_of.update({i: r[3] for i, r in zip(idx, res)})
                    hyps = [hyp_of[i] for i in range(len(spoken))]
                    items = [(c, parse_text(h, c["context"])) for c, h in zip(spoken, hyps)]
                    s = recognition_scores(items)
                    label = f"speech {voice}" + (f" {noise:g} dB SNR" if noise is not None else " clean") \
                        + (f", {kind}" if kind else "")
                    misheard += [{"input": label, "context": c["context"], "said": " ".join(tokenize(c["text"])),
                                  "heard": h} for c, h in zip(spoken, hyps) if h != " ".join(tokenize(c["text"]))]
                    rows.append({"input": label,
                                 "WER": wer([c["text"] for c in spoken], hyps),
                                 **{k: s[k] for k in ("action precision", "action recall", "action F1",
                                                      "full command precision", "full command recall",
                                                      "full command F1")}})
    rows.append({"input": "thesis (speech)", "WER": THESIS_3_5["WER"], "action F1": THESIS_3_5["action F1"],
                 "full command F1": THESIS_3_5["full command F1"]})
    res = ExperimentResult(
        "table-3.5", "Table 3.5: action recognition and full command recognition (P / R / F1, %)",
        ["input", "WER", "action precision", "action recall", "action F1", "full command precision",
         "full command recall", "full command F1"], rows,
        summary={"commands": len(cmds), "text errors": len(errors)},
        reference="thesis Table 3.5 (speech, its own corpus): WER 0.258, action F1 84.82, full command F1 71.51",
        notes=notes + ["each command is parsed with the command grammar plus its context's grammar",
                       "full command: the frame and every element (type and words) right"])
    if out:
        import json

        (out / "table-3.5-text-errors.json").write_text(json.dumps(errors, indent=1))
        if misheard:  # every spoken command not heard word for word, by row
            (out / "table-3.5-misheard.json").write_text(json.dumps(misheard, indent=1))
    return res
