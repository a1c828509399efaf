"""Conditions of Petri Net Plans: prefix boolean expressions over atoms, and the checkers that answer atoms.

The syntax is the original PNP library's: ``(and a (not b))``, ``(or a b c)``, ``(not a)``, a bare atom
``a``; square brackets act as parentheses (``[and a b]``), ``!``/``&&``/``||`` are synonyms of
``not``/``and``/``or``, ``true``/``false`` are constants. At the top level the parentheses may be left out:
``not obstacle`` is ``(not obstacle)``. An atom is any run of characters other than blanks and brackets
(``personhere``, ``timeout_B_3``, ``goto.finished``).

A :class:`ConditionChecker` answers atoms (the knowledge base, in practice); ``None`` means it does not
know the atom. Example::

    >>> c = parse_condition("(and a (not b))")
    >>> c.evaluate(DictConditions({"a": True, "b": False}).holds)
    True
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Protocol, Sequence, runtime_checkable

from knowbot.errors import KnowbotError

OPERATORS = {"not": "not", "!": "not", "and": "and", "&&": "and", "or": "or", "||": "or"}
CONSTANTS = {"true": True, "false": False}


@runtime_checkable
class ConditionChecker(Protocol):
    """Answers condition atoms: True, False, or None when it does not know the atom."""

    def holds(self, atom: str) -> bool | None:
        """Whether ``atom`` holds now; None when this checker does not answer it."""
        ...


@dataclass
class DictConditions:
    """A fixed truth assignment, e.g. read from ``--conditions FILE.json``.

    Args:
        values: atom -> truth value.
        default: the answer for atoms not in ``values``: False, True, or None (unanswered).
    """
    values: dict[str, bool]
    default: bool | None = None

    def holds(self, atom: str) -> bool | None:
        v = self.values.get(atom)
        return self.default if v is None else v

    def set(self, atom: str, value: bool) -> None:
        """Changes one atom (for simulations and tests that change the world between steps)."""
        self.values[atom] = value


@dataclass
class ChainConditions:
    """Asks several checkers in order; the first answer that is not None wins."""
    checkers: Sequence[ConditionChecker]

    def holds(self, atom: str) -> bool | None:
        for c in self.checkers:
            v = c.holds(atom)
            if v is not None:
                return v
        return None


def as_checker(conditions: ConditionChecker | Mapping[str, bool] | None) -> ConditionChecker | None:
    """A checker from a checker, a mapping (unlisted atoms unanswered) or None."""
    if conditions is None or isinstance(conditions, ConditionChecker):
        return conditions  # type: ignore[return-value]
    if isinstance(conditions, Mapping):
        return DictConditions({str(k): bool(v) for k, v in conditions.items()})
    raise KnowbotError(f"conditions must be a ConditionChecker or a mapping, not {type(conditions).__name__}")


# ---- expressions ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Condition:
    """A parsed condition: ``op`` is "atom", "const", "not", "and" or "or"."""
    op: str
    atom: str = ""
    value: bool = False
    args: tuple["Condition", ...] = ()

    def atoms(self) -> list[str]:
        """The atoms, in order of first appearance."""
        out: list[str] = []
        self._atoms(out)
        return out

    def _atoms(self, out: list[str]) -> None:
        if self.op == "atom":
            if self.atom not in out:
                out.append(self.atom)
        for a in self.args:
            a._atoms(out)

    def evaluate(self, answer: Callable[[str], bool]) -> bool:
        """The truth value, asking ``answer`` for each atom needed (short-circuit, left to right)."""
        if self.op == "atom":
            return bool(answer(self.atom))
        if self.op == "const":
            return self.value
        if self.op == "not":
            return not self.args[0].evaluate(answer)
        if self.op == "and":
            return all(a.evaluate(answer) for a in self.args)
        return any(a.evaluate(answer) for a in self.args)

    def compile(self, resolve: Callable[[str], Callable[[], bool]]) -> Callable[[], bool]:
        """A closure computing the value; ``resolve(atom)`` gives a zero-argument function per atom."""
        if self.op == "atom":
            return resolve(self.atom)
        if self.op == "const":
            v = self.value
            return lambda: v
        parts = [a.compile(resolve) for a in self.args]
        if self.op == "not":
            f = parts[0]
            return lambda: not f()
        if len(parts) == 2:
            f, g = parts
            return (lambda: f() and g()) if self.op == "and" else (lambda: f() or g())
        if self.op == "and":
            return lambda: all(p() for p in parts)
        return lambda: any(p() for p in parts)

    def text(self) -> str:
        """Canonical prefix text: ``(and a (not b))``."""
        if self.op == "atom":
            return self.atom
        if self.op == "const":
            return "true" if self.value else "false"
        return "(" + " ".join([self.op] + [a.text() for a in self.args]) + ")"

    def __str__(self) -> str:
        return self.text()


def atom(name: str) -> Condition:
    """The condition that is one atom."""
    return Condition("atom", atom=name)


def negate(c: Condition) -> Condition:
    """``(not c)``."""
    return Condition("not", args=(c,))


def conjunction(cs: Iterable[Condition]) -> Condition:
    """``(and c1 c2 ...)`` (or the one condition when there is one)."""
    cs = tuple(cs)
    return cs[0] if len(cs) == 1 else Condition("and", args=cs)


class ConditionSyntaxError(KnowbotError):
    """A condition that does not parse; the message says where."""


_OPEN = {"(": ")", "[": "]"}


def _tokens(text: str) -> list[tuple[str, int]]:
    out: list[tuple[str, int]] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
        elif c in "()[]":
            out.append((c, i))
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "()[]":
                j += 1
            out.append((text[i:j], i))
            i = j
    return out


def parse_condition(text: str, *, where: str | None = None, path: str | None = None) -> Condition | None:
    """Parses a condition; None for an empty one (no guard).

    Args:
        text: the condition, e.g. ``"(and a (not b))"`` or ``"not obstacle"``.
        where: what the condition belongs to (named in errors), e.g. a transition.
        path: the file it comes from (named in errors).

    Raises:
        ConditionSyntaxError: unbalanced brackets, an operator without operands, two expressions
            without an operator, ``not`` with more than one operand.
    """
    toks = _tokens(text)
    if not toks:
        return None

    def fail(problem: str, pos: int | None) -> ConditionSyntaxError:
        at = f" at character {pos + 1}" if pos is not None else " at the end"
        return ConditionSyntaxError(f"condition {text!r}: {problem}{at}", path=path, field=where)

    pos = 0

    def parse_expr() -> Condition:
        nonlocal pos
        if pos >= len(toks):
            raise fail("expected an expression", None)
        tok, at = toks[pos]
        if tok in _OPEN:
            pos += 1
            inner = parse_sequence(_OPEN[tok], at)
            return inner
        if tok in (")", "]"):
            raise fail(f"unexpected {tok!r}", at)
        if tok.lower() in OPERATORS:
            raise fail(f"operator {tok!r} outside brackets needs brackets here", at)
        pos += 1
        low = tok.lower()
        if low in CONSTANTS:
            return Condition("const", value=CONSTANTS[low])
        return Condition("atom", atom=tok)

    def parse_sequence(close: str | None, open_at: int | None) -> Condition:
        """Items up to ``close`` (or the end): an operator application or one expression."""
        nonlocal pos
        items: list[Condition] = []
        op: str | None = None
        op_at = 0
        first = True
        while True:
            if pos >= len(toks):
                if close is not None:
                    raise fail(f"bracket opened at character {open_at + 1} is not closed", None)
                break
            tok, at = toks[pos]
            if tok in (")", "]"):
                if close is None:
                    raise fail(f"unexpected {tok!r}", at)
                if tok != close:
                    raise fail(f"{tok!r} closes a bracket opened with {'(' if close == ')' else '['!r}", at)
                pos += 1
                break
            if first and tok.lower() in OPERATORS:
                op, op_at = OPERATORS[tok.lower()], at
                pos += 1
            else:
                items.append(parse_expr())
            first = False
        if op is None:
            if not items:
                raise fail("empty brackets", open_at)
            if len(items) > 1:
                raise fail("two expressions without an operator (use and/or)", open_at if open_at is not None else 0)
            return items[0]
        if not items:
            raise fail(f"{op!r} needs at least one operand", op_at)
        if op == "not":
            if len(items) != 1:
                raise fail("'not' takes exactly one operand", op_at)
            return Condition("not", args=(items[0],))
        if len(items) == 1:
            return items[0]
        return Condition(op, args=tuple(items))

    result = parse_sequence(None, None)
    return result
