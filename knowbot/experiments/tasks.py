"""The task-library experiment: Table 4.3 (autocompletion while teaching the Baxter task sets)."""
from __future__ import annotations

import math
import random
import statistics
from pathlib import Path
from typing import Any

from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress

# Table 4.3 of the thesis, and the text around it (OPT bounds, library sizes).
THESIS = {"S_d": {"max": 70.65, "avg": 33.44, "std": 14.0, "partial": (4.72, 1.56), "complete": (0.0, 0.0),
                  "library": 21, "opt": 92},
          "S_r": {"max": 100.0, "avg": 81.92, "std": 7.05, "partial": (4.70, 1.58), "complete": (15.0, 0.0),
                  "library": 45, "opt": 184}}
SETTINGS = {"support": 2, "min_length": 2, "tau": 0.3}


def opt_bound(sizes: list[int], tau: float) -> int:
    """OPT: every task proposed once τ of it is taught, i.e. n - ceil(τ n) steps saved per task (so
    OPT <= (1 - τ) n; the thesis's OPT_d = 92 for 140 vertices)."""
    return sum(n - math.ceil(tau * n - 1e-9) for n in sizes)


def run_set(tasks: list, orderings: int, seed: int, *, oracle: bool = False, progress: Progress | None = None,
            label: str = "") -> dict[str, Any]:
    """Teaches ``orderings`` random orderings of ``tasks`` from an empty library each; per ordering the
    steps saved, the tasks partially / completely autocompleted, proposals, suggestions."""
    from knowbot.tasks import Autocompleter, Catalogue, TaskLibrary
    from knowbot.tasks.simulate import teach_all

    cat = Catalogue.load()
    rng = random.Random(seed)
    bound = opt_bound([len(t) for t in tasks], SETTINGS["tau"])
    per: list[dict[str, float]] = []
    by_position = [0.0] * len(tasks)
    lib = None
    for k in range(orderings):
        order = tasks[:]
        rng.shuffle(order)
        lib = TaskLibrary(cat, support=SETTINGS["support"], min_length=SETTINGS["min_length"])
        ac = Autocompleter(lib, tau=SETTINGS["tau"], random_state=seed * 100_003 + k)
        out = teach_all(order, lib, ac, oracle=oracle)
        per.append({"saved": 100.0 * sum(o.length_saved for o in out) / bound,
                    "teach_saved": 100.0 * sum(o.saved for o in out) / bound,
                    "partial": sum(1 for o in out if o.accepted and not o.complete),
                    "complete": sum(1 for o in out if o.complete),
                    "accepted": sum(o.accepted for o in out), "rejected": sum(o.rejected for o in out),
                    "suggested": sum(o.suggestions for o in out),
                    "suggested_right": sum(o.suggestions_right for o in out)})
        for i, o in enumerate(out):
            by_position[i] += 100.0 if o.accepted else 0.0
        if progress:
            progress.step(f"{label} ordering {k + 1}")
    saved = [p["saved"] for p in per]
    teach = [p["teach_saved"] for p in per]
    sug = sum(p["suggested"] for p in per)

    def ms(key: str) -> tuple[float, float]:
        vals = [p[key] for p in per]
        return statistics.mean(vals), statistics.pstdev(vals)

    return {"orderings": orderings, "bound": bound, "max": max(saved), "avg": statistics.mean(saved),
            "std": statistics.pstdev(saved), "min": min(saved),
            "teach_max": max(teach), "teach_avg": statistics.mean(teach), "teach_std": statistics.pstdev(teach),
            "partial": ms("partial"),
            "complete": ms("complete"), "accepted": ms("accepted"), "rejected": ms("rejected"),
            "suggestions_right": (100.0 * sum(p["suggested_right"] for p in per) / sug) if sug else None,
            "library": len(lib) if lib is not None else 0,
            "patterns": lib.pattern_count() if lib is not None else 0,
            "by_position": [v / orderings for v in by_position], "saved": saved}


def _pm(v: tuple[float, float], nd: int = 2) -> str:
    return f"{v[0]:.{nd}f} ± {v[1]:.{nd}f}"


@register("table-4.3", "Table 4.3: steps saved by autocompletion while teaching the Baxter task sets")
def table_4_3(data: Path, out: Path | None, *, orderings: int = 1000, oracle_orderings: int | None = None,
              seed: int = 0) -> ExperimentResult:
    """1000 random orderings of S_d and S_r (knowbot/tasks/data), the library updated after each task;
    σ = 2, L = 2, τ = 30 %. ``oracle_orderings`` (default min(orderings, 100)) also runs a perfect
    proposer for reference."""
    from knowbot.tasks import load_task_set

    sets = {"S_d": load_task_set("s_d"), "S_r": load_task_set("s_r")}
    frag_sets = {"S_d": load_task_set("s_d_fragments"), "S_r": load_task_set("s_r_fragments")}
    n_oracle = min(orderings, 100) if oracle_orderings is None else oracle_orderings
    prog = Progress("table-4.3", total=2 * (2 * orderings + n_oracle), delay=0.5)
    res = {name: run_set(ts, orderings, seed, progress=prog, label=name) for name, ts in sets.items()}
    frag = {name: run_set(ts, orderings, seed, progress=prog, label=f"{name} fragments")
            for name, ts in frag_sets.items()}
    orc = {name: run_set(ts, n_oracle, seed, oracle=True, progress=prog, label=f"{name} oracle")
           if n_oracle else None for name, ts in sets.items()}
    d, r = res["S_d"], res["S_r"]
    td, tr = THESIS["S_d"], THESIS["S_r"]
    rows = [
        {"measure": "Max. steps saved (%)", "S_d": round(d["max"], 2), "S_d thesis": td["max"],
         "S_r": round(r["max"], 2), "S_r thesis": tr["max"]},
        {"measure": "Avg. steps saved (%)", "S_d": _pm((d["avg"], d["std"])), "S_d thesis": "33.44 ± 14",
         "S_r": _pm((r["avg"], r["std"])), "S_r thesis": "81.92 ± 7.05"},
        {"measure": "Max. teaching steps saved (%)", "S_d": round(d["teach_max"], 2), "S_d thesis": None,
         "S_r": round(r["teach_max"], 2), "S_r thesis": None},
        {"measure": "Avg. teaching steps saved (%)", "S_d": _pm((d["teach_avg"], d["teach_std"])), "S_d thesis": None,
         "S_r": _pm((r["teach_avg"], r["teach_std"])), "S_r thesis": None},
        {"measure": "Part. autocompleted (tasks)", "S_d": _pm(d["partial"]), "S_d thesis": "4.72 ± 1.56",
         "S_r": _pm(r["partial"]), "S_r thesis": "4.70 ± 1.58"},
        {"measure": "Compl. autocompleted (tasks)", "S_d": _pm(d["complete"]), "S_d thesis": "0 ± 0",
         "S_r": _pm(r["complete"]), "S_r thesis": "15 ± 0"},
        {"measure": "Library size (GIGs)", "S_d": d["library"], "S_d thesis": td["library"],
         "S_r": r["library"], "S_r thesis": tr["library"]},
        {"measure": "  before the closed filter", "S_d": d["patterns"], "S_d thesis": None, "S_r": r["patterns"],
         "S_r thesis": None},
        {"measure": "OPT bound (steps)", "S_d": d["bound"], "S_d thesis": td["opt"], "S_r": r["bound"],
         "S_r thesis": tr["opt"]},
        {"measure": "Proposals accepted / ordering", "S_d": _pm(d["accepted"]), "S_d thesis": None,
         "S_r": _pm(r["accepted"]), "S_r thesis": None},
        {"measure": "Proposals rejected / ordering", "S_d": _pm(d["rejected"]), "S_d thesis": None,
         "S_r": _pm(r["rejected"]), "S_r thesis": None},
        {"measure": "Suggested values right (%)",
         "S_d": round(d["suggestions_right"], 1) if d["suggestions_right"] is not None else None,
         "S_d thesis": None,
         "S_r": round(r["suggestions_right"], 1) if r["suggestions_right"] is not None else None,
         "S_r thesis": None},
    ]
    fd, fr = frag["S_d"], frag["S_r"]
    rows += [
        {"measure": "Small-fragment sets: max. steps saved (%)", "S_d": round(fd["max"], 2), "S_d thesis": None,
         "S_r": round(fr["max"], 2), "S_r thesis": None},
        {"measure": "Small-fragment sets: avg. steps saved (%)", "S_d": _pm((fd["avg"], fd["std"])),
         "S_d thesis": None, "S_r": _pm((fr["avg"], fr["std"])), "S_r thesis": None},
        {"measure": "Small-fragment sets: part. / compl. autocompleted",
         "S_d": f"{fd['partial'][0]:.2f} / {fd['complete'][0]:.2f}", "S_d thesis": None,
         "S_r": f"{fr['partial'][0]:.2f} / {fr['complete'][0]:.2f}", "S_r thesis": None},
        {"measure": "Small-fragment sets: proposals accepted / rejected",
         "S_d": f"{fd['accepted'][0]:.2f} / {fd['rejected'][0]:.2f}", "S_d thesis": None,
         "S_r": f"{fr['accepted'][0]:.2f} / {fr['rejected'][0]:.2f}", "S_r thesis": None},
    ]
    if n_oracle:
        od, orr = orc["S_d"], orc["S_r"]
        rows.append({"measure": "Avg. steps saved, perfect proposer (%)", "S_d": _pm((od["avg"], od["std"])),
                     "S_d thesis": None, "S_r": _pm((orr["avg"], orr["std"])), "S_r thesis": None})
        rows.append({"measure": "Avg. teaching steps saved, perfect proposer (%)",
                     "S_d": _pm((od["teach_avg"], od["teach_std"])), "S_d thesis": None,
                     "S_r": _pm((orr["teach_avg"], orr["teach_std"])), "S_r thesis": None})
    summary = {"orderings": orderings, "oracle orderings": n_oracle, "support σ": SETTINGS["support"],
               "minimum length L": SETTINGS["min_length"], "τ": SETTINGS["tau"],
               "S_d avg steps saved (%)": round(d["avg"], 2), "S_r avg steps saved (%)": round(r["avg"], 2),
               "S_d target (avg >= 33.44 %)": "met" if d["avg"] >= td["avg"] else "missed",
               "S_r target (avg >= 81.92 %)": "met" if r["avg"] >= tr["avg"] else "missed",
               "small-fragment sets: S_d / S_r avg (%)": f"{fd['avg']:.2f} / {fr['avg']:.2f}"}
    result = ExperimentResult(
        "table-4.3", "Table 4.3: autocompletion while teaching the Baxter task sets (ours vs the thesis)",
        ["measure", "S_d", "S_d thesis", "S_r", "S_r thesis"], rows, summary,
        reference="thesis Table 4.3 and §4.2.3 (OPT_d <= 92, OPT_r <= 184, libraries of 21 and 45 GIGs)",
        notes=["S_d and S_r are ours (knowbot/tasks/data, written by tools/make_task_sets.py): the thesis's "
               "Baxter tasks are not published; 15 tasks, 140 vertices (9.33 on average, OPT 92 / 184) like the "
               "thesis's; five of them lie whole inside one larger task each (as a user reuses what was taught)",
               "small-fragment sets (s_d_fragments / s_r_fragments, the previous sets): 15 tasks of 140 vertices "
               "that share only small fragments (a pick-and-place, a wave, a conditional pointing, letters)",
               "steps saved = n - the taught task's vertices (an accepted GIG of k vertices becomes one Reference: "
               "k - 1 saved) - the proposals rejected, as a share of OPT = sum(n - ceil(τ n)): the reading under "
               "which the thesis's own figures agree (README, Table 4.3)",
               "teaching steps saved (the other reading): n - the vertices the teacher gives - the proposals it "
               "rejects; parameter answers are not counted as steps",
               "the teacher accepts a proposal exactly when the GIG, with its open parameters set, is the next "
               "fragment of the task (vertices, edges, exits, grounded values)",
               "Autocomplete as Algorithm 2: bestMatch is the largest candidate GIG (a seeded random choice among "
               "equally large ones), proposed once τ of it matches; only candidates that matched at least as "
               "many steps hold it back; a rejected GIG is not proposed again in the task",
               "library: executable frequent patterns of >= L vertices that are closed (no larger GIG in the same "
               "tasks), and every full task",
               "perfect proposer: proposes only right GIGs (the largest right one): what the library could save "
               "on these tasks; the gap to it is the cost of wrong proposals and of larger GIGs holding back"])
    if out:
        from knowbot.experiments.plot import line_chart

        xs = list(range(1, len(sets["S_r"]) + 1))
        line_chart(out / "table-4.3_by_position.png",
                   {"S_d": (xs[:len(sets["S_d"])], d["by_position"]), "S_r": (xs, r["by_position"])},
                   title="Tasks autocompleted (partly or wholly) by their position in the ordering",
                   xlabel="position of the task in the ordering", ylabel="orderings (%)")
    return result
