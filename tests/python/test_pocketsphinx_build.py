"""knowbot's build of pocketsphinx (third_party/pocketsphinx): its AVX2 evaluation of the acoustic model
(ptm-avx2.patch) gives the scalar code's senone scores bit for bit."""
from __future__ import annotations

import importlib.metadata
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

WORKER = r"""
import hashlib, json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from pocketsphinx import Decoder
from knowbot.experiments.speech import PAD_SECONDS, add_noise
from knowbot.language.speech import Recognizer, synthesize

Decoder(loglevel="INFO")  # says which evaluation it uses (stderr)
rec = Recognizer({"g": "#JSGF V1.0; grammar g; public <c> = (go to | bring the cup to) the (kitchen | office);"})
hashes = []
read = rec._read_senones
def keep():
    a = read()
    hashes.append(hashlib.sha1(a.tobytes()).hexdigest())
    return a
rec._read_senones = keep
pad = np.zeros(int(PAD_SECONDS * 16000), np.int16)
x = np.concatenate([pad, synthesize("bring the cup to the kitchen", voice="en-gb"), pad])
out = []
for y in (x, add_noise(x, 10, seed=1)):
    r = rec.recognize(y)
    out.append([r.text, r.confidence, r.scores, hashes[-1]])
print(json.dumps(out))
"""


def _knowbot_build() -> int:
    version = importlib.metadata.version("pocketsphinx")
    return int(version.split("+knowbot.")[1]) if "+knowbot." in version else 0


def _run(scalar: bool) -> tuple[list, str]:
    env = {k: v for k, v in os.environ.items() if k != "POCKETSPHINX_PTM_SCALAR"}
    if scalar:
        env["POCKETSPHINX_PTM_SCALAR"] = "1"
    p = subprocess.run([sys.executable, "-c", WORKER, str(ROOT)], env=env, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1]), p.stderr


@pytest.mark.skipif(_knowbot_build() < 4, reason="pocketsphinx is not knowbot's build with ptm-avx2.patch "
                                                  "(make builds it: third_party/pocketsphinx)")
def test_the_avx2_evaluation_scores_what_the_scalar_one_does():
    if "avx2" not in Path("/proc/cpuinfo").read_text():
        pytest.skip("this processor has no AVX2: only the scalar evaluation runs")
    fast, log_fast = _run(scalar=False)
    slow, log_slow = _run(scalar=True)
    assert "Codebook evaluation: AVX2" in log_fast
    assert "Codebook evaluation: scalar" in log_slow
    assert fast[0][0] == "bring the cup to the kitchen"
    assert fast == slow  # text, confidence, every score and every senone score of every frame
