"""``knowbot mine-trees``, ``knowbot teach-ig`` and ``knowbot tasks ...`` (validate, tree, run, render,
generalize)."""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    """Adds the task-library commands."""
    m = sub.add_parser("mine-trees", help="frequent ordered subtrees of a forest in Zaki's format",
                       description="Mine the frequent ordered subtrees of a forest (Zaki's format: one tree a "
                                   "line, 'tid cid n code...', -1 for a step back up) with TreeMiner / SLEUTH "
                                   "-O semantics; prints each pattern as 'code - support'.")
    m.add_argument("file", help="the forest")
    m.add_argument("--support", type=int, required=True, metavar="N",
                   help="minimum number of trees containing a pattern")
    m.add_argument("--induced", action="store_true", help="induced subtrees (default: embedded)")
    m.add_argument("--max-size", type=int, default=0, metavar="K", help="largest pattern in nodes (0: no limit)")
    m.add_argument("--max-patterns", type=int, default=1_000_000, metavar="P",
                   help="stop after P patterns (default 1,000,000; 0: no limit)")
    m.add_argument("--json", action="store_true")
    m.set_defaults(func=_mine_trees)

    t = sub.add_parser("teach-ig", help="teach a task step by step, with autocompletion from a task library",
                       description="The teaching dialogue of thesis Fig. 4.10 in text: type steps one by one "
                                   "('help' lists them, 'done' ends); the robot proposes completions from the "
                                   "library and the task is saved to it.")
    t.add_argument("--library", metavar="LIB.json", help="the task library (created when missing; saved at the end)")
    t.add_argument("--catalogue", metavar="CAT.json", help="primitive catalogue (default: the Baxter-like one)")
    t.add_argument("--tau", type=float, default=0.3, help="share of a GIG that must match to propose it (0.3)")
    t.add_argument("--seed", type=int, default=0, help="seed for tie breaks and suggestions")
    t.add_argument("--name", help="the task's name (asked at the end otherwise)")
    t.add_argument("--out", metavar="TASK.json", help="also write the task taught (with its References)")
    t.set_defaults(func=_teach)

    tp = sub.add_parser("tasks", help="instruction graphs: validate, tree, run, render, generalize")
    ts = tp.add_subparsers(dest="tasks_command", metavar="SUBCOMMAND", parser_class=parser_class)

    def files_args(p: argparse.ArgumentParser) -> None:
        p.add_argument("files", nargs="+", help="task files (one task, or {\"tasks\": [...]})")
        p.add_argument("--catalogue", metavar="CAT.json", help="primitive catalogue (default: Baxter-like)")
        p.add_argument("--library", metavar="LIB.json", help="a task library whose GIGs References may use")

    v = ts.add_parser("validate", help="check task files against the catalogue")
    files_args(v)
    v.add_argument("--json", action="store_true")
    v.set_defaults(func=_validate)

    tr = ts.add_parser("tree", help="toTree: each task's labelled spanning tree (Zaki's code with labels)")
    files_args(tr)
    tr.add_argument("--zaki", metavar="FOREST.txt", help="also write the forest in Zaki's format (integer labels)")
    tr.add_argument("--json", action="store_true")
    tr.set_defaults(func=_tree)

    r = ts.add_parser("run", help="execute a task on the simulated Baxter-like robot")
    r.add_argument("file", help="task file")
    r.add_argument("--task", help="which task of the file (default: the first)")
    r.add_argument("--catalogue", metavar="CAT.json")
    r.add_argument("--library", metavar="LIB.json", help="library for References")
    r.add_argument("--landmarks", default="", help="landmarks the robot sees, e.g. 1,3")
    r.add_argument("--max-steps", type=int, default=10_000)
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_run)

    d = ts.add_parser("render", help="draw a task or a GIG (dot, svg or png by the suffix of -o)")
    d.add_argument("file", help="task file, or a library with --gig")
    d.add_argument("-o", "--out", required=True)
    d.add_argument("--task", help="which task of the file (default: the first)")
    d.add_argument("--gig", help="draw this GIG of the library FILE")
    d.add_argument("--catalogue", metavar="CAT.json")
    d.set_defaults(func=_render)

    g = ts.add_parser("generalize", help="GeneralizeTasks: a task library (GIGs) from task files")
    files_args(g)
    g.add_argument("--support", type=int, default=2, help="σ: tasks a fragment must occur in (2)")
    g.add_argument("--min-length", type=int, default=2, help="L: fewest vertices of a mined fragment (2)")
    g.add_argument("--ground-threshold", type=float, default=0.8, help="share of one value to ground a parameter")
    g.add_argument("--all-patterns", action="store_true",
                   help="keep every frequent pattern, not only the closed ones (no larger GIG in the same tasks)")
    g.add_argument("-o", "--out", metavar="LIB.json", help="write the library")
    g.add_argument("--json", action="store_true")
    g.set_defaults(func=_generalize)

    def _help(args: argparse.Namespace) -> int:
        tp.print_help()
        return 0
    tp.set_defaults(func=_help)


# ---- mine-trees -------------------------------------------------------------------------------------------
def _mine_trees(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.tasks.trees import Forest, mine

    t0 = time.perf_counter()
    forest = Forest.read(args.file)
    t1 = time.perf_counter()
    res = mine(forest, args.support, induced=args.induced, max_size=args.max_size, max_patterns=args.max_patterns)
    t2 = time.perf_counter()
    doc = {"file": str(args.file), "trees": forest.trees, "nodes": forest.nodes, "support": args.support,
           "induced": bool(args.induced), "count": len(res.patterns), "truncated": res.truncated,
           "seconds": {"read": round(t1 - t0, 4), "mine": round(t2 - t1, 4)},
           "patterns": [{"pattern": " ".join(map(str, p.code)), "size": p.size, "support": p.support}
                        for p in res.patterns]}
    if res.truncated:
        print(f"knowbot: warning: stopped after {args.max_patterns} patterns (--max-patterns)", file=sys.stderr)
    emit(doc, args.json, "\n".join(p.text() for p in res.patterns))
    return 0


# ---- teach-ig ---------------------------------------------------------------------------------------------
def _teach(args: argparse.Namespace) -> int:
    from knowbot.tasks.catalogue import Catalogue
    from knowbot.tasks.generalize import TaskLibrary
    from knowbot.tasks.teaching import TeachingDialogue

    cat = Catalogue.load(args.catalogue)
    lib_path = Path(args.library) if args.library else None
    lib = TaskLibrary.load(lib_path, cat) if lib_path and lib_path.exists() else TaskLibrary(cat)
    interactive = sys.stdin.isatty()

    def read(prompt: str) -> str | None:
        if interactive:
            try:
                return input(prompt)
            except EOFError:
                return None
        line = sys.stdin.readline()
        return None if line == "" else line.rstrip("\n")

    dialogue = TeachingDialogue(lib, read=read, write=lambda s: print(s, flush=True), tau=args.tau,
                                random_state=args.seed, name=args.name, echo=not interactive)
    task = dialogue.run()
    if task is None:
        return 1
    if lib_path:
        lib.save(lib_path)
        print(f"R: (library saved to {lib_path})")
    if args.out:
        task.save(args.out)
    return 0


# ---- tasks ... --------------------------------------------------------------------------------------------
def _load(args: argparse.Namespace):
    from knowbot.tasks.catalogue import Catalogue
    from knowbot.tasks.generalize import TaskLibrary
    from knowbot.tasks.graph import load_tasks

    cat = Catalogue.load(getattr(args, "catalogue", None))
    lib = TaskLibrary.load(args.library, cat) if getattr(args, "library", None) else None
    tasks = []
    for f in getattr(args, "files", None) or [args.file]:
        tasks += load_tasks(f, cat, lib.targets() if lib else None)
    return cat, lib, tasks


def _pick(tasks: list, name: str | None):
    if name is None:
        return tasks[0]
    for t in tasks:
        if t.name == name:
            return t
    raise KnowbotError(f"no task {name!r} (tasks: {', '.join(t.name for t in tasks)})")


def _validate(args: argparse.Namespace) -> int:
    from knowbot.cli import emit

    _cat, _lib, tasks = _load(args)
    doc = {"valid": True, "tasks": [{"name": t.name, "vertices": len(t), "edges": len(t.edges)} for t in tasks]}
    emit(doc, args.json, "\n".join(f"{t.name}: valid ({len(t)} vertices, {len(t.edges)} edges)" for t in tasks))
    return 0


def _tree(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.tasks.trees import Forest, LabelIndex, to_tree

    _cat, _lib, tasks = _load(args)
    index = LabelIndex()
    trees = [to_tree(t) for t in tasks]
    codes = [tr.code(index) for tr in trees]
    if args.zaki:
        Forest.from_codes(codes).write(args.zaki)
    doc = {"labels": [index.label(i) for i in range(len(index))],
           "trees": [{"name": t.name, "tree": tr.text(), "code": c, "vertices": list(tr.vertices)}
                     for t, tr, c in zip(tasks, trees, codes)]}
    emit(doc, args.json, "\n".join(f"{t.name}: {tr.text()}" for t, tr in zip(tasks, trees)))
    return 0


def _run(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.tasks.execution import SimulatedRobot, execute

    cat, lib, tasks = _load(args)
    task = _pick(tasks, args.task)
    try:
        seen = {int(x) for x in args.landmarks.split(",") if x.strip()}
    except ValueError:
        raise KnowbotError(f"--landmarks is a list of landmark ids like 1,3, not {args.landmarks!r}") from None
    robot = SimulatedRobot(cat, landmarks=seen)
    targets = dict(lib.targets()) if lib else {}
    targets.update({t.name: t for t in tasks})
    res = execute(task, robot, targets=targets, catalogue=cat, max_steps=args.max_steps)
    doc = res.to_dict() | {"task": task.name, "final": {"angles": robot.angles, "holding": robot.holding,
                                                       "blocks": robot.blocks, "display": robot.display}}
    lines = [("  " * s.depth) + (f"{s.vertex}: {s.text}" if s.text else f"{s.vertex}: {s.type} {s.action}")
             + (f" -> {s.output}" if s.type in ("Conditional", "Loop") else "") for s in res.steps]
    lines.append(f"{res.status} after {len(res.steps)} steps")
    emit(doc, args.json, "\n".join(lines))
    return 0 if res.status == "done" else 3


def _render(args: argparse.Namespace) -> int:
    from knowbot.tasks.catalogue import Catalogue
    from knowbot.tasks.generalize import TaskLibrary
    from knowbot.tasks.render import render

    if args.gig:
        lib = TaskLibrary.load(args.file, Catalogue.load(args.catalogue))
        out = render(lib.gig(args.gig), args.out)
    else:
        args.library = None
        _cat, _lib, tasks = _load(args)
        out = render(_pick(tasks, args.task), args.out)
    print(out)
    return 0


def _generalize(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.tasks.generalize import TaskLibrary

    cat, _lib, tasks = _load(args)
    t0 = time.perf_counter()
    lib = TaskLibrary(cat, support=args.support, min_length=args.min_length,
                      ground_threshold=args.ground_threshold, closed=not args.all_patterns).fit(tasks)
    dt = time.perf_counter() - t0
    if args.out:
        lib.save(args.out)
    gigs = lib.gigs_
    doc = {"tasks": len(tasks), "gigs": len(gigs), "patterns": lib.pattern_count(), "seconds": round(dt, 4),
           "library": [{"name": g.name, "size": g.size, "support": g.support, "full": g.full,
                        "open": [p.key for p in g.open_params], "pattern": g.pattern} for g in gigs]}
    lines = [f"{len(tasks)} tasks -> {len(gigs)} GIGs ({lib.pattern_count()} before the closed filter) in "
             f"{dt * 1000:.1f} ms"]
    lines += [f"{g.name:8s} {g.size:3d} vertices, in {g.support} task(s){' (full task)' if g.full else ''}, "
              f"open: {', '.join(p.key for p in g.open_params) or '-'}" for g in gigs]
    emit(doc, args.json, "\n".join(lines))
    return 0
