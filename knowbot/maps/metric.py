"""Metric maps: ROS map_server YAML + PGM/PNG/PPM, or a bare image with a resolution."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from knowbot import _core
from knowbot.errors import KnowbotError

DEFAULT_RESOLUTION = 0.05
STATE_NAMES = ("free", "occupied", "unknown")
_YAML_KEYS = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}


@dataclass
class MetricMap:
    """An occupancy map image and its placement in the map frame (ROS map_server semantics).

    Attributes:
        image: the grey image (H, W) uint8, row 0 at the top.
        resolution: metres per pixel.
        origin: (x, y, yaw) of the image's lower-left corner in the map frame.
        negate, occupied_thresh, free_thresh, mode: as in map_server's YAML.
        source: the file it came from.
    """

    image: np.ndarray
    resolution: float = DEFAULT_RESOLUTION
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    mode: str = "trinary"
    source: str = ""
    image_path: str = ""
    _states: np.ndarray | None = field(default=None, repr=False, compare=False)
    _report: dict | None = field(default=None, repr=False, compare=False)
    classification: str = "auto"

    @property
    def height(self) -> int:
        return int(self.image.shape[0])

    @property
    def width(self) -> int:
        return int(self.image.shape[1])

    @classmethod
    def load(cls, path: str | Path, resolution: float | None = None, classification: str = "auto") -> MetricMap:
        """Loads a map: a map_server YAML, or an image (PGM, PNG, PPM, ...) with ``resolution``.

        Args:
            path: the YAML or image file.
            resolution: metres per pixel for a bare image (default 0.05); with a YAML it must agree.
            classification: ``"auto"`` (robust, from the histogram) or ``"ros"`` (the YAML's thresholds).

        Raises:
            KnowbotError: missing or unreadable files, YAML with missing keys or wrong types, a file
                that is not an image.
        """
        path = Path(path)
        if classification not in ("auto", "ros"):
            raise KnowbotError(f"classification must be 'auto' or 'ros', got {classification!r}")
        if not path.exists():
            raise KnowbotError("no such map file", path=str(path))
        if path.suffix.lower() in (".yaml", ".yml"):
            m = cls._from_yaml(path)
            if resolution is not None and not math.isclose(resolution, m.resolution):
                raise KnowbotError(f"--resolution {resolution} disagrees with the YAML's {m.resolution}",
                                   path=str(path), field="resolution")
        else:
            res = DEFAULT_RESOLUTION if resolution is None else resolution
            if not (isinstance(res, (int, float)) and res > 0 and math.isfinite(res)):
                raise KnowbotError(f"resolution must be a positive number, got {res!r}", path=str(path))
            m = cls(image=_read_image(path), resolution=float(res), source=str(path), image_path=str(path))
        m.classification = classification
        return m

    @classmethod
    def _from_yaml(cls, path: Path) -> MetricMap:
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError:
            raise KnowbotError("not a YAML text file (not UTF-8)", path=str(path)) from None
        except OSError as e:
            raise KnowbotError(f"cannot read ({e.strerror})", path=str(path)) from None
        except yaml.YAMLError as e:
            raise KnowbotError(f"not valid YAML: {e}", path=str(path)) from None
        if not isinstance(data, dict):
            raise KnowbotError("a map_server YAML must be a mapping (image, resolution, origin, ...)", path=str(path))
        for key in ("image", "resolution", "origin"):
            if key not in data:
                raise KnowbotError("missing key", path=str(path), field=key)
        unknown = sorted(set(map(str, data)) - _YAML_KEYS)
        if unknown:
            raise KnowbotError(f"unknown key (known: {', '.join(sorted(_YAML_KEYS))})", path=str(path), field=unknown[0])

        def num(key: str, default: float | None = None) -> float:
            v = data.get(key, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise KnowbotError(f"must be a number, got {v!r}", path=str(path), field=key)
            return float(v)

        if not isinstance(data["image"], str):
            raise KnowbotError(f"must be a file name, got {data['image']!r}", path=str(path), field="image")
        res = num("resolution")
        if res <= 0:
            raise KnowbotError("must be > 0", path=str(path), field="resolution")
        origin = data["origin"]
        if (not isinstance(origin, list) or len(origin) not in (2, 3)
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
                       for v in origin)):
            raise KnowbotError(f"must be [x, y, yaw], got {origin!r}", path=str(path), field="origin")
        negate = data.get("negate", 0)
        if negate not in (0, 1, True, False):
            raise KnowbotError(f"must be 0 or 1, got {negate!r}", path=str(path), field="negate")
        occ, free = num("occupied_thresh", 0.65), num("free_thresh", 0.196)
        if not 0 <= free <= occ <= 1:
            raise KnowbotError(f"need 0 <= free_thresh ({free}) <= occupied_thresh ({occ}) <= 1",
                               path=str(path), field="free_thresh")
        mode = data.get("mode", "trinary")
        if mode not in ("trinary", "scale", "raw"):
            raise KnowbotError(f"must be trinary, scale or raw, got {mode!r}", path=str(path), field="mode")
        image_path = Path(data["image"])
        if not image_path.is_absolute():
            image_path = path.parent / image_path
        if not image_path.exists():
            raise KnowbotError(f"the image {image_path} does not exist", path=str(path), field="image")
        o = [float(v) for v in origin] + [0.0] * (3 - len(origin))
        return cls(image=_read_image(image_path), resolution=res, origin=(o[0], o[1], o[2]), negate=bool(negate),
                   occupied_thresh=occ, free_thresh=free, mode=mode, source=str(path), image_path=str(image_path))

    # ---- classification --------------------------------------------------------------------------
    def classify_params(self) -> dict[str, Any]:
        """The core's classification parameters for this map."""
        return {"classify.mode": "auto" if self.classification == "auto" else self.mode,
                "classify.negate": self.negate, "classify.occupied_thresh": self.occupied_thresh,
                "classify.free_thresh": self.free_thresh}

    def _classify(self) -> None:
        if self._states is None:
            try:
                self._states, self._report = _core.gridmap.classify(self.image, self.classify_params())
            except (ValueError, RuntimeError) as e:
                raise KnowbotError(str(e), path=self.source) from None

    @property
    def states(self) -> np.ndarray:
        """Per pixel 0 free, 1 occupied, 2 unknown (H, W) uint8."""
        self._classify()
        assert self._states is not None
        return self._states

    @property
    def classification_report(self) -> dict:
        """What the classification decided: mode, the free / unknown greys and the pixel counts."""
        self._classify()
        assert self._report is not None
        return dict(self._report)

    # ---- frames ----------------------------------------------------------------------------------
    def frame(self) -> dict[str, float]:
        return {"resolution": self.resolution, "origin_x": self.origin[0], "origin_y": self.origin[1],
                "origin_theta": self.origin[2]}

    def to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """Map-frame metres to pixel coordinates (col, row), 0.5 = a pixel's centre."""
        dx, dy = x - self.origin[0], y - self.origin[1]
        c, s = math.cos(self.origin[2]), math.sin(self.origin[2])
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        return lx / self.resolution, self.height - ly / self.resolution

    def to_world(self, col: float, row: float) -> tuple[float, float]:
        """Pixel coordinates (col, row) to map-frame metres."""
        lx, ly = col * self.resolution, (self.height - row) * self.resolution
        c, s = math.cos(self.origin[2]), math.sin(self.origin[2])
        return self.origin[0] + c * lx - s * ly, self.origin[1] + s * lx + c * ly

    def state_at(self, x: float, y: float) -> str | None:
        """'free', 'occupied' or 'unknown' at a map-frame point, None outside the image."""
        col, row = self.to_pixel(x, y)
        c, r = math.floor(col), math.floor(row)
        if not (0 <= c < self.width and 0 <= r < self.height):
            return None
        return STATE_NAMES[int(self.states[r, c])]

    def extent_text(self) -> str:
        xs, ys = zip(*(self.to_world(c, r) for c, r in ((0, 0), (self.width, 0), (0, self.height), (self.width, self.height))))
        return f"x {min(xs):.2f}..{max(xs):.2f} m, y {min(ys):.2f}..{max(ys):.2f} m"


def _read_image(path: Path) -> np.ndarray:
    try:
        img, _info = _core.gridmap.read_gray_image(str(path))
    except (ValueError, RuntimeError) as e:
        msg = str(e)
        prefix = f"{path}: "
        raise KnowbotError(msg[len(prefix):] if msg.startswith(prefix) else msg, path=str(path)) from None
    return img
