"""Experiments and the room segmentation measure."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from knowbot.cli import main
from knowbot.errors import KnowbotError
from knowbot.experiments import REGISTRY, run
from knowbot.maps import MetricMap, build_semantic_map
from knowbot.maps.evaluation import ground_truth_rooms, room_tags, score_segmentation
from knowbot.world import RoomTag, World

DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data"


def need(sub: str) -> Path:
    p = DATA / sub
    if not p.exists():
        pytest.skip(f"{p} not found: the shared data set is absent")
    return p


def test_score_segmentation_known_values():
    truth = np.zeros((20, 40), dtype=np.int32)
    truth[:, :20] = 1
    truth[:, 20:] = 2
    pred = np.zeros_like(truth)
    pred[:, :30] = 1  # covers room 1 and half of room 2
    pred[:, 30:] = 2
    s = score_segmentation(pred, truth, min_size=10)
    assert s.segments == 2 and s.rooms == 2
    assert s.precision == pytest.approx((400 / 600 + 1.0) / 2)
    assert s.recall == pytest.approx((1.0 + 200 / 400) / 2)
    with pytest.raises(KnowbotError):
        score_segmentation(pred[:, :10], truth)


def test_small_segments_and_rooms_are_dropped():
    truth = np.ones((20, 20), dtype=np.int32)
    pred = np.ones_like(truth)
    pred[0, :5] = 2  # 5 px: dropped
    s = score_segmentation(pred, truth, min_size=10)
    assert s.segments == 1 and s.precision == 1.0


def test_experiments_are_registered():
    assert {"table-3.1", "table-3.2", "rooms"} <= set(REGISTRY)
    with pytest.raises(KnowbotError, match="no experiment"):
        run("no-such-table")


def test_table_3_1_is_at_least_as_compact_as_the_thesis(tmp_path):
    need("maps/thesis")
    r = run("table-3.1", out=tmp_path)
    assert len(r.rows) == 10
    for row in r.rows:
        assert row["pixels"] == row["pixels_thesis"], row["map"]  # the very maps of the thesis
        assert row["ratio"] >= row["ratio_thesis"], row["map"]
        assert row["areas"] >= 1
    assert json.loads((tmp_path / "table-3.1.json").read_text())["name"] == "table-3.1"
    assert (tmp_path / "table-3.1_Intel.png").exists()
    assert "ratio_thesis" in r.text()


def test_table_3_2_rows_pair_with_the_thesis():
    need("maps/thesis")
    r = run("table-3.2")
    assert [row["object"] for row in r.rows][:2] == ["Cabinet1", "Cabinet2"] and len(r.rows) == 12
    for row in r.rows:
        assert row["cells"] >= 1 and row["e_W"] >= 0 and row["e_area"] >= 0
    # Covered cells hold at least a fifth of the footprint each, so the map's extent exceeds the object by
    # at most one cell (< 2 x 0.45 m) on each side.
    for row in r.rows:
        w, d = (float(v) for v in row["W x D (m)"].split(" x "))
        assert row["e_W"] <= 2 * 0.9 / w and row["e_D"] <= 2 * 0.9 / d, row


@pytest.mark.parametrize("name", ["office_a", "Freiburg52_scan"])
def test_room_segmentation_on_real_maps(name):
    d = need("maps/ipa")
    m = MetricMap.load(d / f"{name}.png")
    truth = ground_truth_rooms(d / f"{name}_gt_segmentation.png")
    auto = build_semantic_map(m, automatic=True)
    s = score_segmentation(auto.area_labels, truth)
    assert s.precision >= 0.95 and s.recall >= 0.95, s
    tags = room_tags(truth, m.states == 0)
    assert len(tags) == s.rooms
    world = World(path=None, map=Path(m.source),
                  rooms=[RoomTag(f"room{k}", "Room", *m.to_world(c, r)) for k, (c, r) in enumerate(tags)])
    tagged = build_semantic_map(m, world)
    st = score_segmentation(tagged.area_labels, truth)
    assert st.precision >= 0.95 and st.recall >= 0.95, st
    assert {a.label for a in tagged.areas if a.tagged} == {f"room{k}" for k in range(len(tags))}


def test_experiments_cli(capsys):
    assert main(["experiments", "list", "--json"]) == 0
    names = [e["name"] for e in json.loads(capsys.readouterr().out)]
    assert "rooms" in names
    assert main(["experiments", "run", "nope"]) == 2
    assert "no experiment" in capsys.readouterr().err


def test_demo_world_builds():
    need("maps/thesis/dis-B1-2011-09-27.yaml")
    world = World.load(Path(__file__).resolve().parents[2] / "examples" / "dis-B1_world.yaml")
    m = MetricMap.load(world.map)
    sgm = build_semantic_map(m, world)
    assert [a.label for a in sgm.areas] == [r.label for r in world.rooms]
    assert all(o.cells and o.area for o in sgm.objects)
