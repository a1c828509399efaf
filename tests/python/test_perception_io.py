"""Frames from PCD files, RGB-D PNGs with intrinsics and numpy arrays; every bad input a KnowbotError."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.perception import Intrinsics, from_arrays, load_intrinsics, load_pcd, load_rgbd
from perception_scenes import need


def small_cloud(w: int = 20, h: int = 12):
    r, c = np.mgrid[0:h, 0:w]
    xyz = np.stack([0.01 * c - 0.1, 0.01 * r - 0.05, 1.0 + 0.001 * (r + c)], axis=-1).astype(np.float32)
    xyz[min(2, h - 1), 3] = np.nan
    rgb = np.stack([c * 9 % 256, r * 11 % 256, np.full_like(r, 77)], axis=-1).astype(np.uint8)
    label = np.where(r < h // 2, 1, 20).astype(np.uint32)
    return xyz, rgb, label


def body_end(data: bytes, encoding: str, points: int, point_step: int) -> int:
    body = data.index(b"\nDATA ") + 1
    body = data.index(b"\n", body) + 1
    if encoding == "binary":
        return body + points * point_step
    if encoding == "binary_compressed":
        return body + 8 + int.from_bytes(data[body:body + 4], "little")
    return len(data)


@pytest.mark.parametrize("encoding", ["ascii", "binary", "binary_compressed"])
def test_pcd_round_trip_and_truncation(tmp_path: Path, encoding: str):
    xyz, rgb, label = small_cloud()
    p = tmp_path / f"c_{encoding}.pcd"
    _core.perception.write_pcd(str(p), xyz, 20, 12, rgb, label, encoding)
    f = load_pcd(p)
    assert (f.width, f.height) == (20, 12) and f.info["encoding"] == encoding and f.info["organised"]
    assert np.array_equal(f.rgb, rgb) and np.array_equal(f.labels, label.astype(np.int64))
    assert np.isnan(f.xyz[2, 3]).all() and not f.valid[2, 3] and f.valid.sum() == 239
    assert np.allclose(f.xyz[f.valid], xyz[f.valid], atol=1e-6)
    data = p.read_bytes()
    end = body_end(data, encoding, 240, 20)
    for cut in (0.05, 0.5, 0.95):
        t = tmp_path / "cut.pcd"
        t.write_bytes(data[: int(cut * end)])
        with pytest.raises(KnowbotError) as e:
            load_pcd(t)
        assert str(t) in str(e.value) and e.value.path == str(t)


def test_corrupted_compressed_pcd_never_crashes(tmp_path: Path):
    xyz, rgb, label = small_cloud(64, 48)
    p = tmp_path / "c.pcd"
    _core.perception.write_pcd(str(p), xyz, 64, 48, rgb, label, "binary_compressed")
    good = p.read_bytes()
    start = good.index(b"DATA binary_compressed\n") + 23
    rng = np.random.default_rng(3)
    errors = 0
    for trial in range(30):
        bad = bytearray(good)
        for _ in range(1 + trial % 4):
            k = start + 8 + int(rng.integers(len(bad) - start - 8))
            bad[k] ^= int(rng.integers(1, 256))
        t = tmp_path / "bad.pcd"
        t.write_bytes(bytes(bad))
        try:
            f = load_pcd(t)
            assert f.xyz.shape == (48, 64, 3)
        except KnowbotError as e:
            errors += 1
            assert e.path == str(t)
    assert errors > 0


def test_not_a_pcd_missing_file_no_xyz(tmp_path: Path):
    g = tmp_path / "g.pcd"
    g.write_text("hello\n")
    with pytest.raises(KnowbotError, match="not a PCD"):
        load_pcd(g)
    with pytest.raises(KnowbotError, match="cannot open"):
        load_pcd(tmp_path / "absent.pcd")
    n = tmp_path / "n.pcd"
    n.write_text("VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n")
    with pytest.raises(KnowbotError, match="x y z"):
        load_pcd(n)
    huge = tmp_path / "h.pcd"
    huge.write_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000\nHEIGHT 100000\n"
                    "POINTS 10000000000\nDATA binary\n")
    with pytest.raises(KnowbotError, match="POINTS"):
        load_pcd(huge)


def test_unorganised_cloud_needs_intrinsics(tmp_path: Path):
    xyz, rgb, label = small_cloud(30, 1)
    p = tmp_path / "u.pcd"
    _core.perception.write_pcd(str(p), xyz, 30, 1, rgb, label, "binary")
    with pytest.raises(KnowbotError, match="not organised") as e:
        load_pcd(p)
    assert e.value.field == "HEIGHT"
    f = load_pcd(p, intrinsics=Intrinsics(100, 100, 15.5, 10.5, 32, 22))
    assert (f.width, f.height) == (32, 22) and 20 <= f.valid.sum() <= 29 and f.info["projected"]
    assert set(np.unique(f.labels[f.valid])) <= {1, 20}


def test_intrinsics_files(tmp_path: Path):
    o3d = tmp_path / "o3d.json"
    o3d.write_text(json.dumps({"width": 640, "height": 480, "intrinsic_matrix": [525, 0, 0, 0, 520, 0, 319.5, 239.5, 1]}))
    K = load_intrinsics(o3d)
    assert (K.fx, K.fy, K.cx, K.cy, K.width, K.height) == (525, 520, 319.5, 239.5, 640, 480)
    plain = tmp_path / "k.json"
    plain.write_text(json.dumps({"fx": 500, "fy": 500, "cx": 10, "cy": 8, "depth_scale": 5000}))
    assert load_intrinsics(plain).depth_scale == 5000
    cases = [({"fx": 500, "fy": 500, "cx": 10}, "cy"), ({"fx": -1, "fy": 500, "cx": 1, "cy": 1}, "fx"),
             ({"fx": "a", "fy": 500, "cx": 1, "cy": 1}, "fx"), ({"intrinsic_matrix": [1, 2]}, "intrinsic_matrix"),
             ({"fx": 5, "fy": 5, "cx": 1, "cy": 1, "width": 0}, "width")]
    for doc, fld in cases:
        plain.write_text(json.dumps(doc))
        with pytest.raises(KnowbotError) as e:
            load_intrinsics(plain)
        assert e.value.field == fld and e.value.path == str(plain)
    plain.write_text("{not json")
    with pytest.raises(KnowbotError, match="JSON"):
        load_intrinsics(plain)
    with pytest.raises(KnowbotError, match="not found"):
        load_intrinsics(tmp_path / "none.json")


def write_rgbd(folder: Path, h: int = 48, w: int = 64, depth_mm: int = 1500):
    rgb = np.zeros((h, w, 3), np.uint8)
    rgb[..., 0] = 200
    depth = np.full((h, w), depth_mm, np.uint16)
    depth[0, 0] = 0
    c, d = folder / "c.png", folder / "d.png"
    Image.fromarray(rgb).save(c)
    Image.fromarray(depth).save(d)
    k = folder / "k.json"
    k.write_text(json.dumps({"fx": 60.0, "fy": 60.0, "cx": (w - 1) / 2, "cy": (h - 1) / 2}))
    return c, d, k


def test_rgbd_files(tmp_path: Path):
    c, d, k = write_rgbd(tmp_path)
    f = load_rgbd(c, d, k)
    assert f.rgb.shape == (48, 64, 3) and not f.valid[0, 0] and f.valid.sum() == 48 * 64 - 1
    assert np.allclose(f.depth[5, 5], 1.5) and np.isclose(f.xyz[0, 63, 0], (63 - 31.5) * 1.5 / 60)
    assert np.allclose(load_rgbd(c, d, k, depth_scale=5000).depth[5, 5], 0.3)
    with pytest.raises(KnowbotError, match="intrinsics"):
        load_rgbd(c, d, None)
    small = tmp_path / "small.png"
    Image.fromarray(np.zeros((20, 30), np.uint16)).save(small)
    with pytest.raises(KnowbotError, match="differ in size") as e:
        load_rgbd(c, small, k)
    assert e.value.path == str(small)
    eight = tmp_path / "eight.png"
    Image.fromarray(np.zeros((48, 64), np.uint8)).save(eight)
    with pytest.raises(KnowbotError, match="8-bit"):
        load_rgbd(c, eight, k)
    with pytest.raises(KnowbotError, match="not found"):
        load_rgbd(tmp_path / "no.png", d, k)
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not an image")
    with pytest.raises(KnowbotError, match="not a readable image"):
        load_rgbd(bad, d, k)


def test_numpy_frames():
    rgb = np.zeros((10, 12, 3), np.uint8)
    depth = np.ones((10, 12), np.float32)
    f = from_arrays(rgb, depth, intrinsics=Intrinsics(10, 10, 5.5, 4.5))
    assert f.xyz.shape == (10, 12, 3) and f.valid.all()
    assert from_arrays(rgb, xyz=f.xyz).valid.all()
    with pytest.raises(KnowbotError, match="intrinsics"):
        from_arrays(rgb, depth)
    with pytest.raises(KnowbotError, match="differ in size"):
        from_arrays(rgb, np.ones((9, 12)), intrinsics=Intrinsics())
    with pytest.raises(KnowbotError, match="uint8"):
        from_arrays(rgb.astype(np.float32), depth, intrinsics=Intrinsics())
    with pytest.raises(KnowbotError, match="either"):
        from_arrays(rgb)
    with pytest.raises(KnowbotError, match="focal"):
        from_arrays(rgb, depth, intrinsics=Intrinsics(0, 10, 1, 1))
    sliced = np.zeros((10, 24, 3), np.uint8)[:, ::2]  # not contiguous
    assert from_arrays(sliced, depth, intrinsics=Intrinsics()).rgb.flags["C_CONTIGUOUS"]


def test_shared_clouds_load():
    mosd = need("clouds/mosd")
    f = load_pcd(mosd / "test0.pcd")
    assert (f.width, f.height) == (640, 480) and f.info["fields"] == ["label", "x", "y", "z", "rgba"]
    assert {0, 1, 20, 30} == set(np.unique(f.labels)) and 180_000 < f.valid.sum() < 200_000
    g = load_pcd(mosd / "test43.pcd", intrinsics=Intrinsics.kinect())  # stored unorganised: projected exactly
    assert g.valid.sum() == 170_986 and 81 in set(np.unique(g.labels))
    rgbd = need("clouds/rgbd")
    h = load_rgbd(rgbd / "color" / "00000.jpg", rgbd / "depth" / "00000.png", rgbd / "camera_primesense.json")
    assert h.rgb.shape == (480, 640, 3) and 0.5 < np.nanmedian(h.depth) < 4
