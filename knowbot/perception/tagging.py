"""The tagging pipeline (thesis §3.3.1, Fig. 3.4): find the laser dot, cut the pointed object out of the
scene, measure it, place it in the map.

Example::

    from knowbot.perception import Tagger, load_pcd

    tagger = Tagger()                                     # parameters by name: Tagger({"dot.max_range": 2.5})
    r = tagger.tag(load_pcd("scene.pcd"), dot=(240, 320), robot_pose=(1.0, 2.0, 0.0))
    if r.outcome == "tagged":
        print(r.signature.width, r.signature.colour, r.signature.x, r.signature.y)
    else:
        print(r.message)                                  # no dot, several dots, no depth, on a wall ...
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError
from knowbot.perception.background import BackgroundModel
from knowbot.perception.frames import RGBDFrame
from knowbot.perception.signature import InstanceSignature

_P = _core.perception

#: Outcomes of :meth:`Tagger.tag`.
OUTCOMES = ("tagged", "no_dot", "several_dots", "no_depth", "on_structure", "too_small")


def camera_extrinsics(height: float = 1.0, tilt: float = 0.0, forward: float = 0.0) -> np.ndarray:
    """Sensor (optical frame) -> robot (x forward, y left, z up) 4 x 4 transform of a camera ``height`` metres
    above the floor, ``forward`` metres ahead of the robot's centre, pitched down by ``tilt`` radians."""
    for name, v in (("height", height), ("tilt", tilt), ("forward", forward)):
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            raise KnowbotError(f"{name} must be a finite number", field=f"extrinsics.{name}")
    return _core.sim.optical_to_robot(float(height), float(tilt), float(forward))


def extrinsics_from_support(frame: RGBDFrame, params: dict[str, Any] | None = None) -> np.ndarray | None:
    """Extrinsics for a camera whose mount is unknown, from the largest plane of the frame taken as the floor
    (or the table the objects stand on): z up along its normal, the plane at height 0, x along the optical axis
    projected on it. None when the frame has no plane. For clouds such as mOSD's, taken looking down at a table.
    """
    planes, _ = _P.extract_planes(frame.xyz, _check_params(params))
    if not planes:
        return None
    n = np.asarray(planes[0]["normal"], dtype=float)  # towards the sensor: "up" for a support seen from above
    d = float(planes[0]["d"])                          # the sensor's height above the plane
    z_axis = n
    x_axis = np.array([0.0, 0.0, 1.0]) - n * n[2]      # the optical axis, horizontal
    if np.linalg.norm(x_axis) < 1e-6:
        x_axis = np.array([1.0, 0.0, 0.0]) - n * n[0]
    x_axis /= np.linalg.norm(x_axis)
    y_axis = np.cross(z_axis, x_axis)
    E = np.eye(4)
    E[:3, :3] = np.stack([x_axis, y_axis, z_axis])     # rows: robot axes in sensor coordinates
    E[:3, 3] = [0.0, 0.0, d]
    return E


def default_params() -> dict[str, Any]:
    """Every parameter of the pipeline by name (``dot.*``, ``planes.*``, ``segment.*``, ``measure.*``)."""
    return dict(_P.default_params())


def _check_params(params: dict[str, Any] | None) -> dict[str, Any]:
    params = dict(params or {})
    known = _P.default_params()
    for k, v in params.items():
        if k not in known:
            raise KnowbotError(f"unknown parameter {k!r}; known: {', '.join(sorted(known))}", field="params")
        if type(known[k]) is bool and not isinstance(v, bool):
            raise KnowbotError(f"parameter {k!r} is true or false", field=k)
        if type(known[k]) in (int, float) and (isinstance(v, bool) or not isinstance(v, (int, float))
                                                or not math.isfinite(v)):
            raise KnowbotError(f"parameter {k!r} must be a finite number, not {v!r}", field=k)
        if type(known[k]) is int and isinstance(v, float):
            if v != int(v):
                raise KnowbotError(f"parameter {k!r} must be an integer, not {v!r}", field=k)
            params[k] = int(v)
    return params


@dataclass
class DotCandidate:
    row: float
    col: float
    colour: str
    area: int
    contrast: float
    score: float
    range: float | None
    height: float | None


@dataclass
class DotDetection:
    """Outcome ``one``, ``none`` or ``several`` and the candidates, best first."""
    outcome: str
    candidates: list[DotCandidate]
    rejected: list[dict[str, Any]] = field(default_factory=list)

    @property
    def best(self) -> DotCandidate | None:
        return self.candidates[0] if self.candidates else None

    def to_dict(self) -> dict[str, Any]:
        return {"outcome": self.outcome, "candidates": [c.__dict__ for c in self.candidates],
                "rejected": self.rejected}


def _detection(d: dict[str, Any]) -> DotDetection:
    cands = [DotCandidate(c["row"], c["col"], c["colour"], c["area"], c["contrast"], c["score"], c["range"],
                          c["height"]) for c in d["candidates"]]
    return DotDetection(d["outcome"], cands, [dict(r) for r in d["rejected"]])


@dataclass
class TagResult:
    """What one tagging produced.

    Attributes:
        outcome: one of :data:`OUTCOMES`.
        message: for the user (what happened, what to do).
        signature: the instance signature when ``outcome == "tagged"``.
        dot: the dot's (row, col) used, or None.
        detection: the dot detection, when the dot was detected rather than given.
        planes: the extracted planes and their roles (discarded / holds_dot / kept).
        view: the normalised front view (rgb, mask, resolution) for re-recognition.
        mask: the segmentation mask (also when the outcome is not ``tagged``, e.g. the wall).
        seconds: time spent in the core.
    """
    outcome: str
    message: str
    signature: InstanceSignature | None = None
    dot: tuple[float, float] | None = None
    detection: DotDetection | None = None
    planes: list[dict[str, Any]] = field(default_factory=list)
    view: dict[str, Any] | None = None
    mask: np.ndarray | None = None
    seconds: float = 0.0

    @property
    def tagged(self) -> bool:
        return self.outcome == "tagged"

    def to_dict(self) -> dict[str, Any]:
        return {"outcome": self.outcome, "message": self.message,
                "signature": self.signature.to_dict() if self.signature else None,
                "dot": None if self.dot is None else [round(self.dot[0], 2), round(self.dot[1], 2)],
                "dot_detection": self.detection.to_dict() if self.detection else None,
                "planes": self.planes, "seconds": round(self.seconds, 4)}


class Tagger:
    """The tagging pipeline with its parameters and the camera's extrinsics.

    Args:
        params: parameters by name (see :func:`default_params`), e.g. ``{"dot.max_height": 2.0,
            "dot.max_range": 3.0}`` (the thesis's depth filters, the defaults).
        extrinsics: sensor -> robot 4 x 4 (default: a level camera 1 m above the floor, see
            :func:`camera_extrinsics`).
    """

    def __init__(self, params: dict[str, Any] | None = None, extrinsics: np.ndarray | None = None) -> None:
        self.params = _check_params(params)
        E = camera_extrinsics() if extrinsics is None else np.asarray(extrinsics, dtype=float)
        if E.shape != (4, 4) or not np.isfinite(E).all():
            raise KnowbotError("extrinsics must be a finite 4 x 4 matrix", field="extrinsics")
        R = E[:3, :3]
        if not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or not np.allclose(E[3], [0, 0, 0, 1]):
            raise KnowbotError("extrinsics must be a rigid transform (rotation + translation)", field="extrinsics")
        self.extrinsics = E

    def detect_dot(self, frame: RGBDFrame, background: BackgroundModel | None = None) -> DotDetection:
        """Detects the laser dot, on the foreground of ``background`` when given (else on every pixel)."""
        fg, bgi = self._background(frame, background)
        d = _P.detect_dots(frame.rgb, frame.xyz, fg, self.extrinsics, self.params, bgi)
        return _detection(d)

    def tag(self, frame: RGBDFrame, dot: Sequence[float] | None = None, *,
            robot_pose: Sequence[float] = (0.0, 0.0, 0.0), background: BackgroundModel | None = None,
            label: str | None = None, concept: str | None = None) -> TagResult:
        """Tags the pointed object.

        Args:
            frame: the RGB-D frame.
            dot: the dot's pixel (row, col), 0-based; None to detect it (on the foreground of ``background``).
            robot_pose: the robot's (x, y, theta) in the map frame when the frame was taken.
            background: the model gathered while the robot was still (used when the dot is detected).
            label, concept: the name the user gave, if any.

        Returns:
            A :class:`TagResult`; its outcome says whether an object was tagged, else why not.

        Raises:
            KnowbotError: a dot outside the image, a background of another size or not ready, bad parameters.
        """
        pose = [float(v) for v in robot_pose]
        if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
            raise KnowbotError("the robot pose is three finite numbers x, y, theta", field="robot_pose")
        d: list[float] | None = None
        if dot is not None:
            d = [float(v) for v in dot]
            if len(d) != 2 or not all(math.isfinite(v) for v in d):
                raise KnowbotError("the dot is (row, col)", field="dot")
            if not (-0.5 <= d[0] < frame.height - 0.5 and -0.5 <= d[1] < frame.width - 0.5):
                raise KnowbotError(f"the dot ({d[0]:g}, {d[1]:g}) is outside the {frame.height} x {frame.width} "
                                   "image (row, col are 0-based)", field="dot")
        fg, bgi = self._background(frame, background) if d is None else (None, None)
        params = dict(self.params)
        if frame.intrinsics is not None and "fx" not in params:
            params["fx"] = float(frame.intrinsics.fx)
        t0 = time.perf_counter()
        r = _P.tag(frame.rgb, frame.xyz, d, fg, pose, self.extrinsics, params, bgi)
        seconds = time.perf_counter() - t0
        seg = r["segment"]
        res = TagResult(r["outcome"], r["message"], dot=tuple(r["dot"]) if r["dot"] else None,
                        detection=_detection(r["dots"]) if r["dots"] else None,
                        planes=[dict(p) for p in seg["planes"]] if seg else [],
                        mask=(seg["mask"] > 0) if seg else None, seconds=seconds)
        if r["outcome"] == "tagged":
            m = r["measures"]
            x, y, th = r["pose"]
            res.signature = InstanceSignature(label, concept, x, y, th, m["width"], m["height"], m["depth"],
                                              m["colour"], seg["mask"] > 0, int(seg["points"]),
                                              (float(r["dot"][0]), float(r["dot"][1])), float(m["centre"][2]),
                                              float(m["colour_share"]), m["theta_source"], m["shape"],
                                              bool(m["depth_observed"]))
            res.view = dict(r["view"])
        return res

    def _background(self, frame: RGBDFrame, background: BackgroundModel | None):
        if background is None:
            return None, None
        if (background.width, background.height) != (frame.width, frame.height):
            raise KnowbotError(f"the background is {background.width}x{background.height}, the frame "
                               f"{frame.width}x{frame.height}", field="background")
        if not background.ready:
            raise KnowbotError(background.explain(), field="background")
        return background.foreground_reference(frame.rgb)
