"""PNP actions: the lifecycle an executor drives, the context a running action sees, and a registry.

An action is configured by its factory (``__init__``), entered with ``start(ctx)``, stepped once per
executor step with ``step()`` (which must not block and returns a :class:`Status`), and left with exactly
one of ``end()`` (its end transition fired), ``fail()`` (its fail transition fired) or ``interrupt()``
(an interrupt fired, or its execution place lost its token any other way, or the plan stopped). The
executor owns this state machine; an action never fires transitions itself.

Action names carry parameters after underscores, as in PNPgen: ``goto_printer`` is action ``goto``
with parameter ``printer``. The registry looks the full name up first, then the base name.

Example::

    class Say(Action):
        def start(self, ctx):
            super().start(ctx)
            print(" ".join(ctx.call.params))

    registry = ActionRegistry({"say": lambda call: Say()})
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Iterator, Mapping

from knowbot.errors import KnowbotError

if TYPE_CHECKING:  # pragma: no cover
    from knowbot.pnp.executor import Executor


class Status(enum.IntEnum):
    """What ``Action.step()`` reports."""
    RUNNING = 0   #: still working
    FINISHED = 1  #: done: ``A.finished`` holds, the end transition may fire
    FAILED = 2    #: failed: ``A.failed`` holds, a fail transition may fire
    BLOCKED = 3   #: not done, and cannot progress by itself (e.g. a sub-plan waiting for a condition)


@dataclass(frozen=True)
class ActionCall:
    """An action occurrence's name split as PNPgen does: ``goto_printer`` -> base ``goto``, params ``('printer',)``."""
    name: str
    base: str
    params: tuple[str, ...] = ()

    @classmethod
    def parse(cls, name: str) -> "ActionCall":
        parts = name.split("_")
        if len(parts) > 1 and parts[0]:
            return cls(name, parts[0], tuple(parts[1:]))
        return cls(name, name, ())


@dataclass
class ActionContext:
    """What a running action can see: its call, its plan, the contexts and the conditions.

    Attributes:
        call: the action's name and parameters.
        plan: the name of the plan it runs in.
        place: the execution place (a readable key).
        executor: the executor of that plan.
    """
    call: ActionCall
    plan: str
    place: str
    executor: "Executor"

    def contexts(self) -> frozenset[str]:
        """The names of the marked context places of this plan and the plans that run it."""
        return self.executor.visible_contexts()

    def holds(self, atom: str) -> bool | None:
        """Asks the executor's condition checker; None when nobody answers."""
        return self.executor.ask(atom)

    def now(self) -> float:
        """The executor's clock (seconds)."""
        return self.executor.clock()


class Action:
    """Base class of PNP actions: every method has a harmless default (finish at the first step)."""

    ctx: ActionContext | None = None

    def start(self, ctx: ActionContext) -> None:
        """Entered: the start transition fired. Keep ``ctx`` for later."""
        self.ctx = ctx

    def step(self) -> Status:
        """One step of work; must return quickly."""
        return Status.FINISHED

    def end(self) -> None:
        """Left through the end transition."""

    def interrupt(self) -> None:
        """Left without finishing: an interrupt fired, the place lost its token, or the plan stopped."""

    def fail(self) -> None:
        """Left through a fail transition."""

    def condition(self, name: str) -> bool | None:
        """Answers ``A.<name>`` for names other than finished/failed; None when it does not know."""
        return None


ActionFactory = Callable[[ActionCall], Action]


class ActionRegistry:
    """Action name -> factory. Actions with no factory (and no sub-plan) finish at once.

    Args:
        factories: initial entries, name -> ``factory(call) -> Action``.
    """

    def __init__(self, factories: Mapping[str, ActionFactory] | None = None) -> None:
        self._factories: dict[str, ActionFactory] = dict(factories or {})

    def register(self, name: str, factory: ActionFactory | None = None) -> Callable:
        """Adds ``name``; usable as a decorator (``@registry.register("say")``)."""
        def add(f: ActionFactory) -> ActionFactory:
            if not name or any(c.isspace() for c in name):
                raise KnowbotError(f"action name {name!r} must be one word")
            self._factories[name] = f
            return f
        return add(factory) if factory is not None else add

    def find(self, call: ActionCall) -> ActionFactory | None:
        """The factory for this call: by full name, then by base name."""
        return self._factories.get(call.name) or self._factories.get(call.base)

    def __contains__(self, name: str) -> bool:
        return self.find(ActionCall.parse(name)) is not None

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._factories))


@dataclass
class WaitAction(Action):
    """``wait_N``: finishes N seconds (the executor's clock) after it starts. Register it as
    ``registry.register("wait", WaitAction.factory)`` to make PNPgen's timed actions (``a|N``) wait."""
    seconds: float = 0.0
    _until: float = field(default=0.0, repr=False)

    @staticmethod
    def factory(call: ActionCall) -> "WaitAction":
        try:
            return WaitAction(float(call.params[0]) if call.params else 0.0)
        except ValueError:
            raise KnowbotError(f"{call.name}: the wait time {call.params[0]!r} is not a number") from None

    def start(self, ctx: ActionContext) -> None:
        super().start(ctx)
        self._until = ctx.now() + self.seconds

    def step(self) -> Status:
        assert self.ctx is not None
        return Status.FINISHED if self.ctx.now() >= self._until else Status.RUNNING
