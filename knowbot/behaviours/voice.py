"""The robot's ears and mouth (thesis §3.5.2): the user's speech goes through pocketsphinx on the grammars
of the PNP context places that are marked when it is heard, and the text recognised reaches the dialogue
(:meth:`Agent.hear`); what the robot says is synthesised by espeak-ng.

The grammars are built from the parser's lexicon (the knowledge base's taxonomy and what the robot has
learned) and rebuilt when the lexicon grows, so a label learned on the tour can be said afterwards.
"""
from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from knowbot.behaviours.agent import UNINTELLIGIBLE
from knowbot.errors import KnowbotError


@dataclass
class Heard:
    """One spoken exchange: what the recogniser heard and what the robot answered."""
    text: str                 # the recognised text ("" when rejected)
    confidence: float
    rejected: bool
    reason: str
    replies: list[str]
    audio: str | None = None          # the user's recording
    reply_audio: list[str] | None = None  # the robot's answers, synthesised
    hypothesis: str = ""      # the recogniser's best sentence, also when it was rejected


class VoiceChannel:
    """Speech in and out for an :class:`knowbot.behaviours.agent.Agent`.

    Args:
        agent: the dialogue agent.
        out_dir: where the robot's answers are written as WAV files (and the user's synthesised speech);
            None writes nothing.
        user_voice: the espeak-ng voice that speaks the simulated user's lines (:meth:`say_as_user`).
        robot_voice: the voice of the robot.
        play: also play the robot's answers on the sound device (when there is one).
        threshold: the recogniser's rejection threshold (0..1).
    """

    def __init__(self, agent: Any, *, out_dir: str | Path | None = None, user_voice: str = "en-us",
                 robot_voice: str = "en-gb", play: bool = False, threshold: float = 0.4) -> None:
        from knowbot.language.speech import Recognizer, espeak_available

        if not espeak_available():
            raise KnowbotError("voice mode needs espeak-ng (Debian package espeak-ng)", field="--voice")
        self.agent = agent
        self.out_dir = Path(out_dir) if out_dir is not None else None
        if self.out_dir is not None:
            self.out_dir.mkdir(parents=True, exist_ok=True)
        self.user_voice, self.robot_voice = user_voice, robot_voice
        self.play = play
        self.recognizer = Recognizer(threshold=threshold)
        self._built: dict[tuple[tuple[str, ...], int], str] = {}
        self._n = 0
        self.log: list[Heard] = []

    # ---- grammars ---------------------------------------------------------------------------------
    def grammar_sets(self) -> list[str]:
        """The grammar sets active now: ``command`` plus those of the marked context places."""
        from knowbot.language.grammar import active_grammars

        return active_grammars(self.agent.contexts())

    def _activate(self) -> str:
        from knowbot.language.jsgf import to_jsgf

        sets = tuple(self.grammar_sets())
        lexicon = self.agent.parser.lexicon
        key = (sets, lexicon.version)
        name = self._built.get(key)
        if name is None:
            name = f"g{len(self._built)}_" + "_".join(sets)
            self.recognizer.add_grammar(name, to_jsgf(_speakable(lexicon), sets, name=name), activate=True)
            self._built[key] = name
        else:
            self.recognizer.activate(name)
        return name

    # ---- hearing and speaking ---------------------------------------------------------------------
    def hear(self, audio: Any, *, sample_rate: int | None = None) -> Heard:
        """Recognises one utterance (a WAV path, WAV bytes or samples) on the active grammars and passes
        the text to the dialogue. Rejected speech reaches it as :data:`UNINTELLIGIBLE` (the robot says it
        did not understand), never as a guess; a recording without speech adds nothing: the robot goes on
        with what it was doing (waiting for the dot, following)."""
        self._activate()
        r = self.recognizer.recognize(audio, sample_rate=sample_rate)
        text = "" if r.rejected else r.text
        reason = getattr(r, "reason", "") or ""
        silent = r.rejected and any(k in reason for k in ("no speech", "empty audio", "too short"))
        if silent:
            start = len(self.agent.said)
            self.agent.run_until_waiting()
            replies = self.agent.said[start:]
        else:
            replies = self.agent.hear(text if text else UNINTELLIGIBLE)
        h = Heard(text, float(r.confidence), bool(r.rejected), reason, list(replies),
                  str(audio) if isinstance(audio, (str, Path)) else None, hypothesis=r.text or "")
        h.reply_audio = self.speak(replies)
        self.log.append(h)
        return h

    def say_as_user(self, text: str) -> Heard:
        """The simulated user speaks ``text`` (espeak-ng with the user's voice), the robot hears it."""
        from knowbot.language.speech import synthesize

        self._n += 1
        return self.hear(synthesize(text, self._path(f"{self._n:03d}_user.wav"), voice=self.user_voice))

    def speak(self, replies: list[str]) -> list[str]:
        """Synthesises the robot's answers (WAV files in ``out_dir``; the sound device with ``play``)."""
        from knowbot.language.speech import sound_device_available, speak, synthesize

        out = []
        for k, text in enumerate(replies):
            words = re.sub(r"\*[^*]*\*", "", text).strip()  # "*beep*" is a sound, not words
            if not words:
                continue
            path = self._path(f"{self._n:03d}_robot_{k + 1}.wav")
            if path is not None:
                synthesize(words, path, voice=self.robot_voice)
                out.append(str(path))
            if self.play and sound_device_available():
                speak(words, voice=self.robot_voice)
        return out

    def _path(self, name: str) -> Path | None:
        return self.out_dir / name if self.out_dir is not None else None


def _speakable(lexicon: Any) -> Any:
    """The lexicon without the names nobody says: labels with digits ("printer1"), which the user calls
    by their class."""
    lx = copy.copy(lexicon)
    lx.entries = {t: e for t, e in lexicon.entries.items() if all(w.isalpha() or "'" in w or "-" in w for w in t)}
    return lx
