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
def figure_5_4(data: Path, out: Path | None, *, runs: int = 100, commands: int = 50, seed: int = 0,
               cap: int = 400) -> ExperimentResult:
    """``cap``: the descriptions after which a command is given up (counted as ``cap``); the protocol has
    none ("repeated until the robot understood the command"), so it is set where it hardly ever binds:
    the baseline that knows only a shared descriptor (height) succeeds with 1/3 per round of the six."""
    from knowbot.profile.blocks import BLOCKS_DESCRIPTORS, BlocksWorld, SimulatedUser

    names = [d.name for d in BLOCKS_DESCRIPTORS]
    ks = list(range(1, len(names) + 1))
    # the baseline grounds directly: a word it cannot sense matches no block (thesis §5.1.2, the
    # property is changed "for both approaches"); "two-step, ignore": the reading that drops such words
    worlds = {"descriptors": BlocksWorld(pipeline="descriptors", on_multi="random", effects=False),
              "two-step": BlocksWorld(pipeline="two-step", on_multi="random", effects=False),
              "two-step, ignore": BlocksWorld(pipeline="two-step", on_multi="random", effects=False,
                                              unknown_words="ignore")}
    try:
        pool = worlds["descriptors"].all_commands()
        totals: dict[str, dict[int, list[int]]] = {p: {k: [] for k in ks} for p in worlds}
        answers: dict[str, dict[int, list[int]]] = {p: {k: [] for k in ks} for p in worlds}
        curves: dict[str, dict[int, list[float]]] = {p: {k: [0.0] * commands for k in ks} for p in worlds}
        failed = {p: 0 for p in worlds}
        one: dict[str, dict[str, list[int]]] = {}  # 1 known: the runs of each descriptor, per pipeline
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
                        n, ok = user.run(w, c, cap=cap)
                        total += n
                        failed[p] += not ok
                        curves[p][k][i] += total / runs
                    totals[p][k].append(total)
                    if k == 1:
                        one.setdefault(known[0], {q: [] for q in worlds})[p].append(total)
                    answers[p][k].append(user.answers)
                prog.step(f"{k} descriptors known, run {run + 1}")
    finally:
        for w in worlds.values():
            w.close()
    rows = []
    for k in ks:
        o, b = totals["descriptors"][k], totals["two-step"][k]
        mo, mb = statistics.fmean(o), statistics.fmean(b)
        mi = statistics.fmean(totals["two-step, ignore"][k])
        uo = mo + statistics.fmean(answers["descriptors"][k])
        ub = mb + statistics.fmean(answers["two-step"][k])
        rows.append({"descriptors known": k, "ours (mean)": mo, "ours (sd)": statistics.pstdev(o),
                     "two-step (mean)": mb, "two-step (sd)": statistics.pstdev(b),
                     "fewer interactions": 1 - mo / mb if mb else 0.0,
                     "two-step, unknown words ignored (mean)": mi, "fewer than that": 1 - mo / mi if mi else 0.0,
                     "utterances ours": uo, "utterances two-step": ub, "fewer utterances": 1 - uo / ub})
    few = [r for r in rows if r["descriptors known"] <= 2]
    summary = {
        "runs per point": runs, "commands per run": commands, "commands in the setting": len(pool),
        "reduction with 1 descriptor known": rows[0]["fewer interactions"],
        "reduction with 2 descriptors known": rows[1]["fewer interactions"],
        "reduction with all known": rows[-1]["fewer interactions"],
        "reduction with 1 known against the baseline that ignores the words it cannot sense":
            rows[0]["fewer than that"],
        "1 known, by the descriptor (runs; ours / two-step / two-step ignoring; fewer than each)": {
            d: f"{len(r['descriptors'])}; {statistics.fmean(r['descriptors']):.1f} / {statistics.fmean(r['two-step']):.1f} / "
               f"{statistics.fmean(r['two-step, ignore']):.1f}; "
               f"{1 - statistics.fmean(r['descriptors']) / statistics.fmean(r['two-step']):.0%} / "
               f"{1 - statistics.fmean(r['descriptors']) / statistics.fmean(r['two-step, ignore']):.0%}"
            for d, r in sorted(one.items())},
        "fewer utterances (descriptions and yes/no answers) with 1 known": rows[0]["fewer utterances"],
        "target (>= 50 % fewer interactions with few known) met at 1 known":
            "yes" if rows[0]["fewer interactions"] >= 0.5 else "no",
        "target met at 1 and 2 known": "yes" if all(r["fewer interactions"] >= 0.5 for r in few) else "no",
        f"commands not executed within {cap} descriptions": dict(failed),
    }
    res = ExperimentResult(
        "figure-5.4", f"Fig. 5.4: interactions for {commands} commands (mean of {runs} runs) vs sensing descriptors known",
        ["descriptors known", "ours (mean)", "ours (sd)", "two-step (mean)", "two-step (sd)", "fewer interactions",
         "two-step, unknown words ignored (mean)", "fewer than that", "utterances ours", "utterances two-step",
         "fewer utterances"],
        rows, summary=summary,
        reference="thesis Fig. 5.4: significantly fewer interactions with sensing descriptors; comparable when the "
                  "robot knows most descriptors; up to about 50 % fewer when it knows few",
        notes=["blocks world of §5.1.2 (five blocks, Table 5.1's six descriptors); the descriptors known are drawn "
               "at random for each run; commands: every primitive x block x descriptor (150), 50 drawn per run",
               "interactions = descriptions the user gives (the command and every other description after the robot "
               "asks or acts on the wrong block); the user changes to a descriptor not used yet in that command",
               "the two-step baseline grounds directly: a description with a word it cannot sense matches no block "
               "(it says it does not see it, without knowing why) and the user changes the property, as the thesis "
               "does for both approaches; the column 'unknown words ignored' is the baseline that drops such words "
               "and picks among all the blocks instead",
               "both pipelines pick at random among several matching blocks (the thesis's baseline rule); ours also "
               "asks about words it cannot sense, learns them (sd_grounding, Bayes' rule over the counts), combines "
               "the descriptions of one command and leaves out the blocks the user said no to",
               "the simulated user does not adapt to the robot (a random descriptor not used yet)",
               "utterances = interactions plus the user's yes / no to every action"])
    if out:
        from knowbot.experiments.plot import line_chart

        line_chart(out / "figure-5.4.png", {
            "sensing descriptors (ours)": (ks, [r["ours (mean)"] for r in rows]),
            "two-step (ground directly)": (ks, [r["two-step (mean)"] for r in rows]),
            "two-step, unknown words ignored": (ks, [r["two-step, unknown words ignored (mean)"] for r in rows])},
            title=f"Fig. 5.4: interactions for {commands} commands, mean of {runs} runs",
            xlabel="sensing descriptors known", ylabel="interactions", hlines={f"{commands} commands": commands})
        idx = list(range(1, commands + 1))
        line_chart(out / "figure-5.4-cumulative.png", {
            f"ours, {k} known": (idx, curves["descriptors"][k]) for k in (1, 2)} | {
            f"two-step, {k} known": (idx, curves["two-step"][k]) for k in (1, 2)},
            title="cumulative interactions over the commands (1 and 2 descriptors known)",
            xlabel="commands given", ylabel="cumulative interactions")
    return res


def _learn(model, prefs, key, grid, room, user, rng, *, cap: int, extra: int = 0, min_good: int = 0,
           snapshots: list | None = None):
    """Feedback rounds: the robot goes to a pose sampled from the model, the user says whether it likes
    it, until 90 % of the model's probability is in the user's region (the share of sampled poses that
    satisfy the user). Returns the rounds needed (None: not within ``cap``) and the satisfaction per
    round; then ``extra`` more rounds and until ``min_good`` good feedback (a source model in use)."""
    inside = user.inside(room)
    sat, done = [], None
    for r in range(cap + extra + 1):
        dm = model.density(grid)
        s = dm.mass(inside)
        sat.append(s)
        if snapshots is not None:
            snapshots.append((r, dm, list(model.feedback), s))
        if done is None and s >= 0.9:
            done = r
        if (done is not None and r >= done + extra and model.n_good >= min_good) or r >= cap + extra:
            break
        x, y, _ = dm.sample(rng, 1, model.target)[0]
        good = user.likes(room, x, y)
        model.add_feedback(x, y, good)
        if prefs is not None:
            prefs.feedback(*key, x, y, good=good)
    return done, sat


@register("cdsr", "CDSR: feedback rounds to learn a user's preferred region, with and without transfer")
def cdsr(data: Path, out: Path | None, *, seeds: int = 10, cap: int = 80, seed: int = 0) -> ExperimentResult:
    import numpy as np

    from knowbot.kb import KnowledgeBase
    from knowbot.profile.cdsr import PreferenceModel
    from knowbot.profile.preferences import Preferences
    from knowbot.profile.rooms import USERS, office_row

    row = office_row()
    grid = row.grid
    targets = {"office_b": "mirror image", "office_c": "same layout", "office_d": "cabinet moved"}
    rounds: dict[tuple[str, str], list[float]] = {}
    fails: dict[tuple[str, str], int] = {}
    curves: dict[tuple[str, str], list[list[float]]] = {}
    layouts: dict[str, dict] = {}
    chosen_ok = chosen_all = 0
    figs: dict[str, list] = {}
    prog = Progress("cdsr", total=seeds * len(USERS), delay=0.5)

    def record(key: tuple[str, str], done: int | None, sat: list[float]) -> None:
        rounds.setdefault(key, []).append(cap if done is None else done)
        fails[key] = fails.get(key, 0) + (done is None)
        curves.setdefault(key, []).append((sat + [sat[-1]] * (cap + 1))[:cap + 1])

    for s in range(seeds):
        with KnowledgeBase() as kb:
            prefs = Preferences(kb)
            rng = np.random.default_rng([seed, s])
            for u in USERS:  # each user teaches the robot in office_a first (§5.2.2: "the room to the right")
                key = (u.name, "deliver", row.people["office_a"])
                m = prefs.create(*key, target=row.person("office_a"), room=row.rooms["office_a"], area="office_a")
                snaps = [] if (s == 0 and u is USERS[0]) else None
                done, sat = _learn(m, prefs, key, grid, row.rooms["office_a"], u, rng, cap=cap, extra=0, min_good=3,
                                   snapshots=snaps)
                record(("office_a", "default"), done, sat)
                if snaps is not None:
                    figs["office_a"] = snaps
            for u in USERS:
                for room, kind in targets.items():
                    # without transfer: the relation's default
                    m0 = PreferenceModel("near", row.person(room), area=room)
                    done, sat = _learn(m0, None, None, grid, row.rooms[room], u, rng, cap=cap)
                    record((room, "default"), done, sat)
                    # with transfer: chosen among every model stored (each user's, in office_a)
                    key = (u.name, "deliver", row.people[room])
                    rep = prefs.transfer(*key, target=row.person(room), room=row.rooms[room], grid=grid, area=room,
                                         random_state=int(rng.integers(2 ** 31)))
                    chosen_all += 1
                    chosen_ok += rep.choice.chosen is not None and rep.choice.chosen.user == u.name
                    if s == 0 and u is USERS[0]:
                        layouts[room] = rep.to_dict()
                    snaps = [] if (s == 0 and u is USERS[0] and room == "office_b") else None
                    done, sat = _learn(rep.model, prefs, key, grid, row.rooms[room], u, rng, cap=cap,
                                       extra=3 if snaps is not None else 0, snapshots=snaps)
                    record((room, "transfer"), done, sat)
                    if snaps is not None:
                        figs["office_b"] = snaps
                    prefs.forget(*key)
                prog.step(f"seed {s + 1}, {u.name}")
    rows = [{"room": "office_a", "layout": "source", "start": "default",
             "rounds (mean)": statistics.fmean(rounds[("office_a", "default")]),
             "rounds (median)": statistics.median(rounds[("office_a", "default")]),
             "not within cap": fails[("office_a", "default")], "transfer / default": None}]
    for room, kind in targets.items():
        d, t = rounds[(room, "default")], rounds[(room, "transfer")]
        for start, vals in (("default", d), ("transfer", t)):
            rows.append({"room": room, "layout": kind, "start": start, "rounds (mean)": statistics.fmean(vals),
                         "rounds (median)": statistics.median(vals), "not within cap": fails[(room, start)],
                         "transfer / default": statistics.fmean(t) / statistics.fmean(d) if start == "transfer" else None})
    ratio_b = statistics.fmean(rounds[("office_b", "transfer")]) / statistics.fmean(rounds[("office_b", "default")])
    per_user = {}
    n = len(USERS)
    for k, u in enumerate(USERS):
        per_user[u.name] = {room: [round(statistics.fmean(rounds[(room, st)][k::n]), 1) for st in ("default", "transfer")]
                            for room in targets}
    summary = {"users": [f"{u.name}: {u.distance} m from the {u.start.lower()} towards the {u.toward.lower()}, "
                         f"radius {u.radius} m" for u in USERS],
               "seeds": seeds, "cap (rounds)": cap,
               "mirrored room: transfer / default rounds": ratio_b,
               "target (transfer at least halves the rounds in the mirrored room) met": "yes" if ratio_b <= 0.5 else "no",
               "models chosen from the same user": f"{chosen_ok}/{chosen_all}",
               "per user [default, transfer] mean rounds": per_user,
               "transfer office_a -> office_b (ann, seed 0)": layouts.get("office_b")}
    res = ExperimentResult(
        "cdsr", f"CDSR: feedback rounds until 90 % of sampled poses satisfy the user ({len(USERS)} users x {seeds} seeds)",
        ["room", "layout", "start", "rounds (mean)", "rounds (median)", "not within cap", "transfer / default"], rows,
        summary=summary,
        reference="thesis §5.2.2 (a demonstration, no figures): the model learned in one office, transferred to its "
                  "mirror image, needs less feedback there (Figs. 5.8, 5.9)",
        notes=["four offices on a corridor, each with a desk, a chair (the person sits there), a cabinet and a door "
               "(knowbot.profile.rooms); office_b is office_a's mirror image, office_c a copy, office_d has the "
               "cabinet on the other wall",
               "each user's hidden region is a disk placed by the same rule in every room; feedback is good inside it",
               "a round = the robot samples a goal pose from the model, the user gives Boolean feedback; satisfaction = "
               "the model's probability inside the region (what a large sample of goal poses would show)",
               "near default: a ring at 1 m around the person within 2.5 m, inside the person's room; feedback "
               "components sigma 0.1 m",
               "the source model is learned in office_a until 90 % and at least 3 good feedback; transfer chooses among "
               "every user's stored models (same task, same room type, most objects in common, own models first)",
               f"runs that did not reach 90 % count as {cap} rounds"])
    if out:
        from knowbot.experiments.plot import line_chart
        from knowbot.profile.render import heat_map, side_by_side

        xs = list(range(cap + 1))
        series = {}
        for room in ("office_b", "office_d"):
            for st in ("default", "transfer"):
                c = np.array(curves[(room, st)]).mean(axis=0)
                series[f"{room} {st}"] = (xs[:41], list(c[:41]))
        line_chart(out / "cdsr-satisfaction.png", series, title="mean satisfaction vs feedback rounds",
                   xlabel="feedback rounds", ylabel="share of poses the user likes", hlines={"90 %": 0.9})
        for room, name, caption in (("office_a", "cdsr-figure-5.8.png", "office_a from the default"),
                                    ("office_b", "cdsr-figure-5.9.png", "office_b transferred")):
            snaps = figs.get(room)
            if not snaps:
                continue
            first_bad = next((k for k, (_, _, fb, _) in enumerate(snaps) if sum(not f.good for f in fb) >= 2), None)
            picks = [0, first_bad if first_bad is not None else min(2, len(snaps) - 1), len(snaps) - 1]
            r_obj = row.rooms[room]
            panels = []
            for tag, k in zip("abc", picks):
                r, dm, fb, sat = snaps[k]
                panels.append(heat_map(grid, dm.full(), crop=row.bounds[room], objects=r_obj.objects, feedback=fb,
                                       region=USERS[0].region(r_obj), target=row.person(room), scale=3,
                                       title=f"({tag}) {len(fb)} feedback, {100 * sat:.0f} % liked"))
            side_by_side(out / name, panels)
    return res
