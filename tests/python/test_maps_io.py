"""MetricMap loading and classification, bad map input, SemanticGridMap save/load round trips and the
Prolog world facts."""
from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import TwoRooms, is_root, write_two_rooms, write_world
from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.maps import MetricMap, SemanticGridMap, build_semantic_map
from knowbot.world import World

# What the thesis maps are, measured once: (yaml, (height, width), free grey, unknown grey).
THESIS_YAML = [
    ("dis-B1-2011-09-27.yaml", (1070, 1010), 255, 192),
    ("scheggia.yaml", (236, 394), 255, 192),
    ("dis-Basement-2011-11-07.yaml", (905, 1097), 255, 192),
    ("peccioli.yaml", (544, 734), 255, 127),
    ("leonmap.yaml", (714, 535), 254, 205),
    ("simulated_dataset.yaml", (704, 768), 254, 192),
]


def _yaml_map(folder: Path, text: str, name: str = "m.yaml", image: bool = True) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    if image:
        Image.fromarray(np.full((20, 30), 255, np.uint8)).save(folder / "img.png")
    p = folder / name
    p.write_text(text)
    return p


def _raises(fn, *, path: Path | str, field: str | None = None) -> KnowbotError:
    """Calls fn, which must raise KnowbotError naming path (and field, when given)."""
    with pytest.raises(KnowbotError) as ei:
        fn()
    e = ei.value
    assert str(path) in str(e), f"the message does not name {path}: {e}"
    if field is not None:
        assert e.field == field, f"field {e.field!r}, expected {field!r}: {e}"
        assert f"{field}:" in str(e), f"the message does not name the field {field}: {e}"
    return e


# ---- loading real maps ------------------------------------------------------------------------------
def test_load_ros_yaml(thesis_maps: Path):
    p = thesis_maps / "dis-B1-2011-09-27.yaml"
    m = MetricMap.load(p)
    assert m.image.dtype == np.uint8 and m.image.ndim == 2
    assert (m.height, m.width) == (1070, 1010)  # PROVENANCE: 1010 x 1070
    assert m.resolution == 0.05
    assert m.origin == pytest.approx((-12.4537, -12.2613, 0.0))
    assert m.negate is False
    assert m.occupied_thresh == 0.65 and m.free_thresh == 0.2
    assert m.mode == "trinary"
    assert m.source == str(p)
    assert Path(m.image_path) == thesis_maps / "dis-B1-2011-09-27.png"
    assert m.classification == "auto"
    # The image is the PNG's grey values, unchanged.
    ref = np.asarray(Image.open(thesis_maps / "dis-B1-2011-09-27.png").convert("L"))
    np.testing.assert_array_equal(m.image, ref)
    # The origin is the lower-left corner of the image.
    assert m.to_world(0, m.height) == pytest.approx((-12.4537, -12.2613))
    assert m.to_world(m.width, 0) == pytest.approx((-12.4537 + 1010 * 0.05, -12.2613 + 1070 * 0.05))


def test_load_ros_yaml_agreeing_resolution(thesis_maps: Path):
    m = MetricMap.load(thesis_maps / "scheggia.yaml", resolution=0.05)
    assert m.resolution == 0.05


def test_load_ros_yaml_disagreeing_resolution(thesis_maps: Path):
    p = thesis_maps / "scheggia.yaml"
    e = _raises(lambda: MetricMap.load(p, resolution=0.1), path=p, field="resolution")
    assert "0.1" in str(e)


def test_load_bare_png_with_resolution(thesis_maps: Path):
    p = thesis_maps / "DIAG_B1.png"
    m = MetricMap.load(p, resolution=0.1)
    assert (m.height, m.width) == (612, 820)
    assert m.resolution == 0.1
    assert m.origin == (0.0, 0.0, 0.0)
    assert m.source == str(p) and m.image_path == str(p)
    assert m.extent_text() == "x 0.00..82.00 m, y 0.00..61.20 m"
    assert MetricMap.load(p).resolution == 0.05  # the default for a bare image


def test_load_bare_png_synthetic(tmp_path: Path):
    t = write_two_rooms(tmp_path)
    m = MetricMap.load(t.png, resolution=0.025)
    assert (m.height, m.width) == (t.height, t.width)
    np.testing.assert_array_equal(m.image, np.asarray(Image.open(t.png)))
    assert m.resolution == 0.025
    assert m.to_world(t.width, 0) == pytest.approx((t.width * 0.025, t.height * 0.025))


def test_load_ppm_via_yaml(thesis_maps: Path):
    p = thesis_maps / "scheggia.yaml"
    m = MetricMap.load(p)
    assert Path(m.image_path).name == "scheggia.ppm"
    assert (m.height, m.width) == (236, 394)
    assert m.image.dtype == np.uint8 and m.image.ndim == 2
    assert m.origin == pytest.approx((-7.91021, -3.03429, 0.0))
    # The PPM is RGB (unknown is the bluish (190, 190, 210)); it is read as its luma, as Pillow's "L".
    rgb = np.asarray(Image.open(thesis_maps / "scheggia.ppm"))
    assert rgb.ndim == 3
    np.testing.assert_array_equal(m.image, np.asarray(Image.open(thesis_maps / "scheggia.ppm").convert("L")))
    assert set(np.unique(m.image[(rgb == (190, 190, 210)).all(axis=2)])) == {192}


# ---- classification ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name,shape,free_grey,unknown_grey", THESIS_YAML, ids=[t[0] for t in THESIS_YAML])
def test_classification_report_thesis(thesis_maps: Path, name, shape, free_grey, unknown_grey):
    m = MetricMap.load(thesis_maps / name)
    r = m.classification_report
    assert m.image.shape == shape
    assert r["mode"] == "auto"
    assert r["free_value"] == free_grey
    assert r["unknown_value"] == unknown_grey
    assert r["free"] + r["occupied"] + r["unknown"] == m.width * m.height
    assert r["free"] > 0 and r["occupied"] > 0 and r["unknown"] > 0
    # The cuts sit between the greys, and the states follow them pixel by pixel.
    assert unknown_grey < r["free_cut"] <= free_grey
    assert r["occupied_cut"] <= unknown_grey
    img, st = m.image, m.states
    assert st.shape == img.shape and st.dtype == np.uint8
    np.testing.assert_array_equal(st == 0, img >= r["free_cut"])
    np.testing.assert_array_equal(st == 1, img < r["occupied_cut"])
    assert [int((st == k).sum()) for k in range(3)] == [r["free"], r["occupied"], r["unknown"]]
    # The free and unknown greys themselves are free and unknown.
    assert (st[img == free_grey] == 0).all()
    assert (st[img == unknown_grey] == 2).all()
    # ... and the unknown grey is the most common grey of these maps (mostly unexplored space).
    assert np.bincount(img.ravel(), minlength=256).argmax() == unknown_grey


def test_classification_ros_vs_auto_on_antialiased_walls(thesis_maps: Path):
    """dis-B1-2011 has walls drawn with anti-aliased greys. With ROS thresholds (free_thresh 0.2,
    occupied_thresh 0.65) a grey v is occupied when v <= 89 and free when v >= 205; auto puts the
    dark anti-aliasing (90 .. occupied_cut-1) in the walls and the light greys just under free_cut in
    unknown."""
    p = thesis_maps / "dis-B1-2011-09-27.yaml"
    auto, ros = MetricMap.load(p), MetricMap.load(p, classification="ros")
    ra, rr = auto.classification_report, ros.classification_report
    assert rr["mode"] == "trinary"
    assert rr["free_value"] == -1 and rr["unknown_value"] == -1  # no histogram analysis in ros mode
    assert rr["free"] + rr["occupied"] + rr["unknown"] == ros.width * ros.height
    img = auto.image
    sa, sr = auto.states, ros.states
    occ_cut, free_cut = ra["occupied_cut"], ra["free_cut"]
    assert (occ_cut, free_cut) == (189, 224)
    dark_aa = (img >= 90) & (img < occ_cut)
    light_aa = (img >= 205) & (img < free_cut)
    assert dark_aa.sum() > 1000 and light_aa.sum() > 1000  # the map really is anti-aliased
    assert (sa[dark_aa] == 1).all() and (sr[dark_aa] == 2).all()
    assert (sa[light_aa] == 2).all() and (sr[light_aa] == 0).all()
    same = ~(dark_aa | light_aa)
    np.testing.assert_array_equal(sa[same], sr[same])
    assert ra["occupied"] - rr["occupied"] == int(dark_aa.sum())
    assert rr["free"] - ra["free"] == int(light_aa.sum())
    assert ra["occupied"] > rr["occupied"]


def test_classification_ros_equals_auto_on_clean_map(thesis_maps: Path):
    """leonmap is clean (greys 0, 205, 254 only): both classifications agree."""
    p = thesis_maps / "leonmap.yaml"
    np.testing.assert_array_equal(MetricMap.load(p).states, MetricMap.load(p, classification="ros").states)


def test_classification_antialiased_synthetic(tmp_path: Path):
    """A synthetic map whose walls have a grey-128 fringe: auto calls the fringe occupied, ROS unknown."""
    t = write_two_rooms(tmp_path)
    a = np.asarray(Image.open(t.png)).copy()
    black = a == 0
    fringe = np.zeros_like(black)
    fringe[:, 1:] |= black[:, :-1]
    fringe[:, :-1] |= black[:, 1:]
    fringe &= a == 255
    a[fringe] = 128
    Image.fromarray(a).save(t.png)
    auto, ros = MetricMap.load(t.yaml), MetricMap.load(t.yaml, classification="ros")
    assert fringe.sum() > 100
    assert (auto.states[fringe] == 1).all()
    assert (ros.states[fringe] == 2).all()
    assert (auto.states[black] == 1).all() and (ros.states[black] == 1).all()
    assert auto.classification_report["occupied"] - ros.classification_report["occupied"] == int(fringe.sum())


def test_negate_gives_the_same_states(tmp_path: Path):
    t = write_two_rooms(tmp_path)
    a = np.asarray(Image.open(t.png))
    Image.fromarray(255 - a).save(tmp_path / "neg.png")
    y = tmp_path / "neg.yaml"
    y.write_text("image: neg.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 1\n")
    for cl in ("auto", "ros"):
        m0, mn = MetricMap.load(t.yaml, classification=cl), MetricMap.load(y, classification=cl)
        assert mn.negate is True
        np.testing.assert_array_equal(mn.states, m0.states)
    # Without negate the inverted image is nonsense: its walls would be free.
    (tmp_path / "neg0.yaml").write_text("image: neg.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert not np.array_equal(MetricMap.load(tmp_path / "neg0.yaml").states, m0.states)


def test_state_at_and_frames_with_rotated_origin(tmp_path: Path):
    t = write_two_rooms(tmp_path)
    y = tmp_path / "rot.yaml"
    y.write_text(f"image: {t.png.name}\nresolution: 0.05\norigin: [1.0, -2.0, 0.5]\n")
    m = MetricMap.load(y)
    assert m.origin == (1.0, -2.0, 0.5)
    for col, row in ((0, 0), (12.5, 7.25), (t.width, t.height), (93.0, 52.0)):
        x, yy = m.to_world(col, row)
        assert m.to_pixel(x, yy) == pytest.approx((col, row))
    assert m.to_world(0, m.height) == pytest.approx((1.0, -2.0))  # lower-left corner = origin
    # One pixel to the right is 0.05 m along the rotated x axis.
    x0, y0 = m.to_world(0, m.height)
    x1, y1 = m.to_world(1, m.height)
    assert (x1 - x0, y1 - y0) == pytest.approx((0.05 * math.cos(0.5), 0.05 * math.sin(0.5)))
    assert m.state_at(*m.to_world(52.5, 52.5)) == "free"
    assert m.state_at(*m.to_world(11.5, 52.5)) == "occupied"
    assert m.state_at(*m.to_world(3.5, 3.5)) == "unknown"
    assert m.state_at(*m.to_world(-3, 50)) is None


# ---- bad map input ----------------------------------------------------------------------------------
def test_missing_map_file(tmp_path: Path):
    for name in ("nope.yaml", "nope.png"):
        p = tmp_path / name
        e = _raises(lambda: MetricMap.load(p), path=p)
        assert "no such map file" in str(e)


@pytest.mark.skipif(is_root(), reason="running as root: root can read a chmod 000 file")
@pytest.mark.parametrize("kind", ["yaml", "png"])
def test_unreadable_map_file(tmp_path: Path, kind: str):
    t = write_two_rooms(tmp_path)
    p = t.yaml if kind == "yaml" else t.png
    os.chmod(p, 0)
    try:
        _raises(lambda: MetricMap.load(p), path=p)
    finally:
        os.chmod(p, 0o644)


@pytest.mark.parametrize("key", ["resolution", "image", "origin"])
def test_yaml_missing_key(tmp_path: Path, key: str):
    entries = {"image": "image: img.png", "resolution": "resolution: 0.05", "origin": "origin: [0, 0, 0]"}
    p = _yaml_map(tmp_path, "\n".join(v for k, v in entries.items() if k != key) + "\n")
    e = _raises(lambda: MetricMap.load(p), path=p, field=key)
    assert "missing" in str(e)


@pytest.mark.parametrize("field,line,shown", [
    ("resolution", "resolution: abc", "'abc'"),
    ("resolution", "resolution: .inf", "inf"),
    ("resolution", "resolution: true", "True"),
    ("origin", "origin: '0 0 0'", "'0 0 0'"),
    ("origin", "origin: [0, 'a', 0]", "'a'"),
    ("origin", "origin: [0]", "[0]"),
    ("negate", "negate: 7", "7"),
    ("negate", "negate: 'yes'", "'yes'"),
    ("image", "image: 5", "5"),
    ("mode", "mode: fancy", "'fancy'"),
    ("occupied_thresh", "occupied_thresh: high", "'high'"),
])
def test_yaml_wrong_types(tmp_path: Path, field: str, line: str, shown: str):
    base = {"image": "image: img.png", "resolution": "resolution: 0.05", "origin": "origin: [0, 0, 0]"}
    base[field] = line
    p = _yaml_map(tmp_path, "\n".join(base.values()) + "\n")
    e = _raises(lambda: MetricMap.load(p), path=p, field=field)
    assert shown in str(e)


def test_yaml_bad_values(tmp_path: Path):
    p = _yaml_map(tmp_path, "image: img.png\nresolution: 0\norigin: [0, 0, 0]\n")
    _raises(lambda: MetricMap.load(p), path=p, field="resolution")
    p = _yaml_map(tmp_path, "image: img.png\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\n")
    _raises(lambda: MetricMap.load(p), path=p, field="free_thresh")
    p = _yaml_map(tmp_path, "image: img.png\nresolution: 0.05\norigin: [0, 0, 0]\nimagee: x.png\n")
    _raises(lambda: MetricMap.load(p), path=p, field="imagee")


def test_yaml_origin_not_finite(tmp_path: Path):
    p = _yaml_map(tmp_path, "image: img.png\nresolution: 0.05\norigin: [.nan, 0, 0]\n")
    _raises(lambda: MetricMap.load(p), path=p, field="origin")


def test_yaml_not_a_mapping_or_not_yaml(tmp_path: Path):
    for text in ("- 1\n- 2\n", "", "image: [\n"):
        p = _yaml_map(tmp_path, text)
        _raises(lambda: MetricMap.load(p), path=p)


def test_yaml_image_does_not_exist(tmp_path: Path):
    p = _yaml_map(tmp_path, "image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", image=False)
    e = _raises(lambda: MetricMap.load(p), path=p, field="image")
    assert "nothere.pgm" in str(e) and "does not exist" in str(e)


def test_not_an_image(tmp_path: Path):
    p = tmp_path / "x.png"
    p.write_text("this is text, not a PNG\n")
    e = _raises(lambda: MetricMap.load(p), path=p)
    assert "not an image" in str(e)
    # ... and the same when a YAML points to it: the message names the image.
    y = _yaml_map(tmp_path, "image: x.png\nresolution: 0.05\norigin: [0, 0, 0]\n", image=False)
    _raises(lambda: MetricMap.load(y), path=p)


def test_bad_classification_name(tmp_path: Path):
    t = write_two_rooms(tmp_path)
    with pytest.raises(KnowbotError, match="classification"):
        MetricMap.load(t.yaml, classification="otsu")


@pytest.mark.parametrize("resolution", [0, -0.05, float("nan"), float("inf")])
def test_bare_image_bad_resolution(tmp_path: Path, resolution: float):
    t = write_two_rooms(tmp_path)
    _raises(lambda: MetricMap.load(t.png, resolution=resolution), path=t.png)


def test_all_unknown_map(tmp_path: Path):
    p = tmp_path / "grey.png"
    Image.fromarray(np.full((60, 80), 192, np.uint8)).save(p)
    m = MetricMap.load(p)
    r = m.classification_report
    assert r["free"] == 0 and r["unknown"] == 60 * 80  # one mid grey: nothing is free
    e = _raises(lambda: build_semantic_map(m), path=p)
    assert "no free space" in str(e)


def test_map_with_no_walls(tmp_path: Path):
    p = tmp_path / "white.png"
    Image.fromarray(np.full((60, 80), 255, np.uint8)).save(p)
    m = MetricMap.load(p)
    assert m.classification_report["free"] == 60 * 80
    e = _raises(lambda: build_semantic_map(m), path=p)
    assert "no occupied pixels" in str(e)


# ---- round trips ------------------------------------------------------------------------------------
def _assert_same_map(a: SemanticGridMap, b: SemanticGridMap) -> None:
    da, db = a.to_dict(), b.to_dict()
    assert da.keys() == db.keys()
    for k in da:
        assert da[k] == db[k], f"{k} differs after the round trip"
    for name in ("states", "area_labels"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape
        np.testing.assert_array_equal(x, y)
    assert a.states.dtype == np.uint8 and a.area_labels.dtype == np.uint16


def test_save_load_round_trip(built_two_rooms, tmp_path: Path):
    _, sgm, _ = built_two_rooms
    paths = sgm.save(tmp_path / "out")
    assert set(paths) == {"json", "areas", "prolog", "png"}
    for p in paths.values():
        assert p.is_file() and p.stat().st_size > 0
    back = SemanticGridMap.load(tmp_path / "out")
    _assert_same_map(sgm, back)
    assert [a.label for a in back.areas] == ["kitchen", "office"]
    assert back.graph.area_node == sgm.graph.area_node
    # The file too: loading the JSON file directly, and saving the loaded map again, change nothing.
    _assert_same_map(sgm, SemanticGridMap.load(paths["json"]))
    back.save(tmp_path / "again", render=False)
    assert json.loads((tmp_path / "again" / "semantic_map.json").read_text()) == json.loads(paths["json"].read_text())
    assert not (tmp_path / "again" / "semantic_map.png").exists()


def test_round_trip_real_map(thesis_maps: Path, tmp_path: Path):
    sgm = build_semantic_map(MetricMap.load(thesis_maps / "scheggia.yaml"), automatic=True)
    assert len(sgm.cells) > 100 and len(sgm.areas) >= 2
    sgm.save(tmp_path, render=False)
    _assert_same_map(sgm, SemanticGridMap.load(tmp_path / "semantic_map.json"))


def test_areas_png_is_the_label_image(built_two_rooms):
    _, sgm, out = built_two_rooms
    labels = _core.gridmap.read_png16(str(out / "areas.png"))
    assert labels.dtype == np.uint16
    assert labels.shape == (sgm.height, sgm.width)
    np.testing.assert_array_equal(labels, sgm.area_labels)
    assert set(np.unique(labels)) == {0, 1, 2}
    with Image.open(out / "areas.png") as im:  # a plain 16-bit PNG other tools read too
        assert im.mode == "I;16"
        np.testing.assert_array_equal(np.asarray(im), sgm.area_labels)


def test_semantic_map_png_renders(built_two_rooms):
    _, sgm, out = built_two_rooms
    with Image.open(out / "semantic_map.png") as im:
        assert im.mode == "RGB"
        assert im.width >= 1200 and im.width % sgm.width == 0  # scaled up by an integer factor
        assert im.height == sgm.height * (im.width // sgm.width)


def test_malformed_json(built_two_rooms, tmp_path: Path):
    _, _, out = built_two_rooms
    good = (out / "semantic_map.json").read_text()
    d = json.loads(good)
    cases = {
        "truncated.json": good[: len(good) // 2],
        "empty.json": "",
        "format.json": json.dumps({**d, "format": "something.else"}),
        "noformat.json": json.dumps({k: v for k, v in d.items() if k != "format"}),
        "version.json": json.dumps({**d, "version": 99}),
        "nocells.json": json.dumps({k: v for k, v in d.items() if k != "cells"}),
        "runs.json": json.dumps({**d, "states": {"dtype": "uint8", "runs": [0, 5]}}),
        "cellkey.json": json.dumps({**d, "cells": [{**d["cells"][0], "bogus": 1}] + d["cells"][1:]}),
    }
    for name, text in cases.items():
        p = tmp_path / name
        p.write_text(text)
        e = _raises(lambda: SemanticGridMap.load(p), path=p)
        if name == "format.json":
            assert "something.else" in str(e)
        if name == "version.json":
            assert "99" in str(e)
    _raises(lambda: SemanticGridMap.load(tmp_path / "missing_dir"), path=tmp_path / "missing_dir")


@pytest.mark.parametrize("text", ["[1, 2]", "null", "42"])
def test_json_not_an_object(tmp_path: Path, text: str):
    p = tmp_path / "semantic_map.json"
    p.write_text(text)
    _raises(lambda: SemanticGridMap.load(p), path=p)


def test_json_area_node_not_a_mapping(built_two_rooms, tmp_path: Path):
    _, _, out = built_two_rooms
    d = json.loads((out / "semantic_map.json").read_text())
    d["graph"]["area_node"] = [0, 1]
    p = tmp_path / "semantic_map.json"
    p.write_text(json.dumps(d))
    _raises(lambda: SemanticGridMap.load(p), path=p)


def test_json_not_text(tmp_path: Path):
    p = tmp_path / "semantic_map.json"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00binary")
    _raises(lambda: SemanticGridMap.load(p), path=p)


def test_yaml_not_text(tmp_path: Path):
    p = tmp_path / "m.yaml"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00binary")
    _raises(lambda: MetricMap.load(p), path=p)


def test_save_into_unwritable_target(built_two_rooms, tmp_path: Path):
    _, sgm, _ = built_two_rooms
    (tmp_path / "semantic_map.json").mkdir()
    _raises(lambda: sgm.save(tmp_path, render=False), path=tmp_path / "semantic_map.json")


def test_save_into_a_file(built_two_rooms, tmp_path: Path):
    _, sgm, _ = built_two_rooms
    f = tmp_path / "afile"
    f.write_text("x")
    e = _raises(lambda: sgm.save(f), path=f)
    assert "output folder" in str(e)


# ---- Prolog -----------------------------------------------------------------------------------------
def _swipl(swipl: str, goal: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([swipl, "-q", "-g", goal, "-t", "halt(3)"], capture_output=True, text=True, timeout=60,
                          env=env)


def _prolog_quoted(path: Path) -> str:
    return "'" + str(path).replace("\\", "\\\\").replace("'", "\\'") + "'"


def test_world_pl_loads_in_prolog(built_two_rooms, swipl: str):
    _, sgm, out = built_two_rooms
    f = out / "world.pl"
    r = _swipl(swipl, f"consult({_prolog_quoted(f)}), aggregate_all(count, cell(_,_,_,_,_,_,_), N), write(N), nl, "
                      "aggregate_all(count, edge(_,_,_,_), E), write(E), nl, "
                      "forall(area(A, L, C), (write_canonical(area(A, L, C)), nl)), halt.")
    assert r.returncode == 0, r.stderr
    assert "Warning" not in r.stderr and "ERROR" not in r.stderr, r.stderr
    lines = r.stdout.splitlines()
    assert int(lines[0]) == len(sgm.cells)
    assert int(lines[1]) == len(sgm.graph.edges)
    assert lines[2:] == ["area(a1,kitchen,'Kitchen')", "area(a2,office,'Office')"]


def test_prolog_label_cannot_inject(two_rooms: TwoRooms, swipl: str, tmp_path: Path):
    """A label with a quote, a backslash, a newline and "'), halt. %" is one atom in world.pl, the same
    text as in the world file, and runs nothing."""
    t = two_rooms
    marker = tmp_path / "PWNED"
    evil = "it's a \\ back\nslash'), halt. %"
    evil2 = f"x'), shell('touch {marker}'), ('"
    objects = [{"label": evil, "concept": "Socket", "pose": [t.kitchen[0], t.kitchen[1], 0.0], "size": [0.2, 0.1],
                "colour": "whi'te\\"},
               {"label": evil2, "concept": "Lamp", "pose": [t.office[0], t.office[1], 0.0], "size": [0.2, 0.1]}]
    wp = write_world(t.folder, t.world(rooms=t.tags(), objects=objects))
    world = World.load(wp)
    assert [o.label for o in world.objects] == [evil, evil2]
    sgm = build_semantic_map(MetricMap.load(t.yaml), world)
    sgm.save(tmp_path / "out", render=False)
    f = tmp_path / "out" / "world.pl"
    r = _swipl(swipl, f"consult({_prolog_quoted(f)}), write(loaded), nl, "
                      "forall(object(L,_,_,_,_,_,_,_,Col), (atom_codes(L, Cs), atom_codes(Col, Ks), "
                      "write(Cs), write(' '), write(Ks), nl)), "
                      "forall(object_cell(L2, _), (atom_codes(L2, C2), write(C2), nl)), halt.")
    assert r.returncode == 0, r.stderr
    assert "Warning" not in r.stderr and "ERROR" not in r.stderr, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "loaded"  # consult finished: nothing halted it
    got = [tuple(json.loads(part) for part in line.split(" ")) for line in lines[1:3]]
    assert got[0] == ([ord(c) for c in evil], [ord(c) for c in "whi'te\\"])
    assert got[1][0] == [ord(c) for c in evil2]
    assert got[1][1] == [ord(c) for c in "none"]  # no colour
    cell_labels = {tuple(json.loads(line)) for line in lines[3:]}
    assert cell_labels == {tuple(ord(c) for c in evil), tuple(ord(c) for c in evil2)}
    assert not marker.exists()


def test_prolog_atom_escapes_everything(swipl: str, tmp_path: Path):
    from knowbot.maps.prolog import atom

    texts = ["plain", "it's", "back\\slash", "new\nline", "tab\tcr\r", "nul\0x", "del\x7f", "ctl\x01\x1f",
             "'), halt. %", "0'a", "\\x41\\", "", "end\\", "caffè 日本 😀"]
    f = tmp_path / "atoms.pl"
    f.write_text(":- encoding(utf8).\n" + "".join(f"t({k}, {atom(s)}).\n" for k, s in enumerate(texts)),
                 encoding="utf-8")
    r = _swipl(swipl, f"consult({_prolog_quoted(f)}), forall(t(K, A), (atom_codes(A, C), write(K-C), nl)), halt.")
    assert r.returncode == 0, r.stderr
    got = {}
    for line in r.stdout.splitlines():
        k, codes = line.split("-", 1)
        got[int(k)] = json.loads(codes)
    assert got == {k: [ord(c) for c in s] for k, s in enumerate(texts)}


def test_world_pl_non_ascii_label_any_locale(two_rooms: TwoRooms, swipl: str, tmp_path: Path):
    t = two_rooms
    label = "caffè-日本"
    wp = write_world(t.folder, t.world(rooms=[{"label": label, "at": list(t.kitchen)}]))
    sgm = build_semantic_map(MetricMap.load(t.yaml), World.load(wp))
    sgm.save(tmp_path, render=False)
    env = {**os.environ, "LANG": "C", "LC_ALL": "C"}
    r = _swipl(swipl, f"consult({_prolog_quoted(tmp_path / 'world.pl')}), area(a1, L, _), atom_codes(L, C), "
                      "write(C), nl, halt.", env=env)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout.strip()) == [ord(c) for c in label]

