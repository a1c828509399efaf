"""Experiments that regenerate the thesis's tables, our figures next to the thesis's.

``knowbot experiments list`` names them; ``knowbot experiments run NAME [--json] [--out DIR]`` runs one.
Each reads the real inputs from the shared data folder (``--data``, ``$KNOWBOT_DATA`` or
``../shared/data`` next to the repository).
"""
from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from knowbot.errors import KnowbotError


@dataclass
class ExperimentResult:
    """A table: rows of our figures with the thesis's (or the published) figures alongside."""
    name: str
    title: str
    columns: list[str]
    rows: list[dict[str, Any]]
    summary: dict[str, Any] = field(default_factory=dict)
    reference: str = ""
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def text(self) -> str:
        def fmt(v: Any) -> str:
            if v is None:
                return "-"
            if isinstance(v, float):
                return f"{v:.3f}" if abs(v) < 1000 else f"{v:,.0f}"
            if isinstance(v, int):
                return f"{v:,}"
            return str(v)

        cells = [[fmt(r.get(c)) for c in self.columns] for r in self.rows]
        widths = [max([len(c)] + [len(row[k]) for row in cells]) for k, c in enumerate(self.columns)]
        out = [self.title, ""]
        out.append("  ".join(c.rjust(w) if k else c.ljust(w) for k, (c, w) in enumerate(zip(self.columns, widths))))
        out.append("  ".join("-" * w for w in widths))
        for row in cells:
            out.append("  ".join(v.rjust(w) if k else v.ljust(w) for k, (v, w) in enumerate(zip(row, widths))))
        if self.summary:
            out.append("")
            for k, v in self.summary.items():
                out.append(f"{k}: {fmt(v)}")
        if self.reference:
            out += ["", f"reference: {self.reference}"]
        out += [f"note: {n}" for n in self.notes]
        return "\n".join(out)


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    run: Callable[[Path, Path | None], ExperimentResult]


REGISTRY: dict[str, Experiment] = {}


def register(name: str, title: str) -> Callable:
    def deco(fn: Callable[[Path, Path | None], ExperimentResult]) -> Callable:
        REGISTRY[name] = Experiment(name, title, fn)
        return fn
    return deco


def data_dir(data: str | Path | None = None) -> Path:
    """The shared data folder. \\raises KnowbotError when it is not there."""
    candidates = [Path(data)] if data else []
    if not data and os.environ.get("KNOWBOT_DATA"):
        candidates.append(Path(os.environ["KNOWBOT_DATA"]))
    if not data:
        here = Path(__file__).resolve().parents[2]
        candidates += [here.parent / "shared" / "data", Path.cwd().parent / "shared" / "data"]
    for c in candidates:
        if c.is_dir():
            return c
    raise KnowbotError("the shared data folder was not found (looked in "
                       + ", ".join(str(c) for c in candidates) + "); pass --data DIR")


def run(name: str, data: str | Path | None = None, out: str | Path | None = None) -> ExperimentResult:
    """Runs one experiment; with ``out``, writes NAME.json and its plots there."""
    _load_all()
    if name not in REGISTRY:
        raise KnowbotError(f"no experiment {name!r} (known: {', '.join(sorted(REGISTRY))})")
    out_dir = Path(out) if out else None
    if out_dir:
        out_dir.mkdir(parents=True, exist_ok=True)
    result = REGISTRY[name].run(data_dir(data), out_dir)
    if out_dir:
        (out_dir / f"{name}.json").write_text(json.dumps(result.to_dict(), indent=2))
    return result


def _load_all() -> None:
    from knowbot.experiments import maps  # noqa: F401  (registers table-3.1, table-3.2, rooms)
    from knowbot.experiments import grounding  # noqa: F401  (registers figure-3.18, huric-grounding)
    from knowbot.experiments import language  # noqa: F401  (registers huric, table-3.5)
    from knowbot.experiments import robot  # noqa: F401  (registers table-3.6, table-3.7)
    from knowbot.experiments import perception  # noqa: F401  (table-3.3, dot-detection, table-3.4, pose-error)
    from knowbot.experiments import profile  # noqa: F401  (registers figure-5.4, cdsr)
    from knowbot.experiments import speech  # noqa: F401  (registers rejection)
    from knowbot.experiments import tasks  # noqa: F401  (registers table-4.3)


_load_all()
