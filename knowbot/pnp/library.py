"""The plan library: plans by name, from folders (``NAME.pnml`` or ``NAME.plan``) or added in memory."""
from __future__ import annotations

from pathlib import Path
from typing import Iterable, Sequence

from knowbot.errors import KnowbotError
from knowbot.pnp.plan import Plan

PLAN_SUFFIXES = (".pnml", ".plan")


def load_plan(path: str | Path, rules: str | Path | None = None) -> Plan:
    """Reads a plan file: PNML (``.pnml``, or any file starting with ``<``) or plan text (``.plan``).

    Args:
        path: the file.
        rules: execution rules (``.er``) for plan text; by default ``NAME.er`` beside a ``NAME.plan``.

    Raises:
        KnowbotError: a missing or unreadable file, or any error in it.
    """
    from knowbot.pnp.plantext import compile_plan_file
    from knowbot.pnp.pnml import read_pnml

    p = Path(path)
    if not p.is_file():
        raise KnowbotError("no such plan file", path=str(p))
    try:
        head = p.read_bytes()[:200].lstrip()
    except OSError as e:
        raise KnowbotError(f"cannot read the plan: {e.strerror or e}", path=str(p)) from None
    if p.suffix.lower() == ".pnml" or (p.suffix.lower() != ".plan" and head.startswith(b"<")):
        if rules is not None:
            raise KnowbotError("execution rules apply to plan text (.plan), not to PNML", path=str(rules))
        return read_pnml(p)
    return compile_plan_file(p, rules)


class PlanLibrary:
    """Plans found by name: first those added in memory, then ``NAME.pnml`` / ``NAME.plan`` in the folders.

    Args:
        folders: where plan files are looked for, in order.
        plans: plans to add in memory.
    """

    def __init__(self, folders: Sequence[str | Path] = (), plans: Iterable[Plan] = ()) -> None:
        self.folders = [Path(f) for f in folders]
        self._plans: dict[str, Plan] = {}
        self._loaded: dict[str, Plan | None] = {}
        for f in self.folders:
            if not f.is_dir():
                raise KnowbotError("the plan library folder does not exist", path=str(f))
        for p in plans:
            self.add(p)

    def add(self, plan: Plan) -> None:
        """Adds (or replaces) a plan under its name."""
        self._plans[plan.name] = plan

    def file_for(self, name: str) -> Path | None:
        """The file that holds plan ``name``, if any."""
        if not name or "/" in name or "\\" in name or name.startswith("."):
            return None
        for f in self.folders:
            for suf in PLAN_SUFFIXES:
                cand = f / f"{name}{suf}"
                if cand.is_file():
                    return cand
        return None

    def find(self, name: str) -> Plan | None:
        """Plan ``name`` or None. \\raises KnowbotError when its file has errors."""
        if name in self._plans:
            return self._plans[name]
        if name not in self._loaded:
            f = self.file_for(name)
            plan = load_plan(f) if f is not None else None
            if plan is not None:
                plan.name = name  # the library's name for it, whatever its PLAN NAME comment says
            self._loaded[name] = plan
        return self._loaded[name]

    def get(self, name: str) -> Plan:
        """Plan ``name``. \\raises KnowbotError when the library does not have it."""
        p = self.find(name)
        if p is None:
            where = ", ".join(str(f) for f in self.folders) or "no folders"
            raise KnowbotError(f"no sub-plan {name!r} in the plan library (looked for {name}.pnml and "
                               f"{name}.plan in {where}, and among {len(self._plans)} plans in memory)")
        return p

    def __contains__(self, name: str) -> bool:
        return self.find(name) is not None
