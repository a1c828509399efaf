"""The `knowbot` command: `map build` and `map route`, their JSON, and bad input reported on stderr with
exit status 2. Most runs are in-process (knowbot.cli.main); a few go through the installed script."""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import knowbot
from conftest import TwoRooms, is_root, write_two_rooms, write_world
from knowbot.maps import SemanticGridMap

BUILD_KEYS = {"pixels", "free_pixels", "cells", "areas", "nodes", "edges", "seconds", "outputs"}
STAGES = {"classify", "walls", "cells", "objects", "areas", "graph", "total"}


def _error(rc: int, out: str, err: str, *names: str) -> None:
    """Exit status 2, nothing on stdout, one 'knowbot: error: ...' line naming every name."""
    assert rc == 2, (rc, out, err)
    assert out == ""
    lines = [ln for ln in err.splitlines() if ln.startswith("knowbot: error:")]
    assert len(lines) == 1, err
    for n in names:
        assert n in lines[0], f"{n!r} not in {lines[0]!r}"
    assert "Traceback" not in err


# ---- --version, --help ------------------------------------------------------------------------------
def test_version(run_cli):
    rc, out, err = run_cli("--version")
    assert rc == 0
    assert out.strip() == f"knowbot {knowbot.__version__}"


def test_help(run_cli):
    rc, out, _ = run_cli("--help")
    assert rc == 0
    assert out.startswith("usage: knowbot")
    assert "map" in out and "experiments" in out
    rc, out, _ = run_cli("map", "build", "--help")
    assert rc == 0
    for opt in ("--world", "--auto", "--resolution", "--classify", "--out", "--no-render", "--json"):
        assert opt in out
    rc, out, _ = run_cli("map", "--help")
    assert rc == 0 and "build" in out and "route" in out


def test_route_help(run_cli):
    rc, out, _ = run_cli("map", "route", "--help")
    assert rc == 0 and "--json" in out and "X Y" in out


def test_no_command_prints_help(run_cli):
    rc, out, _ = run_cli()
    assert rc == 0 and "usage: knowbot" in out


def test_usage_errors_exit_2(run_cli):
    rc, out, err = run_cli("map", "build")
    assert rc == 2 and "knowbot: error:" in err and "map" in err
    rc, out, err = run_cli("map", "build", "x.yaml", "--classify", "otsu")
    assert rc == 2 and "knowbot: error:" in err and "otsu" in err
    rc, out, err = run_cli("map", "route", "dir", "1", "2", "x", "3")
    assert rc == 2 and "knowbot: error:" in err and "'x'" in err


def test_route_missing_goal_exit_2(run_cli):
    rc, out, err = run_cli("map", "route", "dir", "1", "2")
    assert rc == 2 and "knowbot: error:" in err and "goal" in err


# ---- map build --------------------------------------------------------------------------------------
def test_build_json(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    t = two_rooms
    wp = write_world(t.folder, t.world(rooms=t.tags(), doors=[t.door_entry()],
                                      objects=[{"label": "table1", "pose": list(t.kitchen), "size": [0.8, 0.6]}]))
    out_dir = tmp_path / "out"
    rc, out, err = run_cli("map", "build", t.yaml, "--world", wp, "--out", out_dir, "--json")
    assert rc == 0, err
    doc = json.loads(out)  # exactly one JSON document
    assert BUILD_KEYS <= set(doc)
    assert doc["pixels"] == t.width * t.height
    assert doc["free_pixels"] == doc["classification"]["free"] == int((np.asarray(Image.open(t.png)) == 255).sum())
    assert doc["areas"] == 2 and doc["objects"] == 1
    assert set(doc["seconds"]) == STAGES and all(v >= 0 for v in doc["seconds"].values())
    assert set(doc["outputs"]) == {"json", "areas", "prolog", "png"}
    names = {Path(p).name for p in doc["outputs"].values()}
    assert names == {"semantic_map.json", "areas.png", "world.pl", "semantic_map.png"}
    for p in doc["outputs"].values():
        assert Path(p).is_file() and Path(p).parent == out_dir and Path(p).stat().st_size > 0
    sgm = SemanticGridMap.load(out_dir)
    assert doc["cells"] == len(sgm.cells)
    assert doc["nodes"] == len(sgm.graph.nodes) and doc["edges"] == len(sgm.graph.edges)
    assert [a.label for a in sgm.areas] == ["kitchen", "office"]
    assert "door" in [n.kind for n in sgm.graph.nodes]
    assert not [f for f in out_dir.iterdir() if f.name.startswith(".")]  # no temporary files left


def test_build_text_and_no_render(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    t = two_rooms
    wp = write_world(t.folder, t.world(rooms=t.tags()))
    rc, out, err = run_cli("map", "build", t.yaml, "--world", wp, "--out", tmp_path / "o", "--no-render")
    assert rc == 0, err
    lines = {ln.split()[0]: ln for ln in out.splitlines() if ln.strip()}
    assert lines["pixels"].split()[1] == f"{t.width * t.height:,}"
    assert f"({t.width} x {t.height} at 0.05 m/px)" in lines["pixels"]
    assert "free grey 255, unknown grey 192" in lines["classification"]
    assert lines["areas"].endswith("2 (from room tags)")
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["areas.png", "semantic_map.json", "world.pl"]


def test_build_bare_png_with_resolution(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    rc, out, err = run_cli("map", "build", two_rooms.png, "--resolution", "0.1", "--auto", "--out", tmp_path, "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["areas"] == 2
    sgm = SemanticGridMap.load(tmp_path)
    assert sgm.resolution == 0.1 and sgm.origin == (0.0, 0.0, 0.0)
    assert sgm.areas[0].size_m2 == pytest.approx(sgm.areas[0].pixels * 0.01)


def test_build_classify_ros(thesis_maps: Path, run_cli, tmp_path: Path):
    p = thesis_maps / "scheggia.yaml"
    rc, out, err = run_cli("map", "build", p, "--classify", "ros", "--out", tmp_path, "--json", "--no-render")
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["classification"]["mode"] == "trinary"
    assert doc["pixels"] == 394 * 236
    c = doc["classification"]
    assert c["free"] + c["occupied"] + c["unknown"] == doc["pixels"]


def test_build_real_map_json(thesis_maps: Path, run_cli, tmp_path: Path):
    rc, out, err = run_cli("map", "build", thesis_maps / "scheggia.yaml", "--out", tmp_path, "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["pixels"] == 394 * 236
    assert doc["classification"]["free_value"] == 255 and doc["classification"]["unknown_value"] == 192
    assert doc["cells"] > 100 and doc["areas"] >= 2 and doc["nodes"] >= doc["areas"]
    for p in doc["outputs"].values():
        assert Path(p).is_file()


def test_build_subprocess(two_rooms: TwoRooms, knowbot_exe: Path, tmp_path: Path):
    env = {k: v for k, v in os.environ.items() if k != "KNOWBOT_PROGRESS"}
    r = subprocess.run([str(knowbot_exe), "map", "build", str(two_rooms.yaml), "--out", str(tmp_path / "o"), "--json"],
                       capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert BUILD_KEYS <= set(doc) and doc["areas"] == 2
    assert all(Path(p).is_file() for p in doc["outputs"].values())
    # Bad input through the real script: exit status 2, "knowbot: error:" on stderr, no traceback.
    missing = tmp_path / "nothere.yaml"
    r = subprocess.run([str(knowbot_exe), "map", "build", str(missing), "--out", str(tmp_path / "o2")],
                       capture_output=True, text=True, timeout=120, env=env)
    _error(r.returncode, r.stdout, r.stderr, str(missing), "no such map file")
    assert not (tmp_path / "o2").exists()
    r = subprocess.run([str(knowbot_exe), "--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == f"knowbot {knowbot.__version__}"


# ---- map build: bad input ---------------------------------------------------------------------------
def test_build_missing_map(run_cli, tmp_path: Path):
    p = tmp_path / "nothere.yaml"
    _error(*run_cli("map", "build", p, "--out", tmp_path / "o"), str(p), "no such map file")


@pytest.mark.skipif(is_root(), reason="running as root: root can read a chmod 000 file")
def test_build_unreadable_map(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    os.chmod(two_rooms.yaml, 0)
    try:
        _error(*run_cli("map", "build", two_rooms.yaml, "--out", tmp_path / "o"), str(two_rooms.yaml))
    finally:
        os.chmod(two_rooms.yaml, 0o644)


@pytest.mark.parametrize("yaml_text,field,shown", [
    ("image: two.png\norigin: [0, 0, 0]\n", "resolution", "missing"),
    ("resolution: 0.05\norigin: [0, 0, 0]\n", "image", "missing"),
    ("image: two.png\nresolution: 0.05\n", "origin", "missing"),
    ("image: two.png\nresolution: abc\norigin: [0, 0, 0]\n", "resolution", "'abc'"),
    ("image: two.png\nresolution: 0.05\norigin: '1 2 0'\n", "origin", "'1 2 0'"),
    ("image: two.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 7\n", "negate", "7"),
    ("image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", "image", "gone.pgm"),
])
def test_build_bad_yaml(two_rooms: TwoRooms, run_cli, tmp_path: Path, yaml_text: str, field: str, shown: str):
    p = two_rooms.folder / "bad.yaml"
    p.write_text(yaml_text)
    _error(*run_cli("map", "build", p, "--out", tmp_path / "o"), str(p), f"{field}:", shown)
    assert not (tmp_path / "o").exists()


def test_build_not_an_image(run_cli, tmp_path: Path):
    p = tmp_path / "x.png"
    p.write_text("not a picture\n")
    _error(*run_cli("map", "build", p, "--out", tmp_path / "o"), str(p), "not an image")


def test_build_all_unknown(run_cli, tmp_path: Path):
    p = tmp_path / "grey.png"
    Image.fromarray(np.full((64, 64), 192, np.uint8)).save(p)
    _error(*run_cli("map", "build", p, "--out", tmp_path / "o"), str(p), "no free space")


def test_build_no_walls(run_cli, tmp_path: Path):
    p = tmp_path / "white.png"
    Image.fromarray(np.full((64, 64), 255, np.uint8)).save(p)
    _error(*run_cli("map", "build", p, "--out", tmp_path / "o"), str(p), "no occupied pixels")


def test_build_resolution_disagrees_with_yaml(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    _error(*run_cli("map", "build", two_rooms.yaml, "--resolution", "0.1", "--out", tmp_path / "o"),
           str(two_rooms.yaml), "resolution:")


def test_build_output_is_a_file(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    f = tmp_path / "afile"
    f.write_text("x")
    _error(*run_cli("map", "build", two_rooms.yaml, "--out", f), str(f))


def test_build_output_file_unwritable(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    (tmp_path / "semantic_map.json").mkdir()
    _error(*run_cli("map", "build", two_rooms.yaml, "--out", tmp_path), "semantic_map.json")


# ---- map build: bad world files ---------------------------------------------------------------------
@pytest.mark.parametrize("case", [
    "tag_outside", "tag_in_wall", "overlapping_doors", "map_missing", "unknown_key", "unknown_field",
    "width_wide", "theta_both", "duplicate_labels"])
def test_build_bad_world(two_rooms: TwoRooms, run_cli, tmp_path: Path, case: str):
    t = two_rooms
    x, y = t.door
    worlds = {
        "tag_outside": (t.world(rooms=[{"label": "k", "at": [99.0, 1.0]}]), "rooms[0].at", "outside the map"),
        "tag_in_wall": (t.world(rooms=[{"label": "k", "at": list(t.left_wall)}]), "rooms[0].at", "not in free space"),
        "overlapping_doors": (t.world(doors=[t.door_entry(), t.door_entry(label="door2", at=[x, y + 0.2])]),
                              "doors[1]", "overlaps"),
        "map_missing": ({"map": "elsewhere.yaml"}, "map", "elsewhere.yaml"),
        "unknown_key": (t.world(furniture=[]), "furniture", "unknown key"),
        "unknown_field": (t.world(rooms=[{"label": "k", "at": list(t.kitchen), "size": 3}]), "rooms[0].size",
                          "unknown field"),
        "width_wide": (t.world(doors=[t.door_entry(width="wide")]), "doors[0].width", "'wide'"),
        "theta_both": (t.world(doors=[t.door_entry(theta_deg=0)]), "doors[0].theta", "not both"),
        "duplicate_labels": (t.world(rooms=[{"label": "k", "at": list(t.kitchen)}, {"label": "k", "at": list(t.office)}]),
                             "rooms[1]", "'k'"),
    }
    data, field, shown = worlds[case]
    wp = write_world(t.folder, data)
    _error(*run_cli("map", "build", t.yaml, "--world", wp, "--out", tmp_path / "o"), str(wp), f"{field}:", shown)
    assert not (tmp_path / "o").exists()


def test_build_world_names_another_map(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    t = two_rooms
    other = write_two_rooms(t.folder, name="other")
    wp = write_world(t.folder, other.world(rooms=other.tags()))
    _error(*run_cli("map", "build", t.yaml, "--world", wp, "--out", tmp_path / "o"), str(wp), "map:", "other.yaml")
    # The same map spelled differently is the same map.
    same = t.folder / "sub" / ".." / t.yaml.name
    (t.folder / "sub").mkdir()
    wp2 = write_world(t.folder, t.world(rooms=t.tags()), name="same.yaml")
    rc, out, err = run_cli("map", "build", same, "--world", wp2, "--out", tmp_path / "o2", "--json")
    assert rc == 0, err
    assert json.loads(out)["areas"] == 2


def test_build_world_file_missing(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    wp = tmp_path / "nothere_world.yaml"
    _error(*run_cli("map", "build", two_rooms.yaml, "--world", wp, "--out", tmp_path / "o"), str(wp), "cannot read")


def test_build_world_file_is_an_image(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    _error(*run_cli("map", "build", two_rooms.yaml, "--world", two_rooms.png, "--out", tmp_path / "o"),
           str(two_rooms.png))


def test_build_world_resolution_for_bare_image(two_rooms: TwoRooms, run_cli, tmp_path: Path):
    t = two_rooms
    # At 0.1 m/px the room centres are twice as far from the origin as at 0.05 m/px.
    rooms = [{"label": "kitchen", "at": [2 * t.kitchen[0], 2 * t.kitchen[1]]},
             {"label": "office", "at": [2 * t.office[0], 2 * t.office[1]]}]
    wp = write_world(t.folder, {"map": t.png.name, "resolution": 0.1, "rooms": rooms})
    rc, out, err = run_cli("map", "build", t.png, "--world", wp, "--out", tmp_path / "o", "--json")
    assert rc == 0, err
    sgm = SemanticGridMap.load(tmp_path / "o")
    assert sgm.resolution == 0.1
    assert [a.label for a in sgm.areas] == ["kitchen", "office"]


# ---- map route --------------------------------------------------------------------------------------
@pytest.fixture
def built_dir(two_rooms: TwoRooms, run_cli, tmp_path: Path) -> Path:
    t = two_rooms
    wp = write_world(t.folder, t.world(rooms=t.tags(), doors=[t.door_entry()]))
    out = tmp_path / "built"
    rc, _, err = run_cli("map", "build", t.yaml, "--world", wp, "--out", out, "--no-render")
    assert rc == 0, err
    return out


def test_route_json(two_rooms: TwoRooms, built_dir: Path, run_cli):
    t = two_rooms
    rc, out, err = run_cli("map", "route", built_dir, *t.kitchen, *t.office, "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert set(doc) == {"start_cell", "goal_cell", "length_m", "nodes", "behaviours"}
    sgm = SemanticGridMap.load(built_dir)
    assert doc["start_cell"] == sgm.cell_at(*t.kitchen) and doc["goal_cell"] == sgm.cell_at(*t.office)
    names = [n["name"] for n in doc["nodes"]]
    kinds = [n["kind"] for n in doc["nodes"]]
    assert names[0] == "kitchen" and names[-1] == "office" and "door1" in names
    assert kinds[0] == "area" and kinds[-1] == "area" and "door" in kinds
    assert len(doc["behaviours"]) == len(doc["nodes"]) - 1
    assert "cross_door" in doc["behaviours"]
    route = sgm.route(doc["start_cell"], doc["goal_cell"])
    assert doc["length_m"] == pytest.approx(route.length)
    assert [n["id"] for n in doc["nodes"]] == route.nodes
    # The JSON file itself works as well as its folder.
    rc2, out2, _ = run_cli("map", "route", built_dir / "semantic_map.json", *t.kitchen, *t.office, "--json")
    assert rc2 == 0 and json.loads(out2) == doc


def test_route_text(two_rooms: TwoRooms, built_dir: Path, run_cli):
    t = two_rooms
    rc, out, err = run_cli("map", "route", built_dir, *t.office, *t.kitchen)
    assert rc == 0, err
    line = out.strip()
    assert line.startswith("office -> ") and " -> door1 -> " in line and line.split("  (")[0].endswith("-> kitchen")
    assert line.endswith(" m)")


def test_route_errors(two_rooms: TwoRooms, built_dir: Path, run_cli, tmp_path: Path):
    t = two_rooms
    _error(*run_cli("map", "route", built_dir, *t.kitchen, 60.0, 1.0, "--json"), "goal:", "outside the map")
    _error(*run_cli("map", "route", built_dir, *t.outside, *t.office), "start:", "not in any area")
    _error(*run_cli("map", "route", tmp_path / "nothing", *t.kitchen, *t.office), str(tmp_path / "nothing"))


def test_route_no_route(run_cli, tmp_path: Path):
    t = write_two_rooms(tmp_path / "closed", gap=False)
    wp = write_world(t.folder, t.world(rooms=t.tags()))
    rc, _, err = run_cli("map", "build", t.yaml, "--world", wp, "--out", tmp_path / "b", "--no-render")
    assert rc == 0, err
    rc, out, err = run_cli("map", "route", tmp_path / "b", *t.kitchen, *t.office, "--json")
    assert rc == 1
    doc = json.loads(out)
    assert doc["route"] is None and doc["start_cell"] != doc["goal_cell"]
