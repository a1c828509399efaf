"""The user-profile experiments: Fig. 5.4 (interactions to execute blocks-world commands with sensing
descriptors against the usual two-step pipeline) and CDSR (feedback rounds to learn a user's preferred
region, with and without transfer, in the mirrored offices of §5.2.2 and other layouts)."""
from __future__ import annotations

import random
import statistics
from pathlib import Path

from knowbot.experiments import ExperimentResult, register
from knowbot.progress import Progress


@register("figure-5.4", "Fig. 5.4: interactions to execute 50 blocks-world commands vs sensing descriptors known")
def figure_5_4(data: Path, out: Path | None, *, runs: int = 100, commands: int = 50, seed: int = 0) -> ExperimentResult:
    from knowbot.profile.blocks import BLOCKS_DESCRIPTORS, BlocksWorld, SimulatedUser

    names = [d.name for d in BLOCKS_DESCRIPTORS]
    ks = list(range(1, len(names) + 1))
    worlds = {"descriptors": BlocksWorld(pipeline="descriptors", on_multi="random", effects=False),
              "two-step": BlocksWorld(pipeline="two-step", on_multi="random", effects=False)}
    try:
        pool = worlds["descriptors"].all_commands()
        totals: dict[str, dict[int, list[int]]] = {p: {k: [] for k in ks} for p in worlds}
        answers: dict[str, dict[int, list[int]]] = {p: {k: [] for k in ks} for p in worlds}
        curves: dict[str, dict[int, list[float]]] = {p: {k: [0.0] * commands for k in ks} for p in worlds}
        failed = {p: 0 for p in worlds}
        prog = Progress("figure-5.4", total=len(ks) * runs, delay=0.5)
        for k in ks:
            for run in range(runs):
                rng = random.Random(f"{seed}/{k}/{run}")
                known = rng.sample(names, k)
                chosen = rng.sample(pool, commands)
                user_seed = rng.randrange(2 ** 31)
                for p, w in worlds.items():
                    w.reset(known, random_state=user_seed)
                    user = SimulatedUser(random.Random(user_seed), adaptive=False)
                    total = 0
                    for i, c in enumerate(chosen):
                        n, ok = user.run(w, c)
                        total += n
                        failed[p] += not ok
                        curves[p][k][i] += total / runs
                    totals[p][k].append(total)
                    answers[p][k].append(user.answers)
                prog.step(f"{k} descriptors known, run {run + 1}")
    finally:
        for w in worlds.values():
            w.close()
    rows = []
    for k in ks:
        o, b = totals["descriptors"][k], totals["two-step"][k]
        mo, mb = statistics.fmean(o), statistics.fmean(b)
        uo = mo + statistics.fmean(answers["descriptors"][k])
        ub = mb + statistics.fmean(answers["two-step"][k])
        rows.append({"descriptors known": k, "ours (mean)": mo, "ours (sd)": statistics.pstdev(o),
                     "two-step (mean)": mb, "two-step (sd)": statistics.pstdev(b),
                     "fewer interactions": 1 - mo / mb if mb else 0.0,
                     "utterances ours": uo, "utterances two-step": ub, "fewer utterances": 1 - uo / ub})
    few = [r for r in rows if r["descriptors known"] <= 2]
    summary = {
        "runs per point": runs, "commands per run": commands, "commands in the setting": len(pool),
        "reduction with 1 descriptor known": rows[0]["fewer interactions"],
        "reduction with 2 descriptors known": rows[1]["fewer interactions"],
        "reduction with all known": rows[-1]["fewer interactions"],
        "fewer utterances (descriptions and yes/no answers) with 1 known": rows[0]["fewer utterances"],
        "target (>= 50 % fewer interactions with few known) met at 1 known":
            "yes" if rows[0]["fewer interactions"] >= 0.5 else "no",
        "target met at 1 and 2 known": "yes" if all(r["fewer interactions"] >= 0.5 for r in few) else "no",
        "commands not executed within 40 descriptions": dict(failed),
    }
    res = ExperimentResult(
        "figure-5.4", f"Fig. 5.4: interactions for {commands} commands (mean of {runs} runs) vs sensing descriptors known",
        ["descriptors known", "ours (mean)", "ours (sd)", "two-step (mean)", "two-step (sd)", "fewer interactions",
         "utterances ours", "utterances two-step", "fewer utterances"],
        rows, summary=summary,
        reference="thesis Fig. 5.4: significantly fewer interactions with sensing descriptors; comparable when the "
                  "robot knows most descriptors; up to about 50 % fewer when it knows few",
        notes=["blocks world of §5.1.2 (five blocks, Table 5.1's six descriptors); the descriptors known are drawn "
               "at random for each run; commands: every primitive x block x descriptor (150), 50 drawn per run",
               "interactions = descriptions the user gives (the command and every other description after the robot "
               "asks or acts on the wrong block); the user changes to a descriptor not used yet in that command",
               "both pipelines pick at random among several matching blocks (the thesis's baseline rule); ours also "
               "asks about words it cannot sense, learns them (sd_grounding, Bayes' rule over the counts), combines "
               "the descriptions of one command and leaves out the blocks the user said no to",
               "the simulated user does not adapt to the robot (a random descriptor not used yet)",
               "utterances = interactions plus the user's yes / no to every action"])
    if out:
        from knowbot.experiments.plot import line_chart

        line_chart(out / "figure-5.4.png", {
            "sensing descriptors (ours)": (ks, [r["ours (mean)"] for r in rows]),
            "two-step (ground directly)": (ks, [r["two-step (mean)"] for r in rows])},
            title=f"Fig. 5.4: interactions for {commands} commands, mean of {runs} runs",
            xlabel="sensing descriptors known", ylabel="interactions", hlines={f"{commands} commands": commands})
        idx = list(range(1, commands + 1))
        line_chart(out / "figure-5.4-cumulative.png", {
            f"ours, {k} known": (idx, curves["descriptors"][k]) for k in (1, 2)} | {
            f"two-step, {k} known": (idx, curves["two-step"][k]) for k in (1, 2)},
            title="cumulative interactions over the commands (1 and 2 descriptors known)",
            xlabel="commands given", ylabel="cumulative interactions")
    return res
