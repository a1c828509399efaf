"""Running Instruction Graphs against a robot's primitives (here a simulated Baxter-like robot).

Execution starts at the initial vertex; a vertex's type says how its function's output picks the next
vertex (§4.2.1): actions (Do, DoUntil) and NoOps take their only edge, a Conditional its ``true`` or
``false`` edge, a Loop its ``body`` edge while the sensing function is true and its ``exit`` edge then,
a Reference runs the referenced task (a GIG instantiated with the Reference's bindings) and continues
with its own edge. A vertex without the edge it needs ends the task.

Example::

    robot = SimulatedRobot(Catalogue.load(), landmarks={1})
    result = execute(ig, robot)
    print(result.status, [s.text for s in result.steps])
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Protocol, Sequence

from knowbot.errors import KnowbotError
from knowbot.tasks.catalogue import Catalogue
from knowbot.tasks.graph import InstructionGraph, InstructionType


class Robot(Protocol):
    """What execution needs of a robot: call a primitive, get its output (a bool for sensing ones)."""

    def call(self, action: str, params: Mapping[str, Any]) -> Any: ...


@dataclass(frozen=True)
class Step:
    """One vertex executed: in which task (nested References deepen ``depth``), what, and its output."""
    task: str
    vertex: int
    type: str
    action: str
    params: Mapping[str, Any]
    output: Any
    depth: int
    text: str = ""


@dataclass
class ExecutionResult:
    """``status``: ``done`` (the task ended) or ``step_limit`` (stopped after ``max_steps`` vertices)."""
    status: str
    steps: list[Step] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"status": self.status, "steps": [
            {"task": s.task, "vertex": s.vertex, "type": s.type, "action": s.action, "params": dict(s.params),
             "output": s.output, "depth": s.depth, "text": s.text} for s in self.steps]}


class SimulatedRobot:
    """A Baxter-like robot in simulation.

    Args:
        catalogue: its primitives (calls are checked against them; ``says`` gives each step's text).
        landmarks: the landmarks it can see (``detect_landmark``), unless ``sensing`` scripts them.
        blocks: location -> block on the table at the start (default: a block at A, B, C and D).
        sensing: scripted outputs of sensing calls, by call text: ``{"detect_landmark(3)": [True, False]}``
            answers True, then False, then keeps the last answer.

    State: ``angles`` (per arm), ``gripper_open``, ``holding`` (per arm), ``blocks`` (per location),
    ``display``, ``log`` (every call with its output).
    """

    def __init__(self, catalogue: Catalogue | None = None, *, landmarks: Iterable[int] = (),
                 blocks: Mapping[str, str] | None = None, sensing: Mapping[str, Any] | None = None) -> None:
        self.catalogue = catalogue if catalogue is not None else Catalogue.load()
        self.landmarks = set(landmarks)
        self.blocks: dict[str, str | None] = dict(blocks if blocks is not None else
                                                 {"A": "red", "B": "green", "C": "blue", "D": "yellow"})
        self.sensing = {k: (list(v) if isinstance(v, (list, tuple)) else [v]) for k, v in (sensing or {}).items()}
        self.angles = {"left": 0.0, "right": 0.0}
        self.gripper_open = {"left": False, "right": False}
        self.holding: dict[str, str | None] = {"left": None, "right": None}
        self.display = ""
        self.log: list[tuple[str, dict, Any]] = []

    def call(self, action: str, params: Mapping[str, Any]) -> Any:
        """Performs a primitive; returns its output. \\raises KnowbotError on an unknown primitive or bad
        parameters."""
        self.catalogue.check_params(action, params)
        handler = getattr(self, f"_{action}", None)  # primitives the simulation does not model return None
        out = handler(**params) if handler is not None else None
        if self.catalogue.primitive(action).kind == "sensing":
            key = f"{action}({', '.join(str(params[n]) for n in self.catalogue.primitive(action).param_names)})"
            if key in self.sensing:
                seq = self.sensing[key]
                out = seq.pop(0) if len(seq) > 1 else seq[0]
            out = bool(out)
        self.log.append((action, dict(params), out))
        return out

    # the Baxter-like primitives
    def _set_arm_angle(self, arm: str, angle: float) -> bool:
        self.angles[arm] = float(angle)
        return True

    def _open_gripper(self, arm: str) -> bool:
        self.gripper_open[arm] = True
        return True

    def _close_gripper(self, arm: str) -> bool:
        self.gripper_open[arm] = False
        return True

    def _display_message(self, text: str) -> bool:
        self.display = text
        return True

    def _detect_landmark(self, landmark: int) -> bool:
        return landmark in self.landmarks

    def _holding(self, arm: str) -> bool:
        return self.holding[arm] is not None

    def _pick_up(self, arm: str, location: str) -> bool:
        block = self.blocks.get(location)
        if block is None or self.holding[arm] is not None or not self.gripper_open[arm]:
            return False
        self.holding[arm] = block
        self.blocks[location] = None
        return True

    def _drop(self, arm: str, location: str) -> bool:
        block = self.holding[arm]
        if block is None or self.blocks.get(location) is not None:
            return False
        self.blocks[location] = block
        self.holding[arm] = None
        return True

    def _point(self, arm: str, landmark: int) -> bool:
        self.angles[arm] = 90.0
        return landmark in self.landmarks

    def _wave(self, arm: str, times: int) -> bool:
        return True


def execute(ig: InstructionGraph, robot: Robot, *, targets: Mapping[str, Any] | None = None,
            catalogue: Catalogue | None = None, max_steps: int = 10_000) -> ExecutionResult:
    """Runs a task on a robot.

    Args:
        ig: the task (validated first, with ``catalogue`` when given).
        robot: anything with ``call(action, params)``.
        targets: what References may name (e.g. ``TaskLibrary.targets()``).
        max_steps: stop after this many vertices (status ``step_limit``): loops whose condition never
            turns false end here instead of hanging.

    \\raises KnowbotError on an invalid task, a Reference to an unknown task, or References nesting more
    than 50 deep (a cycle).
    """
    cat = catalogue if catalogue is not None else getattr(robot, "catalogue", None)
    ig.validate(cat, targets)
    result = ExecutionResult("done")
    budget = [max_steps]
    _run(ig, robot, targets or {}, cat, result, budget, 0)
    return result


def _run(ig: InstructionGraph, robot: Robot, targets: Mapping[str, Any], cat: Catalogue | None,
         result: ExecutionResult, budget: list[int], depth: int) -> bool:
    if depth > 50:
        raise KnowbotError("References nest more than 50 deep (do they form a cycle?)")
    vid: int | None = ig.initial
    while vid is not None:
        if budget[0] <= 0:
            result.status = "step_limit"
            return False
        budget[0] -= 1
        v = ig.vertex(vid)
        text = ""
        if v.type is InstructionType.NOOP:
            out = None
        elif v.type is InstructionType.REFERENCE:
            target = targets.get(v.action)
            if target is None:
                raise KnowbotError(f"vertex {vid} references an unknown task {v.action!r}")
            sub = target.instantiate(v.params, cat) if hasattr(target, "instantiate") else target
            result.steps.append(Step(ig.name, vid, v.type.value, v.action, dict(v.params), None, depth,
                                     f"run {v.action}"))
            if not _run(sub, robot, targets, cat, result, budget, depth + 1):
                return False
            vid = ig.successor(vid)
            continue
        else:
            out = robot.call(v.action, v.params)
            if cat is not None:
                text = cat.primitive(v.action).sentence(v.params)
        result.steps.append(Step(ig.name, vid, v.type.value, v.action, dict(v.params), out, depth, text))
        if v.type is InstructionType.CONDITIONAL:
            vid = ig.successor(vid, "true" if out else "false")
        elif v.type is InstructionType.LOOP:
            vid = ig.successor(vid, "body" if out else "exit")
        else:
            vid = ig.successor(vid)
    return True


def describe(steps: Sequence[Step]) -> list[str]:
    """The steps as sentences (``set my left arm to 80 degrees``)."""
    return [s.text or f"{s.action or s.type}" for s in steps]
