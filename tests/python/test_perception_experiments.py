"""The perception experiments: registered, and on the shared data they meet (or report) the targets."""
from __future__ import annotations

import math

import pytest

from knowbot.experiments import REGISTRY, run
from knowbot.experiments import perception as pe
from perception_scenes import DATA, need


def test_registered():
    assert {"table-3.3", "dot-detection", "table-3.4", "pose-error"} <= set(REGISTRY)


def test_table_3_3_on_mosd(tmp_path):
    need("clouds/mosd")
    r = run("table-3.3", out=tmp_path)
    mosd = [row for row in r.rows if not row["object"].endswith("(rendered)")]
    rendered = [row for row in r.rows if row["object"].endswith("(rendered)")]
    assert len(mosd) == 31 and len(rendered) == 12 and all(row["DR_thesis"] is not None for row in rendered)
    assert r.summary["mOSD mean DR"] >= 0.90 and r.summary["mOSD mean FAR"] <= 0.10
    assert r.summary["target met (mOSD)"] == "yes" and (tmp_path / "table-3.3.png").exists()
    assert abs(r.summary["thesis mean DR"] - 0.795) < 1e-3


def test_table_3_4_widths():
    need("clouds/mosd")
    r = run("table-3.4")
    rendered = [row for row in r.rows if row["object"].endswith("(rendered)")]
    assert len(rendered) == 12 and all(row["outcome"] == "tagged" for row in rendered)
    assert r.summary["rendered mean e_W"] < r.summary["thesis mean e_W"]
    assert all(row["e_W"] < 0.1 for row in rendered if row["object"].startswith(("Cabinet", "RecycleBin")))


def test_dot_detection_small():
    need("clouds/mosd")
    rows = pe.dot_detection_rows(DATA, trials=8, clean=4, frames_limit=2)
    result = pe._dot_detection_result(rows, None)
    assert result.summary["frames"] == 2 and result.summary["dots"] == 16
    assert result.summary["detection rate"] >= 0.9 and result.summary["false alarm rate"] == 0.0
    assert result.summary["max error px"] <= 2.0


def test_pose_error_small(tmp_path):
    rows = pe.pose_error_rows(n=12, seed=5)
    result = pe._pose_error_result(rows, tmp_path)
    assert result.summary["scenes"] == 12 and [row["threshold_m"] for row in result.rows] == [0.1, 0.2, 0.3, 0.4, 0.5]
    within = {row["threshold_m"]: row["ours"] for row in result.rows}
    assert within[0.2] >= 0.9 and within[0.5] >= within[0.2]
    assert all(math.isfinite(r["position_error_m"]) for r in rows if r["outcome"] == "tagged")
    assert (tmp_path / "pose-error_position.png").exists()
