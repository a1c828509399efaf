"""The perception experiments: Table 3.3 (segmentation DR / FAR), laser-dot detection, Table 3.4 (width
error) and the pose error of Table 3.7, each with the thesis's figures alongside (thesis §3.3.1, §3.6)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from knowbot.errors import KnowbotError
from knowbot.experiments import ExperimentResult, register
from knowbot.perception import (Intrinsics, RGBDFrame, Tagger, camera_extrinsics, extrinsics_from_support, load_pcd,
                                load_rgbd)
from knowbot.perception.evaluation import (angle_error, distance_bins, interior_pixel, jittered, random_dot_style,
                                           segmentation_score)
from knowbot.perception.synthetic import (DepthNoise, LaserPointer, SimCamera, SimObject, SimScene, SyntheticFrame,
                                          draw_laser_dot)
from knowbot.progress import Progress

# Thesis Table 3.3: object -> (DR, FAR); Table 3.4: object -> (ground-truth W, detected W, e_W), metres.
TABLE_3_3 = {
    "Cabinet1": (0.865, 0.055), "Cabinet2": (0.946, 0.010), "Cabinet3": (0.622, 0.000), "Cabinet4": (0.841, 0.037),
    "Cabinet5": (0.911, 0.022), "FireExt.1": (0.621, 0.151), "FireExt.2": (0.677, 0.151), "FireExt.3": (0.795, 0.280),
    "RecycleBin1": (0.892, 0.195), "RecycleBin2": (0.839, 0.119), "RecycleBin3": (0.900, 0.502),
    "RecycleBin4": (0.628, 0.022)}
TABLE_3_4 = {
    "Cabinet1": (1.00, 0.9656, 0.034), "Cabinet2": (1.00, 0.7603, 0.239), "Cabinet3": (1.00, 0.7916, 0.208),
    "Cabinet4": (1.00, 1.3820, 0.382), "Cabinet5": (1.00, 0.8050, 0.195), "FireExt.1": (0.15, 0.1129, 0.247),
    "FireExt.2": (0.15, 0.1172, 0.218), "FireExt.3": (0.15, 0.1571, 0.047), "RecycleBin1": (0.38, 0.4430, 0.165),
    "RecycleBin2": (0.38, 0.2925, 0.230), "RecycleBin3": (0.38, 0.7930, 1.086), "RecycleBin4": (0.38, 0.3485, 0.082)}
# Thesis Table 3.7: distance threshold -> share of the tagged objects within it (average, experts, non-experts).
TABLE_3_7 = {0.1: (0.18, 0.20, 0.16), 0.2: (0.42, 0.37, 0.47), 0.3: (0.48, 0.46, 0.50), 0.4: (0.76, 0.72, 0.80),
             0.5: (0.88, 0.94, 0.82)}
TARGETS = {"segmentation DR": 0.90, "segmentation FAR": 0.10, "dot detection rate": 0.99, "dot false alarms": 0.01,
           "dot error px": 2.0, "positions within 0.2 m": 0.95}


def _mosd(data: Path) -> list[Path]:
    d = data / "clouds" / "mosd"
    files = sorted(d.glob("test*.pcd"), key=lambda p: int(p.stem[4:]) if p.stem[4:].isdigit() else 0)
    if not files:
        raise KnowbotError(f"{d} has no test*.pcd: the mOSD clouds are needed for this experiment")
    return files


def _load_mosd(path: Path) -> RGBDFrame:
    """An mOSD cloud as a frame (test43 is stored unorganised: projected with the Kinect intrinsics, exact)."""
    f = load_pcd(path, intrinsics=Intrinsics.kinect())
    if f.labels is None:
        raise KnowbotError("the cloud has no label field", path=str(path))
    return f


def _mosd_parts(frame: RGBDFrame) -> list[int]:
    """Labels of object parts: 0 = NaN, 1-9 = the table, 10k + j = part j of object k - 1 (PROVENANCE.md)."""
    return [int(v) for v in np.unique(frame.labels) if v >= 10]


# ---- rendered objects of the thesis's classes ------------------------------------------------------------------
@dataclass
class RenderedObject:
    name: str
    kind: str              # Cabinet, FireExt., RecycleBin
    scene: SimScene
    index: int             # the tagged object in the scene
    shot: SyntheticFrame
    camera: SimCamera


def _thesis_object(name: str, rng: np.random.Generator, camera: SimCamera) -> RenderedObject:
    """One of the thesis's objects in a rendered corridor: cabinets (1 m wide) and recycle bins (0.38 m) on the
    floor against a wall, fire extinguishers (0.15 m) hung on it; RecycleBin3 stands beside a cabinet as in the
    thesis's worst case. The robot stands 1.6-2.6 m in front, up to 35 degrees to the side; the dot is near
    the middle of the front."""
    kind = name.rstrip("0123456789")
    wall = SimObject.box("wall", 0.0, 0.05, -math.pi / 2, 6.0, 0.1, 2.5, colour=(205, 205, 195))
    objs = [wall]
    colours = ["brown", "grey", "white", "blue", "orange"]
    if kind == "Cabinet":
        target = SimObject.box(name, rng.uniform(-0.5, 0.5), -0.25, -math.pi / 2, 1.0, 0.5, 1.2,
                               colour=colours[int(rng.integers(len(colours)))])
    elif kind == "FireExt.":
        target = SimObject.cylinder(name, rng.uniform(-0.5, 0.5), -0.095, 0.15, 0.5, z=0.7, colour="red",
                                    theta=-math.pi / 2)
    else:
        target = SimObject.cylinder(name, rng.uniform(-0.5, 0.5), -0.21, 0.38, 0.6,
                                    colour=["green", "blue", "grey"][int(rng.integers(3))], theta=-math.pi / 2)
    objs.append(target)
    if name == "RecycleBin3":
        objs.append(SimObject.box("cabinet", target.x + 0.2 + 0.5, -0.25, -math.pi / 2, 1.0, 0.5, 1.2, colour="grey"))
    scene = SimScene(objs)
    for _ in range(50):
        dist, ang = rng.uniform(1.6, 2.6), rng.uniform(-math.radians(35), math.radians(35))
        front = target.front_point(0.0, 0.5)
        bearing = -math.pi / 2 + ang
        rx, ry = front[0] + dist * math.cos(bearing), front[1] + dist * math.sin(bearing)
        heading = math.atan2(front[1] - ry, front[0] - rx) + rng.uniform(-0.1, 0.1)
        spot = target.front_point(rng.uniform(-0.4, 0.4), rng.uniform(0.3, 0.7))
        hand = (rx + 0.4 * math.cos(heading - math.pi / 2), ry + 0.4 * math.sin(heading - math.pi / 2), 1.3)
        shot = scene.render(camera, (rx, ry, heading), LaserPointer(hand, spot), DepthNoise(seed=int(rng.integers(1 << 30))))
        if shot.dot is not None and shot.dot_object == 1:
            return RenderedObject(name, kind, scene, 1, shot, camera)
    raise KnowbotError(f"no view of {name} with the dot visible was found")


def _rendered_thesis_objects(seed: int) -> list[RenderedObject]:
    rng = np.random.default_rng(seed)
    camera = SimCamera(tilt=0.2)
    return [_thesis_object(name, rng, camera) for name in TABLE_3_3]


def _width_of(frame: RGBDFrame, mask: np.ndarray, extrinsics: np.ndarray, theta: float, trim: float = 0.01) -> float:
    """W of masked points as the pipeline measures it: robot frame, rotated by pi/2 - theta about z, trimmed."""
    P = frame.xyz[mask & frame.valid].astype(float)
    if len(P) == 0:
        return 0.0
    Q = P @ extrinsics[:3, :3].T + extrinsics[:3, 3]
    a = math.pi / 2 - theta
    x = math.cos(a) * Q[:, 0] - math.sin(a) * Q[:, 1]
    return float(np.quantile(x, 1 - trim) - np.quantile(x, trim))


# ---- Table 3.3 ---------------------------------------------------------------------------------------------
def table_3_3_rows(data: Path, seed: int = 33) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """(mOSD rows, rendered rows): DR / FAR of the seeded segmentation per object."""
    files = _mosd(data)
    tagger = Tagger()
    mosd_rows = []
    prog = Progress("table-3.3", total=len(files) + len(TABLE_3_3), delay=0.5)
    for path in files:
        frame = _load_mosd(path)
        valid = frame.valid
        for label in _mosd_parts(frame):
            truth = frame.labels == label
            row, col = interior_pixel(truth & valid)
            r = tagger.tag(frame, (row, col))
            mask = r.mask if r.mask is not None else np.zeros_like(truth)
            s = segmentation_score(mask, truth, valid)
            whole = (frame.labels // 10) == label // 10  # all parts of the same object
            s_obj = segmentation_score(mask, whole, valid)
            mosd_rows.append({"object": f"{path.stem}/{label}", "pixels": int((truth & valid).sum()), "DR": s.dr,
                              "FAR": s.far, "FAR_whole_object": s_obj.far, "outcome": r.outcome})
        prog.step(path.stem)
    sim_rows = []
    for obj in _rendered_thesis_objects(seed):
        r = Tagger(extrinsics=obj.camera.extrinsics).tag(obj.shot.frame, obj.shot.dot)
        truth = obj.shot.labels == obj.index
        mask = r.mask if r.mask is not None else np.zeros_like(truth)
        s = segmentation_score(mask, truth, obj.shot.frame.valid)
        t = TABLE_3_3[obj.name]
        sim_rows.append({"object": f"{obj.name} (rendered)", "pixels": int((truth & obj.shot.frame.valid).sum()),
                         "DR": s.dr, "DR_thesis": t[0], "FAR": s.far, "FAR_thesis": t[1], "outcome": r.outcome})
        prog.step(obj.name)
    return mosd_rows, sim_rows


@register("table-3.3", "Table 3.3: seeded segmentation, detection rate and false alarm rate per object")
def table_3_3(data: Path, out: Path | None) -> ExperimentResult:
    mosd_rows, sim_rows = table_3_3_rows(data)
    rows = mosd_rows + sim_rows
    dr = float(np.mean([r["DR"] for r in mosd_rows]))
    far = float(np.mean([r["FAR"] for r in mosd_rows]))
    summary = {
        "mOSD objects": len(mosd_rows), "mOSD mean DR": dr, "mOSD mean FAR": far,
        "mOSD mean FAR, parts of one object merged": float(np.mean([r["FAR_whole_object"] for r in mosd_rows])),
        "rendered mean DR": float(np.mean([r["DR"] for r in sim_rows])),
        "rendered mean FAR": float(np.mean([r["FAR"] for r in sim_rows])),
        "thesis mean DR": float(np.mean([v[0] for v in TABLE_3_3.values()])),
        "thesis mean FAR": float(np.mean([v[1] for v in TABLE_3_3.values()])),
        "target": f"mean DR >= {TARGETS['segmentation DR']}, mean FAR <= {TARGETS['segmentation FAR']}",
        "target met (mOSD)": "yes" if dr >= TARGETS["segmentation DR"] and far <= TARGETS["segmentation FAR"] else "no",
    }
    if out:
        _plot_bars(out / "table-3.3.png", [r["object"] for r in rows], [r["DR"] for r in rows],
                   [r["FAR"] for r in rows], "DR", "FAR", "seeded segmentation per object")
    return ExperimentResult(
        "table-3.3", REGISTRY_TITLE["table-3.3"],
        ["object", "pixels", "DR", "DR_thesis", "FAR", "FAR_thesis", "FAR_whole_object", "outcome"], rows, summary,
        reference="thesis Table 3.3 (12 objects of the DIAG department, manual silhouettes); the mOSD rows have no "
                  "thesis counterpart: the thesis's figures pair with the rendered objects of the same names",
        notes=["mOSD: the dot on the pixel of each labelled part farthest from its border (where a user points); "
               "truth = that part (shared/data/PROVENANCE.md); DR and FAR over pixels with depth",
               "FAR_whole_object counts pixels of the same object's other parts (a bowl's inside and outside) as "
               "right, not false alarms",
               "rendered: the thesis's objects (cabinets 1 m, fire extinguishers 0.15 m, recycle bins 0.38 m) in a "
               "corridor with Kinect-like noise, seed 33; rows pair by name, not by instance"])


# ---- dot detection -----------------------------------------------------------------------------------------
def _dot_frames(data: Path) -> list[tuple[str, RGBDFrame, np.ndarray]]:
    """Real frames of shared/data/clouds with the pixels a dot may land on (objects of mOSD; elsewhere any
    surface in the detector's working volume)."""
    frames: list[tuple[str, RGBDFrame, np.ndarray]] = []
    for p in _mosd(data):
        f = _load_mosd(p)
        frames.append((f"mosd/{p.stem}", f, (f.labels >= 10) & f.valid))
    tut = data / "clouds" / "pcl-tutorials"
    # table_scene_mug_stereo_textured is left out: its colours are a projected stereo texture painted pure red
    # where depth is missing, not a camera image; milk_cartoon_all_small_clorox has no point in front of the camera.
    for name in ("region_growing_rgb_tutorial",):
        if (tut / f"{name}.pcd").exists():
            f = load_pcd(tut / f"{name}.pcd")
            frames.append((f"pcl-tutorials/{name}", f, f.valid))
    rgbd = data / "clouds" / "rgbd"
    if (rgbd / "camera_primesense.json").exists():
        for k in range(5):
            c, d = rgbd / "color" / f"{k:05d}.jpg", rgbd / "depth" / f"{k:05d}.png"
            if c.exists() and d.exists():
                f = load_rgbd(c, d, rgbd / "camera_primesense.json")
                frames.append((f"rgbd/{k:05d}", f, f.valid))
        tum = rgbd / "other_formats"
        if (tum / "TUM_color.png").exists():
            f = load_rgbd(tum / "TUM_color.png", tum / "TUM_depth.png", Intrinsics.kinect(), depth_scale=5000.0)
            frames.append(("rgbd/TUM", f, f.valid))
    return frames


def dot_detection_rows(data: Path, trials: int = 40, clean: int = 20, seed: int = 7) -> list[dict[str, Any]]:
    """Per frame: dots composited at random spots, detected on the foreground of a background model built from
    noisy, slightly shifted copies; dot-free copies for false alarms."""
    frames = _dot_frames(data)
    rng = np.random.default_rng(seed)
    extr = camera_extrinsics(1.0, 0.0)
    tagger = Tagger(extrinsics=extr)
    rows = []
    prog = Progress("dot-detection", total=len(frames), delay=0.5)
    from knowbot.perception import BackgroundModel

    for name, frame, where in frames:
        # The working volume: within 3 m and below 2 m (the thesis's filters), away from the border.
        pts = frame.xyz.astype(float) @ extr[:3, :3].T + extr[:3, 3]
        rng_m = np.linalg.norm(frame.xyz, axis=2)
        ok = where & (rng_m <= 3.0) & (pts[..., 2] <= 2.0)
        ok[:8], ok[-8:], ok[:, :8], ok[:, -8:] = False, False, False, False
        spots = np.argwhere(ok)
        if len(spots) == 0:
            continue
        bg = BackgroundModel.gather([jittered(frame.rgb, rng) for _ in range(10)])
        if not bg.ready:
            raise KnowbotError(f"{name}: the background model is not ready: {bg.explain()}")
        det, several, errs, visible, det_all = 0, 0, [], 0, 0
        for _ in range(trials):
            r0, c0 = spots[int(rng.integers(len(spots)))]
            row, col = r0 + rng.uniform(-0.5, 0.5), c0 + rng.uniform(-0.5, 0.5)
            style = random_dot_style(rng)
            base = jittered(frame.rgb, rng)
            rgb = draw_laser_dot(base, row, col, **style)
            # Seen by the camera: the laser's own channel gained 40 or more at the dot (not on a surface already
            # saturated in that channel).
            ch = 0 if style["colour"] == "red" else 1
            seen = int(rgb[r0, c0, ch]) - int(base[r0, c0, ch]) >= 40
            visible += seen
            shot = RGBDFrame(rgb, frame.xyz, frame.intrinsics, frame.source)
            d = tagger.detect_dot(shot, bg)
            if d.outcome == "several":
                several += 1
            if d.best is not None:
                e = math.hypot(d.best.row - row, d.best.col - col)
                if d.outcome == "one" and e <= 3.0 and d.best.colour == style["colour"]:
                    det_all += 1
                    if seen:
                        det += 1
                        errs.append(e)
        false = sum(tagger.detect_dot(RGBDFrame(jittered(frame.rgb, rng), frame.xyz, frame.intrinsics, frame.source),
                                      bg).outcome != "none" for _ in range(clean))
        rows.append({"frame": name, "dots": trials, "visible": visible, "detected": det / visible if visible else None,
                     "detected_all": det_all / trials, "several": several,
                     "mean_error_px": float(np.mean(errs)) if errs else None,
                     "max_error_px": float(np.max(errs)) if errs else None, "dot_free": clean,
                     "false_alarms": false / clean if clean else 0.0, "_errors": errs, "_det": det,
                     "_det_all": det_all, "_false": false})
        prog.step(name)
    return rows


@register("dot-detection", "Laser-dot detection on real frames with composited dots")
def dot_detection(data: Path, out: Path | None) -> ExperimentResult:
    return _dot_detection_result(dot_detection_rows(data), out)


def _dot_detection_result(rows: list[dict[str, Any]], out: Path | None) -> ExperimentResult:
    if not rows:
        raise KnowbotError("no frames with depth were found under clouds/ for this experiment")
    errs = [e for r in rows for e in r["_errors"]]
    dots = sum(r["dots"] for r in rows)
    visible = sum(r["visible"] for r in rows)
    det = sum(r["_det"] for r in rows)
    clean = sum(r["dot_free"] for r in rows)
    false = sum(r["_false"] for r in rows)
    rate, fa = (det / visible if visible else 0.0), (false / clean if clean else 0.0)
    summary = {"frames": len(rows), "dots": dots, "dots the camera can see": visible, "detection rate": rate,
               "detection rate, all dots": sum(r["_det_all"] for r in rows) / dots, "dot-free frames": clean,
               "false alarm rate": fa, "mean error px": float(np.mean(errs)) if errs else None,
               "95th percentile error px": float(np.quantile(errs, 0.95)) if errs else None,
               "max error px": float(np.max(errs)) if errs else None,
               "target": ">= 99 % detected, <= 1 % false alarms, <= 2 px",
               "target met": "yes" if rate >= 0.99 and fa <= 0.01 and errs and np.quantile(errs, 0.95) <= 2.0 else "no"}
    clean_rows = [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
    if out:
        _plot_hist(out / "dot-detection_error.png", errs, "dot centre error (px)")
    return ExperimentResult(
        "dot-detection", REGISTRY_TITLE["dot-detection"],
        ["frame", "dots", "visible", "detected", "detected_all", "several", "mean_error_px", "max_error_px", "dot_free",
         "false_alarms"],
        clean_rows, summary,
        reference="the thesis gives no figures for the dot detection; the targets are issue #6's",
        notes=["real frames of shared/data/clouds (mOSD, PCL tutorials, Open3D/TUM RGB-D); background model from "
               "10 copies shifted by up to 1 px with noise sigma 2.5 and a 2 % brightness change",
               "dots: red or green, spread 1.2-3 px, brightness 1-3 (saturated core, coloured halo), on mOSD objects or "
               "on any surface within 3 m and below 2 m elsewhere, composited into another such copy",
               "detected = outcome 'one', the right colour, within 3 px, among the dots the camera can see (the "
               "laser's channel gained 40 or more at the dot: not on a surface already saturated in it); "
               "detected_all counts every dot; a false alarm is any outcome but 'none' on a dot-free copy",
               "table_scene_mug_stereo_textured is left out: its colours are a stereo texture painted pure red where "
               "depth is missing, not a camera image"])


# ---- Table 3.4 ---------------------------------------------------------------------------------------------
@register("table-3.4", "Table 3.4: width error e_W of tagged objects")
def table_3_4(data: Path, out: Path | None) -> ExperimentResult:
    rows = []
    for obj in _rendered_thesis_objects(33):
        r = Tagger(extrinsics=obj.camera.extrinsics).tag(obj.shot.frame, obj.shot.dot)
        gt, det_t, e_t = TABLE_3_4[obj.name]
        w = r.signature.width if r.signature else None
        rows.append({"object": f"{obj.name} (rendered)", "W_truth_m": gt, "W_m": w,
                     "e_W": abs(w - gt) / gt if w is not None else None, "W_thesis_m": det_t, "e_W_thesis": e_t,
                     "outcome": r.outcome})
    sim_err = [r["e_W"] for r in rows if r["e_W"] is not None]
    mosd_err = []
    for path in _mosd(data):
        frame = _load_mosd(path)
        E = extrinsics_from_support(frame)
        tagger = Tagger(extrinsics=E)
        for label in _mosd_parts(frame):
            truth = (frame.labels == label) & frame.valid
            if truth.sum() < 300:  # slivers have no meaningful width
                continue
            r = tagger.tag(frame, interior_pixel(truth))
            if r.signature is None:
                rows.append({"object": f"{path.stem}/{label}", "outcome": r.outcome})
                continue
            w_gt = _width_of(frame, truth, E, r.signature.theta)
            e = abs(r.signature.width - w_gt) / w_gt
            mosd_err.append(e)
            rows.append({"object": f"{path.stem}/{label}", "W_truth_m": w_gt, "W_m": r.signature.width, "e_W": e,
                         "outcome": r.outcome})
    summary = {"rendered mean e_W": float(np.mean(sim_err)), "rendered max e_W": float(np.max(sim_err)),
               "thesis mean e_W": float(np.mean([v[2] for v in TABLE_3_4.values()])),
               "thesis max e_W": float(np.max([v[2] for v in TABLE_3_4.values()])),
               "mOSD objects": len(mosd_err), "mOSD mean e_W": float(np.mean(mosd_err)) if mosd_err else None,
               "mOSD median e_W": float(np.median(mosd_err)) if mosd_err else None}
    for kind in ("Cabinet", "FireExt.", "RecycleBin"):
        ours = [r["e_W"] for r in rows if r["object"].startswith(kind) and r.get("e_W") is not None]
        summary[f"{kind} mean e_W / thesis"] = (f"{np.mean(ours):.3f} / "
                                                f"{np.mean([v[2] for k, v in TABLE_3_4.items() if k.startswith(kind)]):.3f}")
    return ExperimentResult(
        "table-3.4", REGISTRY_TITLE["table-3.4"],
        ["object", "W_truth_m", "W_m", "e_W", "W_thesis_m", "e_W_thesis", "outcome"], rows, summary,
        reference="thesis Table 3.4 (e_W = |detected W - GT W| / GT W)",
        notes=["rendered: the objects of table-3.3 (same scenes, seed 33), truth = their modelled width",
               "mOSD: truth = the width of the labelled part's own points measured the same way (same bearing, "
               "rotation by pi/2 - theta about the vertical of the table, 1 % trimmed); parts under 300 pixels left out",
               "the vertical of the mOSD clouds is the table's normal (their camera mount is unknown)"])


# ---- pose error --------------------------------------------------------------------------------------------
def pose_error_rows(n: int = 200, seed: int = 37) -> list[dict[str, Any]]:
    """n rendered scenes: a random object against a wall or free-standing, a random robot pose in front of it,
    a random pointing spot on its front; the error of the estimated position and bearing in the map frame."""
    rng = np.random.default_rng(seed)
    camera = SimCamera(tilt=0.2)
    rows = []
    prog = Progress("pose-error", total=n, delay=0.5)
    for k in range(n):
        kind = ["cabinet", "fire extinguisher", "recycle bin", "box"][k % 4]
        # The object's map pose.
        ox, oy, oth = rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-math.pi, math.pi)
        c, s = math.cos(oth), math.sin(oth)
        objs = []
        if kind == "cabinet":
            obj = SimObject.box("cabinet", ox, oy, oth, 1.0, 0.5, 1.2, colour="brown")
        elif kind == "fire extinguisher":
            obj = SimObject.cylinder("fire_ext", ox, oy, 0.15, 0.5, z=0.7, colour="red", theta=oth)
        elif kind == "recycle bin":
            obj = SimObject.cylinder("bin", ox, oy, 0.38, 0.6, colour="green", theta=oth)
        else:
            w, d, h = rng.uniform(0.3, 0.9), rng.uniform(0.3, 0.8), rng.uniform(0.3, 1.2)
            obj = SimObject.box("box", ox, oy, oth, w, d, h, colour=["blue", "grey", "orange", "white"][k % 4])
        back = obj.depth / 2 if obj.shape == "box" else obj.width / 2
        against_wall = kind != "box" or rng.random() < 0.5
        if against_wall:  # a wall right behind it
            objs.append(SimObject.box("wall", ox - c * (back + 0.05 + (0.02 if obj.shape == "cylinder" else 0)),
                                      oy - s * (back + 0.05 + (0.02 if obj.shape == "cylinder" else 0)),
                                      oth, 6.0, 0.1, 2.5, colour=(205, 205, 195)))
        objs.insert(0, obj)
        scene = SimScene(objs)
        found = None
        for _ in range(50):
            dist, ang = rng.uniform(1.2, 2.8), rng.uniform(-math.radians(60), math.radians(60))
            front = obj.front_point(0.0, 0.5)
            rx, ry = front[0] + dist * math.cos(oth + ang), front[1] + dist * math.sin(oth + ang)
            heading = math.atan2(front[1] - ry, front[0] - rx) + rng.uniform(-0.15, 0.15)
            spot = obj.front_point(rng.uniform(-0.6, 0.6), rng.uniform(0.2, 0.8))
            side = heading - math.pi / 2 if rng.random() < 0.5 else heading + math.pi / 2
            hand = (rx + 0.4 * math.cos(side), ry + 0.4 * math.sin(side), rng.uniform(1.1, 1.5))
            shot = scene.render(camera, (rx, ry, heading), LaserPointer(hand, spot),
                                DepthNoise(seed=int(rng.integers(1 << 30))))
            if shot.dot is not None and shot.dot_object == 0:
                found = (shot, ang, dist)
                break
        if found is None:
            continue
        shot, ang, dist = found
        r = Tagger(extrinsics=camera.extrinsics).tag(shot.frame, shot.dot, robot_pose=shot.robot_pose)
        row = {"scene": k, "object": kind, "against_wall": against_wall, "distance_m": dist,
               "view_deg": math.degrees(ang), "outcome": r.outcome, "position_error_m": math.inf,
               "bearing_error_deg": None}
        if r.signature is not None:
            row["position_error_m"] = math.hypot(r.signature.x - obj.x, r.signature.y - obj.y)
            if obj.shape == "box":
                row["bearing_error_deg"] = math.degrees(angle_error(r.signature.theta, obj.theta))
            else:  # a cylinder's front is where it was pointed: the direction from its axis to the dot
                true = math.atan2(shot.dot_point[1] - obj.y, shot.dot_point[0] - obj.x)
                row["bearing_error_deg"] = math.degrees(angle_error(r.signature.theta, true))
        rows.append(row)
        prog.step(f"scene {k}")
    return rows


@register("pose-error", "Pose error of tagged objects in the map frame (Table 3.7's bins) on rendered scenes")
def pose_error(data: Path, out: Path | None) -> ExperimentResult:
    return _pose_error_result(pose_error_rows(), out)


def _pose_error_result(rows: list[dict[str, Any]], out: Path | None) -> ExperimentResult:
    errs = [r["position_error_m"] for r in rows]
    bins = distance_bins(errs)
    table = [{"threshold_m": b, "ours": bins[b], "thesis_average": TABLE_3_7[b][0], "thesis_experts": TABLE_3_7[b][1],
              "thesis_non_experts": TABLE_3_7[b][2]} for b in bins]
    bearing = [r["bearing_error_deg"] for r in rows if r["bearing_error_deg"] is not None]
    finite = [e for e in errs if math.isfinite(e)]
    summary: dict[str, Any] = {
        "scenes": len(rows), "tagged": sum(r["outcome"] == "tagged" for r in rows),
        "mean position error m": float(np.mean(finite)) if finite else None,
        "median bearing error deg": float(np.median(bearing)) if bearing else None,
        "95th percentile bearing error deg": float(np.quantile(bearing, 0.95)) if bearing else None,
        "target": ">= 95 % of positions within 0.2 m", "target met": "yes" if bins[0.2] >= TARGETS["positions within 0.2 m"] else "no"}
    for kind in ("cabinet", "fire extinguisher", "recycle bin", "box"):
        ks = [r["position_error_m"] for r in rows if r["object"] == kind]
        if ks:
            summary[f"{kind}: within 0.2 m"] = distance_bins(ks)[0.2]
    if out:
        _plot_hist(out / "pose-error_position.png", [min(e, 1.0) for e in errs], "position error (m), 1 = failed")
        import json

        (out / "pose-error_scenes.json").write_text(json.dumps(rows, indent=1, default=str))
    return ExperimentResult(
        "pose-error", REGISTRY_TITLE["pose-error"],
        ["threshold_m", "ours", "thesis_average", "thesis_experts", "thesis_non_experts"], table, summary,
        reference="thesis Table 3.7 (the whole system with 16 users: segmentation and Semantic Grid Map errors "
                  "together); ours is the perception alone, so the comparison flatters us",
        notes=["200 rendered scenes (seed 37): cabinets 1 x 0.5 x 1.2 m and recycle bins against a wall, fire "
               "extinguishers hung on it, random boxes free-standing or against a wall; the robot 1.2-2.8 m away, "
               "up to 60 degrees off the front; the dot anywhere on the front",
               "position = the object's footprint centre; bearing error of boxes against their front, of cylinders "
               "against the direction from the axis to the dot; failed taggings count as errors beyond every bin"])


# ---- plots ------------------------------------------------------------------------------------------------
def _plot_bars(path: Path, names: list[str], a: list[float], b: list[float], la: str, lb: str, title: str) -> None:
    from PIL import Image, ImageDraw

    n = len(names)
    W, H, left = 40 + 18 * n, 260, 30
    im = Image.new("RGB", (W, H), "white")
    d = ImageDraw.Draw(im)
    d.text((left, 4), f"{title}: {la} (blue), {lb} (red)", fill="black")
    base = H - 20
    for k, (x, y) in enumerate(zip(a, b)):
        x0 = left + 18 * k
        d.rectangle([x0, base - 200 * x, x0 + 7, base], fill=(60, 90, 200))
        d.rectangle([x0 + 8, base - 200 * y, x0 + 15, base], fill=(200, 60, 60))
    d.line([left, base - 200, W - 5, base - 200], fill=(180, 180, 180))
    d.line([left, base, W - 5, base], fill="black")
    im.save(path)


def _plot_hist(path: Path, values: list[float], label: str, bins: int = 30) -> None:
    from PIL import Image, ImageDraw

    W, H = 420, 240
    im = Image.new("RGB", (W, H), "white")
    d = ImageDraw.Draw(im)
    d.text((10, 4), label, fill="black")
    if values:
        hist, edges = np.histogram(values, bins=bins)
        top = max(1, hist.max())
        for k, h in enumerate(hist):
            x0 = 10 + k * (W - 20) / bins
            d.rectangle([x0, H - 20 - 180 * h / top, x0 + (W - 20) / bins - 2, H - 20], fill=(60, 90, 200))
        d.text((10, H - 16), f"{edges[0]:.2f}", fill="black")
        d.text((W - 50, H - 16), f"{edges[-1]:.2f}", fill="black")
    im.save(path)


REGISTRY_TITLE = {
    "table-3.3": "Table 3.3: seeded segmentation, detection rate and false alarm rate per object",
    "dot-detection": "Laser-dot detection on real frames with composited dots",
    "table-3.4": "Table 3.4: width error e_W of tagged objects",
    "pose-error": "Pose error of tagged objects in the map frame (Table 3.7's bins) on rendered scenes",
}
