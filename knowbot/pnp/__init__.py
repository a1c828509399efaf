"""Petri Net Plans (thesis §3.4.1-3.4.2, §4.1.1; Ziparo et al.'s PNP): plans, their execution, PNML and
plan text, analysis and rendering. The token game runs in C++ (``knowbot._core.petri``).

Example::

    from knowbot.pnp import PlanBuilder, Executor

    b = PlanBuilder("hello")
    b.goal(b.sequence(["goto_kitchen", "say_hello"], b.init))
    result = Executor(b.build()).run()
    assert result.status == "goal"
"""
from __future__ import annotations

from knowbot.pnp.actions import Action, ActionCall, ActionContext, ActionRegistry, Status, WaitAction
from knowbot.pnp.analysis import Analysis, analyze
from knowbot.pnp.builder import ActionHandle, PlanBuilder
from knowbot.pnp.conditions import (ChainConditions, Condition, ConditionChecker, ConditionSyntaxError,
                                    DictConditions, parse_condition)
from knowbot.pnp.executor import Executor, RunResult, SubPlanAction
from knowbot.pnp.library import PlanLibrary, load_plan
from knowbot.pnp.plan import Arc, Place, Plan, Structure, Transition
from knowbot.pnp.plantext import PlanSyntaxError, compile_plan, compile_plan_file, parse_rules
from knowbot.pnp.pnml import read_pnml, write_pnml
from knowbot.pnp.render import render, to_dot
from knowbot.pnp.trace import TraceWriter, read_trace, replay

__all__ = [
    "Action", "ActionCall", "ActionContext", "ActionHandle", "ActionRegistry", "Analysis", "Arc", "ChainConditions",
    "Condition", "ConditionChecker", "ConditionSyntaxError", "DictConditions", "Executor", "Place", "Plan",
    "PlanBuilder", "PlanLibrary", "PlanSyntaxError", "RunResult", "Status", "Structure", "SubPlanAction",
    "TraceWriter", "Transition", "WaitAction", "analyze", "compile_plan", "compile_plan_file", "load_plan",
    "parse_condition", "parse_rules", "read_pnml", "read_trace", "render", "replay", "to_dot", "write_pnml",
]
