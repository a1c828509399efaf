"""The background model gathered while the robot is still (thesis §3.3.1): a multimodal per-pixel model of
the scene, then the foreground of the frame in which the user points."""
from __future__ import annotations

from typing import Any, Iterable, Sequence

import numpy as np

from knowbot import _core
from knowbot.errors import KnowbotError


class BackgroundModel:
    """Per-pixel colour modes from frames taken while the robot stands still.

    Args:
        width, height: frame size.
        params: by name (``max_modes``, ``mode_tolerance``, ``min_mode_fraction``, ``match_tolerance``,
            ``min_frames``, ``max_translation``, ``max_rotation``, ``stable_fraction``, ``max_unstable``,
            ``max_image_shift``, ``neighbourhood``); unknown names are a KnowbotError.

    Example::

        bg = BackgroundModel(640, 480)
        for rgb, pose in frames_while_still:
            bg.add(rgb, pose)          # pose: the odometry (x, y, theta)
        if bg.status != "ready":
            print(bg.explain())        # e.g. the robot moved: gather again
        mask = bg.foreground(current_rgb)
    """

    def __init__(self, width: int, height: int, params: dict[str, Any] | None = None) -> None:
        self.width, self.height = int(width), int(height)
        self.params = dict(params or {})
        self._m = _core.perception.BackgroundModel(self.width, self.height, self.params)

    @classmethod
    def gather(cls, frames: Iterable[np.ndarray], odometry: Iterable[Sequence[float]] | None = None,
               params: dict[str, Any] | None = None) -> "BackgroundModel":
        """A model from frames (H, W, 3) and the odometry pose of each (all (0, 0, 0) when not given)."""
        frames = list(frames)
        if not frames:
            raise KnowbotError("no frames to build a background from", field="background")
        poses = list(odometry) if odometry is not None else [(0.0, 0.0, 0.0)] * len(frames)
        if len(poses) != len(frames):
            raise KnowbotError(f"{len(frames)} frames but {len(poses)} odometry poses", field="background")
        h, w = frames[0].shape[:2]
        m = cls(w, h, params)
        for f, p in zip(frames, poses):
            m.add(f, p)
        return m

    def add(self, rgb: np.ndarray, odometry: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        """Adds a frame seen at an odometry pose (x, y, theta)."""
        rgb = np.asarray(rgb)
        if rgb.shape != (self.height, self.width, 3) or rgb.dtype != np.uint8:
            raise KnowbotError(f"background frames must be ({self.height}, {self.width}, 3) uint8, got "
                               f"{rgb.shape} {rgb.dtype}", field="background")
        pose = [float(v) for v in odometry]
        if len(pose) != 3:
            raise KnowbotError("odometry is (x, y, theta)", field="odometry")
        self._m.add(rgb, pose)

    @property
    def status(self) -> str:
        """``ready``, ``too_few_frames``, ``robot_moved`` or ``scene_changed``."""
        return self._m.status()

    def explain(self) -> str:
        """A sentence on the status (what to do when it is not ready)."""
        return self._m.explain()

    @property
    def frames(self) -> int:
        return self._m.frames

    @property
    def ready(self) -> bool:
        return self.status == "ready"

    def foreground(self, rgb: np.ndarray) -> np.ndarray:
        """(H, W) uint8 mask, 255 = foreground. Raises KnowbotError when the model is not ready."""
        return self._m.foreground(np.ascontiguousarray(rgb, dtype=np.uint8))

    def foreground_reference(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(mask, reference): the foreground and, per pixel, the background colour nearest to the frame's among
        the modes of its neighbourhood (the frame minus it is the light a laser dot added)."""
        return self._m.foreground(np.ascontiguousarray(rgb, dtype=np.uint8), True)

    def background_image(self) -> np.ndarray:
        """(H, W, 3) the strongest background colour of every pixel."""
        return self._m.background_image()

    def summary(self) -> dict[str, Any]:
        return {"status": self.status, "frames": self.frames, "message": self.explain(),
                "unstable_fraction": round(self._m.unstable_fraction, 4),
                "odometry_drift_m": round(self._m.max_translation, 4),
                "odometry_turn_rad": round(self._m.max_rotation, 4),
                "image_shift_px": round(self._m.max_image_shift, 2)}
