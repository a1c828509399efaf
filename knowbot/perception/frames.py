"""RGB-D frames and where they come from: PCD files, colour + 16-bit depth PNGs with intrinsics, numpy arrays
(and the simulated camera, :mod:`knowbot.perception.synthetic`).

A frame is organised: one colour and one 3-D point per pixel, in the sensor's optical frame (x right, y down,
z forward, metres), NaN where the depth is missing.

Example::

    from knowbot.perception import load_pcd, load_rgbd

    f = load_pcd("../shared/data/clouds/mosd/test0.pcd")
    g = load_rgbd("color/00000.jpg", "depth/00000.png", "camera_primesense.json")
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError

_P = _core.perception


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of the colour camera (depth registered to it), pixels."""
    fx: float = 525.0
    fy: float = 525.0
    cx: float = 319.5
    cy: float = 239.5
    width: int | None = None
    height: int | None = None
    depth_scale: float | None = None  # depth PNG units per metre (1000 = millimetres), when the file says

    @classmethod
    def kinect(cls) -> "Intrinsics":
        """The default Kinect / PrimeSense 640 x 480 intrinsics (fx = fy = 525, cx = 319.5, cy = 239.5)."""
        return cls(525.0, 525.0, 319.5, 239.5, 640, 480)

    def check(self, path: str | None = None) -> "Intrinsics":
        for name in ("fx", "fy", "cx", "cy"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise KnowbotError(f"{name} must be a finite number, not {v!r}", path=path, field=name)
        if self.fx <= 0 or self.fy <= 0:
            raise KnowbotError("focal lengths fx, fy must be positive", path=path, field="fx")
        return self

    def to_dict(self) -> dict[str, Any]:
        return {"fx": self.fx, "fy": self.fy, "cx": self.cx, "cy": self.cy, "width": self.width,
                "height": self.height}


def load_intrinsics(path: str | Path) -> Intrinsics:
    """Reads intrinsics from JSON: Open3D's camera file (``width``, ``height``, ``intrinsic_matrix``: 9 numbers,
    column-major) or ``{"fx", "fy", "cx", "cy"}`` (optionally ``width``, ``height``, ``depth_scale``).

    Raises:
        KnowbotError: missing file, not JSON, missing or invalid numbers (naming the field).
    """
    p = Path(path)
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise KnowbotError("intrinsics file not found", path=str(p)) from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise KnowbotError(f"not a JSON intrinsics file ({e})", path=str(p)) from None
    if not isinstance(doc, dict):
        raise KnowbotError("expected a JSON object with fx, fy, cx, cy or intrinsic_matrix", path=str(p))

    def num(key: str, v: Any) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise KnowbotError(f"expected a finite number, got {v!r}", path=str(p), field=key)
        return float(v)

    if "intrinsic_matrix" in doc:
        m = doc["intrinsic_matrix"]
        if not isinstance(m, list) or len(m) != 9:
            raise KnowbotError("expected 9 numbers (a 3 x 3 matrix, column-major as Open3D writes it)",
                               path=str(p), field="intrinsic_matrix")
        v = [num("intrinsic_matrix", x) for x in m]
        fx, fy, cx, cy = v[0], v[4], v[6], v[7]
    else:
        missing = [k for k in ("fx", "fy", "cx", "cy") if k not in doc]
        if missing:
            raise KnowbotError(f"missing {', '.join(missing)} (or an intrinsic_matrix)", path=str(p), field=missing[0])
        fx, fy, cx, cy = (num(k, doc[k]) for k in ("fx", "fy", "cx", "cy"))
    size = []
    for k in ("width", "height"):
        v = doc.get(k)
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v <= 0):
            raise KnowbotError(f"expected a positive integer, got {v!r}", path=str(p), field=k)
        size.append(v)
    scale = doc.get("depth_scale")
    if scale is not None:
        scale = num("depth_scale", scale)
        if scale <= 0:
            raise KnowbotError("depth_scale must be positive", path=str(p), field="depth_scale")
    return Intrinsics(fx, fy, cx, cy, size[0], size[1], scale).check(str(p))


@dataclass
class RGBDFrame:
    """An organised RGB-D frame.

    Attributes:
        rgb: (H, W, 3) uint8 colours.
        xyz: (H, W, 3) float32 points in the optical frame, metres; NaN where depth is missing.
        intrinsics: the camera's, when known.
        source: where the frame came from (a path, ``"synthetic"``, ``"arrays"``).
        labels: per-pixel ground-truth labels when the source has them (mOSD's ``label`` field, the simulator).
    """
    rgb: np.ndarray
    xyz: np.ndarray
    intrinsics: Intrinsics | None = None
    source: str = "arrays"
    labels: np.ndarray | None = None
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.rgb.ndim != 3 or self.rgb.shape[2] != 3 or self.rgb.dtype != np.uint8:
            raise KnowbotError(f"rgb must be an (H, W, 3) uint8 array, got {self.rgb.shape} {self.rgb.dtype}",
                               path=self.source, field="rgb")
        if self.xyz.shape != self.rgb.shape:
            raise KnowbotError(f"colour {self.rgb.shape[1]}x{self.rgb.shape[0]} and depth "
                               f"{self.xyz.shape[1] if self.xyz.ndim > 1 else '?'}x{self.xyz.shape[0]} differ in size",
                               path=self.source, field="depth")
        self.rgb = np.ascontiguousarray(self.rgb)
        self.xyz = np.ascontiguousarray(self.xyz, dtype=np.float32)

    @property
    def height(self) -> int:
        return int(self.rgb.shape[0])

    @property
    def width(self) -> int:
        return int(self.rgb.shape[1])

    @property
    def depth(self) -> np.ndarray:
        """(H, W) z in metres, NaN where missing."""
        return self.xyz[..., 2]

    @property
    def valid(self) -> np.ndarray:
        """(H, W) bool: pixels with depth."""
        return np.isfinite(self.xyz).all(axis=2) & (self.xyz[..., 2] > 0)


def from_arrays(rgb: np.ndarray, depth: np.ndarray | None = None, *, xyz: np.ndarray | None = None,
                intrinsics: Intrinsics | None = None, source: str = "arrays") -> RGBDFrame:
    """A frame from numpy: a colour image with either a depth image (metres, 0 or NaN = missing) and intrinsics,
    or an organised (H, W, 3) point array.

    Raises:
        KnowbotError: wrong shapes or dtypes, colour and depth of different sizes, depth without intrinsics.
    """
    rgb = np.asarray(rgb)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb[..., None], 3, axis=2)
    if rgb.ndim != 3 or rgb.shape[2] not in (3, 4):
        raise KnowbotError(f"expected an (H, W, 3) colour image, got shape {rgb.shape}", path=source, field="rgb")
    if rgb.dtype != np.uint8:
        raise KnowbotError(f"expected uint8 colours, got {rgb.dtype}", path=source, field="rgb")
    rgb = np.ascontiguousarray(rgb[..., :3])
    if (depth is None) == (xyz is None):
        raise KnowbotError("give either a depth image or an xyz point array", path=source, field="depth")
    if xyz is not None:
        xyz = np.asarray(xyz, dtype=np.float32)
        if xyz.shape != rgb.shape:
            raise KnowbotError(f"colour {rgb.shape[1]}x{rgb.shape[0]} and points {xyz.shape} differ in size",
                               path=source, field="xyz")
        return RGBDFrame(rgb, xyz, intrinsics, source)
    depth = np.asarray(depth)
    if depth.ndim != 2 or not np.issubdtype(depth.dtype, np.number):
        raise KnowbotError(f"expected an (H, W) numeric depth image, got shape {depth.shape} {depth.dtype}",
                           path=source, field="depth")
    if depth.shape != rgb.shape[:2]:
        raise KnowbotError(f"colour {rgb.shape[1]}x{rgb.shape[0]} and depth {depth.shape[1]}x{depth.shape[0]} "
                           "differ in size: register the depth to the colour image first", path=source, field="depth")
    if intrinsics is None:
        raise KnowbotError("a depth image needs the camera's intrinsics (fx, fy, cx, cy)", path=source,
                           field="intrinsics")
    intrinsics.check(source)
    pts = _P.depth_to_xyz(depth.astype(np.float32), intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy)
    return RGBDFrame(rgb, pts, intrinsics, source)


def load_pcd(path: str | Path, intrinsics: Intrinsics | None = None) -> RGBDFrame:
    """Reads a PCD file (ascii, binary or binary_compressed) as a frame. Organised clouds give one pixel per
    point; an unorganised cloud is projected with ``intrinsics`` onto their image size (640 x 480 when not
    given). A ``label`` field becomes ``frame.labels``.

    Raises:
        KnowbotError: missing, truncated or corrupted file, no x y z, an unorganised cloud without intrinsics.
    """
    p = str(path)
    d = _P.read_pcd(p)
    w, h = d["width"], d["height"]
    n = w * h
    if n == 0:
        raise KnowbotError("the cloud has no points", path=p)
    rgb = d["rgb"] if d["rgb"] is not None else np.full((n, 3), 128, np.uint8)
    info = {"fields": d["fields"], "encoding": d["encoding"], "organised": h > 1, "points": n}
    if h > 1:
        xyz = d["xyz"].reshape(h, w, 3).copy()
        bad = ~(np.isfinite(xyz).all(axis=2) & (xyz[..., 2] > 0))
        xyz[bad] = np.nan
        labels = d["label"].reshape(h, w).astype(np.int64) if d["label"] is not None else None
        return RGBDFrame(rgb.reshape(h, w, 3), xyz, intrinsics, p, labels, info)
    if intrinsics is None:
        raise KnowbotError("the cloud is not organised (HEIGHT 1): give the camera's intrinsics to project it "
                           "onto an image (--intrinsics K.json)", path=p, field="HEIGHT")
    intrinsics.check(p)
    W, H = intrinsics.width or 640, intrinsics.height or 480
    rgb_i, xyz_i, lab_i = _P.organise(d["xyz"], rgb, d["label"], intrinsics.fx, intrinsics.fy, intrinsics.cx,
                                      intrinsics.cy, W, H)
    info["projected"] = True
    labels = lab_i.astype(np.int64) if d["label"] is not None else None
    return RGBDFrame(rgb_i, xyz_i, intrinsics, p, labels, info)


def _read_colour(path: Path) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("RGB"), dtype=np.uint8).copy()
    except FileNotFoundError:
        raise KnowbotError("colour image not found", path=str(path)) from None
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise KnowbotError(f"not a readable image ({e})", path=str(path)) from None


def _read_depth(path: Path) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            a = np.asarray(im)
    except FileNotFoundError:
        raise KnowbotError("depth image not found", path=str(path)) from None
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise KnowbotError(f"not a readable image ({e})", path=str(path)) from None
    if a.ndim != 2 or a.dtype not in (np.uint16, np.int32, np.uint8):
        raise KnowbotError(f"expected a single-channel 16-bit depth image, got shape {a.shape} {a.dtype}",
                           path=str(path))
    if a.dtype == np.uint8:
        raise KnowbotError("the depth image is 8-bit: expected 16-bit depth (e.g. millimetres)", path=str(path))
    return a.astype(np.float32)


def load_rgbd(colour: str | Path, depth: str | Path, intrinsics: Intrinsics | str | Path | None,
              depth_scale: float | None = None) -> RGBDFrame:
    """Reads a registered colour image and a 16-bit depth PNG.

    Args:
        colour: JPEG/PNG colour image.
        depth: 16-bit PNG, ``depth_scale`` units per metre (default: the intrinsics file's, else 1000 = mm).
        intrinsics: an :class:`Intrinsics` or its JSON file (see :func:`load_intrinsics`).

    Raises:
        KnowbotError: missing or unreadable files, colour and depth of different sizes, intrinsics missing.
    """
    if intrinsics is None:
        raise KnowbotError("RGB-D images need the camera's intrinsics (--intrinsics K.json)", field="intrinsics")
    K = intrinsics if isinstance(intrinsics, Intrinsics) else load_intrinsics(intrinsics)
    rgb = _read_colour(Path(colour))
    raw = _read_depth(Path(depth))
    if raw.shape != rgb.shape[:2]:
        raise KnowbotError(f"colour {rgb.shape[1]}x{rgb.shape[0]} ({colour}) and depth {raw.shape[1]}x{raw.shape[0]} "
                           "differ in size: register the depth to the colour image first", path=str(depth))
    scale = depth_scale or K.depth_scale or 1000.0
    frame = from_arrays(rgb, raw / scale, intrinsics=K, source=str(colour))
    frame.info.update({"depth": str(depth), "depth_scale": scale})
    return frame
