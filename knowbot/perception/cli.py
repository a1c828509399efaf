"""``knowbot tag``: the instance signature of the object under the laser dot in one RGB-D frame."""
from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    p = sub.add_parser(
        "tag", help="tag the object under a laser dot in an RGB-D frame (size, colour, pose in the map)",
        description="Find the laser dot (or take its pixel), segment the pointed object, measure it and place it in "
                    "the map frame; prints the instance signature. Exit status 0 when an object was tagged, 1 for "
                    "a clear outcome without one (no dot, several dots, no depth at the dot, the dot on a floor or "
                    "wall), 2 for bad input. Negative numbers need '=': --robot-pose=-1.5,2,0.",
        epilog="The cloud's points (or the depth image back-projected) are in the camera's optical frame; "
               "--camera gives its mount on the robot (default 1.0 m high, level).")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--cloud", metavar="X.pcd", help="an organised PCD cloud (ascii, binary, binary_compressed); "
                                                       "an unorganised one needs --intrinsics")
    src.add_argument("--rgb", metavar="C.png", help="colour image registered with --depth")
    p.add_argument("--depth", metavar="D.png", help="16-bit depth PNG (millimetres unless the intrinsics give "
                                                     "depth_scale)")
    p.add_argument("--intrinsics", metavar="K.json", help="camera intrinsics: {fx, fy, cx, cy} or Open3D's file")
    dot = p.add_mutually_exclusive_group(required=True)
    dot.add_argument("--dot", metavar="ROW,COL", help="the dot's pixel, 0-based row and column")
    dot.add_argument("--detect", action="store_true", help="detect the dot (red or green) in the frame")
    p.add_argument("--robot-pose", metavar="X,Y,THETA", default="0,0,0",
                   help="the robot's pose in the map frame, metres and radians (default 0,0,0)")
    p.add_argument("--camera", metavar="HEIGHT,TILT", default="1.0,0.0",
                   help="the camera's height above the floor (m) and downward tilt (rad) (default 1.0,0.0)")
    p.add_argument("--mask-out", metavar="M.png", help="write the object mask (255 = object) at the input's size")
    p.add_argument("--label", help="the name the user gave the object")
    p.add_argument("--concept", help="its class, e.g. Cabinet")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_tag)


def _numbers(text: str, n: int, option: str) -> list[float]:
    parts = [t.strip() for t in text.split(",")]
    try:
        vals = [float(t) for t in parts]
    except ValueError:
        vals = []
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise KnowbotError(f"expected {n} comma-separated numbers, got {text!r}", field=option)
    return vals


def _tag(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.perception import Tagger, camera_extrinsics, load_intrinsics, load_pcd, load_rgbd

    if args.cloud and args.depth:
        raise KnowbotError("--depth goes with --rgb, not with --cloud", field="--depth")
    K = load_intrinsics(args.intrinsics) if args.intrinsics else None
    if args.cloud:
        frame = load_pcd(args.cloud, intrinsics=K)
        kind = "pcd"
    else:
        if not args.depth:
            raise KnowbotError("--rgb needs --depth D.png (16-bit depth registered to the colour image)", field="--depth")
        if K is None:
            raise KnowbotError("--rgb/--depth need --intrinsics K.json (fx, fy, cx, cy)", field="--intrinsics")
        frame = load_rgbd(args.rgb, args.depth, K)
        kind = "rgbd"
    pose = _numbers(args.robot_pose, 3, "--robot-pose")
    height, tilt = _numbers(args.camera, 2, "--camera")
    dot = None
    if args.dot:
        dot = _numbers(args.dot, 2, "--dot")
        if not (0 <= dot[0] <= frame.height - 1 and 0 <= dot[1] <= frame.width - 1):
            raise KnowbotError(f"the dot ({dot[0]:g}, {dot[1]:g}) is outside the {frame.height} x {frame.width} image "
                               "(row, col are 0-based)", field="--dot")
    tagger = Tagger(extrinsics=camera_extrinsics(height, tilt))
    r = tagger.tag(frame, dot, robot_pose=pose, label=args.label, concept=args.concept)
    doc = r.to_dict()
    doc["input"] = {"kind": kind, "source": frame.source, "width": frame.width, "height": frame.height,
                    "valid_depth": int(frame.valid.sum())}
    if kind == "pcd":
        doc["input"].update({"encoding": frame.info.get("encoding"), "fields": frame.info.get("fields"),
                             "organised": frame.info.get("organised")})
    if args.detect:
        doc["background"] = "none: a single frame, every pixel searched for the dot"
    doc["robot_pose"] = pose
    doc["camera"] = {"height": height, "tilt": tilt}
    doc["mask_out"] = None
    if args.mask_out:
        if r.signature is None:
            doc["mask_out"] = None
        else:
            from PIL import Image

            out = Path(args.mask_out)
            try:
                out.parent.mkdir(parents=True, exist_ok=True)
                Image.fromarray(np.where(r.signature.mask, 255, 0).astype(np.uint8)).save(out, format="PNG")
            except OSError as e:
                raise KnowbotError(f"cannot write the mask ({e.strerror or e})", path=str(out)) from None
            doc["mask_out"] = str(out)
    emit(doc, args.json, _text(doc))
    return 0 if r.tagged else 1


def _text(doc: dict[str, Any]) -> str:
    lines = [f"outcome    {doc['outcome']}: {doc['message']}"]
    d = doc.get("dot")
    if d:
        lines.append(f"dot        row {d[0]}, col {d[1]}" + (" (detected)" if doc.get("dot_detection") else ""))
    det = doc.get("dot_detection")
    if det and det["outcome"] == "several":
        lines.append("candidates " + "; ".join(f"({c['row']:.1f}, {c['col']:.1f}) {c['colour']} score {c['score']:.2f}"
                                              for c in det["candidates"]))
    s = doc.get("signature")
    if s:
        lines += [f"object     {s['label'] or '(unnamed)'}" + (f" ({s['concept']})" if s["concept"] else ""),
                  f"pose       x {s['x']:.3f} m, y {s['y']:.3f} m, theta {s['theta']:.3f} rad (map frame)",
                  f"size       W {s['width']:.3f} x H {s['height']:.3f} x D {s['depth']:.3f} m ({s['shape']}"
                  + ("" if s["depth_observed"] else ", depth assumed") + ")",
                  f"colour     {s['colour']} ({100 * s['colour_share']:.0f}% of the pixels)",
                  f"points     {s['points']}"]
    if doc.get("mask_out"):
        lines.append(f"mask       {doc['mask_out']}")
    return "\n".join(lines)
