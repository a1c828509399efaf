"""Plan text (PNPgen's plan language) and execution rules (``.er``), compiled to Petri Net Plans.

Plan text::

    plan   := item (';' item)*                  # ';' at the end is allowed; '#' starts a comment
    item   := ACTION ['|' SECONDS] ['*']        # goto_printer, say_hello|30 (timed), lookForPerson*
            | '<' COND '?' plan (':' COND '?' plan)* '>'     # conditional branches
            | '{' plan '}' ('||' '{' plan '}')+ # parallel branches (fork, then join)
            | LABEL_NAME                        # a word starting with LABEL names the current place
            | 'GOTO' LABEL_NAME                 # jump (ends the branch)
            | '!' '*if*' COND '*do*' recovery '!'   # an execution rule for the item before it

Example: ``a; b; <c ? p : (not c) ? q>; {a; b} || {c; d}``. The place after the last item is the goal.
``a|N`` runs ``a`` and ``wait_N`` in parallel; whichever ends first interrupts the other (PNPgen's timed
actions; when both end in the same step, a join goes on). An action marked ``*`` in a recovery gets the execution rules too.

Execution rules, one per line::

    *if* COND *during* ACTION *do* r1; r2; ...; FINAL

apply to every occurrence of ACTION (matched on the base name: ``goto`` matches ``goto_printer``): an
interrupt ``ACTION.interrupt [COND]`` leaves the execution place (``action_failed`` as COND makes it an
``ACTION.fail`` transition instead), runs the recovery actions r1, r2, ..., then FINAL: ``skip_action``
(continue after the action), ``restart_action``, ``restart_plan``, ``fail_plan`` (a fail place),
``goal`` (a goal place) or ``GOTO LABEL``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Union

from knowbot.errors import KnowbotError
from knowbot.pnp.builder import PlanBuilder
from knowbot.pnp.conditions import Condition, ConditionSyntaxError, parse_condition
from knowbot.pnp.plan import Plan

FINALS = ("skip_action", "restart_action", "restart_plan", "fail_plan", "goal")
_ACTION = re.compile(r"^([A-Za-z0-9_@.\-]+)(?:\|(\d+))?(\*)?$")
_SPECIAL = set(";<>{}!?:")


# ---- syntax tree ------------------------------------------------------------------------------------
@dataclass
class Act:
    name: str
    timeout: int | None = None
    star: bool = False
    line: int = 0


@dataclass
class Branches:
    branches: list[tuple[Condition, "Seq"]]
    line: int = 0


@dataclass
class Parallel:
    branches: list["Seq"]
    line: int = 0


@dataclass
class Label:
    name: str
    line: int = 0


@dataclass
class Goto:
    name: str
    line: int = 0


@dataclass
class Rule:
    """An execution rule: during ``action`` (None: the item before it), if ``condition`` then ``recovery``
    then ``final``."""
    condition: Condition | None  # None: action_failed
    action: str | None
    recovery: list[Act]
    final: str
    line: int = 0


Item = Union[Act, Branches, Parallel, Label, Goto, Rule]


@dataclass
class Seq:
    items: list[Item] = field(default_factory=list)


class PlanSyntaxError(KnowbotError):
    """Plan text or execution rules that do not parse; the message gives line and column."""


# ---- parser -----------------------------------------------------------------------------------------
class _Parser:
    def __init__(self, text: str, path: str | None) -> None:
        # comments: '#' to the end of the line (not inside !...! rules, which have none)
        self.src = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
        self.path = path
        self.i = 0

    def where(self, i: int | None = None) -> tuple[int, int]:
        i = self.i if i is None else i
        line = self.src.count("\n", 0, i) + 1
        col = i - (self.src.rfind("\n", 0, i) + 1) + 1
        return line, col

    def error(self, problem: str, i: int | None = None) -> PlanSyntaxError:
        line, col = self.where(i)
        return PlanSyntaxError(f"{problem} (line {line}, column {col})", path=self.path)

    def ws(self) -> None:
        while self.i < len(self.src) and self.src[self.i].isspace():
            self.i += 1

    def peek(self) -> str:
        return self.src[self.i] if self.i < len(self.src) else ""

    def parse(self) -> Seq:
        seq = self.seq(stops="")
        self.ws()
        if self.i < len(self.src):
            raise self.error(f"unexpected {self.peek()!r}")
        return seq

    def seq(self, stops: str) -> Seq:
        items: list[Item] = []
        while True:
            self.ws()
            c = self.peek()
            if not c or c in stops:
                return Seq(items)
            if c == ";":
                self.i += 1
                continue
            items.append(self.item())
            self.ws()
            c = self.peek()
            if c == ";":
                self.i += 1
            elif c and c not in stops and c != "!":
                raise self.error(f"expected ';' before {c!r}")

    def item(self) -> Item:
        start = self.i
        line = self.where()[0]
        c = self.peek()
        if c == "<":
            self.i += 1
            return self.branches(start, line)
        if c == "{":
            return self.parallel(line)
        if c == "!":
            end = self.src.find("!", self.i + 1)
            if end < 0:
                raise self.error("execution rule '!' is not closed by '!'", start)
            text = self.src[self.i + 1:end]
            self.i = end + 1
            return parse_rule(text, path=self.path, line=line, inline=True)
        if c in _SPECIAL or c == "|" or c == "}":
            raise self.error(f"unexpected {c!r}")
        j = self.i
        while j < len(self.src) and self.src[j] not in _SPECIAL and self.src[j] != "}":
            j += 1
        word = " ".join(self.src[self.i:j].split())
        self.i = j
        if word.startswith("GOTO"):
            target = word[4:].strip()
            if not target or " " in target:
                raise self.error("GOTO needs one label name", start)
            return Goto(target, line)
        if word.startswith("LABEL"):
            if " " in word:
                raise self.error(f"label {word!r} must be one word", start)
            return Label(word, line)
        m = _ACTION.match(word)
        if not m:
            raise self.error(f"{word!r} is not an action (a name of letters, digits, _ @ . -, then "
                             f"optional |SECONDS and *)", start)
        return Act(m.group(1), int(m.group(2)) if m.group(2) else None, bool(m.group(3)), line)

    def branches(self, start: int, line: int) -> Branches:
        out: list[tuple[Condition, Seq]] = []
        while True:
            self.ws()
            j, depth = self.i, 0
            while j < len(self.src):
                ch = self.src[j]
                if ch in "([":
                    depth += 1
                elif ch in ")]":
                    depth -= 1
                elif depth == 0 and ch in "?>;:":
                    break
                j += 1
            if j >= len(self.src) or self.src[j] != "?":
                raise self.error("expected 'CONDITION ?' in a conditional branch", self.i)
            ctext = self.src[self.i:j]
            cl, cc = self.where()
            try:
                cond = parse_condition(ctext, where=f"line {cl}, column {cc}", path=self.path)
            except ConditionSyntaxError as e:
                raise PlanSyntaxError(e.problem, path=self.path, field=e.field) from None
            if cond is None:
                raise self.error("empty condition before '?'")
            self.i = j + 1
            body = self.seq(stops=":>")
            out.append((cond, body))
            c = self.peek()
            if c == ":":
                self.i += 1
                continue
            if c == ">":
                self.i += 1
                return Branches(out, line)
            raise self.error("conditional branches opened here are not closed by '>'", start)

    def parallel(self, line: int) -> Parallel:
        out: list[Seq] = []
        while True:
            self.ws()
            if self.peek() != "{":
                raise self.error("expected '{' to start a parallel branch")
            open_at = self.i
            self.i += 1
            body = self.seq(stops="}")
            if self.peek() != "}":
                raise self.error("'{' is not closed by '}'", open_at)
            self.i += 1
            out.append(body)
            self.ws()
            if self.src.startswith("||", self.i):
                self.i += 2
                continue
            if len(out) < 2:
                raise self.error("a parallel block needs at least two branches: {a} || {b}", open_at)
            return Parallel(out, line)


def parse_plan_text(text: str, *, path: str | None = None) -> Seq:
    """Parses plan text. \\raises PlanSyntaxError with line and column."""
    return _Parser(text, path).parse()


_RULE_SPLIT = re.compile(r"\*[^ *]*\*")


def parse_rule(text: str, *, path: str | None = None, line: int = 0, inline: bool = False) -> Rule:
    """Parses ``*if* C *during* A *do* r1; ...; FINAL`` (``*during* A`` is left out in inline rules)."""
    def fail(problem: str) -> PlanSyntaxError:
        return PlanSyntaxError(problem, path=path, field=f"line {line}" if line else None)

    keys = _RULE_SPLIT.findall(text)
    parts = [p.strip() for p in _RULE_SPLIT.split(text)]
    want = ["*if*", "*do*"] if inline else ["*if*", "*during*", "*do*"]
    if keys != want or parts[0]:
        raise fail(f"execution rule {text.strip()!r} is not of the form "
                   + ("!*if* CONDITION *do* RECOVERY!" if inline else "*if* CONDITION *during* ACTION *do* RECOVERY"))
    ctext = parts[1]
    action = None if inline else parts[2]
    rec = parts[-1]
    if not ctext:
        raise fail("execution rule without a condition")
    if not inline and (not action or not re.match(r"^[A-Za-z0-9_@.\-]+$", action or "")):
        raise fail(f"execution rule: {action!r} is not an action name")
    cond: Condition | None
    if ctext == "action_failed":
        cond = None
    else:
        try:
            cond = parse_condition(ctext, where=f"line {line}" if line else None, path=path)
        except ConditionSyntaxError as e:
            raise PlanSyntaxError(e.problem, path=path, field=e.field) from None
    steps = [s.strip() for s in rec.split(";") if s.strip()]
    if not steps:
        raise fail("execution rule without a recovery (end it with skip_action, restart_action, restart_plan, "
                   "fail_plan, goal or GOTO LABEL)")
    final = " ".join(steps[-1].split())
    if final not in FINALS and not (final.startswith("GOTO ") and len(final.split()) == 2):
        raise fail(f"the recovery must end with one of {', '.join(FINALS)} or GOTO LABEL, not {final!r}")
    recovery = []
    for s in steps[:-1]:
        m = _ACTION.match(s)
        if not m:
            raise fail(f"recovery step {s!r} is not an action")
        recovery.append(Act(m.group(1), int(m.group(2)) if m.group(2) else None, bool(m.group(3)), line))
    return Rule(cond, action, recovery, final, line)


def parse_rules(text: str, *, path: str | None = None) -> list[Rule]:
    """Parses an ``.er`` file: one rule per line, ``#`` comments. \\raises PlanSyntaxError with the line."""
    rules = []
    for n, raw in enumerate(text.splitlines(), 1):
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        rules.append(parse_rule(s, path=path, line=n))
    return rules


# ---- compiler ---------------------------------------------------------------------------------------
@dataclass
class _Site:
    """Where an action occurrence sits, for execution rules."""
    name: str
    base: str
    input: str    # input place (restart_action goes back here)
    exec: str     # execution place (interrupts leave from here)
    output: str   # place after the action (skip_action goes here)
    wait_exec: str | None = None  # timed actions: the wait's execution place


class _Compiler:
    def __init__(self, name: str, path: str | None) -> None:
        self.b = PlanBuilder(name)
        self.path = path
        self.labels: dict[str, str] = {}
        self.defined: set[str] = set()
        self.gotos: list[Goto] = []
        self.sites: list[_Site] = []
        self.starred: list[_Site] = []

    def error(self, problem: str, line: int) -> KnowbotError:
        return PlanSyntaxError(problem, path=self.path, field=f"line {line}" if line else None)

    def label_place(self, name: str) -> str:
        if name not in self.labels:
            self.labels[name] = self.b.place(name)
        return self.labels[name]

    def act(self, a: Act, at: str, collect: list[_Site]) -> str:
        b = self.b
        if a.timeout is None:
            h = b.action(a.name, at)
            site = _Site(a.name, a.name.split("_")[0] or a.name, at, h.exec, h.output)
        else:
            fork = b.transition("", after=at)
            b.arc(at, fork)
            r = b._grid[fork][1]
            p1 = b.place("", at=(b._grid[fork][0] + 1, r))
            p2 = b.place("", at=(b._grid[fork][0] + 1, r + 1))
            b.arc(fork, p1)
            b.arc(fork, p2)
            h1 = b.action(a.name, p1)
            wait = f"wait_{a.timeout}"
            h2 = b.action(wait, p2)
            po = b.place("", after=h1.output)
            ti_wait = b.transition(f"{wait}.interrupt", after=h1.output)  # the action ended first
            b.arc(h2.exec, ti_wait)
            b.arc(h1.output, ti_wait)
            b.arc(ti_wait, po)
            ti_act = b.transition(f"{a.name}.interrupt", after=h1.output, row=r + 1)  # the wait ended first
            b.arc(h1.exec, ti_act)
            b.arc(h2.output, ti_act)
            b.arc(ti_act, po)
            both = b.transition("", after=h1.output, row=r + 2)  # both ended in the same step
            b.arc(h1.output, both)
            b.arc(h2.output, both)
            b.arc(both, po)
            site = _Site(a.name, a.name.split("_")[0] or a.name, at, h1.exec, po, wait_exec=h2.exec)
        if a.star or collect is self.sites:
            (self.sites if collect is self.sites else self.starred).append(site)
        self.last_site = site
        return site.output

    def seq(self, s: Seq, at: str | None, collect: list[_Site]) -> str | None:
        p = at
        for item in s.items:
            if p is None and not isinstance(item, Label):
                raise self.error("nothing leads here: after a GOTO the next item must be a LABEL",
                                 getattr(item, "line", 0))
            p = self.item(item, p, collect)
        return p

    def item(self, it: Item, at: str | None, collect: list[_Site]) -> str | None:
        b = self.b
        if isinstance(it, Act):
            assert at is not None
            return self.act(it, at, collect)
        if isinstance(it, Label):
            if it.name in self.defined:
                raise self.error(f"label {it.name} is defined twice", it.line)
            self.defined.add(it.name)
            lp = self.label_place(it.name)
            if at is not None:
                b.connect(at, lp)
            return lp
        if isinstance(it, Goto):
            assert at is not None
            self.gotos.append(it)
            b.connect(at, self.label_place(it.name))
            return None
        if isinstance(it, Branches):
            assert at is not None
            starts = b.branch(at, [c for c, _ in it.branches])
            ends = [self.seq(body, st, collect) for (_, body), st in zip(it.branches, starts)]
            live = [e for e in ends if e is not None]
            if not live:
                return None
            m = b.place("", after=max(live, key=lambda e: b._grid[e][0]))
            for e in live:
                b.connect(e, m)
            return m
        if isinstance(it, Parallel):
            assert at is not None
            starts = b.fork(at, len(it.branches))
            ends = []
            for body, st in zip(it.branches, starts):
                e = self.seq(body, st, collect)
                if e is None:
                    raise self.error("a parallel branch cannot end with GOTO (the join would wait for it)", it.line)
                ends.append(e)
            return b.join(ends)
        if isinstance(it, Rule):
            if not self.sites and not self.starred:
                raise self.error("an execution rule !...! must follow an action", it.line)
            self.apply(it, self.last_site)
            return at
        raise AssertionError(it)

    def apply(self, rule: Rule, site: _Site) -> None:
        b = self.b
        entry = b.place("", after=site.exec)
        if rule.condition is None:
            t = b.transition(f"{site.name}.fail", after=site.exec)
        else:
            t = b.transition(f"{site.name}.interrupt [{rule.condition.text()}]", after=site.exec)
        b.arc(site.exec, t)
        if site.wait_exec is not None:
            b.arc(site.wait_exec, t)
        b.arc(t, entry)
        end: str | None = entry
        for a in rule.recovery:
            assert end is not None
            end = self.act(a, end, self.starred if a.star else [])
        assert end is not None
        f = rule.final
        if f == "fail_plan":
            b.fail(end)
        elif f == "goal":
            b.goal(end)
        elif f == "restart_plan":
            b.connect(end, b.init)
        elif f == "restart_action":
            b.connect(end, site.input)
        elif f == "skip_action":
            b.connect(end, site.output)
        else:
            target = f.split()[1]
            self.gotos.append(Goto(target, rule.line))
            b.connect(end, self.label_place(target))

    def finish(self, end: str | None, rules: list[Rule]) -> Plan:
        b = self.b
        if end is not None:
            if end == b.init:
                raise self.error("the plan is empty", 0)
            b.goal(end)
        # Rules apply to every occurrence, in plan order, then to the starred recovery actions they add.
        done = 0
        work = list(self.sites)
        while done < len(work):
            site = work[done]
            done += 1
            for r in rules:
                if r.action in (site.name, site.base):
                    before = len(self.starred)
                    self.apply(r, site)
                    work.extend(self.starred[before:])
        for g in self.gotos:
            if g.name not in self.defined:
                raise self.error(f"GOTO {g.name}: no such LABEL in the plan", g.line)
        return b.build()


def compile_plan(text: str, name: str, *, rules: str | list[Rule] | None = None, path: str | None = None,
                 rules_path: str | None = None) -> Plan:
    """Compiles plan text (and execution rules, as text or parsed) into a :class:`Plan`.

    Raises:
        PlanSyntaxError: syntax errors (line and column), GOTO to a missing label, an empty plan.
    """
    seq = parse_plan_text(text, path=path)
    rl = parse_rules(rules, path=rules_path) if isinstance(rules, str) else list(rules or [])
    c = _Compiler(name, path)
    end = c.seq(seq, c.b.init, c.sites)
    plan = c.finish(end, rl)
    plan.path = path
    return plan


def compile_plan_file(path: str | Path, rules: str | Path | None = None) -> Plan:
    """Compiles ``NAME.plan`` with ``rules`` (default: ``NAME.er`` beside it, if it exists)."""
    from knowbot.pnp.pnml import plan_name_from_path

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise KnowbotError(f"cannot read the plan: {getattr(e, 'strerror', None) or e}", path=str(p)) from None
    rp = Path(rules) if rules is not None else p.with_suffix(".er")
    rtext = None
    if rules is not None or rp.is_file():
        try:
            rtext = rp.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise KnowbotError(f"cannot read the execution rules: {getattr(e, 'strerror', None) or e}",
                               path=str(rp)) from None
    return compile_plan(text, plan_name_from_path(p), rules=rtext, path=str(p),
                        rules_path=str(rp) if rtext is not None else None)
