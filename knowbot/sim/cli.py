"""``knowbot demo`` (the scripted tour) and ``knowbot chat`` (the robot driven from the keyboard)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError


def register(sub: Any, parser_class: type) -> None:
    d = sub.add_parser("demo", help="the scripted guided tour on a simulated robot (transcript and pictures)",
                       description="Runs the scripted tour: follow me, tagging objects with the laser pointer "
                                   "(a kept conflict, a replaced one, a specialisation), go-to commands with "
                                   "a clarification; prints the transcript, writes the pictures.")
    d.add_argument("--world", default="office", help="office, home or a world file (default office)")
    d.add_argument("--out", default="out/tour", help="folder for transcript.txt, tour_map.png, knowledge/")
    d.add_argument("--seed", type=int, default=0)
    d.add_argument("--voice", action="store_true",
                   help="spoken: the user's lines synthesised by espeak-ng and recognised by pocketsphinx on the "
                        "grammars of the active contexts, the robot's answers synthesised (WAVs in OUT/voice)")
    _model_options(d, "OUT/voice_model")
    d.add_argument("--json", action="store_true")
    d.set_defaults(func=_demo)
    c = sub.add_parser("chat", help="talk to the simulated robot from the keyboard",
                       description="The robot of the demo, driven by the person at the keyboard: type commands "
                                   "('follow me', 'go to the kitchen', 'memorize'...). '/point LABEL' points the "
                                   "laser at a world object, '/walk LABEL' walks there (the robot follows when "
                                   "told), '/where' prints the poses, '/quit' ends. The world knowledge is saved "
                                   "on exit and loaded on the next start.")
    c.add_argument("--world", default="office", help="office, home or a world file (default office)")
    c.add_argument("--kb", default="out/chat_knowledge", help="where the world knowledge is kept")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--voice", action="store_true",
                   help="spoken: a line naming a WAV file (a microphone recording) is recognised by pocketsphinx "
                        "on the grammars of the active contexts; the robot answers aloud (the sound device when "
                        "there is one) and in WAV files in --voice-out")
    c.add_argument("--voice-out", default="out/chat_voice", help="where the robot's spoken answers are written")
    _model_options(c, "VOICE_OUT/voice_model")
    c.set_defaults(func=_chat)


def _model_options(p: Any, where: str) -> None:
    g = p.add_mutually_exclusive_group()
    g.add_argument("--enroll", action="store_true",
                   help="with --voice: the simulated user (espeak-ng en-us) first reads the 150 enrollment prompts "
                        f"and the robot adapts its acoustic model to that voice (MAP, about 15 s; written to {where}, "
                        "made again on every run)")
    g.add_argument("--voice-model", metavar="DIR",
                   help="with --voice: recognise with this acoustic model or speaker adaptation (knowbot adapt)")


def _check_voice_options(args: argparse.Namespace) -> None:
    for flag, given in (("--enroll", args.enroll), ("--voice-model", args.voice_model is not None)):
        if given and not args.voice:
            raise KnowbotError("needs --voice", field=flag)
    if args.voice_model is not None:  # a bad directory is reported before the tour starts
        from knowbot.language.adapt import model_settings

        model_settings(args.voice_model)


def _world(name: str) -> Any:
    from knowbot.sim import WORLDS, world_path

    return world_path(name) if name in WORLDS and not Path(name).exists() else name


def _demo(args: argparse.Namespace) -> int:
    from knowbot.cli import emit
    from knowbot.progress import Progress
    from knowbot.sim.tour import run_tour

    _check_voice_options(args)
    prog = Progress("demo tour", delay=1.0)
    r = run_tour(_world(args.world), seed=args.seed, out=args.out, progress=prog.step, voice=args.voice,
                 enroll=args.enroll, voice_model=args.voice_model)
    doc = {"world": r.world, "commands": r.commands, "wall_seconds": round(r.wall_seconds, 2),
           "sim_seconds": round(r.sim_seconds, 1), "learned": r.learned, "outputs": r.outputs,
           "turns": [{"user": t.user, "robot": t.robot, "time": t.sim_time, "note": t.note}
                     | ({"heard": t.heard, "confidence": round(t.confidence, 3)} if t.heard is not None else {})
                     for t in r.turns]}
    heard = ""
    if args.voice:
        doc["heard_as_said"] = r.heard_as_said
        doc["voice_model"] = r.enrollment["model"] if r.enrollment else args.voice_model
        heard = f"; {r.heard_as_said} of {r.commands} utterances recognised word for word"
        if r.enrollment:
            doc["enrollment"] = r.enrollment
            heard += f" after enrollment ({r.enrollment['seconds']:.0f} s, model in {r.enrollment['model']})"
        elif args.voice_model:
            heard += f" with the acoustic model {args.voice_model}"
    text = (r.transcript() + f"\n\n{r.commands} commands in {r.wall_seconds:.1f} s of wall time "
            f"({r.sim_seconds:.0f} s simulated){heard}; learned {len(r.learned)} objects:\n"
            + "\n".join(f"  {x['label']:22s} {x['concept']:18s} ({x['true_object']}, {x['error_m']:.2f} m off)"
                        for x in r.learned)
            + "\noutputs: " + ", ".join(r.outputs.values()))
    emit(doc, args.json, text)
    return 0


def _chat(args: argparse.Namespace) -> int:
    from knowbot.sim.tour import Tour

    _check_voice_options(args)
    tour = Tour(_world(args.world), seed=args.seed, kb_dir=args.kb, voice=args.voice, voice_dir=args.voice_out,
                voice_model=args.voice_model)
    if args.enroll:
        print("(the simulated user reads the enrollment prompts; the robot adapts to that voice)", flush=True)
        try:
            e = tour.enroll(Path(args.voice_out) / "voice_model")
        except BaseException:
            tour.kb.close()
            raise
        for r in e["robot"]:
            print(f"ROBOT: {r}")
        print(f"(adapted on {e['aligned']} of {e['prompts']} sentences in {e['seconds']:.0f} s: {e['model']})")
    known = len([i for i in tour.kb.instances() if tour.kb.concept(i["concept"])["top"] == "Object"
                 and not tour.kb.is_a(i["concept"], "Person")])
    print(f"knowbot chat: {args.world}; the robot knows {known} objects. Type a command, /help, or /quit.")
    try:
        for line in sys.stdin:
            text = line.strip()
            if text in ("/quit", "/exit"):
                break
            if text == "/help":
                print("commands: follow me, stop, memorize (then /point LABEL and 'this is the ...'), "
                      "go to the ..., forget the ..., go home; /walk LABEL, /point LABEL, /where, /quit")
                continue
            if text.startswith("/point "):
                try:
                    tour.user.point_at(text.split(None, 1)[1])
                    print("(you point the laser at it)")
                except KnowbotError as e:
                    print(f"({e})")
                continue
            if text.startswith("/walk "):
                try:
                    if tour.user.stand_near(text.split(None, 1)[1]):
                        for _ in range(3000):
                            tour.sim.tick()
                            tour.agent.run_until_waiting()
                            if not tour.user.person.path:
                                break
                    print(f"(you are at {tour.user.position[0]:.1f}, {tour.user.position[1]:.1f})")
                except KnowbotError as e:
                    print(f"({e})")
                continue
            if text == "/where":
                x, y, th = tour.sim.robot.pose
                print(f"(robot at {x:.1f}, {y:.1f}; you at {tour.user.position[0]:.1f}, {tour.user.position[1]:.1f})")
                continue
            if tour.voice is not None and text.lower().endswith(".wav"):
                try:
                    h = tour.voice.hear(text)
                except KnowbotError as e:
                    print(f"({e})")
                    continue
                print(f"(heard: {h.text!r}, confidence {h.confidence:.2f})" if h.text
                      else f"(nothing understood: {h.reason or 'rejected'})")
                replies = h.replies
            else:
                replies = tour.agent.hear(text)
                if tour.voice is not None:
                    tour.voice.speak(replies)
            for r in replies:
                print(f"ROBOT: {r}")
            tour.user.stop_pointing() if not tour.agent.state.waiting else None
            sys.stdout.flush()
    finally:
        tour.kb.save(args.kb)
        print(f"(the world knowledge is saved in {args.kb})")
        tour.kb.close()
    return 0
