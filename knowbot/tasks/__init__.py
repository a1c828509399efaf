"""Task library (thesis §4.2): Instruction Graphs, their generalisation by frequent subtree mining
(GeneralizeTasks, Algorithm 1) and autocompletion while teaching (Autocomplete, Algorithm 2).

Example::

    from knowbot.tasks import Autocompleter, Catalogue, TaskBuilder, TaskLibrary, load_task_set

    lib = TaskLibrary(Catalogue.load(), support=2, min_length=2)
    for task in load_task_set("s_d")[:5]:
        lib.add(task)                                  # GeneralizeTasks, incrementally
    ac = Autocompleter(lib, tau=0.3, random_state=0)
    b = TaskBuilder("new_task")
    b.step("display_message", {"text": "Hello"})
    proposal = ac.observe(b)                           # None, or a GIG to propose
"""
from __future__ import annotations

from pathlib import Path

from knowbot.tasks.autocomplete import Autocompleter, Proposal
from knowbot.tasks.builder import Command, TaskBuilder, teaching_script
from knowbot.tasks.catalogue import Catalogue, ParamType, Primitive
from knowbot.tasks.execution import ExecutionResult, SimulatedRobot, Step, execute
from knowbot.tasks.generalize import GIG, GeneralParam, ParamDistribution, TaskLibrary, expand_references, generalize_tasks
from knowbot.tasks.graph import (Edge, InstructionGraph, InstructionType, Vertex, check_reference_cycles, load_tasks,
                                 validate_tasks)
from knowbot.tasks.render import render, to_dot
from knowbot.tasks.trees import FrequentPattern, Forest, LabelIndex, MiningResult, TaskTree, mine, to_tree

DATA = Path(__file__).resolve().parent / "data"


def load_task_set(name: str, catalogue: Catalogue | None = None) -> list[InstructionGraph]:
    """One of the shipped task sets: ``"s_d"`` (15 distinct Baxter tasks), ``"s_r"`` (each twice), or
    ``"s_d_fragments"`` / ``"s_r_fragments"`` (tasks that share only small fragments)."""
    return load_tasks(DATA / f"{name}.json", catalogue if catalogue is not None else Catalogue.load())


__all__ = [
    "Autocompleter", "Catalogue", "Command", "DATA", "Edge", "ExecutionResult", "Forest", "FrequentPattern", "GIG",
    "GeneralParam", "InstructionGraph", "InstructionType", "LabelIndex", "MiningResult", "ParamDistribution",
    "ParamType", "Primitive", "Proposal", "SimulatedRobot", "Step", "TaskBuilder", "TaskLibrary", "TaskTree",
    "Vertex", "check_reference_cycles", "execute", "expand_references", "generalize_tasks", "load_task_set",
    "load_tasks", "mine", "render", "teaching_script", "to_dot", "to_tree", "validate_tasks",
]
