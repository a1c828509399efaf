"""Steady background noise taken out of speech before it is recognised (:func:`denoise`).

A Wiener filter on the short-time spectrum (Ephraim and Malah's decision-directed a-priori SNR), the
noise's spectrum estimated on the quietest frames. The recogniser applies it to what pocketsphinx's own
model hears (``Recognizer(denoise=...)``): on the corpus's development commands with white noise at 10 dB
SNR it cut the word error rate from 0.523 to 0.392 (en-us) and 0.705 to 0.596 (en-gb); a model adapted
on filtered enrollment copies gained nothing from it when it heard one copy a prompt in one pass
(0.127 -> 0.135, 0.157 -> 0.156), but with six copies, two passes and the accent's alignment it does, so
a model adapted for noise learns the filtered copies (``adapt(..., denoise=True)``, the default with
``noise_db``) and hears filtered speech: 0.041 -> 0.020, 0.025 -> 0.012 with the gain floor
:data:`ADAPTED_GAIN_FLOOR` (0.037 and 0.012 with :data:`GAIN_FLOOR`;
``tools/noise_enrollment_dev.py --copies 6 --passes 2``). Figures: ``tools/denoise_dev.py``, which also
compares spectral subtraction and the ``noisereduce`` package's spectral gate (no better, more
dependencies).
"""
from __future__ import annotations

import numpy as np

from knowbot.errors import KnowbotError

ALPHA = 0.98
"""The decision-directed weight of the previous frame's clean-speech estimate (Ephraim and Malah's 0.98)."""
GAIN_FLOOR = 0.3
"""The Wiener gain's floor (0.3, -10.5 dB): the noise is lowered, not removed, which keeps speech's weak
parts and avoids musical noise. With 0.1 (-20 dB) the dev WER at 10 dB was the same but the recogniser
rejected many more in-grammar commands (adapted: 21 and 34 of 156 against 7 and 8)."""
ADAPTED_GAIN_FLOOR = 0.15
"""The gain floor for a model adapted on denoised recordings (``adapt(..., denoise=True)``), which learns
the filter's output and hears it again: its manifest records the floor (``denoise_floor``) and the
recogniser filters with it. Chosen on the dev commands at 10 dB over :data:`GAIN_FLOOR` (WER en-us /
en-gb 0.020 / 0.012 against 0.037 / 0.012); on the rejection experiment at 10 dB it rejected 3.8 % of
the in-grammar commands, against 2.5 %."""
NO_OP_DBFS = 55.0
"""Input whose quietest 32 ms blocks average under -NO_OP_DBFS dBFS is left as it is (nothing to remove)."""


def denoise(x: np.ndarray, sample_rate: int = 16000, *, gain_floor: float | None = None,
            alpha: float | None = None, no_op_dbfs: float | None = None) -> np.ndarray:
    """Removes steady (stationary) background noise from speech: an STFT Wiener filter with
    Ephraim and Malah's decision-directed a-priori SNR, the noise spectrum taken from the quietest
    tenth of the frames.

    Args:
        x: mono samples, int16 (any integer or float array is taken in int16 units).
        sample_rate: their rate (Hz); the analysis frame is the power of two nearest 32 ms (512 samples
            at 16 kHz) with 75 % overlap, Hann windows.
        gain_floor, alpha, no_op_dbfs: override ``GAIN_FLOOR``, ``ALPHA``, ``NO_OP_DBFS``.

    Returns:
        int16 samples, as many as ``x``. Each time-frequency bin is scaled by the gain
        ``xi / (1 + xi)`` (``xi`` the a-priori SNR, smoothed over frames with weight ``ALPHA`` 0.98 on
        the previous frame's estimate of clean speech), never below ``GAIN_FLOOR`` (0.3, -10.5 dB), so
        speech is kept and the noise left is lowered about 10 dB, not gated to silence. Audio whose
        quietest 32 ms blocks average no more than ``-NO_OP_DBFS`` (-55 dBFS: digital silence,
        synthetic speech, a quiet room) comes back unchanged: the filter is a no-op on clean input.
        Input shorter than one frame comes back unchanged too.

    It assumes the recording has some frames without speech (a pause, the margin before or after the
    words, as the recogniser's input has): otherwise the noise estimate holds speech and the filter
    lowers the speech's quieter parts. Cost: about 3 ms of one core per second of noisy 16 kHz audio
    (0.003 x real time; clean input, passed through, costs next to nothing). numpy and scipy only.
    """
    from scipy.signal import istft, stft

    floor = GAIN_FLOOR if gain_floor is None else float(gain_floor)
    a_dd = ALPHA if alpha is None else float(alpha)
    no_op = NO_OP_DBFS if no_op_dbfs is None else float(no_op_dbfs)
    a = np.asarray(x)
    if a.ndim != 1:
        raise KnowbotError(f"denoise takes mono samples, shape (n,), not {a.shape}", field="audio")
    f = a.astype(np.float64)
    n = len(f)
    nperseg = 1 << int(round(np.log2(0.032 * sample_rate)))  # 512 at 16 kHz
    unchanged = np.clip(np.round(f), -32768, 32767).astype(np.int16)
    if n < nperseg:
        return unchanged
    # clean input: the mean power of the quietest tenth (at least 5) of the 32 ms blocks is under -55 dBFS
    k = n // nperseg
    block_power = np.sort((f[:k * nperseg].reshape(k, nperseg) ** 2).mean(axis=1))
    if block_power[:min(k, max(5, round(0.1 * k)))].mean() <= (32768.0 * 10 ** (-no_op / 20)) ** 2:
        return unchanged
    hop = nperseg // 4
    _, _, spec = stft(f, fs=sample_rate, window="hann", nperseg=nperseg, noverlap=nperseg - hop)
    power = np.abs(spec) ** 2
    # the noise's spectrum: the mean power spectrum of the quietest tenth (at least 5) of the frames
    frames = power.shape[1]
    quiet = np.argsort(power.sum(axis=0), kind="stable")[:min(frames, max(5, round(0.1 * frames)))]
    noise = power[:, quiet].mean(axis=1)
    noise = np.maximum(noise, 1e-12 * max(float(noise.max()), 1e-30))
    gain = np.empty_like(power)
    clean_prev = np.zeros(power.shape[0])
    for t in range(power.shape[1]):
        gamma = power[:, t] / noise                       # a-posteriori SNR
        xi = a_dd * clean_prev / noise + (1 - a_dd) * np.maximum(gamma - 1.0, 0.0)
        g = np.maximum(xi / (1.0 + xi), floor)
        gain[:, t] = g
        clean_prev = g * g * power[:, t]
    _, y = istft(spec * gain, fs=sample_rate, window="hann", nperseg=nperseg, noverlap=nperseg - hop)
    y = y[:n] if len(y) >= n else np.concatenate([y, np.zeros(n - len(y))])
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)
