"""The ``knowbot`` command. Every command prints text, or one JSON document with ``--json``; bad input
is reported on stderr with exit status 2."""
from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path
from typing import Any, Sequence

from knowbot import __version__
from knowbot.errors import KnowbotError

# Modules whose ``cli.register`` adds commands (one line each; keep the order of ``knowbot --help``):
# "X" means knowbot/X/cli.py, a dotted "X.Y" the module knowbot/X/Y.py.
COMMAND_MODULES: tuple[str, ...] = (
    "kb",
    "pnp",
    "language",
    "language.speech_cli",
    "perception",
    "sim",
    "profile",
    "tasks",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit status 2, like every other bad input
        self.print_usage(sys.stderr)
        print(f"knowbot: error: {message}", file=sys.stderr)
        sys.exit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="knowbot", description="knowbot: a robot knowledge layer that learns from people.")
    p.add_argument("--version", action="version", version=f"knowbot {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    mp = sub.add_parser("map", help="semantic maps: build a Semantic Grid Map and Topological Graph")
    msub = mp.add_subparsers(dest="map_command", metavar="SUBCOMMAND", parser_class=_Parser)
    b = msub.add_parser("build", help="build the semantic map of a metric map",
                        description="Build the Semantic Grid Map, areas and Topological Graph of a metric map; "
                                    "writes semantic_map.json, areas.png, semantic_map.png and world.pl.")
    b.add_argument("map", help="ROS map_server YAML, or an image (PGM/PNG/PPM) with --resolution")
    b.add_argument("--world", help="world file (rooms, doors, objects) as in DESIGN.md")
    b.add_argument("--auto", action="store_true", help="segment areas automatically (room tags only name them)")
    b.add_argument("--resolution", type=float, help="metres per pixel of a bare image (default 0.05)")
    b.add_argument("--classify", choices=("auto", "ros"), default="auto",
                   help="free/occupied/unknown from the histogram (auto) or the YAML's thresholds (ros)")
    b.add_argument("--out", default="out/map", help="output folder (default out/map)")
    b.add_argument("--no-render", action="store_true", help="skip semantic_map.png")
    b.add_argument("--json", action="store_true", help="print the summary as JSON")
    r = msub.add_parser("route", help="shortest route between two points of a built map")
    r.add_argument("semantic_map", help="semantic_map.json or its folder")
    r.add_argument("start", type=float, nargs=2, metavar="start", help="X Y of the start, metres")
    r.add_argument("goal", type=float, nargs=2, metavar="goal", help="X Y of the goal, metres")
    r.add_argument("--json", action="store_true")
    b.set_defaults(func=_map_build)
    r.set_defaults(func=_map_route)
    mp.set_defaults(func=lambda a: _help(mp))

    ex = sub.add_parser("experiments", help="regenerate the thesis's tables next to our figures")
    esub = ex.add_subparsers(dest="exp_command", metavar="SUBCOMMAND", parser_class=_Parser)
    el = esub.add_parser("list", help="list the experiments")
    el.add_argument("--json", action="store_true")
    er = esub.add_parser("run", help="run one experiment")
    er.add_argument("name")
    er.add_argument("--json", action="store_true", help="print the result as one JSON document")
    er.add_argument("--out", help="folder for plots and the JSON result")
    er.add_argument("--data", help="the shared data folder (default ../shared/data)")
    el.set_defaults(func=_experiments)
    er.set_defaults(func=_experiments)
    ex.set_defaults(func=lambda a: _help(ex))

    # Each module with commands of its own registers them: knowbot/<module>/cli.py has
    # ``register(sub, parser_class)``, which adds its parsers and sets ``func`` on each.
    for module in COMMAND_MODULES:
        importlib.import_module(f"knowbot.{module}" if "." in module else f"knowbot.{module}.cli").register(sub, _Parser)
    return p


def _help(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        func = getattr(args, "func", None)
        if func is None:
            parser.print_help()
            return 0
        return int(func(args))
    except KnowbotError as e:
        print(f"knowbot: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("knowbot: interrupted", file=sys.stderr)
        return 130


def emit(doc: Any, as_json: bool, text: str) -> None:
    if as_json:
        json.dump(doc, sys.stdout, indent=2, default=str)
        sys.stdout.write("\n")
    else:
        print(text)


def _map_build(args: argparse.Namespace) -> int:
    from knowbot.maps import MetricMap, build_semantic_map
    from knowbot.progress import Progress
    from knowbot.world import World

    world = World.load(args.world) if args.world else None
    map_path = args.map
    resolution = args.resolution
    if resolution is None and world is not None:
        resolution = world.resolution  # the world file's resolution is for a map given as a bare image
    if (args.resolution is not None and world is not None and world.resolution is not None
            and args.resolution != world.resolution):
        raise KnowbotError(f"--resolution {args.resolution} disagrees with the world file's {world.resolution}",
                           path=args.world, field="resolution")
    m = MetricMap.load(map_path, resolution=resolution, classification=args.classify)
    if world is not None and world.map.resolve() != Path(map_path).resolve():
        raise KnowbotError(f"the world file names the map {world.map}, not {map_path}", path=args.world, field="map")
    prog = Progress(f"map build {Path(map_path).name}", total=6)
    sgm = build_semantic_map(m, world, automatic=args.auto, progress=prog.step)
    paths = sgm.save(args.out, render=not args.no_render)
    s = sgm.summary()
    s["outputs"] = {k: str(v) for k, v in paths.items()}
    cl = s["classification"]
    lines = [
        f"map            {s['map']}",
        f"pixels         {s['pixels']:,} ({m.width} x {m.height} at {m.resolution} m/px)",
        f"classification {cl['mode']}: free {cl['free']:,}, occupied {cl['occupied']:,}, unknown {cl['unknown']:,}"
        + (f" (free grey {cl['free_value']}, unknown grey {cl['unknown_value']})" if cl["mode"] == "auto" else ""),
        f"walls          {s['wall_lines']} lines, grid at {s['grid_theta_deg']} deg "
        f"(wall directions {', '.join(f'{d:g}' for d in s['wall_directions_deg'])} deg), "
        f"x_min {s['x_min_m']} m, y_min {s['y_min_m']} m",
        f"cells          {s['cells']:,} ({s['pixels_per_cell']} pixels per cell), {s['connect']:,} connected pairs",
        f"areas          {s['areas']}" + (" (automatic)" if args.auto or world is None or not world.rooms else " (from room tags)"),
        f"graph          {s['nodes']} nodes, {s['edges']} edges",
        f"objects        {s['objects']}",
        "seconds        " + ", ".join(f"{k} {v:.3f}" for k, v in s["seconds"].items()),
        "outputs        " + ", ".join(str(p) for p in paths.values()),
    ]
    emit(s, args.json, "\n".join(lines))
    return 0


def _map_route(args: argparse.Namespace) -> int:
    from knowbot.maps import SemanticGridMap

    sgm = SemanticGridMap.load(args.semantic_map)
    cells = []
    for name, (x, y) in (("start", args.start), ("goal", args.goal)):
        c = sgm.cell_at(x, y)
        if c is None:
            raise KnowbotError(f"({x:g}, {y:g}) is outside the map", field=name)
        if not sgm.cells[c].area:
            raise KnowbotError(f"({x:g}, {y:g}) is not in any area (cell c{c} has no free space)", field=name)
        cells.append(c)
    route = sgm.route(cells[0], cells[1])
    if route is None:
        doc = {"start_cell": cells[0], "goal_cell": cells[1], "route": None}
        emit(doc, args.json, "no route: the two areas are not connected")
        return 1
    nodes = [sgm.graph.nodes[n] for n in route.nodes]
    doc = {"start_cell": cells[0], "goal_cell": cells[1], "length_m": route.length,
           "nodes": [{"id": n.id, "name": n.name, "kind": n.kind, "x": n.x, "y": n.y} for n in nodes],
           "behaviours": route.behaviours}
    text = " -> ".join(f"{n.name}" for n in nodes) + f"  ({route.length:.2f} m)"
    emit(doc, args.json, text)
    return 0


def _experiments(args: argparse.Namespace) -> int:
    from knowbot import experiments

    if args.exp_command == "list":
        items = [{"name": e.name, "title": e.title} for e in experiments.REGISTRY.values()]
        emit(items, args.json, "\n".join(f"{e['name']:12s} {e['title']}" for e in items))
        return 0
    result = experiments.run(args.name, data=args.data, out=args.out)
    emit(result.to_dict(), args.json, result.text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
