"""The recogniser's phone loop on the grammar pass's senone scores (knowbot.language.phone_loop) against
pocketsphinx's own phone loop on the same audio."""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from knowbot.errors import KnowbotError
from knowbot.language.adapt import default_model
from knowbot.language.phone_loop import read_model_phones, read_senone_scores, read_transitions
from knowbot.language.speech import PHONE_LOOP, Recognizer, espeak_available, prepare_audio, synthesize

NAV = """#JSGF V1.0;
grammar nav;
public <cmd> = [please] (go | move) to the (kitchen | bathroom | office) | bring the (cup | book) to the kitchen | stop;
"""
SENTENCES = ("go to the kitchen", "please move to the bathroom", "bring the book to the kitchen", "stop",
             "what is the weather like today", "the quick brown fox jumps over the lazy dog")


@pytest.fixture(scope="module")
def model_phones():
    m = default_model()
    return read_model_phones(m / "mdef", m / "transition_matrices")


def test_the_default_models_phones(model_phones):
    p = model_phones
    assert "SIL" in p.names and p.names[p.silence] == "SIL" and "AA" in p.names and "ZH" in p.names
    assert p.senones.shape == (len(p.names), 3) and p.transitions.shape == (len(p.names), 3, 4)
    # the CI phones' senones come first, three each, all different
    assert sorted(p.senones.ravel().tolist()) == list(range(3 * len(p.names)))
    # stored as counts (pocketsphinx normalises each row): left to right, no skips, a way out of state 2
    assert (p.transitions >= 0).all() and (p.transitions.sum(axis=2) > 0).all()
    assert (p.transitions[:, :, :][:, [0, 1, 2, 2], [2, 3, 0, 1]] == 0).all() and (p.transitions[:, 2, 3] > 0).all()
    assert p.n_senones > 3 * len(p.names)


def test_a_text_mdef_reads_the_same(model_phones, tmp_path):
    # the text format (version 0.3) as pocketsphinx_mdef_convert writes it, CI lines only
    lines = ["0.3", f"{len(model_phones.names)} n_base", "0 n_tri", f"{4 * len(model_phones.names)} n_state_map",
             f"{model_phones.n_senones} n_tied_state", f"{3 * len(model_phones.names)} n_tied_ci_state",
             f"{len(model_phones.names)} n_tied_tmat", "#", "# Columns definitions",
             "#base lft  rt p attrib tmat      ... state id's ..."]
    for i, (name, sen) in enumerate(zip(model_phones.names, model_phones.senones)):
        lines.append(f"{name} - - - {'filler' if name == 'SIL' else 'n/a'} {i} {sen[0]} {sen[1]} {sen[2]} N")
    (tmp_path / "mdef").write_text("\n".join(lines) + "\n")
    # matrices in CI order, so tmat i is phone i's
    text = read_model_phones(tmp_path / "mdef", default_model() / "transition_matrices")
    assert text.names == model_phones.names and text.silence == model_phones.silence
    assert (text.senones == model_phones.senones).all() and text.n_senones == model_phones.n_senones


@pytest.mark.parametrize("content, problem", [
    (b"", "neither"), (b"hello world\n", "neither"), (b"BMDF\x01\x00\x00\x00", "cannot be parsed")])
def test_a_bad_mdef_is_an_error(tmp_path, content, problem):
    (tmp_path / "mdef").write_bytes(content)
    with pytest.raises(KnowbotError, match=problem) as e:
        read_model_phones(tmp_path / "mdef", default_model() / "transition_matrices")
    assert str(tmp_path / "mdef") in str(e.value)


def test_bad_transition_matrices_are_an_error(tmp_path):
    with pytest.raises(KnowbotError, match="cannot read"):
        read_transitions(tmp_path / "missing")
    (tmp_path / "t").write_bytes(b"not sphinx")
    with pytest.raises(KnowbotError, match="not a Sphinx-3 file"):
        read_transitions(tmp_path / "t")
    good = (default_model() / "transition_matrices").read_bytes()
    (tmp_path / "t").write_bytes(good[:len(good) // 2])
    with pytest.raises(KnowbotError, match="cut short"):
        read_transitions(tmp_path / "t")


def _senone_file(path: Path, n_sen: int, frames: list[list[int]], n_active: int | None = None) -> Path:
    head = b"s3\nversion 0.1\nn_sen %d\nlogbase 1.000100\nendhdr\n" % n_sen + struct.pack("<I", 0x11223344)
    body = b"".join(struct.pack("<h", n_sen if n_active is None else n_active) + struct.pack(f"<{len(f)}h", *f)
                    for f in frames)
    path.write_bytes(head + body)
    return path


def test_senone_score_files_are_read_and_checked(tmp_path):
    f = _senone_file(tmp_path / "a.sen", 4, [[0, 5, 7, 9], [3, 0, 1, 2]])
    assert read_senone_scores(f, 4).tolist() == [[0, 5, 7, 9], [3, 0, 1, 2]]
    assert read_senone_scores(_senone_file(tmp_path / "e.sen", 4, []), 4).shape == (0, 4)
    with pytest.raises(KnowbotError, match="3 senones, not 4"):
        read_senone_scores(_senone_file(tmp_path / "b.sen", 3, [[0, 1, 2]]), 4)
    # a frame with only the active senones (deltas, then scores) does not divide into whole frames
    with pytest.raises(KnowbotError, match="compallsen"):
        read_senone_scores(_senone_file(tmp_path / "c.sen", 4, [[1, 1, 0]], n_active=2), 4)
    with pytest.raises(KnowbotError, match="compallsen"):
        read_senone_scores(_senone_file(tmp_path / "d.sen", 4, [[0, 5, 7, 9]], n_active=3), 4)
    # cut short (a disk that filled up), an odd byte, a header without the count, no file
    whole = f.read_bytes()
    (tmp_path / "short.sen").write_bytes(whole[:-3])
    with pytest.raises(KnowbotError, match="cut short"):
        read_senone_scores(tmp_path / "short.sen", 4)
    (tmp_path / "odd.sen").write_bytes(whole + b"x")
    with pytest.raises(KnowbotError, match="cut short"):
        read_senone_scores(tmp_path / "odd.sen", 4)
    (tmp_path / "nohead.sen").write_bytes(whole.replace(b"n_sen 4", b"n_sen x"))
    with pytest.raises(KnowbotError, match="x senones, not 4"):
        read_senone_scores(tmp_path / "nohead.sen", 4)
    with pytest.raises(KnowbotError, match="cannot read"):
        read_senone_scores(tmp_path / "missing.sen", 4)


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")
def test_the_loop_on_shared_scores_is_pocketsphinxs_loop():
    shared = Recognizer({"nav": NAV})
    own = Recognizer({"nav": NAV}, phone_loop="pocketsphinx")
    assert (shared.loop_source, own.loop_source) == ("scores", "pocketsphinx")
    for text in SENTENCES:
        x = prepare_audio(synthesize(text), shared.noise_floor, shared.margin_seconds)[0]
        shared._decode(x, "nav")
        mine = shared._shared_loop.decode(shared._senones)
        ref = own._decode(x, PHONE_LOOP)[2]
        assert len(mine) > 3
        assert not list(Path(shared._senone_dir).iterdir())  # each utterance's file is read and removed
        # every phone, its frames and its score
        assert mine == ref, text
    # and the recognitions agree
    for text in SENTENCES:
        a, b = shared.recognize(synthesize(text)), own.recognize(synthesize(text))
        assert (a.text, a.rejected) == (b.text, b.rejected), text
        assert bool(a.scores) == bool(b.scores), text  # none when no sentence of the grammar fits
        if a.scores:
            assert abs(shared.margin(a.scores, shared.margin_weights)
                       - own.margin(b.scores, own.margin_weights)) < 1.0, text


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")
def test_the_senone_directory_comes_back_if_removed():
    import shutil

    rec = Recognizer({"nav": NAV})
    shutil.rmtree(rec._senone_dir)
    r = rec.recognize(synthesize("go to the kitchen"))
    assert r.text == "go to the kitchen" and not r.rejected


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")
def test_a_model_the_loop_cannot_read_falls_back_on_pocketsphinxs(monkeypatch):
    import knowbot.language.phone_loop as pl

    def refuse(*a, **k):
        raise KnowbotError("five-state phones")

    monkeypatch.setattr(pl, "read_model_phones", refuse)
    rec = Recognizer({"nav": NAV})
    assert rec.loop_source == "pocketsphinx" and rec._decoder.config["senlogdir"] is None
    r = rec.recognize(synthesize("go to the kitchen"))
    assert r.text == "go to the kitchen" and not r.rejected and r.scores["glob"] > r.scores["score"]


def test_the_senone_files_go_to_the_ram_disk_only_when_it_has_room(monkeypatch):
    import os

    from knowbot.language import speech

    class Small:
        f_bavail, f_frsize = 1000, 4096   # 4 MB: a small container's /dev/shm

    class Big:
        f_bavail, f_frsize = 10 ** 7, 4096

    monkeypatch.setattr(os, "statvfs", lambda p: Small())
    assert speech._senone_parent(60.0) is None      # the temporary directory
    monkeypatch.setattr(os, "statvfs", lambda p: Big())
    if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK):
        assert speech._senone_parent(60.0) == "/dev/shm"


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")
def test_no_room_for_the_scores_is_an_error_not_a_crash(monkeypatch):
    import os

    rec = Recognizer({"nav": NAV})

    class Full:
        f_bavail, f_frsize = 10, 4096

    monkeypatch.setattr(os, "statvfs", lambda p: Full())
    with pytest.raises(KnowbotError, match="no room for this utterance's senone scores") as e:
        rec.recognize(synthesize("go to the kitchen"))
    assert rec._senone_dir in str(e.value)


@pytest.mark.skipif(not espeak_available(), reason="espeak-ng is not installed (apt-get install espeak-ng)")
def test_a_forked_copy_is_refused():
    rec = Recognizer({"nav": NAV})
    rec._owner = -1   # as in a child process: another pid than the one that made it
    with pytest.raises(KnowbotError, match="another process"):
        rec.recognize(synthesize("go to the kitchen"))


def test_the_directories_of_dead_processes_are_removed():
    import os

    from knowbot.language import speech

    parent = speech._senone_parent(60.0)
    base = Path(parent) if parent else Path(__import__("tempfile").gettempdir())
    dead = base / "knowbot-senones-4194999-test"      # above Linux's largest pid
    alive = base / f"knowbot-senones-{os.getppid()}-test"
    for d in (dead, alive):
        d.mkdir(exist_ok=True)
        (d / "000000001.sen").write_bytes(b"s3\n")
    try:
        Recognizer({"nav": NAV})
        assert not dead.exists() and alive.exists()
    finally:
        import shutil

        for d in (dead, alive):
            shutil.rmtree(d, ignore_errors=True)
