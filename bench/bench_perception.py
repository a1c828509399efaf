#!/usr/bin/env python3
"""Benchmark: laser-dot detection and seeded segmentation at 640 x 480 on one core (issue #6's targets: dot
detection >= 100 frames/s, segmentation >= 30 frames/s).

Runs the C++ benchmark binary (bench_perception, built with the package) on a rendered scene and the mOSD
clouds, then times the same calls through the Python API; writes one JSON document (parameters, machine,
every figure) to --out and prints a table. ``make bench`` pins it to one core with ``taskset -c 0``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _binary() -> Path | None:
    for cand in (ROOT / "build" / "py" / "bench_perception", ROOT / "build" / "bench_perception"):
        if cand.exists():
            return cand
    return None


def _median_ms(fn, repeat: int) -> dict:
    """Wall and CPU time per call (the core releases the GIL and runs on this thread); fps from the CPU time,
    as the machine may be shared (the wall clock also counts other processes' turns on the core)."""
    ms, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        cpu.append(1000 * (time.thread_time() - c0))
        ms.append(1000 * (time.perf_counter() - t0))
    med, cmed = statistics.median(ms), statistics.median(cpu)
    return {"median_ms": round(med, 3), "min_ms": round(min(ms), 3), "cpu_median_ms": round(cmed, 3),
            "fps": round(1000 / cmed, 1)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--data", help="shared data folder (default ../shared/data)")
    ap.add_argument("--out", default="bench/results/perception.json")
    args = ap.parse_args()

    from knowbot.experiments import data_dir
    from knowbot.perception import BackgroundModel, Tagger, load_pcd
    from knowbot.perception.evaluation import interior_pixel
    from knowbot.perception.synthetic import DepthNoise, LaserPointer, SimCamera, SimObject, SimScene
    from knowbot import _core
    from knowbot.progress import Progress

    try:
        mosd = sorted((data_dir(args.data) / "clouds" / "mosd").glob("test*.pcd"))
    except Exception as e:  # no data: the rendered scene only
        print(f"note: {e}; timing the rendered scene only", file=sys.stderr)
        mosd = []
    prog = Progress("bench perception", total=2 + len(mosd), delay=0.0)
    doc: dict = {"benchmark": "perception", "repeat": args.repeat,
                 "machine": {"python": platform.python_version(), "platform": platform.platform(),
                             "cpus_allowed": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
                             "cpu_count": os.cpu_count()},
                 "targets": {"dot_detection_fps": 100, "segmentation_fps": 30}}
    exe = _binary()
    if exe is None:
        print("note: bench_perception binary not found (build with `make build`)", file=sys.stderr)
        doc["cpp"] = None
    else:
        out = subprocess.run([str(exe), "--repeat", str(args.repeat), *map(str, mosd)], capture_output=True, text=True,
                             check=False)
        if out.returncode != 0:
            print(out.stderr, file=sys.stderr)
            return 1
        doc["cpp"] = json.loads(out.stdout)
    prog.step("C++ core")

    # The same through the Python API (array copies included).
    cam = SimCamera(tilt=0.2)
    scene = SimScene([SimObject.box("wall", 3.0, 0, 3.14159, 4.0, 0.1, 2.5, colour=(205, 205, 195)),
                      SimObject.box("cabinet", 2.7, 0.1, 3.14159, 1.0, 0.5, 1.2, colour="brown")])
    bg = BackgroundModel.gather(scene.still_frames(cam, n=8))
    shot = scene.render(cam, (0, 0, 0), LaserPointer((0.3, -0.8, 1.3), (2.45, 0.3, 0.6)), DepthNoise(seed=7))
    tagger = Tagger(extrinsics=cam.extrinsics)
    py = [{"name": "rendered cabinet",
           "dot_detection": _median_ms(lambda: tagger.detect_dot(shot.frame, bg), args.repeat),
           "segmentation": _median_ms(lambda: _core.perception.segment(shot.frame.rgb, shot.frame.xyz, *shot.dot),
                                      args.repeat),
           "tag": _median_ms(lambda: tagger.tag(shot.frame, shot.dot), args.repeat)}]
    prog.step("Python API, rendered")
    for p in mosd:
        f = load_pcd(p) if "43" not in p.stem else None
        if f is None:
            from knowbot.perception import Intrinsics
            f = load_pcd(p, intrinsics=Intrinsics.kinect())
        dot = interior_pixel((f.labels >= 10) & f.valid)
        py.append({"name": p.name,
                   "segmentation": _median_ms(lambda: _core.perception.segment(f.rgb, f.xyz, *dot), args.repeat),
                   "tag": _median_ms(lambda: Tagger().tag(f, dot), args.repeat)})
        prog.step(p.name)
    doc["python"] = py

    frames = (doc["cpp"] or {}).get("frames", [])
    dot_fps = [fr["dot_detection"]["fps"] for fr in frames if "dot_detection" in fr]
    seg_fps = [fr["segmentation"]["fps"] for fr in frames]
    doc["summary"] = {
        "cpp_dot_detection_fps_min": min(dot_fps) if dot_fps else None,
        "cpp_segmentation_fps_min": min(seg_fps) if seg_fps else None,
        "python_dot_detection_fps": py[0]["dot_detection"]["fps"],
        "python_segmentation_fps_min": min(r["segmentation"]["fps"] for r in py),
    }
    s = doc["summary"]
    s["dot_detection_target_met"] = bool(s["cpp_dot_detection_fps_min"] and s["cpp_dot_detection_fps_min"] >= 100
                                         and s["python_dot_detection_fps"] >= 100)
    s["segmentation_target_met"] = bool(s["cpp_segmentation_fps_min"] and s["cpp_segmentation_fps_min"] >= 30
                                        and s["python_segmentation_fps_min"] >= 30)
    out_path = Path(args.out)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"{'frame':40s} {'dot det. fps':>14s} {'segment fps':>12s}   (C++ core | Python API)")
    for fr in frames:
        pyr = next((r for r in py if r["name"] == Path(fr["name"]).name or r["name"] == fr["name"]), {})
        d = fr.get("dot_detection", {}).get("fps")
        dp = pyr.get("dot_detection", {}).get("fps")
        print(f"{Path(fr['name']).name:40s} {(f'{d:.0f} | {dp:.0f}' if d and dp else '-'):>14s} "
              f"{fr['segmentation']['fps']:>5.0f} | {pyr.get('segmentation', {}).get('fps', float('nan')):<5.0f}")
    print(f"targets: dot detection >= 100 fps: {'met' if s['dot_detection_target_met'] else 'MISSED'}; "
          f"segmentation >= 30 fps: {'met' if s['segmentation_target_met'] else 'MISSED'}  -> {out_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
