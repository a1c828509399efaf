"""The language experiments: HuRIC frames on text, Table 3.5 (action and full command recognition)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path
from typing import Any, Iterable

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
