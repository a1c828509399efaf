"""The teaching dialogue in text (thesis Fig. 4.10): the user gives steps one by one, the robot says what
it will do, proposes completions from its library (Autocomplete), demonstrates them, asks for the open
parameters with suggested values, and at the end adds the task to the library.

Steps the user may type::

    open_gripper left                  a primitive and its parameters, in order (or name=value)
    set arm angle left 80              words of a primitive's name may be spaced; "to", "degrees" ... are ignored
    display message Hello there        a text parameter takes the rest of the line (quotes allowed)
    if detect_landmark 3               a Conditional: the steps that follow are its true branch
    else                               its false branch
    while detect_landmark 2            a Loop: the steps that follow are its body
    end                                closes the innermost if / while
    show                               the task so far;  help;  done (finish and save);  quit (drop it)

Example::

    dialogue = TeachingDialogue(library, read=input, write=print)
    task = dialogue.run()
"""
from __future__ import annotations

import shlex
from dataclasses import dataclass, field
from typing import Any, Callable

from knowbot.errors import KnowbotError
from knowbot.tasks.autocomplete import Autocompleter, Proposal
from knowbot.tasks.builder import Command, TaskBuilder
from knowbot.tasks.catalogue import Catalogue, Primitive
from knowbot.tasks.execution import SimulatedRobot, execute
from knowbot.tasks.generalize import TaskLibrary, expand_references
from knowbot.tasks.graph import InstructionGraph, InstructionType

FILLER = {"to", "at", "with", "degrees", "degree", "times", "the", "my", "your", "on", "for", "of", "and",
          "please", "arm", "gripper", "landmark", "location", "message"}
YES = {"y", "yes", "ok", "okay", "sure", "yes please", "please do"}
HELP = __doc__.split("Steps the user may type::")[1].split("Example::")[0].rstrip()


def parse_step(line: str, catalogue: Catalogue) -> Command:
    """Reads one typed step as a teaching command. \\raises KnowbotError saying what is wrong."""
    try:
        words = shlex.split(line)
    except ValueError as e:
        raise KnowbotError(f"cannot read that ({e}): check the quotes") from None
    if not words:
        raise KnowbotError("say a step, or 'help'")
    head = words[0].lower()
    if head in ("else", "end") and len(words) == 1:
        return Command(head)
    op = "do"
    if head in ("if", "while", "until"):
        op = {"if": "if", "while": "while", "until": "until"}[head]
        words = words[1:]
    while words and words[0].lower() in ("please", "now", "then"):
        words = words[1:]
    prim, rest = _primitive(words, catalogue)
    want = "sensing" if op in ("if", "while") else "action"
    if prim.kind != want:
        raise KnowbotError(f"{prim.name} is a{'n' if prim.kind == 'action' else ''} {prim.kind} primitive: "
                           + ("use it with 'if' or 'while'" if prim.kind == "sensing" else "'if' and 'while' "
                              "need a sensing primitive"))
    return Command(op, prim.name, _params(prim, rest, catalogue))


def _primitive(words: list[str], catalogue: Catalogue) -> tuple[Primitive, list[str]]:
    low = [w.lower() for w in words]
    for n in range(len(low), 0, -1):
        name = "_".join(low[:n])
        if name in catalogue.primitives:
            return catalogue.primitives[name], words[n:]
    raise KnowbotError(f"I do not know how to {' '.join(words[:3])!r} (I know: "
                       f"{', '.join(sorted(catalogue.primitives))})")


def _params(prim: Primitive, rest: list[str], catalogue: Catalogue) -> dict[str, Any]:
    out: dict[str, Any] = {}
    positional = []
    for w in rest:
        if "=" in w and w.split("=", 1)[0] in prim.param_names:
            k, v = w.split("=", 1)
            out[k] = catalogue.types[dict(prim.params)[k]].parse(v)
        else:
            positional.append(w)
    todo = [(n, t) for n, t in prim.params if n not in out]
    if todo and catalogue.types[todo[-1][1]].text:
        # a text parameter takes what the others leave
        i = 0
        for n, t in todo[:-1]:
            while i < len(positional) and positional[i].lower() in FILLER:
                i += 1
            if i >= len(positional):
                break
            out[n] = catalogue.types[t].parse(positional[i])
            i += 1
        if positional[i:]:
            out[todo[-1][0]] = " ".join(positional[i:])
    else:
        words = [w for w in positional if w.lower() not in FILLER]
        if len(words) > len(todo):
            raise KnowbotError(f"{prim.name} takes {len(prim.params)} parameter(s) "
                               f"({', '.join(prim.param_names) or 'none'}); '{' '.join(words[len(todo):])}' is extra")
        for (n, t), w in zip(todo, words):
            out[n] = catalogue.types[t].parse(w)
    missing = [n for n in prim.param_names if n not in out]
    if missing:
        types = ", ".join(f"{n} ({catalogue.types[dict(prim.params)[n]].describe()})" for n in missing)
        raise KnowbotError(f"{prim.name} needs {types}")
    return out


@dataclass
class TeachingDialogue:
    """The dialogue of Fig. 4.10 over text (see the module's docstring).

    Args:
        library: the task library (its GIGs are proposed; the new task is added to it).
        read: returns the user's next line, or None at the end of the input.
        write: prints one line of the robot's.
        tau: τ for autocompletion; random_state: seed for tie breaks and suggestions.
        name: the task's name (asked for at the end otherwise).
        echo: also write the user's lines (``U: ...``), for a transcript of piped input.
    """
    library: TaskLibrary
    read: Callable[[str], str | None]
    write: Callable[[str], None]
    tau: float = 0.3
    random_state: int = 0
    name: str | None = None
    echo: bool = False
    steps: int = field(default=0, init=False)
    saved: int = field(default=0, init=False)
    proposals: list[tuple[str, bool]] = field(default_factory=list, init=False)

    def __post_init__(self) -> None:
        if self.library.catalogue is None:
            raise KnowbotError("the teaching dialogue needs a library with a primitive catalogue")
        self.catalogue: Catalogue = self.library.catalogue
        self.completer = Autocompleter(self.library, tau=self.tau, random_state=self.random_state)

    def _say(self, text: str) -> None:
        self.write(f"R: {text}")

    def _ask(self, prompt: str) -> str | None:
        line = self.read(prompt)
        if line is not None:
            line = line.strip()
            if self.echo:
                self.write(f"U: {line}")
        return line

    def _yes(self, question: str) -> bool:
        self._say(question)
        ans = self._ask("U: ")
        return ans is not None and ans.lower().rstrip(".!") in YES

    def run(self) -> InstructionGraph | None:
        """Runs the dialogue; returns the task learned (None when the user quits)."""
        b = TaskBuilder(self.name or "task", self.catalogue.robot)
        self._say("Teach me a task one step at a time ('help' lists what I understand, 'done' ends it).")
        self._say("What should I do first?")
        while True:
            line = self._ask("U: ")
            if line is None or line.lower() in ("done", "finish", "that's all", "that is all"):
                break
            low = line.lower()
            if low in ("quit", "exit", "cancel"):
                self._say("Ok, I will forget this task.")
                return None
            if low == "help":
                for hl in HELP.splitlines():
                    self._say(hl.strip())
                continue
            if low == "show":
                self._show(b)
                continue
            if not line:
                continue
            try:
                cmd = parse_step(line, self.catalogue)
                vid = cmd.apply(b)
            except KnowbotError as e:
                self._say(f"Sorry, {e.problem}.")
                continue
            if vid is None:
                self._say("Ok, and otherwise?")
                continue
            self.steps += 1
            self._say(self._confirm(b, cmd))
            self._autocomplete(b)
        if not b.order:
            self._say("You taught me no steps: there is nothing to learn.")
            return None
        return self._finish(b)

    def _confirm(self, b: TaskBuilder, cmd: Command) -> str:
        if cmd.op == "end":
            return "Ok, that ends it. What should I do next?"
        sentence = self.catalogue.primitive(cmd.action).sentence(cmd.params)
        if cmd.op == "if":
            return f"If I {sentence} successfully, what should I do?"
        if cmd.op == "while":
            return f"While I {sentence} successfully, what should I do?"
        return f"I will {sentence}. What should I do next?"

    def _autocomplete(self, b: TaskBuilder) -> None:
        prop = self.completer.observe(b)
        if prop is None:
            return
        g = prop.gig
        self._say(f"I think you are teaching me something similar to: {g.name}.")
        if not self._yes("Can I demonstrate it to you?"):
            self.completer.reject(prop)
            self.proposals.append((g.name, False))
            self._say("Ok, what should I do next?")
            return
        self._demonstrate(prop)
        if not self._yes("Would you like to use it?"):
            self.completer.reject(prop)
            self.proposals.append((g.name, False))
            self._say("Ok, what should I do next?")
            return
        bindings = dict(prop.suggestion)
        taught = set(range(1, prop.matched + 1))
        for p in g.open_params:
            if p.vertex in taught:
                continue  # the user gave it already
            bindings[p.key] = self._ask_param(prop, p.vertex, p.name, p.type, bindings[p.key])
        self.completer.accept(prop, b, bindings)
        self.saved += prop.remaining
        self.proposals.append((g.name, True))
        self._say(f"Ok, I will use {g.name}. What should I do next?")

    def _demonstrate(self, prop: Proposal) -> None:
        g = prop.gig
        inst = g.instantiate(prop.suggestion, self.catalogue)
        open_ = {(p.vertex, p.name) for p in g.open_params}
        robot = SimulatedRobot(self.catalogue)
        execute(inst, robot, max_steps=200)  # the demonstration runs on the simulated robot
        for k, v in enumerate(inst.vertices):
            if v.type is InstructionType.NOOP:
                continue
            first = "First" if k == 0 else ("Then" if k < prop.matched else "Now")
            sentence = self.catalogue.primitive(v.action).sentence(v.params)
            mark = " (open)" if any((v.id, n) in open_ for n in v.params) and k >= prop.matched else ""
            if v.type is InstructionType.CONDITIONAL:
                sentence = f"{sentence} and if I succeed"
            elif v.type is InstructionType.LOOP:
                sentence = f"{sentence} and repeat while I succeed"
            self._say(f"{first} I will {sentence}{mark}.")
        self._say("This is my full suggestion.")

    def _ask_param(self, prop: Proposal, vertex: int, name: str, ptype: str, suggestion: Any) -> Any:
        v = prop.gig.graph.vertex(vertex)
        t = self.catalogue.types.get(ptype)
        for _ in range(3):
            self._say(f"What should the {name} of step {vertex} ({v.action}) be? [{suggestion}]")
            ans = self._ask("U: ")
            if not ans:
                return suggestion
            try:
                return t.parse(ans) if t is not None else ans
            except KnowbotError as e:
                self._say(f"Sorry, {e.problem}.")
        self._say(f"I will use {suggestion}.")
        return suggestion

    def _show(self, b: TaskBuilder) -> None:
        if not b.order:
            self._say("The task has no steps yet.")
        for vid in b.order:
            v = b.vertices[vid]
            if v.type is InstructionType.NOOP:
                self._say(f"{vid}. (end)")
            elif v.type is InstructionType.REFERENCE:
                self._say(f"{vid}. {v.action} {dict(v.params)}")
            else:
                self._say(f"{vid}. {v.type.value} {self.catalogue.primitive(v.action).sentence(v.params)}")

    def _finish(self, b: TaskBuilder) -> InstructionGraph:
        name = self.name
        if name is None:
            self._say("What should I call this task?")
            ans = self._ask("U: ")
            name = "_".join(ans.split()) if ans else ""
        taken = {t.name for t in self.library.tasks_} | {g.name for g in self.library.index_entries()}
        base = name or f"task_{len(self.library.tasks_) + 1}"
        name, k = base, 2
        while name in taken:
            name, k = f"{base}_{k}", k + 1
        b.name = name
        ig = b.finish()
        ig = InstructionGraph(name, ig.vertices, ig.edges, ig.initial, ig.robot)
        expanded = expand_references(ig, self.library.targets())
        self.library.add(expanded)
        self._say(f"I have learned {name}: {len(expanded)} steps, {self.saved} of them autocompleted. "
                  f"My library has {len(self.library.tasks_)} tasks and {len(self.library)} generalised tasks.")
        return ig
