"""Spatial preference models (thesis §5.2.1): the floor grid, the default densities, eq. 5.3 with Boolean
feedback, goal poses off the occupied cells, the store in the knowledge base (saved with it), and the
bad inputs: feedback for a model that does not exist, a room with no free space."""
from __future__ import annotations

import math

import numpy as np
import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase
from knowbot.profile import (DensityParams, FloorGrid, PreferenceModel, Preferences, Target, default_density,
                             empty_grid, heat_map)
from knowbot.profile.grid import OCCUPIED


@pytest.fixture(scope="module")
def grid():
    return empty_grid(8.0, 8.0, 0.05)


def test_grid_geometry():
    g = FloorGrid(np.zeros((40, 60), np.uint8), 0.1, (2.0, 1.0))
    assert g.extent == pytest.approx((2.0, 1.0, 8.0, 5.0))
    for r, c in ((0, 0), (39, 59), (10, 33)):
        assert g.cell(*g.centre(r, c)) == (r, c)
    assert g.cell(1.9, 1.5) is None and g.cell(3.0, 5.01) is None
    assert g.centre(39, 0) == pytest.approx((2.05, 1.05))  # row 0 is the top
    f = g.with_footprints([type("O", (), {"x": 4.0, "y": 3.0, "theta": 0.0, "width": 1.0, "depth": 0.4})()])
    assert f.states[f.cell(4.0, 3.0)] == OCCUPIED and f.states[f.cell(4.0, 3.45)] == OCCUPIED
    assert f.states[f.cell(4.3, 3.0)] == 0 and g.states.sum() == 0  # depth 0.4 along theta; a copy
    with pytest.raises(KnowbotError, match="2-D"):
        FloorGrid(np.zeros(5), 0.1)
    with pytest.raises(KnowbotError, match="resolution"):
        FloorGrid(np.zeros((2, 2)), 0.0)


def test_default_densities(grid):
    t = Target("p", 4.0, 4.0, 0.0)
    xs, ys = grid.coords((0, grid.shape[0], 0, grid.shape[1]))
    near = default_density("near", t, xs, ys)
    d = np.hypot(xs - 4.0, ys - 4.0) * np.ones_like(ys)
    assert near[d > 2.5].max() == 0.0
    ring = [near[(d > a) & (d < a + 0.1)].mean() for a in (0.3, 0.95, 1.8)]
    assert ring[1] > ring[0] and ring[1] > ring[2]  # a ring at 1 m
    front = default_density("front", t, xs, ys) * np.ones_like(ys)
    ang = np.arctan2(ys - 4.0, xs - 4.0) * np.ones_like(xs)
    assert front[np.abs(ang) > math.radians(45.001)].max() == 0.0 and front.max() > 0
    left = default_density("left", t, xs, ys) * np.ones_like(ys)  # knowbot.kb: left is theta - pi/2
    assert left[(ys * np.ones_like(xs)) > 4.0].max() == 0.0 and left.max() > 0
    far = default_density("far", t, xs, ys) * np.ones_like(ys)
    assert far[d < 1.0].max() < 0.01 and far[d > 3.9].min() > 0.98
    with pytest.raises(KnowbotError, match="no front"):
        default_density("front", Target("q", 1.0, 1.0), xs, ys)
    with pytest.raises(KnowbotError, match="no default density"):
        PreferenceModel("inside", t)


def test_eq_5_3_good_and_bad_feedback(grid):
    m = PreferenceModel("near", Target("p", 4.0, 4.0), sigma=0.1)
    d0 = m.density(grid)
    assert d0.status == "default" and d0.p.sum() == pytest.approx(1.0)
    bad1, bad2, good = grid.centre(*grid.cell(5.01, 4.01)), grid.centre(*grid.cell(3.01, 4.01)), \
        grid.centre(*grid.cell(4.01, 5.01))

    def at(d, xy):
        r, c = grid.cell(*xy)
        return d.p[r - d.window[0], c - d.window[2]]

    m.add_feedback(*bad1, good=False)
    m.add_feedback(*bad2, good=False)
    d1 = m.density(grid)
    assert d1.status == "no good feedback yet"  # the default with two holes (Fig. 5.8b)
    assert at(d1, bad1) == 0.0 and at(d1, bad2) == 0.0
    assert at(d1, good) > 0 and d1.p.sum() == pytest.approx(1.0)
    m.add_feedback(*good, good=True)
    d2 = m.density(grid)
    assert d2.status == "feedback" and d2.p.min() >= 0 and d2.p.sum() == pytest.approx(1.0)
    assert d2.mass(lambda x, y: np.hypot(x - good[0], y - good[1]) < 0.3) > 0.95  # around the good one (3 sigma)
    assert d2.best() == pytest.approx(good, abs=0.1)
    # weights 1/N: a bad feedback at the good pose cancels it exactly; the model falls back
    m.add_feedback(*good, good=False)
    d3 = m.density(grid)
    assert d3.status == "fallback" and at(d3, good) == 0.0


def test_goal_poses_never_on_occupied_cells():
    g = empty_grid(6.0, 6.0, 0.05)
    rng = np.random.default_rng(1)
    g.states[rng.random(g.shape) < 0.4] = OCCUPIED  # 40 % of the cells occupied at random
    m = PreferenceModel("near", Target("p", 3.0, 3.0), sigma=0.1)
    m.add_feedback(3.5, 3.0, good=False)
    poses = m.sample(g, rng, 3000)
    assert all(g.states[g.cell(x, y)] == 0 for x, y, _ in poses)
    assert np.allclose(poses[:, 2], np.arctan2(3.0 - poses[:, 1], 3.0 - poses[:, 0]))  # facing the person
    d = np.hypot(poses[:, 0] - 3.0, poses[:, 1] - 3.0)
    assert d.max() < 2.5 + 0.05


def test_a_room_with_no_free_space_is_refused_and_nothing_is_lost():
    g = FloorGrid(np.full((60, 60), OCCUPIED, np.uint8), 0.05)
    m = PreferenceModel("near", Target("p", 1.5, 1.5))
    m.add_feedback(1.0, 1.0, good=True)
    with pytest.raises(KnowbotError, match="no free space"):
        m.sample(g, 0)
    assert len(m.feedback) == 1
    with pytest.raises(KnowbotError, match="positive integer"):
        m.sample(empty_grid(4, 4), 0, n=0)
    with pytest.raises(KnowbotError, match="finite"):
        m.add_feedback(float("nan"), 1.0, good=True)


def test_area_keeps_the_model_in_the_room():
    st = np.zeros((80, 120), np.uint8)
    st[:, 60] = OCCUPIED
    st[35:45, 60] = 0  # a doorway
    areas = np.zeros_like(st, dtype=np.int32)
    areas[:, :60], areas[:, 61:] = 1, 2
    g = FloorGrid(st, 0.05, areas=areas, area_ids={"left": 1, "right": 2})
    m = PreferenceModel("near", Target("p", 2.5, 2.0), area="left")
    assert g.area_of(2.5, 2.0) == "left"
    poses = m.sample(g, 3, 1000)
    assert poses[:, 0].max() < 3.0


@pytest.fixture()
def prefs():
    with KnowledgeBase() as kb:
        kb.add_instance("luca", "Person", x=4.0, y=4.0)
        yield Preferences(kb)


def test_models_per_user_task_parameter_in_the_knowledge_base(prefs, grid, tmp_path):
    m = prefs.create("ann", "deliver", "luca", target="luca")
    assert m.target == Target("luca", 4.0, 4.0, None) and m.feedback == []
    with pytest.raises(KnowbotError, match="already exists"):
        prefs.create("ann", "deliver", "luca", target="luca")
    x, y, _ = prefs.goal_pose("ann", "deliver", "luca", grid, rng=0)
    assert prefs.feedback("ann", "deliver", "luca", x, y, good=False) == {"good": 0, "bad": 1}
    assert prefs.feedback("ann", "deliver", "luca", 4.0, 5.0, good=True) == {"good": 1, "bad": 1}
    prefs.create("bob", "deliver", "luca", target=Target("luca", 4.0, 4.0), relation="next_to")
    assert [(i.user, i.relation, i.good, i.bad) for i in prefs.models()] == [("ann", "near", 1, 1),
                                                                              ("bob", "next_to", 0, 0)]
    prefs.kb.save(tmp_path / "kb")
    with KnowledgeBase.load(tmp_path / "kb") as kb2:
        p2 = Preferences(kb2)
        m2 = p2.model("ann", "deliver", "luca")
        assert [(f.x, f.y, f.good) for f in m2.feedback] == [(x, y, False), (4.0, 5.0, True)]
        assert p2.goal_pose("ann", "deliver", "luca", grid, rng=5) == pytest.approx(
            prefs.goal_pose("ann", "deliver", "luca", grid, rng=5))
        p2.feedback("bob", "deliver", "luca", 4.5, 4.0, good=True)
    assert prefs.model("bob", "deliver", "luca").feedback == []  # the other knowledge base is apart


def test_feedback_for_a_model_that_does_not_exist(prefs):
    prefs.create("ann", "deliver", "luca", target="luca")
    prefs.feedback("ann", "deliver", "luca", 4.0, 5.0, good=True)
    for user, task in (("zoe", "deliver"), ("ann", "fetch")):
        with pytest.raises(KnowbotError, match=r"no preference model for user .* \(models: ann/deliver/luca\)"):
            prefs.feedback(user, task, "luca", 4.0, 5.0, good=True)
    assert [(i.user, i.task, i.good, i.bad) for i in prefs.models()] == [("ann", "deliver", 1, 0)]
    with pytest.raises(KnowbotError, match="true or false"):
        prefs.feedback("ann", "deliver", "luca", 4.0, 5.0, good="yes")
    with pytest.raises(KnowbotError, match="non-empty"):
        prefs.model("", "deliver", "luca")
    with pytest.raises(KnowbotError, match="no instance labelled nobody"):
        prefs.create("ann", "deliver", "nobody", target="nobody")


def test_heat_map_renders(grid, tmp_path):
    m = PreferenceModel("near", Target("p", 4.0, 4.0)).add_feedback(4.0, 5.0, good=True)
    img = heat_map(grid, m.density(grid).full(), crop=(1, 1, 7, 7), feedback=m.feedback, target=m.target,
                   region=(4.0, 5.0, 0.5), title="t")
    assert img.size == (121 * 3, 121 * 3 + 18)
    px = np.asarray(img)
    assert (px[..., 0] > 200).any() and (px[..., 2] < 100).any()  # white floor, heat colours
