"""Preference models per user, task and parameter, kept in the knowledge base (``cdsr_model/4`` and
``cdsr_feedback/7`` of ``prolog/profile.pl``) and so saved and loaded with the world knowledge
(:meth:`KnowledgeBase.save`, :meth:`KnowledgeBase.load`).

Example::

    prefs = Preferences(kb)
    prefs.create("ann", "deliver", "luca", relation="near", target="luca", room=RoomLayout.from_kb(kb, "office1"))
    grid = FloorGrid.from_semantic_map(kb.semantic_map)
    x, y, theta = prefs.goal_pose("ann", "deliver", "luca", grid)
    prefs.feedback("ann", "deliver", "luca", x, y, good=False)
    kb.save("out/kb")                       # the models and their feedback with it
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Any

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.profile.cdsr import DensityParams, PreferenceModel, Target
from knowbot.profile.grid import FloorGrid
from knowbot.profile.transfer import Candidate, RoomLayout, TransferReport, choose_model, transfer


@dataclass(frozen=True)
class ModelInfo:
    """A stored model: its key, relation, target, room, and how much feedback it has."""
    user: str
    task: str
    parameter: str
    relation: str
    target: str
    room: str | None
    room_type: str | None
    good: int
    bad: int
    transferred: bool


class Preferences:
    """The users' preference models in a knowledge base.

    Args:
        kb: the :class:`~knowbot.kb.KnowledgeBase`.
        sigma: the fixed standard deviation of the feedback components of new models (metres).
        params: the default densities of new models.
    """

    def __init__(self, kb: Any, *, sigma: float = 0.1, params: DensityParams | None = None) -> None:
        self.kb, self.sigma, self.params = kb, sigma, params or DensityParams()

    # ---- models ---------------------------------------------------------------------------------------
    def create(self, user: str, task: str, parameter: str, *, target: Target | str, relation: str = "near",
               room: RoomLayout | None = None, area: str | None = None, model: PreferenceModel | None = None,
               replace: bool = False) -> PreferenceModel:
        """A new model (from the relation's default, or ``model``: a transferred one) for a user, a task and
        a parameter. ``target``: a :class:`Target` or the label of an instance of the knowledge base.
        \\raises KnowbotError: a model with that key exists (``replace=True`` starts it again)."""
        if model is None:
            t = target if isinstance(target, Target) else self._target(target)
            model = PreferenceModel(relation, t, sigma=self.sigma, area=area, params=self.params)
        doc = model.to_doc()
        doc["room"] = None if room is None else room.to_doc()
        doc["task"] = task
        self.kb._call("cdsr_create", user=_key(user, "user"), task=_key(task, "task"),
                      param=_key(parameter, "parameter"), doc=doc, replace=bool(replace))
        for f in model.feedback:
            self.feedback(user, task, parameter, f.x, f.y, good=f.good)
        return self.model(user, task, parameter)

    def model(self, user: str, task: str, parameter: str) -> PreferenceModel:
        """The stored model with its feedback. \\raises KnowbotError: no such model (the message names
        those there are)."""
        r = self.kb._call("cdsr_get", user=_key(user, "user"), task=_key(task, "task"), param=_key(parameter, "parameter"))
        return PreferenceModel.from_doc(r["doc"], r["feedback"])

    def room(self, user: str, task: str, parameter: str) -> RoomLayout | None:
        r = self.kb._call("cdsr_get", user=_key(user, "user"), task=_key(task, "task"), param=_key(parameter, "parameter"))
        return None if r["doc"].get("room") is None else RoomLayout.from_doc(r["doc"]["room"])

    def models(self) -> list[ModelInfo]:
        out = []
        for m in self.kb._call("cdsr_models"):
            d = m["doc"]
            room = d.get("room") or {}
            out.append(ModelInfo(m["user"], m["task"], m["param"], d["relation"], d["target"]["label"],
                                 room.get("label"), room.get("concept"), m["good"], m["bad"], d.get("prior") is not None))
        return out

    def forget(self, user: str, task: str, parameter: str) -> None:
        self.kb._call("cdsr_forget", user=_key(user, "user"), task=_key(task, "task"), param=_key(parameter, "parameter"))

    # ---- using and teaching them -------------------------------------------------------------------------
    def feedback(self, user: str, task: str, parameter: str, x: float, y: float, *, good: bool) -> dict[str, int]:
        """Records the user's Boolean feedback on the pose (x, y) reached for that task; returns the
        counts {good, bad}. \\raises KnowbotError: no model for that user, task and parameter (nothing
        is recorded)."""
        for v, n in ((x, "x"), (y, "y")):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)) or not np.isfinite(v):
                raise KnowbotError(f"must be a finite number, not {v!r}", field=n)
        if not isinstance(good, (bool, np.bool_)):
            raise KnowbotError(f"feedback is true or false, not {good!r}", field="good")
        return self.kb._call("cdsr_feedback", user=_key(user, "user"), task=_key(task, "task"),
                             param=_key(parameter, "parameter"), x=float(x), y=float(y), good=bool(good))

    def goal_pose(self, user: str, task: str, parameter: str, grid: FloorGrid,
                  rng: np.random.Generator | int | None = None, n: int = 1) -> np.ndarray:
        """Goal poses (x, y, theta) sampled from the model: (3,) for n = 1, else (n, 3).
        \\raises KnowbotError: no such model; a room with no free space."""
        poses = self.model(user, task, parameter).sample(grid, rng, n)
        return poses[0] if n == 1 else poses

    def transfer(self, user: str, task: str, parameter: str, *, target: Target | str, room: RoomLayout,
                 grid: FloorGrid, relation: str = "near", area: str | None = None, source_grid: FloorGrid | None = None,
                 random_state: int = 0, threshold: float = 0.5, replace: bool = False) -> TransferReport:
        """A new model for a room or user that has none, transferred from the best stored one (same task,
        same room type, most objects in common), or the default when none fits; stored under
        (user, task, parameter). \\raises KnowbotError: the model exists (``replace``)."""
        t = target if isinstance(target, Target) else self._target(target)
        cands = [Candidate(i.user, i.task, i.parameter, self.room(i.user, i.task, i.parameter), i.good)
                 for i in self.models()]
        choice = choose_model(cands, user=user, task=task, room=room, exclude=(user, task, parameter),
                              random_state=random.Random(random_state))
        if choice.chosen is None:
            m = self.create(user, task, parameter, target=t, relation=relation, room=room, area=area, replace=replace)
            return TransferReport(choice, {}, None, [], m)
        c = choice.chosen
        src = self.model(c.user, c.task, c.parameter)
        model, rels, matching, layout = transfer(src, c.room, room, t, grid, source_grid, relation=relation, area=area,
                                                 threshold=threshold, random_state=random_state)
        model.prior.source = [c.user, c.task, c.parameter]
        m = self.create(user, task, parameter, target=t, room=room, model=model, replace=replace)
        return TransferReport(choice, matching, layout, rels, m)

    def _target(self, label: str) -> Target:
        i = self.kb.instance(label)
        return Target(i["label"], float(i["x"]), float(i["y"]), None if i.get("theta") is None else float(i["theta"]))


def _key(v: Any, name: str) -> str:
    if not isinstance(v, str) or not v.strip():
        raise KnowbotError(f"the {name} is a non-empty text, not {v!r}", field=name)
    return v.strip()
