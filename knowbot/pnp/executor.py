"""The PNP executor: runs a plan step by step, with its actions, sub-plans, contexts and conditions.

Step semantics (deterministic). One step of a plan:

1. Every running action of the plan, in the order of its execution place in the plan, gets one
   ``step()`` call (a sub-plan takes one step of its own, recursively); actions that reported FINISHED
   or FAILED are not stepped again.
2. The transitions enabled at that moment are taken in increasing index order (document order in
   PNML, creation order in built or compiled plans) and each one fires if it is still enabled when its
   turn comes (an earlier firing in the same step may have taken its tokens: that is how conflicts are
   resolved, the lower index wins) and its guard holds now. Each transition fires at most once per step;
   transitions enabled by this step's firings wait for the next step.
3. Firing a transition ends (``end``/``fail``, or ``interrupt`` when the label names no such function)
   the action of each input execution place left without tokens, then starts the action of each output
   execution place that has none running. An action that loses its place any other way is interrupted:
   nothing leaks.
4. The plan has reached its goal when a goal place holds its tokens, it has failed when a fail place
   does (checked first). A sub-plan that reached its goal reports FINISHED to its parent in the same step.

An action with no implementation (not registered, not a sub-plan) finishes at once: its end transition
fires in the step after its start. A plan whose whole hierarchy consists of such actions and of guards
that need no condition checker runs entirely in C++ (``knowbot._core.petri._Machine``), with the same
semantics.

Atoms in guards: ``A.finished`` / ``A.failed`` (and ``A.x`` for an action's own conditions) are answered
by the action at the transition's input execution place; every other atom goes to the condition checker;
an atom nobody answers is an error (``unknown="error"``) or false (``unknown="false"``).
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import IO, Any, Callable, Mapping

from knowbot.errors import KnowbotError
from knowbot.pnp.actions import Action, ActionCall, ActionContext, ActionRegistry, Status
from knowbot.pnp.conditions import ConditionChecker, as_checker
from knowbot.pnp.library import PlanLibrary, load_plan
from knowbot.pnp.plan import Plan, Structure
from knowbot.pnp.trace import TraceWriter

_INSTANT, _PYTHON, _SUBPLAN = 0, 1, 2
_END_FNS = ("end", "fail", "interrupt")


@dataclass
class RunResult:
    """How a run ended: status is goal, fail, deadlock (nothing enabled, nothing running), blocked
    (nothing can change without the world changing: guards false, actions done) or limit."""
    plan: str
    status: str
    steps: int
    fired: int
    marking: dict[str, int]
    reached: list[str] = field(default_factory=list)
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class _Shared:
    """What every executor of one hierarchy shares: settings, counters, the trace."""

    def __init__(self, library: PlanLibrary | None, registry: ActionRegistry, checker: ConditionChecker | None,
                 unknown: str, trace: TraceWriter | None, strict: bool, fast: bool, clock: Callable[[], float]) -> None:
        self.library = library
        self.registry = registry
        self.checker = checker
        self.unknown = unknown
        self.trace = trace
        self.strict = strict
        self.fast = fast
        self.clock = clock
        self.step = 0
        self.programs: dict[str, _Program] = {}


class _Program:
    """One plan of the hierarchy, resolved: what runs at each execution place, which transitions need
    Python, and (when the whole sub-hierarchy needs none) its C++ form."""

    def __init__(self, plan: Plan, shared: _Shared, stack: list[str]) -> None:
        self.plan = plan
        self.name = plan.name
        self.s: Structure = plan.structure()
        s = self.s
        self.net = s.net()
        P, T = len(plan.places), len(plan.transitions)
        self.kind = [_INSTANT] * P
        self.call: list[ActionCall | None] = [None] * P
        self.factory: list[Any] = [None] * P
        self.sub: list[_Program | None] = [None] * P
        stack = stack + [plan.name]
        for name, places in s.exec_places.items():
            call = ActionCall.parse(name)
            sub = shared.library.find(name) if shared.library is not None else None
            if sub is not None:
                if sub.name in stack or name in stack:
                    raise KnowbotError("cycle of sub-plans: " + " -> ".join(stack + [name]), path=plan.path)
                prog = shared.programs.get(name)
                if prog is None:
                    prog = _Program(sub, shared, stack)
                    shared.programs[name] = prog
                else:
                    prog.check_no_cycle(stack)
                for p in places:
                    self.kind[p], self.sub[p], self.call[p] = _SUBPLAN, prog, call
                continue
            if name in plan.subplans:
                if shared.library is not None:
                    shared.library.get(name)  # raises, saying where it looked
                raise KnowbotError(f"no sub-plan {name!r}: the plan needs it and there is no plan library",
                                   path=plan.path, field=plan.name)
            f = shared.registry.find(call)
            if f is not None:
                for p in places:
                    self.kind[p], self.factory[p], self.call[p] = _PYTHON, f, call
            elif shared.strict:
                raise KnowbotError(f"action {name!r} has no implementation and no sub-plan of that name is in the "
                                   f"plan library (strict mode)", path=plan.path, field=plan.name)
            else:
                for p in places:
                    self.call[p] = call
        # What each transition needs.
        self.machine_guard = [0] * T
        self.machine_guard_place = [-1] * T
        self.auto = [False] * T
        expressible = [True] * T
        for t, m in enumerate(s.transitions):
            g = m.guard
            kind = 0
            if g is None:
                kind = 0
            elif g.op == "const":
                kind = 0 if g.value else 1
            elif g.op == "atom" and g.atom.rpartition(".")[2] in ("finished", "failed"):
                head, _, prop = g.atom.rpartition(".")
                ps = [p for p, _ in s.inputs[t] if s.places[p].action == head]
                if len(ps) == 1 and self.kind[ps[0]] == _INSTANT:
                    kind = 0 if prop == "finished" else 1
                elif len(ps) == 1 and self.kind[ps[0]] == _SUBPLAN:
                    kind = 2 if prop == "finished" else 3
                    self.machine_guard_place[t] = ps[0]
                else:
                    expressible[t] = False
            else:
                expressible[t] = False
            self.machine_guard[t] = kind
            touches = any(self.kind[p] != _INSTANT for p, _ in s.inputs[t] + s.outputs[t])
            self.auto[t] = expressible[t] and kind == 0 and not touches
        self.self_pure = all(expressible) and _PYTHON not in self.kind
        self._pure: bool | None = None
        self.exec_keys = s.place_keys
        self.contexts = [(p, m.context) for p, m in enumerate(s.places) if m.context]
        self.py_places = [p for p in range(P) if self.kind[p] != _INSTANT]

    def check_no_cycle(self, stack: list[str]) -> None:
        for prog in self.sub:
            if prog is not None:
                if prog.name in stack + [self.name]:
                    raise KnowbotError("cycle of sub-plans: " + " -> ".join(stack + [self.name, prog.name]),
                                       path=self.plan.path)
                prog.check_no_cycle(stack + [self.name])

    @property
    def pure(self) -> bool:
        """No transition anywhere in the sub-hierarchy needs Python."""
        if self._pure is None:
            self._pure = self.self_pure and all(p.pure for p in self.sub if p is not None)
        return self._pure

    def machine(self) -> Any:
        """The C++ executor of this (pure) sub-hierarchy, and the programs in its order."""
        from knowbot._core import petri as core

        order: list[_Program] = []
        index: dict[str, int] = {}

        def visit(p: _Program) -> None:
            if p.name in index:
                return
            index[p.name] = len(order)
            order.append(p)
            for c in p.sub:
                if c is not None:
                    visit(c)

        visit(self)
        progs = []
        for p in order:
            s = p.s
            progs.append(core._program(
                p.name, p.net, s.initial, [index[c.name] if c is not None else -1 for c in p.sub],
                p.machine_guard, p.machine_guard_place, [q for q, _ in s.goals], [n for _, n in s.goals],
                [q for q, _ in s.fails], [n for _, n in s.fails]))
        return core._Machine(progs, 0), order


@dataclass
class _Run:
    action: Action
    status: Status
    call: ActionCall
    place: int


class SubPlanAction(Action):
    """Runs a sub-plan as the action of an execution place: one sub-plan step per step of its parent;
    FINISHED at its goal, FAILED at a fail place, BLOCKED when it cannot progress."""

    def __init__(self, parent: "Executor", program: _Program) -> None:
        self.parent = parent
        self.program = program
        self.child: Executor | None = None

    def start(self, ctx: ActionContext) -> None:
        super().start(ctx)
        self.child = Executor._make(self.program, self.parent._shared, self.parent)

    def step(self) -> Status:
        c = self.child
        assert c is not None
        if c._status is None:
            c.step()
        if c._status == "goal":
            return Status.FINISHED
        if c._status == "fail":
            return Status.FAILED
        return Status.BLOCKED if c._idle else Status.RUNNING

    def end(self) -> None:
        if self.child is not None:
            self.child.stop()

    def interrupt(self) -> None:
        self.end()

    def fail(self) -> None:
        self.end()


class Executor:
    """Runs a Petri Net Plan.

    Args:
        plan: the plan, or a plan file (PNML or plan text).
        library: where sub-plans are found by name (default: the plan file's folder, if any).
        registry: action implementations; actions not in it finish at once.
        conditions: the condition checker (or a mapping atom -> bool).
        unknown: "error" (default) or "false": what a guard atom nobody answers is.
        trace: a JSON-lines trace (path, open stream, or TraceWriter).
        strict: every action must have an implementation or be a sub-plan.
        fast: run all-instant hierarchies in C++ (default True; False forces the Python stepping, with
            the same semantics).
        clock: seconds, for actions that wait (default time.monotonic).

    Raises:
        KnowbotError: a bad plan, a missing sub-plan, a cycle of sub-plans, a bad ``unknown``.

    Example::

        ex = Executor(plan, conditions={"obstacle": False})
        result = ex.run(max_steps=1000)   # RunResult(status="goal", ...)
    """

    def __init__(self, plan: Plan | str | Path, *, library: PlanLibrary | None = None,
                 registry: ActionRegistry | None = None,
                 conditions: ConditionChecker | Mapping[str, bool] | None = None, unknown: str = "error",
                 trace: TraceWriter | str | Path | IO[str] | None = None, strict: bool = False, fast: bool = True,
                 clock: Callable[[], float] | None = None) -> None:
        if unknown not in ("error", "false"):
            raise KnowbotError(f"unknown must be 'error' or 'false', not {unknown!r}")
        if not isinstance(plan, Plan):
            path = Path(plan)
            plan = load_plan(path)
            if library is None:
                library = PlanLibrary([path.parent])
        writer = trace if isinstance(trace, TraceWriter) or trace is None else TraceWriter(trace)
        shared = _Shared(library, registry or ActionRegistry(), as_checker(conditions), unknown, writer, strict, fast,
                         clock or time.monotonic)
        prog = _Program(plan, shared, [])
        shared.programs[plan.name] = prog
        self._init(prog, shared, None)

    @classmethod
    def _make(cls, program: _Program, shared: _Shared, parent: "Executor | None") -> "Executor":
        ex = cls.__new__(cls)
        ex._init(program, shared, parent)
        return ex

    def _init(self, program: _Program, shared: _Shared, parent: "Executor | None") -> None:
        from knowbot._core import petri as core

        self.program = program
        self.plan = program.plan
        self.name = program.name
        self._shared = shared
        self.parent = parent
        self.depth = 0 if parent is None else parent.depth + 1
        self._status: str | None = None
        self._idle = False
        self._running: dict[int, _Run] = {}
        self._order: list[int] = []
        self.errors: list[str] = []
        self._machine = None
        self._fired_base = 0
        if shared.fast and program.pure:
            self._machine, self._mprogs = program.machine()
            self._machine.set_logging(shared.trace is not None)
            self._game = None
        else:
            self._game = core._TokenGame(program.net)
            self._game.set_automatic([bool(a) for a in program.auto] if shared.trace is None
                                     else [False] * len(program.auto))
            self._game.reset(program.s.initial)
            self._tinfo = [None if program.auto[t] and shared.trace is None else self._compile_transition(t)
                           for t in range(len(program.plan.transitions))]
        if parent is None:
            self._emit({"event": "begin", "marking": self.marking()})
        if self._game is not None:
            for p in program.py_places:
                if self._game.tokens(p) > 0:
                    self._enter(p)
        self._update_status()

    # ---- guards -----------------------------------------------------------------------------------
    def _compile_transition(self, t: int) -> tuple:
        prog = self.program
        s = prog.s
        m = s.transitions[t]
        key = s.transition_key(t)
        game = self._game
        running = self._running

        def resolve(atom: str) -> Callable[[], bool]:
            head, dot, prop = atom.rpartition(".")
            if dot and head in s.exec_places:
                ps = [p for p, _ in s.inputs[t] if s.places[p].action == head] or s.exec_places[head]
                kind = prog.kind[ps[0]]
                if kind == _INSTANT:
                    if prop == "finished":
                        return lambda: any(game.tokens(p) > 0 for p in ps)
                    if prop == "failed":
                        return lambda: False
                else:
                    if prop in ("finished", "failed"):
                        want = Status.FINISHED if prop == "finished" else Status.FAILED
                        return lambda: any((r := running.get(p)) is not None and r.status == want for p in ps)

                    def own() -> bool:
                        for p in ps:
                            r = running.get(p)
                            if r is not None:
                                v = r.action.condition(prop)
                                if v is not None:
                                    return bool(v)
                        return self._ask_guard(atom, key)
                    return own
            return lambda: self._ask_guard(atom, key)

        guard = m.guard.compile(resolve) if m.guard is not None else None
        fn_of: dict[int, str] = {}
        for act, fn in m.calls:
            if fn in _END_FNS:
                for p, _ in s.inputs[t]:
                    if s.places[p].action == act:
                        fn_of[p] = fn
        ins = tuple((p, fn_of.get(p)) for p, _ in s.inputs[t] if prog.kind[p] != _INSTANT)
        outs = tuple(p for p, _ in s.outputs[t] if prog.kind[p] != _INSTANT)
        instant_calls = tuple((a, fn) for a, fn in m.calls
                              if all(prog.kind[p] == _INSTANT for p in s.exec_places.get(a, [])))
        return guard, ins, outs, instant_calls, key

    def ask(self, atom: str) -> bool | None:
        """The condition checker's answer for ``atom`` (None when there is none or it does not know)."""
        c = self._shared.checker
        return None if c is None else c.holds(atom)

    def _ask_guard(self, atom: str, key: str) -> bool:
        v = self.ask(atom)
        if v is None:
            if self._shared.unknown == "false":
                return False
            raise KnowbotError(f"guard atom {atom!r} of transition {key!r} is answered by no condition checker "
                               f"(give it a value, or treat unknown atoms as false)", path=self.plan.path,
                               field=self.name)
        return bool(v)

    # ---- actions ----------------------------------------------------------------------------------
    def _enter(self, p: int) -> None:
        prog = self.program
        call = prog.call[p]
        assert call is not None
        key = prog.exec_keys[p]
        action: Action
        if prog.kind[p] == _SUBPLAN:
            action = SubPlanAction(self, prog.sub[p])  # type: ignore[arg-type]
        else:
            try:
                action = prog.factory[p](call)
            except KnowbotError:
                raise
            except Exception as e:  # an implementation that cannot be made: the action fails
                self._error(call, key, e)
                action = Action()
                self._running[p] = _Run(action, Status.FAILED, call, p)
                self._order = sorted(self._running)
                return
        r = _Run(action, Status.RUNNING, call, p)
        self._running[p] = r
        self._order = sorted(self._running)
        self._emit({"event": "start", "action": call.name, "place": key})
        try:
            action.start(ActionContext(call, self.name, key, self))
        except KnowbotError:
            raise
        except Exception as e:
            self._error(call, key, e)
            r.status = Status.FAILED

    def _leave(self, r: _Run, fn: str | None) -> None:
        key = self.program.exec_keys[r.place]
        ev: dict[str, Any] = {"event": fn or "interrupt", "action": r.call.name, "place": key}
        if fn is None:
            ev["cleanup"] = True
        self._emit(ev)
        if isinstance(r.action, SubPlanAction) and r.action.child is not None:
            self._fired_base += r.action.child._fired_total()
        try:
            if fn == "end":
                r.action.end()
            elif fn == "fail":
                r.action.fail()
            else:
                r.action.interrupt()
        except KnowbotError:
            raise
        except Exception as e:
            self._error(r.call, key, e)

    def _error(self, call: ActionCall, key: str, e: Exception) -> None:
        msg = f"action {call.name} at {key}: {type(e).__name__}: {e}"
        self.errors.append(msg)
        self._emit({"event": "error", "action": call.name, "place": key, "error": f"{type(e).__name__}: {e}"})

    # ---- stepping ---------------------------------------------------------------------------------
    def _emit(self, ev: dict[str, Any]) -> None:
        tr = self._shared.trace
        if tr is not None:
            tr.write({"step": self._shared.step, "plan": self.name, "depth": self.depth, **ev})

    def _handle(self, t: int) -> None:
        guard, ins, outs, instant_calls, key = self._tinfo[t]
        if guard is not None and not guard():
            return
        game = self._game
        game.fire(t)
        tr = self._shared.trace
        if tr is not None:
            self._emit({"event": "fire", "transition": key, "id": self.plan.transitions[t].id})
            for a, fn in instant_calls:
                self._emit({"event": fn, "action": a})
        for p, fn in ins:
            if game.tokens(p) == 0:
                r = self._running.pop(p, None)
                if r is not None:
                    self._order = sorted(self._running)
                    self._leave(r, fn)
        for p in outs:
            if p not in self._running and game.tokens(p) > 0:
                self._enter(p)

    def step(self) -> int:
        """One step (see the module docstring). Returns the transitions fired in this plan and its
        sub-plans; 0 once the plan has reached a goal or fail place."""
        if self._status is not None:
            return 0
        if self.parent is None:
            self._shared.step += 1
        m = self._machine
        if m is not None:
            n = m.step()
            self._after_machine()
            self._idle = n == 0
            return n
        game = self._game
        before = self._fired_total()
        progressed = False
        for p in self._order:
            r = self._running[p]
            if r.status is Status.FINISHED or r.status is Status.FAILED:
                continue
            try:
                st = r.action.step()
                st = Status(st)
            except KnowbotError:
                raise
            except Exception as e:
                self._error(r.call, self.program.exec_keys[p], e)
                st = Status.FAILED
            r.status = st
            if st is Status.RUNNING:
                progressed = True
        game.begin_step()
        t = game.advance()
        handle = self._handle
        while t >= 0:
            handle(t)
            t = game.advance()
        n = self._fired_total() - before
        self._update_status()
        self._idle = n == 0 and not progressed
        return n

    def _fired_total(self) -> int:
        """Transitions fired here and in the sub-plans running now or before."""
        n = self._fired_base + (self._game.fired_count if self._game is not None else self._machine.fired)
        for r in self._running.values():
            if isinstance(r.action, SubPlanAction) and r.action.child is not None:
                n += r.action.child._fired_total()
        return n

    def _update_status(self) -> None:
        s = self.program.s
        if self._machine is not None:
            st = self._machine.status
            self._status = {1: "goal", 2: "fail"}.get(st)
            return
        g = self._game
        for p, need in s.fails:
            if g.tokens(p) >= need:
                self._status = "fail"
                return
        for p, need in s.goals:
            if g.tokens(p) >= need:
                self._status = "goal"
                return

    def _after_machine(self) -> None:
        self._update_status()
        if self._shared.trace is not None:
            self._write_machine_log()

    def _write_machine_log(self) -> None:
        m = self._machine
        log = m.take_log()
        offset = self._shared.step - m.steps  # the root's steps and the machine's advance together
        for i in range(0, len(log), 4):
            mstep, depth, pi, t = log[i:i + 4]
            prog = self._mprogs[pi]
            s = prog.s
            tr = self._shared.trace
            step = mstep + offset if self.parent is None else self._shared.step
            base = {"step": step, "plan": prog.name, "depth": self.depth + depth}
            tr.write({**base, "event": "fire", "transition": s.transition_key(t), "id": prog.plan.transitions[t].id})
            for a, fn in s.transitions[t].calls:
                tr.write({**base, "event": fn, "action": a})

    # ---- running ----------------------------------------------------------------------------------
    @property
    def status(self) -> str | None:
        """"goal", "fail" or None while neither is reached."""
        return self._status

    @property
    def idle(self) -> bool:
        """The last step fired nothing and no action progressed."""
        return self._idle

    def run(self, max_steps: int = 100000, *, stop_when_idle: bool = True) -> RunResult:
        """Steps until a goal or fail place is reached, the plan is idle (with ``stop_when_idle``: nothing
        can change unless the world does), or ``max_steps`` steps. Running actions are interrupted at the
        end (cleanly: each gets ``interrupt()``)."""
        if max_steps < 0:
            raise KnowbotError(f"max_steps must be at least 0, not {max_steps}")
        m = self._machine
        if m is not None and self.parent is None and self._shared.trace is None and self._status is None:
            return self._run_machine(max_steps)
        t0 = time.perf_counter()
        steps0 = self._shared.step
        fired0 = self._fired_total()
        status = self._status
        m = self._machine
        if m is not None and self.parent is None and status is None:
            left = max_steps
            while left > 0 and status is None:
                chunk = min(left, 100000 if self._shared.trace is not None else left)
                s0 = m.steps
                code = m.run(chunk)
                self._shared.step += m.steps - s0
                left -= m.steps - s0
                self._after_machine()
                status = self._status
                if code == 3:
                    self._idle = True
                    status = "deadlock" if stop_when_idle else None
                    if stop_when_idle:
                        break
                if m.steps - s0 == 0:
                    break
            if status is None:
                status = "limit"
        else:
            for _ in range(max_steps):
                if self._status is not None:
                    break
                self.step()
                if self._idle and stop_when_idle:
                    break
            status = self._status
            if status is None:
                if self._idle and stop_when_idle:
                    status = "deadlock" if self._deadlocked() else "blocked"
                else:
                    status = "limit"
        self.stop()
        res = RunResult(self.name, status, self._shared.step - steps0, self._fired_total() - fired0, self.marking(),
                        self.reached(), time.perf_counter() - t0)
        if self.parent is None:
            self._emit({"event": "stop", "status": status, "steps": self._shared.step, "marking": res.marking})
            if self._shared.trace is not None:
                self._shared.trace.close()
        return res

    def _run_machine(self, max_steps: int) -> RunResult:
        """run() of an all-instant hierarchy without a trace: one call into C++ (the lean path)."""
        t0 = time.perf_counter()
        m = self._machine
        s0, f0 = m.steps, m.fired
        code = m.run(max_steps)
        steps = m.steps - s0
        self._shared.step += steps
        st = m.status
        status = "goal" if st == 1 else "fail" if st == 2 else "deadlock" if code == 3 else "limit"
        self._status = status if st else None
        self._idle = code == 3
        s = self.program.s
        keys = s.place_keys
        mk = m.marking
        marking = {keys[p]: v for p, v in enumerate(mk) if v}
        reached = [keys[p] for p, need in s.fails + s.goals if mk[p] >= need]
        return RunResult(self.name, status, steps, m.fired - f0, marking, reached, time.perf_counter() - t0)

    def _deadlocked(self) -> bool:
        if self._machine is not None:
            return True
        return self._game.enabled_count() == 0 and not self._running

    def stop(self) -> None:
        """Interrupts every running action (and sub-plan), leaving the marking as it is."""
        for p in list(self._order):
            self._leave(self._running.pop(p), None)
        self._order = []

    def reset(self) -> None:
        """Back to the initial marking (running actions are interrupted first)."""
        self.stop()
        if self._machine is not None:
            self._machine.reset()
        else:
            self._game.reset(self.program.s.initial)
            for p in self.program.py_places:
                if self._game.tokens(p) > 0:
                    self._enter(p)
        self._status = None
        self._idle = False
        self._update_status()

    # ---- state ------------------------------------------------------------------------------------
    def marking(self) -> dict[str, int]:
        """The marking of this plan: {place key: tokens} for the non-empty places."""
        mk = self._machine.marking if self._machine is not None else self._game.marking
        keys = self.program.s.place_keys
        return {keys[p]: int(v) for p, v in enumerate(mk) if v}

    def tokens(self) -> list[int]:
        """Tokens per place, in place order."""
        return list(self._machine.marking if self._machine is not None else self._game.marking)

    def reached(self) -> list[str]:
        """The goal and fail places that hold their tokens now."""
        s = self.program.s
        mk = self.tokens()
        return [s.place_keys[p] for p, need in s.fails + s.goals if mk[p] >= need]

    def contexts(self, deep: bool = True) -> frozenset[str]:
        """Names of the marked context places of this plan (and, with ``deep``, of its running sub-plans)."""
        mk = self.tokens()
        out = {name for p, name in self.program.contexts if mk[p] > 0}
        if deep:
            for r in self._running.values():
                if isinstance(r.action, SubPlanAction) and r.action.child is not None:
                    out |= r.action.child.contexts(deep=True)
        return frozenset(out)

    def visible_contexts(self) -> frozenset[str]:
        """The contexts an action of this plan sees: those of this plan and of the plans running it."""
        own = self.contexts(deep=False)
        return own | self.parent.visible_contexts() if self.parent is not None else own

    def running(self) -> dict[str, str]:
        """The running actions: {execution place key: action name}."""
        return {self.program.exec_keys[p]: self._running[p].call.name for p in self._order}

    def clock(self) -> float:
        """The executor's clock."""
        return self._shared.clock()

    @property
    def fast(self) -> bool:
        """Whether this plan runs in C++ (an all-instant hierarchy)."""
        return self._machine is not None
