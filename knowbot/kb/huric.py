"""Reading HuRIC examples (``.hrc`` XML, HuRIC 2.1): sentence tokens, frames with frame elements,
the semantic map of entities and the gold lexical groundings token -> entity."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from knowbot.errors import KnowbotError


@dataclass
class HuricEntity:
    atom: str
    type: str
    x: float
    y: float
    angle: float
    words: list[str]


@dataclass
class HuricFrameElement:
    frame: str
    type: str
    tokens: list[int]
    head: int | None


@dataclass
class HuricExample:
    id: str
    path: Path
    sentence: str
    tokens: dict[int, str]
    frames: list[HuricFrameElement]
    entities: list[HuricEntity]
    groundings: dict[int, str] = field(default_factory=dict)

    def text(self, ids: list[int]) -> str:
        return " ".join(self.tokens[i] for i in sorted(ids) if i in self.tokens)


def read_huric(path: str | Path) -> HuricExample:
    """One ``.hrc`` file. \\raises KnowbotError naming the file when it is not HuRIC XML."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise KnowbotError(f"not a HuRIC example ({e})", path=str(path)) from None
    cmd = root.find("commands/command")
    if root.tag != "huricExample" or cmd is None:
        raise KnowbotError("not a HuRIC example (no huricExample/commands/command)", path=str(path))
    toks = {int(t.get("id")): t.get("surface", "") for t in cmd.iterfind("tokens/token")}
    fes = []
    for fr in cmd.iterfind("semantics/frames/frame"):
        for fe in fr.iterfind("frameElements/frameElement"):
            ids = [int(t.get("id")) for t in fe.iterfind("token")]
            head = fe.get("semanticHead")
            fes.append(HuricFrameElement(fr.get("name", ""), fe.get("type", ""), ids,
                                         int(head) if head and head.isdigit() else None))
    ents = []
    for e in root.iterfind("semanticMap/entities/entity"):
        words: list[str] = []
        for a in e.iterfind("attributes/attribute"):
            if a.get("name") == "lexical_references":
                words = [v.text.replace("_", " ") for v in a.iterfind("value") if v.text]
        c = e.find("coordinate")
        x, y, ang = ((float(c.get("x", 0)), float(c.get("y", 0)), float(c.get("angle", 0)))
                     if c is not None else (0.0, 0.0, 0.0))
        ents.append(HuricEntity(e.get("atom", ""), e.get("type", ""), x, y, ang, words))
    gr = {int(g.get("tokenId")): g.get("atom", "") for g in root.iterfind("lexicalGroundings/lexicalGrounding")}
    sentence = (cmd.findtext("sentence") or "").strip()
    return HuricExample(root.get("id", path.stem), path, sentence, toks, fes, ents, gr)
