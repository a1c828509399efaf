"""The scripted guided tour on the simulated robot (issue #7's target: the tour of 30 commands in under 20 s
of wall time): ``run_tour`` on the built-in office and home worlds, from a robot that knows only the map
and the rooms to the end of the tour, with the rendered RGB-D camera and the tagging pipeline for every
object learned. Wall and CPU time per run (the machine is shared: CPU time says how much of the wall time
was this process's), commands, and wall time per 30 commands. Results as JSON (``--out``).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from _results import finish

from knowbot.progress import Progress


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--worlds", nargs="+", default=["office", "home"])
    ap.add_argument("--out", help="JSON results file")
    a = ap.parse_args(argv)
    from knowbot.sim.tour import run_tour

    run_tour("home")  # warm up: imports, the Prolog engine, the C++ core
    rows = []
    prog = Progress("bench tour", total=a.repeats * len(a.worlds), delay=0.0)
    for world in a.worlds:
        runs = []
        for k in range(a.repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            r = run_tour(world, seed=k)
            runs.append({"seed": k, "wall_s": time.perf_counter() - w0, "cpu_s": time.process_time() - c0,
                         "commands": r.commands, "learned": len(r.learned), "sim_s": r.sim_seconds})
            prog.step(f"{world} seed {k}")
        best = min(runs, key=lambda x: x["wall_s"])
        row = {"world": world, "runs": runs, "best_wall_s": best["wall_s"],
               "median_wall_s": statistics.median(x["wall_s"] for x in runs),
               "median_cpu_s": statistics.median(x["cpu_s"] for x in runs),
               "wall_s_per_30_commands": max(30 * x["wall_s"] / x["commands"] for x in runs)}
        rows.append(row)
        print(f"{world}: {statistics.median(x['commands'] for x in runs):.0f} commands, wall median "
              f"{row['median_wall_s']:.1f} s (CPU {row['median_cpu_s']:.1f} s), at most "
              f"{row['wall_s_per_30_commands']:.1f} s per 30 commands")
    met = {"tour_30_commands_under_20_s": all(r["wall_s_per_30_commands"] < 20.0 and
                                               min(x["commands"] for x in r["runs"]) >= 30 for r in rows)}
    return finish("tour", {"tours": rows, "targets": {"wall_s_per_30_commands": 20.0}, "met": met}, a.out)


if __name__ == "__main__":
    sys.exit(main())
