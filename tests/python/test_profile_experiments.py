"""The user-profile experiments at a reduced size (the full runs: knowbot experiments run figure-5.4 / cdsr)."""
from __future__ import annotations

from pathlib import Path

import pytest

from knowbot.experiments import REGISTRY
from knowbot.experiments.profile import cdsr, figure_5_4


def test_registered():
    assert {"figure-5.4", "cdsr"} <= set(REGISTRY)


def test_figure_5_4_reduced(tmp_path: Path):
    r = figure_5_4(tmp_path, tmp_path, runs=2, commands=20)
    assert [row["descriptors known"] for row in r.rows] == [1, 2, 3, 4, 5, 6]
    for row in r.rows:
        assert row["ours (mean)"] >= 20 and row["two-step (mean)"] >= 20  # one description per command at least
    assert r.rows[0]["ours (mean)"] < r.rows[0]["two-step (mean)"]  # fewer when few descriptors are known
    assert r.summary["commands not executed within 400 descriptions"] == {"descriptors": 0, "two-step": 0,
                                                                           "two-step, ignore": 0}
    for row in r.rows:  # the same commands: the baseline that drops the words it cannot sense is reported too
        assert row["two-step, unknown words ignored (mean)"] >= 20
        assert row["fewer than that"] == pytest.approx(1 - row["ours (mean)"] / row["two-step, unknown words ignored (mean)"])
    by = r.summary["1 known, by the descriptor (runs; ours / two-step / two-step ignoring; fewer than each)"]
    assert set(by) <= {"colour", "shape", "block_id", "height", "width", "location"}
    assert sum(int(v.split(";")[0]) for v in by.values()) == 2  # every run with one descriptor known, once
    # with everything known no word is unknown: both readings of the baseline are the same pipeline
    assert r.rows[-1]["two-step (mean)"] == r.rows[-1]["two-step, unknown words ignored (mean)"]
    assert (tmp_path / "figure-5.4.png").stat().st_size > 1000
    assert (tmp_path / "figure-5.4-cumulative.png").is_file()


def test_cdsr_reduced(tmp_path: Path):
    r = cdsr(tmp_path, tmp_path, seeds=1, cap=40)
    rows = {(x["room"], x["start"]): x for x in r.rows}
    assert rows[("office_b", "transfer")]["rounds (mean)"] < rows[("office_b", "default")]["rounds (mean)"]
    assert r.summary["transfer office_a -> office_b (ann, seed 0)"]["layout"]["transform"] == "mirror"
    assert r.summary["models chosen from the same user"] == "12/12"
    for f in ("cdsr-figure-5.8.png", "cdsr-figure-5.9.png", "cdsr-satisfaction.png"):
        assert (tmp_path / f).stat().st_size > 1000
