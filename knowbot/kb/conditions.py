"""The knowledge base's answers as PNP conditions (thesis §3.4.3, §3.4.4): KB_OK, KB_NONE, KB_MULTI
after a grounding, KB_OK and KB_Conflict after a memorize."""
from __future__ import annotations

from typing import Any

from knowbot.kb.knowledge_base import Grounding, KnowledgeBase, MemorizeResult


class KBConditions:
    """Runs the knowledge-base queries of a behaviour and answers its condition atoms from the last one.

    ``holds(atom)`` returns True/False for the KB atoms and None for atoms it does not answer, so it
    can be chained with other condition checkers.
    """

    ATOMS = ("KB_OK", "KB_NONE", "KB_MULTI", "KB_Conflict")

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.last: Grounding | MemorizeResult | None = None

    def ground(self, description: str, **kw: Any) -> Grounding:
        self.last = self.kb.ground(description, **kw)
        return self.last

    def memorize(self, what: str, **kw: Any) -> MemorizeResult:
        self.last = self.kb.memorize(what, **kw)
        return self.last

    def holds(self, atom: str) -> bool | None:
        if atom not in self.ATOMS:
            return None
        r = self.last
        if r is None:
            return False
        if isinstance(r, Grounding):
            return {"KB_OK": r.status == "OK", "KB_NONE": r.status == "NONE",
                    "KB_MULTI": r.status == "MULTI", "KB_Conflict": False}[atom]
        return {"KB_OK": r.status in ("added", "duplicate", "resolved"), "KB_Conflict": r.status == "conflict",
                "KB_NONE": False, "KB_MULTI": False}[atom]
