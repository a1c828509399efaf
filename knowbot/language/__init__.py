"""Spoken commands (thesis §3.5.2, §4.1.1, §5.1.1): grammars whose rules carry semantic output, frames
with typed frame elements, a lexicon generated from the knowledge base's taxonomy, contextual grammars
chosen by the PNP context places, and their JSGF export for the speech recogniser.

Public API: :func:`parse`, :class:`Parser`, :class:`Lexicon`, :class:`Frame`, :class:`FrameElement`,
:func:`tokenize`, :func:`active_grammars`, :func:`to_jsgf`, :func:`command_grammar`.
"""
from knowbot.language.frames import Frame, FrameElement
from knowbot.language.grammar import GRAMMARS, RULES, FrameRule, Grammar, Role, active_grammars
from knowbot.language.jsgf import command_grammar, to_jsgf
from knowbot.language.lexicon import Lexicon
from knowbot.language.parse import Parser, default_parser, parse, tokenize

__all__ = ["Frame", "FrameElement", "FrameRule", "GRAMMARS", "Grammar", "Lexicon", "Parser", "RULES", "Role",
           "active_grammars", "command_grammar", "default_parser", "parse", "to_jsgf", "tokenize"]
