"""Fixtures for the map tests: the shared data folder, small synthetic maps written with Pillow, and
helpers that write world files and run the CLI."""
from __future__ import annotations

import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from PIL import Image

RES = 0.05  # metres per pixel of every synthetic map
MARGIN = 10  # unknown (grey 192) pixels around the building
WALL = 2  # wall thickness, pixels
ROOM = 80  # room side, pixels (4 m at 0.05 m/px)
GAP = 16  # the opening in the middle wall, pixels (0.8 m)
UNKNOWN_GREY = 192


# ---- shared data ------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The shared data folder: ../shared/data relative to the repository root (may not exist)."""
    return Path(__file__).resolve().parents[2].parent / "shared" / "data"


@pytest.fixture(scope="session")
def thesis_maps(shared_data: Path) -> Path:
    """../shared/data/maps/thesis, or a skip saying it is missing."""
    d = shared_data / "maps" / "thesis"
    if not (d / "dis-B1-2011-09-27.yaml").is_file():
        pytest.skip(f"../shared/data/maps/thesis not found: {d} (the thesis maps are needed for this test)")
    return d


# ---- synthetic maps ---------------------------------------------------------------------------------
def two_rooms_image(*, gap: bool = True) -> np.ndarray:
    """Two 4 m x 4 m rooms side by side, 2-px black walls, a 0.8 m gap in the middle wall (or none),
    grey 192 (unknown) outside. (H, W) uint8."""
    w = MARGIN + WALL + ROOM + WALL + ROOM + WALL + MARGIN
    h = MARGIN + WALL + ROOM + WALL + MARGIN
    a = np.full((h, w), UNKNOWN_GREY, np.uint8)
    a[MARGIN:MARGIN + 2 * WALL + ROOM, MARGIN:MARGIN + 3 * WALL + 2 * ROOM] = 0
    a[MARGIN + WALL:MARGIN + WALL + ROOM, MARGIN + WALL:MARGIN + WALL + ROOM] = 255
    a[MARGIN + WALL:MARGIN + WALL + ROOM, MARGIN + 2 * WALL + ROOM:MARGIN + 2 * WALL + 2 * ROOM] = 255
    if gap:
        r0 = MARGIN + WALL + (ROOM - GAP) // 2
        c0 = MARGIN + WALL + ROOM
        a[r0:r0 + GAP, c0:c0 + WALL] = 255
    return a


@dataclass(frozen=True)
class TwoRooms:
    """A synthetic two-room map on disk and the map-frame coordinates of its features (metres)."""
    folder: Path
    png: Path
    yaml: Path
    width: int
    height: int
    kitchen: tuple[float, float]  # centre of the left room
    office: tuple[float, float]  # centre of the right room
    door: tuple[float, float]  # centre of the gap in the middle wall
    left_wall: tuple[float, float]  # a point on the outer left wall
    outside: tuple[float, float]  # a point in the unknown margin

    def world(self, **entries: Any) -> dict[str, Any]:
        """A world file dict on this map with the given entries."""
        return {"map": self.yaml.name, **entries}

    def tags(self) -> list[dict[str, Any]]:
        return [{"label": "kitchen", "concept": "Kitchen", "at": list(self.kitchen)},
                {"label": "office", "concept": "Office", "at": list(self.office)}]

    def door_entry(self, **kw: Any) -> dict[str, Any]:
        return {"label": "door1", "concept": "Door", "at": list(self.door), "theta": 0.0, "width": 0.8, **kw}


def write_two_rooms(folder: Path, *, gap: bool = True, name: str = "two") -> TwoRooms:
    folder.mkdir(parents=True, exist_ok=True)
    a = two_rooms_image(gap=gap)
    h, w = a.shape
    png = folder / f"{name}.png"
    Image.fromarray(a).save(png)
    y = folder / f"{name}.yaml"
    y.write_text(f"image: {png.name}\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n")

    def xy(col: float, row: float) -> tuple[float, float]:  # pixel coordinates -> map frame (origin 0, 0, 0)
        return col * RES, (h - row) * RES

    mid_row = MARGIN + WALL + ROOM / 2
    return TwoRooms(
        folder=folder, png=png, yaml=y, width=w, height=h,
        kitchen=xy(MARGIN + WALL + ROOM / 2, mid_row),
        office=xy(MARGIN + 2 * WALL + ROOM + ROOM / 2, mid_row),
        door=xy(MARGIN + WALL + ROOM + WALL / 2, mid_row),
        left_wall=xy(MARGIN + WALL / 2, mid_row),
        outside=xy(MARGIN / 2, MARGIN / 2))


@pytest.fixture
def two_rooms(tmp_path: Path) -> TwoRooms:
    """A fresh two-room map (with a gap in the middle wall) in this test's tmp_path."""
    return write_two_rooms(tmp_path / "map")


@pytest.fixture(scope="session")
def two_rooms_ro(tmp_path_factory: pytest.TempPathFactory) -> TwoRooms:
    """A two-room map shared by the whole session: tests must not modify it."""
    return write_two_rooms(tmp_path_factory.mktemp("two_rooms_ro"))


def write_world(folder: Path, data: dict[str, Any] | str, name: str = "world.yaml") -> Path:
    """Writes a world file (a dict as YAML, or text as is) into folder."""
    p = folder / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return p


@pytest.fixture(scope="session")
def built_two_rooms(two_rooms_ro: TwoRooms, tmp_path_factory: pytest.TempPathFactory):
    """The two-room map built with room tags (kitchen, office), a door in the gap and one object per room,
    and saved: (TwoRooms, SemanticGridMap, output folder). Read only."""
    from knowbot.maps import MetricMap, build_semantic_map
    from knowbot.world import World

    t = two_rooms_ro
    world = t.world(rooms=t.tags(), doors=[t.door_entry()], objects=[
        {"label": "table1", "concept": "Table", "pose": [t.kitchen[0], t.kitchen[1] - 1.0, 0.0], "size": [0.8, 0.7, 0.6]},
        {"label": "desk1", "concept": "Desk", "pose": [t.office[0] + 1.0, t.office[1], 0.0], "size": [1.2, 0.6]}])
    wp = write_world(t.folder, world, name="built_world.yaml")
    sgm = build_semantic_map(MetricMap.load(t.yaml), World.load(wp))
    out = tmp_path_factory.mktemp("built_two_rooms_out")
    sgm.save(out)
    return t, sgm, out


# ---- tools ------------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def swipl() -> str:
    exe = shutil.which("swipl") or ("/usr/bin/swipl" if Path("/usr/bin/swipl").exists() else None)
    if exe is None:
        pytest.skip("swipl (SWI-Prolog) not found: install swi-prolog-nox to run the Prolog tests")
    return exe


@pytest.fixture(scope="session")
def knowbot_exe() -> Path:
    """The installed console script (next to the running interpreter, e.g. .venv/bin/knowbot)."""
    for cand in (Path(sys.executable).parent / "knowbot", Path(__file__).resolve().parents[2] / ".venv" / "bin" / "knowbot"):
        if cand.exists():
            return cand
    pytest.skip("the knowbot console script is not installed (pip install -e .)")


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch):
    """Runs knowbot.cli.main(argv) in-process: returns (exit status, stdout, stderr). SystemExit (argparse)
    counts as its exit status."""
    from knowbot import cli

    monkeypatch.delenv("KNOWBOT_PROGRESS", raising=False)

    def run(*argv: Any) -> tuple[int, str, str]:
        capsys.readouterr()
        try:
            rc = cli.main([str(a) for a in argv])
        except SystemExit as e:
            rc = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        out, err = capsys.readouterr()
        return rc, out, err

    return run


def is_root() -> bool:
    return hasattr(os, "geteuid") and os.geteuid() == 0
