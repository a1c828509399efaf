"""Laser-pointer tagging on RGB-D frames (thesis §3.3.1, §3.3.3): find the dot, cut the object out, measure it
(W, H, D, colour), place it in the map (x, y, theta), recognise it again.

Example::

    from knowbot.perception import Tagger, BackgroundModel, load_rgbd

    frame = load_rgbd("color.png", "depth.png", "intrinsics.json")
    r = Tagger().tag(frame, dot=(240, 320), robot_pose=(1.0, 2.0, 0.0))
    print(r.outcome, r.signature)
"""
from __future__ import annotations

from knowbot.perception.background import BackgroundModel
from knowbot.perception.frames import Intrinsics, RGBDFrame, from_arrays, load_intrinsics, load_pcd, load_rgbd
from knowbot.perception.recognition import InstanceGallery, Match, Recognition
from knowbot.perception.signature import InstanceSignature
from knowbot.perception.tagging import (OUTCOMES, DotCandidate, DotDetection, Tagger, TagResult, camera_extrinsics,
                                        default_params, extrinsics_from_support)

__all__ = ["OUTCOMES", "BackgroundModel", "DotCandidate", "DotDetection", "InstanceGallery", "InstanceSignature",
           "Intrinsics", "Match", "RGBDFrame", "Recognition", "TagResult", "Tagger", "camera_extrinsics",
           "default_params", "extrinsics_from_support", "from_arrays", "load_intrinsics", "load_pcd", "load_rgbd"]
