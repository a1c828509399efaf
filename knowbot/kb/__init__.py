"""The spatial knowledge base in SWI-Prolog (``prolog/``), reached through one engine thread.

Public API: :class:`KnowledgeBase`, :class:`SpatialParams`, :class:`Grounding`,
:class:`MemorizeResult`, :class:`KBConditions` (the KB_* conditions of the behaviours), :func:`tokens`.
"""
from knowbot.kb.conditions import KBConditions
from knowbot.kb.knowledge_base import (DEFAULT_DOMAIN, Grounding, KnowledgeBase, MemorizeResult,
                                       SpatialParams, tokens)

__all__ = ["DEFAULT_DOMAIN", "KBConditions", "Grounding", "KnowledgeBase", "MemorizeResult", "SpatialParams", "tokens"]
