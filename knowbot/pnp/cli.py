"""``knowbot pnp``: run, render, analyze, convert and replay Petri Net Plans.

Exit statuses of ``run``: 0 a goal place was reached, 1 a fail place was, 3 neither (deadlock, blocked
or the step limit); 2 is bad input, as for every command.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError

RUN_EXIT = {"goal": 0, "fail": 1}


def register(sub: Any, parser_class: type) -> None:
    """Adds ``knowbot pnp`` and its subcommands."""
    pp = sub.add_parser("pnp", help="Petri Net Plans: run, render, analyze, convert, replay")
    ps = pp.add_subparsers(dest="pnp_command", metavar="SUBCOMMAND", parser_class=parser_class)

    def plan_args(p: argparse.ArgumentParser) -> None:
        p.add_argument("plan", help="a plan: PNML (.pnml) or plan text (.plan), or a name in --library")
        p.add_argument("--rules", help="execution rules (.er) for plan text (default NAME.er beside NAME.plan)")
        p.add_argument("--library", action="append", default=[], metavar="DIR",
                       help="folder of sub-plans NAME.pnml / NAME.plan (repeatable; the plan's folder is first)")

    r = ps.add_parser("run", help="execute a plan (actions without an implementation finish at once)",
                      description="Execute a plan. Exit status 0 at a goal place, 1 at a fail place, 3 when "
                                  "it stops otherwise (deadlock, blocked, step limit), 2 on bad input.")
    plan_args(r)
    r.add_argument("--conditions", metavar="FILE.json", help="JSON object: condition atom -> true/false")
    r.add_argument("--trace", metavar="T.jsonl", help="write the execution trace, one JSON event per line")
    r.add_argument("--max-steps", type=int, default=10000, help="stop after this many steps (default 10000)")
    r.add_argument("--unknown", choices=("false", "error"), default="false",
                   help="an atom the conditions do not list: false (default) or an error")
    r.add_argument("--strict", action="store_true", help="every action must be a sub-plan (no instant actions)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_run)

    d = ps.add_parser("render", help="draw a plan (dot, svg or png by the suffix of -o)")
    plan_args(d)
    d.add_argument("-o", "--out", required=True, help="output file: .dot, .svg or .png")
    d.add_argument("--steps", type=int, default=0, help="show the marking after this many execution steps")
    d.add_argument("--conditions", metavar="FILE.json", help="condition values for --steps")
    d.set_defaults(func=_render)

    a = ps.add_parser("analyze", help="reachability, deadlocks, dead transitions, boundedness, goal reachability")
    plan_args(a)
    a.add_argument("--max-states", type=int, default=100000, help="stop after this many markings (default 100000)")
    a.add_argument("--max-seconds", type=float, default=10.0, help="stop after this long (default 10 s)")
    a.add_argument("--no-coverability", action="store_true",
                   help="plain reachability: enumerate markings of unbounded places up to the limit")
    a.add_argument("--json", action="store_true")
    a.set_defaults(func=_analyze)

    c = ps.add_parser("convert", help="write a plan (e.g. plan text) as PNML")
    plan_args(c)
    c.add_argument("-o", "--out", required=True, help="output .pnml")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=_convert)

    rp = ps.add_parser("replay", help="check a trace against its plan and print the final marking")
    plan_args(rp)
    rp.add_argument("trace", help="the trace (.jsonl) written by run --trace")
    rp.add_argument("--json", action="store_true")
    rp.set_defaults(func=_replay)

    i = ps.add_parser("info", help="places, transitions, actions, goal and fail places of a plan")
    plan_args(i)
    i.add_argument("--json", action="store_true")
    i.set_defaults(func=_info)

    def _help(args: argparse.Namespace) -> int:
        pp.print_help()
        return 0
    pp.set_defaults(func=_help)


def _library(args: argparse.Namespace, plan_file: Path | None) -> Any:
    from knowbot.pnp.library import PlanLibrary

    folders = ([plan_file.parent] if plan_file is not None else []) + [Path(d) for d in args.library]
    return PlanLibrary(folders)


def _load(args: argparse.Namespace) -> tuple[Any, Any]:
    """The plan and its library."""
    from knowbot.pnp.library import load_plan

    p = Path(args.plan)
    if p.is_file():
        return load_plan(p, args.rules), _library(args, p)
    lib = _library(args, None)
    if args.library and lib.find(args.plan) is not None:
        if args.rules:
            raise KnowbotError("--rules applies to a plan file, not a plan found by name", path=args.rules)
        return lib.get(args.plan), lib
    raise KnowbotError("no such plan file" + (" and no plan of that name in --library" if args.library else ""),
                       path=args.plan)


def _conditions(path: str | None) -> dict[str, bool]:
    if path is None:
        return {}
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as e:
        raise KnowbotError(f"cannot read the conditions: {e.strerror or e}", path=path) from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise KnowbotError(f"not JSON: {e}", path=path) from None
    if not isinstance(data, dict):
        raise KnowbotError("the conditions must be a JSON object: {\"atom\": true, ...}", path=path)
    for k, v in data.items():
        if not isinstance(v, bool):
            raise KnowbotError(f"must be true or false, not {json.dumps(v)}", path=path, field=k)
    return data


def _run(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.pnp.conditions import DictConditions
    from knowbot.pnp.executor import Executor

    if args.max_steps < 0:
        raise KnowbotError(f"--max-steps must be at least 0, not {args.max_steps}")
    plan, lib = _load(args)
    conds = DictConditions(_conditions(args.conditions), default=False if args.unknown == "false" else None)
    ex = Executor(plan, library=lib, conditions=conds, unknown=args.unknown, trace=args.trace, strict=args.strict)
    res = ex.run(args.max_steps)
    doc = res.to_dict()
    if args.trace:
        doc["trace"] = args.trace
    text = (f"{res.plan}: {res.status} after {res.steps} steps, {res.fired} transitions fired"
            + (f" (reached {', '.join(res.reached)})" if res.reached else "")
            + "\nmarking: " + (", ".join(f"{k}: {v}" for k, v in res.marking.items()) or "(empty)"))
    emit(doc, args.json, text)
    return RUN_EXIT.get(res.status, 3)


def _render(args: argparse.Namespace) -> int:
    from knowbot.pnp.conditions import DictConditions
    from knowbot.pnp.executor import Executor
    from knowbot.pnp.render import render

    plan, lib = _load(args)
    marking = None
    if args.steps < 0:
        raise KnowbotError(f"--steps must be at least 0, not {args.steps}")
    if args.steps:
        ex = Executor(plan, library=lib, conditions=DictConditions(_conditions(args.conditions), default=False),
                      unknown="false")
        for _ in range(args.steps):
            ex.step()
        marking = ex.tokens()
        ex.stop()
    out = render(plan, args.out, marking)
    print(out)
    return 0


def _analyze(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.pnp.analysis import analyze

    plan, _ = _load(args)
    a = analyze(plan, max_states=args.max_states, max_seconds=args.max_seconds,
                coverability=not args.no_coverability)
    emit(a.to_dict(), args.json, a.text())
    return 0


def _convert(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.pnp.pnml import write_pnml

    plan, _ = _load(args)
    if Path(args.out).suffix.lower() != ".pnml":
        raise KnowbotError("convert writes PNML: give an output ending in .pnml", path=args.out)
    out = write_pnml(plan, args.out)
    doc = {**plan.summary(), "out": str(out)}
    emit(doc, args.json, f"{plan.name}: {doc['places']} places, {doc['transitions']} transitions -> {out}")
    return 0


def _replay(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.pnp.trace import read_trace, replay

    plan, _ = _load(args)
    events = read_trace(args.trace)
    marking = replay(plan, events)
    stops = [e for e in events if e.get("event") == "stop" and e.get("depth", 0) == 0]
    recorded = stops[-1].get("marking") if stops else None
    doc = {"plan": plan.name, "fired": sum(1 for e in events if e.get("event") == "fire" and e.get("depth", 0) == 0),
           "marking": marking, "matches_trace": recorded == marking if recorded is not None else None}
    emit(doc, args.json, f"{plan.name}: {doc['fired']} firings replayed; marking "
         + (", ".join(f"{k}: {v}" for k, v in marking.items()) or "(empty)")
         + ("" if recorded is None else ("; matches the trace" if doc["matches_trace"] else "; DIFFERS from the trace")))
    return 0 if doc["matches_trace"] is not False else 1


def _info(args: argparse.Namespace) -> int:
    from knowbot.cli import emit

    plan, _ = _load(args)
    s = plan.summary()
    emit(s, args.json, "\n".join(f"{k:12s} {v}" for k, v in s.items()))
    return 0
