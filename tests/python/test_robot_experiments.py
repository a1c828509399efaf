"""Tables 3.6 and 3.7 on the simulated robot, on small runs: what they count is what happened."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from knowbot.experiments.robot import _holds, _table_3_6_once, table_3_6, table_3_7


def test_a_users_reading_of_the_relations():
    ref = (0.0, 0.0, 0.0)  # facing +x
    assert _holds("near", (2.0, 0.0), ref, vicinity=2.5, next_to=1.0, frame="intrinsic", viewer=(0, 0))
    assert not _holds("near", (3.0, 0.0), ref, vicinity=2.5, next_to=1.0, frame="intrinsic", viewer=(0, 0))
    assert _holds("front", (1.5, 0.2), ref, vicinity=2.5, next_to=1.0, frame="intrinsic", viewer=(-3, 0))
    # deictic: the front is the side facing the viewer
    assert _holds("front", (-1.5, 0.2), ref, vicinity=2.5, next_to=1.0, frame="deictic", viewer=(-3, 0))
    assert not _holds("front", (1.5, 0.2), ref, vicinity=2.5, next_to=1.0, frame="deictic", viewer=(-3, 0))


def test_table_3_6_counts_every_command_once():
    rows, reasons = _table_3_6_once(users=3, commands=4, objects=23, seed=5)
    assert len(rows) == 3 and all(r["correct"] + r["wrong"] == 4 for r in rows)
    assert sum(reasons.values()) == sum(r["wrong"] for r in rows)
    res = table_3_6(Path("."), None, users=3, commands=4, repeats=2, seed=5)
    assert res.summary["commands"] == 24
    assert res.summary["first repetition"] == pytest.approx(sum(r["correct"] for r in rows) / 12)
    assert 0.0 <= res.summary["grounded as meant"] <= 1.0
    assert res.rows[-1]["user"] == "thesis"


def test_table_3_7_measures_the_learned_positions():
    res = table_3_7(Path("."), None, users=2, per_user=2, seed=1, world=("home",))
    s = res.summary
    assert s["objects tagged"] + s["not tagged"] == 4
    assert s["home: tagged / not tagged"] == f"{s['objects tagged']} / {s['not tagged']}"
    assert {r["world"] for r in res.rows} == {"home"}
    shares = [s[f"<= {b} m"] for b in (0.1, 0.2, 0.3, 0.4, 0.5)]
    assert shares == sorted(shares) and all(0.0 <= x <= 1.0 for x in shares)
    assert s["objects tagged"] >= 1 and shares[-1] > 0
    assert {r["kind"] for r in res.rows} == {"expert", "non-expert"}
    assert math.isclose(s["target <= 0.2 m"], 0.9)
