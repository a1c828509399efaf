"""The robot's ears and mouth (thesis §3.5.2): the user's speech goes through pocketsphinx on the grammars
of the PNP context places that are marked when it is heard, and the text recognised reaches the dialogue
(:meth:`Agent.hear`); what the robot says is synthesised by espeak-ng.

The grammars are built from the parser's lexicon (the knowledge base's taxonomy and what the robot has
learned) and rebuilt when the lexicon grows, so a label learned on the tour can be said afterwards.

The recogniser can use an acoustic model adapted to the speaker (``model=``, made by
:func:`knowbot.language.adapt.adapt` or ``knowbot adapt``), or adapt one itself: :meth:`VoiceChannel.enroll`
has the simulated user read the enrollment prompts and reloads the recogniser with the adapted model.
"""
from __future__ import annotations

import copy
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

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


ENROLL_REQUEST = "Please read these sentences so that I learn your voice."
ENROLL_DONE = "Thank you. I have learned your voice."
ENROLL_PAD_SECONDS = 0.25
"""Silence before and after each enrollment prompt (as ``knowbot.experiments.speech`` pads utterances)."""


@dataclass
class Enrollment:
    """What :meth:`VoiceChannel.enroll` did: the adaptation made (``model``, a
    :class:`knowbot.language.adapt.AdaptedModel`), how many ``prompts`` the user read, what the robot
    said before and after (``robot``, its WAV files in ``reply_audio``) and the wall time it took."""
    model: Any
    prompts: int
    robot: list[str] = field(default_factory=list)
    reply_audio: list[str] = field(default_factory=list)
    seconds: float = 0.0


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
        model: an acoustic model directory or a speaker adaptation (``knowbot adapt``,
            :meth:`enroll`) for the recogniser; pocketsphinx's US English model by default.

    Raises:
        KnowbotError: espeak-ng missing, a ``model`` that is not a model or an adaptation.
    """

    def __init__(self, agent: Any, *, out_dir: str | Path | None = None, user_voice: str = "en-us",
                 robot_voice: str = "en-gb", play: bool = False, threshold: float = 0.4,
                 model: str | Path | None = None) -> None:
        from knowbot.language.speech import Recognizer, espeak_available

        if not espeak_available():
            raise KnowbotError("voice mode needs espeak-ng (Debian package espeak-ng)", field="--voice")
        self.agent = agent
        self.out_dir = Path(out_dir) if out_dir is not None else None
        if self.out_dir is not None:
            self.out_dir.mkdir(parents=True, exist_ok=True)
        self.user_voice, self.robot_voice = user_voice, robot_voice
        self.play = play
        self.threshold = float(threshold)
        self.recognizer = Recognizer(threshold=threshold, model=model)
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

    # ---- the speaker's voice ----------------------------------------------------------------------
    def enroll(self, out_dir: str | Path, prompts: list[str] | None = None, *, progress: bool | str = True,
               overwrite: bool = True, request: str | None = ENROLL_REQUEST,
               done: str | None = ENROLL_DONE) -> Enrollment:
        """The simulated user reads the enrollment prompts (espeak-ng with ``user_voice``, each padded with
        0.25 s of silence as the speech experiments pad theirs), the robot adapts its acoustic model to
        them (:func:`knowbot.language.adapt.adapt`, MAP) into ``out_dir`` and from then on recognises with
        it, on the grammars it had.

        Args:
            out_dir: the adaptation's directory (replaced when it is already an adaptation, unless not
                ``overwrite``).
            prompts: the sentences read (default :func:`knowbot.language.adapt.enrollment_prompts`, 150).
            progress: show the adaptation's progress on stderr (a string gives the title).
            request, done: what the robot says before and after (None: nothing).

        Raises:
            KnowbotError: the adaptation tools missing, ``out_dir`` not an adaptation (or one, without
                ``overwrite``), no prompt aligned.
        """
        from knowbot.language.adapt import adapt, enrollment_prompts
        from knowbot.language.speech import synthesize

        t0 = time.perf_counter()
        texts = list(prompts) if prompts is not None else enrollment_prompts()
        said = [request] if request else []
        audio = self.speak(said, prefix="enroll_request")
        pad = np.zeros(int(ENROLL_PAD_SECONDS * 16000), np.int16)
        recordings = [(np.concatenate([pad, np.asarray(synthesize(t, voice=self.user_voice)), pad]), t)
                      for t in texts]
        # the simulated user speaks with an espeak-ng voice: its accent, as `knowbot adapt --voice` records it
        model = adapt(recordings, out_dir, voice=self.recognizer.voice, overwrite=overwrite, accent=self.user_voice,
                      progress="enroll" if progress is True else progress)
        self.use_model(model.path)
        if done:
            said.append(done)
            audio += self.speak([done], prefix="enroll_done")
        return Enrollment(model, len(texts), said, audio, round(time.perf_counter() - t0, 2))

    def use_model(self, model: str | Path | None) -> None:
        """Reloads the recogniser with another acoustic model (None: pocketsphinx's own), keeping its
        grammars, the words added for them and the active grammar.
        \\raises KnowbotError when ``model`` is not a model or an adaptation."""
        from knowbot.language.speech import Recognizer

        old = self.recognizer
        new = Recognizer(threshold=self.threshold, model=model, voice=old.voice)
        for word, phones in old.added_words.items():
            new.add_word(word, phones)
        for name in old.grammars:
            new.add_grammar(name, old.grammar(name), activate=name == old.active)
        self.recognizer = new  # the names in _built stay valid: every grammar is in the new recogniser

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

    def speak(self, replies: list[str], *, prefix: str | None = None) -> list[str]:
        """Synthesises the robot's answers (WAV files in ``out_dir``, named after the utterance they answer
        or ``prefix``; the sound device with ``play``)."""
        from knowbot.language.speech import sound_device_available, speak, synthesize

        out = []
        for k, text in enumerate(replies):
            words = re.sub(r"\*[^*]*\*", "", text).strip()  # "*beep*" is a sound, not words
            if not words:
                continue
            path = self._path(f"{prefix or f'{self._n:03d}_robot'}_{k + 1}.wav")
            if path is not None:
                synthesize(words, path, voice=self.robot_voice)
                out.append(str(path))
            if self.play and sound_device_available():
                speak(words, voice=self.robot_voice)
        return out

    def _path(self, name: str) -> Path | None:
        return self.out_dir / name if self.out_dir is not None else None


def _speakable(lexicon: Any) -> Any:
    """The lexicon without the names a recogniser cannot hear: labels written with digits ("printer1",
    "printer 1"); the knowledge base gives each such label a spoken name too ("printer one")."""
    from knowbot.language.lexicon import is_speakable

    lx = copy.copy(lexicon)
    lx.entries = {t: e for t, e in lexicon.entries.items() if is_speakable(t)}
    return lx
