"""PNML: every fixture of the original library loads and round-trips byte for byte; the hand-written
fixtures (weights, inhibitor arcs, PLAN NAME); malformed files name the element and the line."""
from __future__ import annotations

from pathlib import Path

import pytest

from knowbot.errors import KnowbotError
from knowbot.pnp import PlanBuilder, read_pnml, write_pnml
from knowbot.pnp.pnml import pnml_bytes

HERE = Path(__file__).parent / "data" / "pnp"


@pytest.fixture(scope="module")
def original(shared_data: Path) -> Path:
    d = shared_data / "plans" / "pnp-original"
    if not d.is_dir():
        pytest.skip(f"../shared/data/plans/pnp-original not found: {d} (the original PNP fixtures are needed)")
    return d


def test_every_original_fixture_loads_and_round_trips(original: Path, tmp_path: Path):
    files = sorted(original.glob("*.pnml"))
    assert len(files) == 8
    for f in files:
        plan = read_pnml(f)
        assert plan.places and plan.transitions and plan.arcs
        assert pnml_bytes(plan) == f.read_bytes(), f.name  # nothing lost, nothing changed
        out = write_pnml(plan, tmp_path / f.name)
        again = read_pnml(out)
        assert again.places == plan.places and again.transitions == plan.transitions and again.arcs == plan.arcs


def test_original_labels_are_understood(original: Path):
    simple = read_pnml(original / "simple.pnml").structure()
    assert simple.action_names() == ["action1", "action2"]  # 'ex.action1' (old form) and 'action2.ex'
    guards = [str(m.guard) for m in simple.transitions]
    assert guards[1] == "cond1"  # '[cond1] action1.end': the explicit guard replaces action1.finished
    assert guards[3] == "action1.finished"
    sensing = read_pnml(original / "sensing.pnml").structure()
    assert str(sensing.transitions[0].guard) == "(not obstacle)"
    sub = read_pnml(original / "subplan.pnml").structure()
    assert sub.transitions[0].calls == (("action1b", "start"), ("action2", "start"))  # bare 'start' resolved
    assert read_pnml(original / "parallel.pnml").name == "parallel"  # from the 'plan name:' comment


def test_hand_written_fixtures():
    w = read_pnml(HERE / "weighted.pnml")
    assert w.name == "weighted_batches"  # PLAN NAME comment
    assert w.places[0].marking == 3  # "Default,3"
    assert w.arcs[0].weight == 2 and w.arcs[2].inhibitor
    assert pnml_bytes(w) == (HERE / "weighted.pnml").read_bytes()
    s = w.structure()
    assert s.goals == [(2, 1)]


def test_edits_are_written_and_read_back(tmp_path: Path):
    w = read_pnml(HERE / "weighted.pnml")
    w.places[0].marking = 7
    w.arcs[0].weight = 3
    w.arcs[2].inhibitor = False
    w.places[1].label = "halt"
    back = read_pnml(write_pnml(w, tmp_path / "w.pnml"))
    assert back.places[0].marking == 7 and back.arcs[0].weight == 3 and not back.arcs[2].inhibitor
    assert back.places[1].label == "halt"
    assert "Default,3" in (tmp_path / "w.pnml").read_text(encoding="latin-1")  # the weight kept its form


def test_built_plan_round_trips(tmp_path: Path):
    b = PlanBuilder("built")
    h = b.action("goto_kitchen", b.init)
    b.interrupt(h, "(and obstacle (not person))", b.init)
    b.subplan("fetch", h.output)
    b.goal(b.place("", after=h.output))
    p = b.build()
    back = read_pnml(write_pnml(p, tmp_path / "built.pnml"))
    assert back.name == "built"
    assert back.places == p.places and back.transitions == p.transitions and back.arcs == p.arcs
    assert back.subplans == ["fetch"]


@pytest.mark.parametrize("name,needle", [
    ("bad_arc.pnml", "arc a6 (line 139): target 'p9' is no place or transition"),
    ("bad_xml.pnml", "not well-formed XML"),
])
def test_malformed_fixtures(name: str, needle: str):
    with pytest.raises(KnowbotError) as e:
        read_pnml(HERE / name)
    assert needle in str(e.value) and name in str(e.value)
    assert "line" in str(e.value)


@pytest.mark.parametrize("xml,needle", [
    ("<net/>", "root element is <net> (line 1)"),
    ("<pnml></pnml>", "has no <net>"),
    ('<pnml><net><place id="p1"><initialMarking><value>x</value></initialMarking></place></net></pnml>',
     "<place id='p1'> (line 1): initial marking 'x' is not a whole number"),
    ('<pnml><net><place/></net></pnml>', "<place> has no id"),
    ('<pnml><net><place id="p1"/><transition id="t1"/>\n<arc id="a1" source="p1"/></net></pnml>',
     "arc has no target"),
    ('<pnml><net><place id="p1"/><place id="p2"/><arc id="a1" source="p1" target="p2"/></net></pnml>',
     "connects two places"),
    ('<pnml><net><place id="p1"/><transition id="t1"><name><value>[and a</value></name></transition>'
     '</net></pnml>', "'[' is not closed"),
    ('<pnml><net><place id="p1"/><transition id="t1"><name><value>[and a (b]</value></name></transition>'
     '</net></pnml>', "transition t1"),
    ('<pnml><net><transition id="t1"><name><value>end</value></name></transition></net></pnml>',
     "bare 'end' but no execution place"),
    ('<pnml><net><transition id="t1"><name><value>a.jump</value></name></transition></net></pnml>',
     "unknown action function 'jump'"),
])
def test_malformed_pnml_names_element_and_line(tmp_path: Path, xml: str, needle: str):
    f = tmp_path / "bad.pnml"
    f.write_text(xml)
    with pytest.raises(KnowbotError) as e:
        read_pnml(f)
    assert needle in str(e.value)
    assert str(f) in str(e.value)
