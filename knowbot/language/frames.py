"""Frames and frame elements (FrameNet, as in HuRIC): the meaning of an utterance."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class FrameElement:
    """A frame element: its type (Goal, Theme, ...), its words and their token span (0-based, inclusive),
    and the index of its semantic head token."""
    type: str
    text: str
    first: int
    last: int
    head: int | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.type, "text": self.text, "tokens": [self.first, self.last], "head": self.head}


@dataclass
class Frame:
    """A frame: name, lexical unit (the words that evoke it, with their span), elements, and a score
    (higher is better; frames of one utterance are ranked by it)."""
    name: str
    lexical_unit: str
    lu_span: tuple[int, int]
    elements: list[FrameElement] = field(default_factory=list)
    score: float = 0.0
    grammar: str = "command"

    def element(self, type_: str) -> FrameElement | None:
        return next((e for e in self.elements if e.type == type_), None)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "lexical_unit": self.lexical_unit, "lu_tokens": list(self.lu_span),
                "elements": [e.to_dict() for e in self.elements], "score": round(self.score, 3),
                "grammar": self.grammar}
