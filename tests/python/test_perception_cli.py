"""``knowbot tag`` on files written here: a rendered scene as PCD and as RGB-D PNGs; every bad input exit 2."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from knowbot import _core
from perception_scenes import cabinet_scene, need, point_at


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory):
    scene = cabinet_scene()
    shot = point_at(scene, scene.objects[1].front_point(0.2, 0.5), seed=21)
    d = tmp_path_factory.mktemp("tag")
    f = shot.frame
    _core.perception.write_pcd(str(d / "scene.pcd"), f.xyz, f.width, f.height, f.rgb, None, "binary_compressed")
    Image.fromarray(f.rgb).save(d / "c.png")
    depth = np.where(np.isfinite(f.depth), np.rint(f.depth * 1000), 0).astype(np.uint16)
    Image.fromarray(depth).save(d / "d.png")
    K = f.intrinsics
    (d / "k.json").write_text(json.dumps({"fx": K.fx, "fy": K.fy, "cx": K.cx, "cy": K.cy}))
    return d, shot


def test_tag_a_cloud_with_the_dot(files, run_cli):
    d, shot = files
    dot = f"{shot.dot[0]:.2f},{shot.dot[1]:.2f}"
    rc, out, err = run_cli("tag", "--cloud", d / "scene.pcd", "--dot", dot, "--camera", "1.0,0.2", "--json",
                           "--mask-out", d / "m.png", "--label", "cabinet1", "--concept", "Cabinet")
    assert rc == 0, err
    doc = json.loads(out)
    s = doc["signature"]
    assert doc["outcome"] == "tagged" and s["label"] == "cabinet1" and s["colour"] == "brown"
    assert abs(s["width"] - 1.0) < 0.05 and abs(s["x"] - 2.7) < 0.06 and doc["input"]["encoding"] == "binary_compressed"
    m = np.asarray(Image.open(d / "m.png"))
    assert m.shape == (480, 640) and set(np.unique(m)) == {0, 255} and (m == 255).sum() == s["points"]
    assert doc["mask_out"] == str(d / "m.png")
    rc, out, _ = run_cli("tag", "--cloud", d / "scene.pcd", "--dot", dot, "--robot-pose=10,-2,1.5708",
                         "--camera", "1.0,0.2")
    assert rc == 0 and "pose" in out and "brown" in out


def test_tag_rgbd_files_and_detect(files, run_cli):
    d, shot = files
    rc, out, err = run_cli("tag", "--rgb", d / "c.png", "--depth", d / "d.png", "--intrinsics", d / "k.json", "--detect",
                           "--camera", "1.0,0.2", "--json")
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["dot_detection"]["outcome"] == "one" and doc["background"].startswith("none")
    assert abs(doc["dot"][0] - shot.dot[0]) < 0.5 and abs(doc["dot"][1] - shot.dot[1]) < 0.5
    assert doc["input"]["kind"] == "rgbd" and doc["signature"]["shape"] == "box"


def test_tag_outcomes_without_an_object(files, run_cli):
    d, _ = files
    rc, out, _ = run_cli("tag", "--cloud", d / "scene.pcd", "--dot", "20,320", "--camera", "1.0,0.2", "--json",
                         "--mask-out", d / "none.png")
    doc = json.loads(out)
    assert rc == 1 and doc["outcome"] in ("on_structure", "no_depth") and doc["signature"] is None
    assert not (d / "none.png").exists()


@pytest.mark.parametrize("args,message", [
    (["--cloud", "{d}/scene.pcd", "--dot", "1,2,3"], "2 comma-separated numbers"),
    (["--cloud", "{d}/scene.pcd", "--dot", "480,3"], "outside"),
    (["--cloud", "{d}/scene.pcd", "--dot", "10,10", "--robot-pose", "1,2"], "3 comma-separated"),
    (["--cloud", "{d}/scene.pcd", "--depth", "{d}/d.png", "--dot", "1,1"], "--depth goes with --rgb"),
    (["--rgb", "{d}/c.png", "--dot", "1,1"], "needs --depth"),
    (["--rgb", "{d}/c.png", "--depth", "{d}/d.png", "--dot", "1,1"], "need --intrinsics"),
    (["--rgb", "{d}/c.png", "--depth", "{d}/small.png", "--intrinsics", "{d}/k.json", "--dot", "1,1"], "differ in size"),
    (["--cloud", "{d}/cut.pcd", "--dot", "1,1"], "truncated"),
    (["--cloud", "{d}/absent.pcd", "--dot", "1,1"], "cannot open"),
    (["--cloud", "{d}/scene.pcd", "--dot", "{dot}", "--camera", "1.0,0.2", "--mask-out", "{d}/scene.pcd/m.png"],
     "cannot write the mask"),
])
def test_tag_bad_input_exits_2(files, run_cli, args, message):
    d, shot = files
    data = (d / "scene.pcd").read_bytes()
    (d / "cut.pcd").write_bytes(data[: len(data) // 2])
    Image.fromarray(np.zeros((10, 10), np.uint16)).save(d / "small.png")
    rc, out, err = run_cli("tag", *[a.format(d=d, dot=f"{shot.dot[0]},{shot.dot[1]}") for a in args])
    assert rc == 2 and message in err and out == "", err


def test_tag_needs_a_source_and_a_dot(run_cli):
    rc, _, err = run_cli("tag", "--detect")
    assert rc == 2 and "--cloud" in err
    rc, _, err = run_cli("tag", "--cloud", "x.pcd")
    assert rc == 2 and "--dot" in err


def test_tag_an_unorganised_cloud_with_intrinsics(run_cli, tmp_path: Path):
    mosd = need("clouds/mosd")
    rc, _, err = run_cli("tag", "--cloud", mosd / "test43.pcd", "--dot", "200,300")
    assert rc == 2 and "not organised" in err
    k = tmp_path / "k.json"
    k.write_text(json.dumps({"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5, "width": 640, "height": 480}))
    rc, out, err = run_cli("tag", "--cloud", mosd / "test43.pcd", "--intrinsics", k, "--dot", "260,160", "--json")
    assert rc in (0, 1) and json.loads(out)["input"]["organised"] is False, err
