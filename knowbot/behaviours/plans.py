"""The robot's behaviours as Petri Net Plans (thesis §3.4.2-3.4.4, Figs 3.13, 3.14), built with
:class:`knowbot.pnp.PlanBuilder`. Action names are ``base_param`` (PNPgen's convention): the base names
the implementation in :mod:`knowbot.behaviours.agent`, the parameter says what to say or do.

Conditions (answered by the agent's condition checker): ``cmd_<Frame>`` (the frame of the last command),
``KB_OK``, ``KB_NONE``, ``KB_MULTI``, ``KB_Conflict`` (the knowledge base's last answer), ``DotDetected``,
``UserLabel``, ``Yes``, ``No``, ``UserSpecification_ANY``, ``UserSpecification_DETAILS``, ``Reached``,
``PersonLost``, ``HeardStop``, ``KnownHere``, ``Recognized``. Context places: ``CCategorize``, ``CConfirm`` (Memorize),
``CWhichPlace`` (GoToPlace).
"""
from __future__ import annotations

from knowbot.pnp import PlanBuilder as _Builder


class PlanBuilder(_Builder):
    """PlanBuilder whose action names are made unique within the plan (``say_memorized`` twice becomes
    ``say_memorized`` and ``say_memorized_2``: the implementation reads only the first parameter)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._used: dict[str, int] = {}

    def _unique(self, name: str) -> str:
        n = self._used.get(name, 0) + 1
        self._used[name] = n
        return name if n == 1 else f"{name}_{n}"

    def action(self, name, at, **kw):  # type: ignore[override]
        return super().action(self._unique(name), at, **kw)

    def sensing(self, name, at, condition):  # type: ignore[override]
        return super().sensing(self._unique(name), at, condition)

# the frames the top-level plan dispatches, and the behaviour (sub-plan) of each
DISPATCH = {
    "Motion": "GoToPlace", "Arriving": "GoToPlace", "Memorize": "Memorize", "Being_in_category": "Memorize",
    "Forget": "Forget", "Update": "Update", "Home": "Home", "Cotheme": "Follow", "Change_direction": "Turn",
    "Perception_active": "LookAt", "Get_closer": "GetCloser", "Identify": "TellObjectKnown",
    "Stop": "StopRobot",
}


def main_plan() -> PlanBuilder:
    """Waits for a command and dispatches it to its behaviour; anything else gets an answer; loops."""
    b = PlanBuilder("Main")
    listen, got, nothing = b.sensing("listen_command", b.init, "UserRequest")
    silent, nonsense = b.branch(nothing, ["Silence", "(not Silence)"])
    b.connect(silent, b.init)
    b.connect(b.action("say_notunderstood", nonsense).output, b.init)
    outs = b.branch(got, [f"cmd_{f}" for f in DISPATCH] + ["cmd_none"])
    for (frame, behaviour), place in zip(DISPATCH.items(), outs):
        h = b.subplan(behaviour, place)
        b.connect(h.output, b.init)
    h = b.action("say_notunderstood", outs[-1])
    b.connect(h.output, b.init)
    return b


def memorize_plan() -> PlanBuilder:
    """Fig 3.13: Say / AddObject / AskForHelp; DotDetected, UserLabel, Yes / No, KB_OK / KB_Conflict;
    context places CCategorize and CConfirm choose the grammars."""
    b = PlanBuilder("Memorize")
    p = b.action("say_ready", b.init).output
    dot, seen, unseen = b.sensing("waitdot_memorize", p, "DotDetected")
    b.goal(b.action("say_nodot", unseen).output)
    lab, labelled, unlabelled = b.sensing("listen_label", seen, "UserLabel")
    b.context("CCategorize", enter=dot.start, leave=lab.end)  # the user names it while pointing
    # no label: a label that does not parse, or silence: ask once more, then give up
    again, labelled2, none2 = b.sensing("listen_label", b.action("say_whatisit", unlabelled).output, "UserLabel")
    b.goal(b.action("say_nolabel", none2).output)
    b.connect(labelled2, labelled)
    add, ok, conflict = b.sensing("addobject_new", labelled, "KB_OK")
    b.goal(b.action("say_memorized", ok).output)
    ask = b.action("askforhelp_conflict", conflict)
    ans, yes, not_yes = b.sensing("listen_confirm", ask.output, "Yes")
    b.context("CConfirm", enter=ask.start, leave=ans.end)
    keep = b.action("addobject_keep", yes)
    b.goal(b.action("say_memorized", keep.output).output)
    no_place, other = b.branch(not_yes, ["No", "(not No)"])
    rep = b.action("addobject_replace", no_place)
    b.goal(b.action("say_memorized", rep.output).output)
    b.goal(b.action("say_notmemorized", other).output)
    return b


def goto_place_plan() -> PlanBuilder:
    """Fig 3.14: GoTo and Say; KB_OK / KB_NONE / KB_MULTI, UserSpecification_ANY / _DETAILS, context
    CWhichPlace; the clarification loops until one place is left."""
    b = PlanBuilder("GoToPlace")
    g = b.action("ground_request", b.init)
    ok, none, multi = b.branch(g.output, ["KB_OK", "KB_NONE", "KB_MULTI"])
    b.goal(b.action("say_unknownplace", none).output)
    ask = b.action("say_whichone", multi)
    spec, answered, silent = b.sensing("listen_which", ask.output, "UserRequest")
    b.context("CWhichPlace", enter=ask.start, leave=spec.end)
    b.goal(b.action("say_notunderstood", silent).output)
    any_, details, other = b.branch(answered, ["UserSpecification_ANY", "UserSpecification_DETAILS",
                                               "(and (not UserSpecification_ANY) (not UserSpecification_DETAILS))"])
    b.goal(b.action("say_notunderstood", other).output)
    closest = b.action("choose_closest", any_)
    b.connect(closest.output, ok)
    refine = b.action("ground_specification", details)
    b.connect(refine.output, g.output)
    go = b.action("say_going", ok)
    nav, reached, failed = b.sensing("goto_target", go.output, "Reached")
    b.goal(b.action("say_arrived", reached).output)
    b.goal(b.action("say_cannotreach", failed).output)
    return b


def simple_plans() -> list[PlanBuilder]:
    """Forget, Update, Home, Follow, Turn, LookAt, GetCloser, TellObjectKnown, RecognizeObject, StopRobot."""
    out = []
    b = PlanBuilder("Forget")
    g = b.action("ground_theme", b.init)
    ok, none, multi = b.branch(g.output, ["KB_OK", "KB_NONE", "KB_MULTI"])
    b.goal(b.action("say_forgotten", b.action("forget_target", ok).output).output)
    b.goal(b.action("say_unknownobject", none).output)
    b.goal(b.action("say_toomany", multi).output)
    out.append(b)

    b = PlanBuilder("Update")
    g = b.action("ground_theme", b.init)
    ok, none, multi = b.branch(g.output, ["KB_OK", "KB_NONE", "KB_MULTI"])
    b.goal(b.action("say_unknownobject", none).output)
    b.goal(b.action("say_toomany", multi).output)
    show = b.action("say_showme", ok)
    dot, seen, unseen = b.sensing("waitdot_update", show.output, "DotDetected")
    b.goal(b.action("say_nodot", unseen).output)
    b.goal(b.action("say_updated", b.action("update_target", seen).output).output)
    out.append(b)

    b = PlanBuilder("Home")
    nav, reached, failed = b.sensing("goto_home", b.action("say_goinghome", b.init).output, "Reached")
    b.goal(b.action("say_arrived", reached).output)
    b.goal(b.action("say_cannotreach", failed).output)
    out.append(b)

    b = PlanBuilder("Follow")
    f, stopped, lost = b.sensing("follow_user", b.action("say_following", b.init).output, "HeardStop")
    b.goal(b.action("say_stopped", stopped).output)
    b.goal(b.action("say_lostyou", lost).output)
    out.append(b)

    b = PlanBuilder("Turn")
    b.goal(b.action("turn_direction", b.action("say_turning", b.init).output).output)
    out.append(b)

    b = PlanBuilder("LookAt")
    b.goal(b.action("lookat_phenomenon", b.action("say_looking", b.init).output).output)
    out.append(b)

    b = PlanBuilder("GetCloser")
    b.goal(b.action("getcloser_user", b.action("say_comingcloser", b.init).output).output)
    out.append(b)

    b = PlanBuilder("TellObjectKnown")
    dot, seen, unseen = b.sensing("waitdot_identify", b.init, "DotDetected")
    b.goal(b.action("say_nodot", unseen).output)
    known, unknown = b.branch(b.action("recognize_object", seen).output, ["KnownHere", "(not KnownHere)"])
    b.goal(b.action("say_whatitis", known).output)
    b.goal(b.subplan("RecognizeObject", unknown).output)  # nothing known there: what does it look like?
    out.append(b)

    b = PlanBuilder("RecognizeObject")  # thesis Fig. 3.7: the class from the views of those memorized
    like, unlike = b.branch(b.action("match_gallery", b.init).output, ["Recognized", "(not Recognized)"])
    b.goal(b.action("say_whatitis", like).output)  # "... it looks like a socket, like the socket."
    b.goal(b.action("say_whatitis", unlike).output)  # "I do not know this object."
    out.append(b)

    b = PlanBuilder("StopRobot")
    b.goal(b.action("say_stopping", b.action("stop_robot", b.init).output).output)
    out.append(b)
    return out


def all_plans() -> dict[str, object]:
    """Every behaviour's plan, built: {name: Plan}."""
    builders = [main_plan(), memorize_plan(), goto_place_plan(), *simple_plans()]
    return {b.name: b.build() for b in builders}
