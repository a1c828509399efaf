"""The tagging pipeline on rendered scenes: signature, background model, dot outcomes, bad input, recognition."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.perception import (BackgroundModel, InstanceGallery, RGBDFrame, Tagger, camera_extrinsics,
                                default_params, load_pcd)
from knowbot.perception.evaluation import interior_pixel, segmentation_score
from knowbot.perception.synthetic import COLOURS, DepthNoise, SimObject, SimScene, draw_laser_dot
from perception_scenes import CAMERA, cabinet_scene, need, point_at, texture

TAGGER = Tagger(extrinsics=CAMERA.extrinsics)


@pytest.fixture(scope="module")
def cabinet():
    scene = cabinet_scene()
    return scene, point_at(scene, scene.objects[1].front_point(0.3, 0.5), seed=3)


@pytest.fixture(scope="module")
def background():
    return BackgroundModel.gather(cabinet_scene().still_frames(CAMERA, n=6))


def test_signature_of_the_cabinet(cabinet):
    scene, shot = cabinet
    r = TAGGER.tag(shot.frame, shot.dot, robot_pose=(0, 0, 0), label="cabinet1", concept="Cabinet")
    assert r.tagged and r.outcome == "tagged"
    s = r.signature
    assert (s.label, s.concept, s.colour, s.shape) == ("cabinet1", "Cabinet", "brown", "box")
    assert abs(s.width - 1.0) < 0.05 and abs(s.height - 1.2) < 0.05
    assert not s.depth_observed and abs(s.depth - 0.5) < 0.05  # only the front is seen: the gap to the wall
    assert math.hypot(s.x - 2.7, s.y - 0.1) < 0.05 and abs(abs(s.theta) - math.pi) < 0.05
    truth = shot.labels == 1
    sc = segmentation_score(s.mask, truth, shot.frame.valid)
    assert sc.dr > 0.95 and sc.far < 0.03 and s.points == int(s.mask.sum())
    d = s.to_dict()
    assert d["mask"]["pixels"] == s.points and "rows" not in d["mask"] and d["dot"] == [round(shot.dot[0], 2),
                                                                                      round(shot.dot[1], 2)]
    assert {p["role"] for p in r.planes} >= {"discarded", "holds_dot"}
    w = s.as_world_object()
    assert (w.label, w.concept, w.width, w.depth, w.colour) == ("cabinet1", "Cabinet", s.width, s.depth, "brown")
    with pytest.raises(KnowbotError, match="name the object"):
        dataclasses.replace(s, label=None).as_world_object()
    assert s.named("cab2", "Cupboard").concept == "Cupboard"
    with pytest.raises(KnowbotError, match="label"):
        s.named("  ")


def test_robot_pose_moves_the_object_into_the_map_frame(cabinet):
    scene, _ = cabinet
    robot = (4.0, -2.0, 1.0)
    c, s = math.cos(robot[2]), math.sin(robot[2])
    moved = SimScene([SimObject.box(o.label, robot[0] + c * o.x - s * o.y, robot[1] + s * o.x + c * o.y,
                                    o.theta + robot[2], o.width, o.depth, o.height, colour=o.colour)
                      for o in scene.objects])
    target = moved.objects[1].front_point(-0.2, 0.6)
    shot = moved.render(CAMERA, robot, point_at_laser(robot, target), DepthNoise(seed=4))
    r = TAGGER.tag(shot.frame, shot.dot, robot_pose=robot)
    assert r.tagged
    assert math.hypot(r.signature.x - moved.objects[1].x, r.signature.y - moved.objects[1].y) < 0.05
    assert abs((r.signature.theta - moved.objects[1].theta + math.pi) % (2 * math.pi) - math.pi) < 0.05


def point_at_laser(robot, target):
    from knowbot.perception.synthetic import LaserPointer

    x, y, th = robot
    return LaserPointer((x + 0.3 * math.cos(th) + 0.8 * math.sin(th), y + 0.3 * math.sin(th) - 0.8 * math.cos(th), 1.3),
                        target)


def test_detected_dot_with_the_background_model(cabinet, background):
    _, shot = cabinet
    assert background.ready and background.summary()["frames"] == 6
    r = TAGGER.tag(shot.frame, None, background=background)
    assert r.tagged and r.detection.outcome == "one"
    assert math.hypot(r.dot[0] - shot.dot[0], r.dot[1] - shot.dot[1]) < 0.5
    d = TAGGER.detect_dot(shot.frame, background)
    assert d.best.colour == "red" and d.best.range is not None and abs(d.best.range - 2.5) < 0.3
    green = point_at(cabinet_scene(), cabinet_scene().objects[1].front_point(-0.3, 0.4), seed=5, colour="green")
    assert TAGGER.detect_dot(green.frame, background).best.colour == "green"


def test_dot_outcomes_none_and_several(cabinet, background):
    scene, shot = cabinet
    clean = scene.render(CAMERA, (0, 0, 0), None, DepthNoise(seed=9))
    r = TAGGER.tag(clean.frame, None, background=background)
    assert r.outcome == "no_dot" and r.signature is None and "no laser dot" in r.message
    two = draw_laser_dot(shot.frame.rgb, shot.dot[0] + 30, shot.dot[1] - 50)
    r2 = TAGGER.tag(RGBDFrame(two, shot.frame.xyz), None, background=background)
    assert r2.outcome == "several_dots" and len(r2.detection.candidates) == 2
    assert r2.detection.candidates[0].score >= r2.detection.candidates[1].score


def test_depth_filters_drop_far_and_high_dots(cabinet, background):
    _, shot = cabinet
    near = Tagger({"dot.max_range": 2.0}, extrinsics=CAMERA.extrinsics).detect_dot(shot.frame, background)
    assert near.outcome == "none" and near.rejected[0]["reason"] == "range"
    low = Tagger({"dot.max_height": 0.5}, extrinsics=CAMERA.extrinsics).detect_dot(shot.frame, background)
    assert low.outcome == "none" and low.rejected[0]["reason"] == "height"


def test_robot_moved_while_gathering(cabinet):
    scene, shot = cabinet
    frames = [scene.render(CAMERA, (0.02 * k, 0, 0), None, DepthNoise(seed=k)).frame.rgb for k in range(6)]
    bg = BackgroundModel.gather(frames, [(0.02 * k, 0.0, 0.0) for k in range(6)])
    assert bg.status == "robot_moved" and "moved" in bg.explain()
    with pytest.raises(KnowbotError, match="moved"):
        TAGGER.tag(shot.frame, None, background=bg)
    few = BackgroundModel.gather(frames[:2])
    assert few.status == "too_few_frames"
    with pytest.raises(KnowbotError, match="frames but"):
        BackgroundModel.gather(frames, [(0, 0, 0)])
    with pytest.raises(KnowbotError):
        BackgroundModel(640, 480, {"no_such": 1})
    small = BackgroundModel.gather([f[:100, :100].copy() for f in frames[:1]] * 6)
    with pytest.raises(KnowbotError, match="background is 100x100"):
        TAGGER.tag(shot.frame, None, background=small)


def test_dot_on_wall_floor_and_without_depth(cabinet):
    scene, shot = cabinet
    wall = point_at(scene, (2.95, -1.2, 1.5), seed=6)
    assert wall.dot_object == 0 and TAGGER.tag(wall.frame, wall.dot).outcome == "on_structure"
    floor = point_at(scene, (1.5, -0.4, 0.0), seed=7)
    assert floor.dot_object == -2 and TAGGER.tag(floor.frame, floor.dot).outcome == "on_structure"
    xyz = shot.frame.xyz.copy()
    r, c = int(shot.dot[0]), int(shot.dot[1])
    xyz[r - 6:r + 7, c - 6:c + 7] = np.nan
    res = TAGGER.tag(RGBDFrame(shot.frame.rgb, xyz), shot.dot)
    assert res.outcome == "no_depth" and "no depth" in res.message
    xyz[...] = 0.0  # zero depth everywhere: the same clear outcome, never a crash
    assert TAGGER.tag(RGBDFrame(shot.frame.rgb, xyz), shot.dot).outcome == "no_depth"


def test_bad_arguments(cabinet):
    _, shot = cabinet
    for dot in [(480, 10), (-3, 5), (10, 640), (float("nan"), 3)]:
        with pytest.raises(KnowbotError, match="dot"):
            TAGGER.tag(shot.frame, dot)
    with pytest.raises(KnowbotError, match="robot pose"):
        TAGGER.tag(shot.frame, shot.dot, robot_pose=(1, 2))
    with pytest.raises(KnowbotError, match="unknown parameter"):
        Tagger({"dot.nope": 1})
    with pytest.raises(KnowbotError, match="finite number"):
        Tagger({"dot.max_range": "far"})
    with pytest.raises(KnowbotError, match="integer"):
        Tagger({"segment.seed_radius": 2.5})
    with pytest.raises(KnowbotError, match="rigid"):
        Tagger(extrinsics=np.eye(4) * 2)
    with pytest.raises(KnowbotError, match="4 x 4"):
        Tagger(extrinsics=np.eye(3))
    with pytest.raises(KnowbotError):
        camera_extrinsics(float("inf"))
    assert default_params()["dot.max_height"] == 2.0 and default_params()["dot.max_range"] == 3.0
    with pytest.raises(KnowbotError, match="differ in size"):
        RGBDFrame(np.zeros((4, 4, 3), np.uint8), np.zeros((4, 5, 3), np.float32))


def test_cylinder_and_colour_names():
    names = _core.perception.colour_names()
    assert names == list(COLOURS)
    for name, rgb in COLOURS.items():
        assert _core.perception.colour_name(*rgb) == name
    scene = SimScene([SimObject.cylinder("bin1", 2.0, -0.2, 0.38, 0.6, colour="green")])
    shot = point_at(scene, scene.objects[0].front_point(0.0, 0.6), seed=8)
    s = TAGGER.tag(shot.frame, shot.dot).signature
    assert s.shape == "cylinder" and s.theta_source == "axis" and s.colour == "green"
    assert abs(s.width - 0.38) < 0.03 and math.hypot(s.x - 2.0, s.y + 0.2) < 0.03 and abs(s.height - 0.6) < 0.03


def test_recognition_of_a_second_instance():
    def view(tex_seed: int, x: float, y: float, theta: float, robot, seed: int):
        scene = SimScene([SimObject.box("o", x, y, theta, 0.5, 0.3, 0.5, texture=texture(tex_seed))])
        shot = scene.render(CAMERA, robot, point_at_laser(robot, scene.objects[0].front_point(0.0, 0.6)),
                            DepthNoise(seed=seed))
        r = TAGGER.tag(shot.frame, shot.dot, robot_pose=robot)
        assert r.tagged
        return r.view

    gallery = InstanceGallery()
    gallery.add("plug1", "Plug", view(1, 1.6, 0.0, math.pi, (0, 0, 0), 50))
    gallery.add("poster1", "Poster", view(2, 1.6, 0.0, math.pi, (0, 0, 0), 51))
    r = gallery.recognise(view(1, 2.3, 0.9, math.pi + 0.5, (0.5, 0.3, 0.2), 52))
    assert r.concept == "Plug" and r.best.label == "plug1" and r.best.inliers >= 8
    assert r.by_concept["Poster"].score < 0.5 * r.best.score and len(gallery) == 2
    blank = {"rgb": np.full((120, 120, 3), 90, np.uint8), "mask": np.full((120, 120), 255, np.uint8)}
    assert gallery.recognise(blank).best is None
    with pytest.raises(KnowbotError):
        gallery.add("", "Plug", blank)
    with pytest.raises(KnowbotError, match="no normalised view"):
        gallery.recognise(None)


def test_sim_camera_truth_and_errors():
    scene = SimScene([SimObject.box("b", 2.0, 0.0, math.pi, 0.6, 0.4, 0.8, colour="red")])
    shot = scene.render(CAMERA, (0, 0, 0), None, None)
    assert shot.dot is None and shot.frame.source == "synthetic" and (shot.labels == 0).sum() > 1000
    hit = scene.cast_ray((0, 0, 0.5), (1, 0, 0))
    assert hit is not None and hit[1] == 0 and np.allclose(hit[0], [1.8, 0, 0.5]) and np.allclose(hit[2], [-1, 0, 0])
    assert scene.cast_ray((0, 0, 0.5), (-1, 0, 0.1)) is None
    with pytest.raises(KnowbotError, match="objects\\[0\\]"):
        SimScene([SimObject.box("b", 2, 0, 0, -1, 0.4, 0.8)]).render(CAMERA)
    with pytest.raises(KnowbotError, match="unknown colour"):
        SimScene([SimObject.box("b", 2, 0, 0, 1, 0.4, 0.8, colour="teal")]).render(CAMERA)
    with pytest.raises(KnowbotError, match="red or green"):
        draw_laser_dot(np.zeros((8, 8, 3), np.uint8), 4, 4, colour="blue")
    with pytest.raises(KnowbotError):
        draw_laser_dot(np.zeros((8, 8), np.uint8), 4, 4)


def test_seeded_segmentation_on_a_real_cloud():
    mosd = need("clouds/mosd")
    f = load_pcd(mosd / "test16.pcd")
    for label in (20, 30, 40):  # stacked boxes: the pointed one alone
        truth = f.labels == label
        r = Tagger().tag(f, interior_pixel(truth & f.valid))
        s = segmentation_score(r.mask, truth, f.valid)
        assert r.tagged and s.dr > 0.9 and s.far < 0.05, (label, s)


def test_binding_boundaries(cabinet):
    """The core's numpy boundary: wrong shapes and dtypes are a ValueError naming the expected shape; sliced and
    non-contiguous arrays are accepted; empty images are refused."""
    _, shot = cabinet
    P = _core.perception
    rgb, xyz = shot.frame.rgb, shot.frame.xyz
    with pytest.raises(ValueError, match="height, width, 3"):
        P.segment(rgb[..., 0], xyz, 10, 10)
    with pytest.raises(ValueError, match="480, 640"):
        P.segment(rgb, xyz[:100], 10, 10)
    with pytest.raises(ValueError):
        P.segment(np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0, 3), np.float32), 0, 0)
    with pytest.raises(ValueError, match="foreground"):
        P.detect_dots(rgb, xyz, np.zeros((10, 10), np.uint8))
    flipped = np.ascontiguousarray(rgb[:, ::-1])[:, ::-1]  # a negative-stride view: copied, not refused
    r = P.segment(flipped, xyz.astype(np.float64), *shot.dot)  # float64 points are cast
    assert r["outcome"] == "object" and r["mask"].shape == (480, 640)
    with pytest.raises(KnowbotError, match="unknown parameter"):
        P.segment(rgb, xyz, *shot.dot, {"segment.nope": 1})
    with pytest.raises(KnowbotError, match="outside"):
        P.segment(rgb, xyz, 1000.0, 5.0)
