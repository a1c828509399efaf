"""Domain knowledge: the default taxonomy, synonyms, generic/specific look-ups, user domain files."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from knowbot.errors import KnowbotError
from knowbot.kb import KnowledgeBase


@pytest.fixture(scope="module")
def kb():
    with KnowledgeBase() as k:
        yield k


def test_default_domain_has_150_concepts_under_three_top_classes(kb):
    concepts = kb.concepts()
    assert len(concepts) >= 150
    tops = {kb.concept(c)["top"] for c in concepts}
    assert tops == {"Area", "StructuralElement", "Object"}
    assert kb.concept("Kitchen")["top"] == "Area"
    assert kb.concept("EmergencyDoor")["top"] == "StructuralElement"
    assert kb.concept("Socket")["top"] == "Object"


def test_synonyms_and_plurals(kb):
    assert kb.lookup("plug") == ["Socket"]
    assert kb.lookup("socket") == ["Socket"]
    assert kb.lookup("sockets") == ["Socket"]
    assert kb.lookup("fire extinguishers") == ["FireExtinguisher"]
    assert kb.lookup("trash can") == ["RecycleBin"]
    assert kb.lookup("shelves") != []
    assert kb.lookup("flux capacitor") == []


def test_more_generic_and_more_specific(kb):
    assert "BookCabinet" in kb.more_specific("Cabinet")
    assert "Cabinet" in kb.more_generic("BookCabinet")
    assert kb.is_a("BookCabinet", "Furniture")
    assert not kb.is_a("Cabinet", "BookCabinet")
    assert kb.resolve_concept("book cabinet") == "BookCabinet"
    assert kb.resolve_concept("lamp") == "Lamp"  # names Lamp and Light: the more specific


def test_concept_properties_and_default_locations(kb):
    info = kb.concept("Fridge")
    assert "Kitchen" in info["usually_in"]
    assert info["size"][0] == [0.4, 1.2]
    with pytest.raises(KnowbotError, match="unknown concept"):
        kb.concept("Flux")


def test_covers_huric_entity_types_and_words(kb, shared_data: Path):
    d = shared_data / "nlu" / "huric-dev" / "en"
    files = sorted(d.glob("*/*.hrc"))
    if not files:
        pytest.skip(f"HuRIC examples not found under {d}")
    concepts = set(kb.concepts())
    missing = set()
    for f in files:
        for e in ET.parse(f).getroot().iterfind("semanticMap/entities/entity"):
            if e.get("type") not in concepts:
                missing.add(e.get("type"))
    assert not missing


def test_covers_gpsr_objects_and_locations(kb, shared_data: Path):
    d = shared_data / "nlu" / "gpsrcmdgen" / "CommonFiles"
    if not (d / "Objects.xml").is_file():
        pytest.skip(f"the GPSR generator's knowledge base is not at {d}")
    names = [o.get("name") for o in ET.parse(d / "Objects.xml").getroot().iter("object")]
    names += [r.get("name") for r in ET.parse(d / "Locations.xml").getroot().iter("room")]
    names += [loc.get("name") for loc in ET.parse(d / "Locations.xml").getroot().iter("location")]
    unknown = [n for n in names if not kb.lookup(n)]
    assert not unknown, unknown


def test_user_domain_files_prolog_and_yaml(tmp_path):
    pl = tmp_path / "lab.pl"
    pl.write_text("c('Robotino', 'Robot', [\"robotino\", \"festo robot\"]).\n"
                  "usually_in('Robotino', 'Laboratory').\n")
    ym = tmp_path / "lab.yaml"
    ym.write_text("concepts:\n  - {name: SolderingStation, is_a: Device, words: [soldering iron],"
                  " size: {width: [0.1, 0.5]}, usually_in: Laboratory}\n")
    with KnowledgeBase([pl, ym]) as kb:
        assert kb.lookup("festo robot") == ["Robotino"]
        assert kb.is_a("Robotino", "Device")
        assert kb.lookup("soldering iron") == ["SolderingStation"]
        assert kb.concept("SolderingStation")["size"][0] == [0.1, 0.5]
        g = kb.ground("the soldering iron")
        assert g.status == "NONE" and g.usual_location["concept"] == "Laboratory"


@pytest.mark.parametrize("text, match", [
    ("c('A', 'Object', [\"a\"]).\nc('B' 'Object').\n", r"bad\.pl:2: syntax error"),
    (":- shell('touch PWNED').\n", "not a domain fact"),
    ("c('A', 'Nothing', []).\n", "not a concept"),
    ("c('A', 'B', []).\nc('B', 'A', []).\n", "cycle"),
    ("usually_in('Socket', 'Socket').\n", "an Area"),
    ("c('Socket', 'Furniture', []).\n", "already a kind of"),
])
def test_bad_user_domain_files(tmp_path, text, match):
    f = tmp_path / "bad.pl"
    f.write_text(text)
    with pytest.raises(KnowbotError, match=match):
        KnowledgeBase([f])
    assert not (Path.cwd() / "PWNED").exists() and not (tmp_path / "PWNED").exists()


def test_bad_yaml_domain_file(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("concepts:\n  - {name: X, is_a: Object\n")
    with pytest.raises(KnowbotError, match="line"):
        KnowledgeBase([f])
    f.write_text("concepts:\n  - {name: X}\n")
    with pytest.raises(KnowbotError, match=r"concepts\[0\]"):
        KnowledgeBase([f])
    with pytest.raises(KnowbotError, match="does not exist"):
        KnowledgeBase([tmp_path / "missing.pl"])
