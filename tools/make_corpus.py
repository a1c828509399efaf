"""Writes knowbot/language/data/commands.yaml: the command corpus of the language experiments (Table 3.5).

Commands for the robot's behaviours, from templates filled with the built-in worlds' vocabulary (a fixed
seed, so the file is the same every time) plus hand-written variants. Each template marks its frame
elements as [Type:words]; the frame is the template's. Each command says which grammar context it is
spoken in (command, categorize, confirm, which_place: the PNP context places of §3.4.3).

    python tools/make_corpus.py [--out FILE]
"""
from __future__ import annotations

import argparse
import random
import re
from pathlib import Path

import yaml

PLACES = ["kitchen", "kitchenette", "meeting room", "corridor", "storage room", "restroom", "stairwell",
          "laboratory", "lab", "office", "living room", "bedroom", "bathroom", "hall"]
OBJECTS = ["socket", "plug", "cabinet", "book cabinet", "fire extinguisher", "recycle bin", "desk", "chair",
           "printer", "whiteboard", "plant", "coffee machine", "fridge", "microwave", "sink", "table", "sofa",
           "television", "bed", "lamp", "oven", "wardrobe", "bookshelf", "emergency door", "window", "door"]
THINGS = ["cup", "bottle", "book", "phone", "mug", "glass", "plate", "newspaper", "apple", "box", "bag",
          "keys", "pen", "remote", "folder", "laptop", "towel", "pillow"]
DEVICES = ["television", "lamp", "light", "printer", "coffee machine", "radio", "computer", "microwave"]
PEOPLE = ["luca", "maria", "john", "anna", "marco", "sara", "paolo", "linda"]
RELS = ["near", "next to", "close to", "in front of", "behind", "on the left of", "on the right of",
        "far from", "nearest to"]

# (frame, context, template); {p} place, {o} object, {o2} another object, {t} thing, {d} device,
# {n} a person's name, {r} a relation
TEMPLATES = [
    ("Motion", "command", "go [Goal:to the {p}]"),
    ("Motion", "command", "move [Goal:to the {o}]"),
    ("Motion", "command", "navigate [Goal:to the {p}]"),
    ("Motion", "command", "go [Goal:{r} the {o}]"),
    ("Motion", "command", "please go [Goal:to the {o} {r} the {o2}]"),
    ("Motion", "command", "walk [Manner:slowly] [Goal:to the {p}]"),
    ("Motion", "command", "robot go [Goal:into the {p}]"),
    ("Motion", "command", "move [Goal:towards the {o}] [Manner:quickly]"),
    ("Bringing", "command", "bring [Theme:the {t}] [Goal:to the {p}]"),
    ("Bringing", "command", "bring [Beneficiary:me] [Theme:the {t}]"),
    ("Bringing", "command", "take [Theme:the {t}] [Goal:to the {o}]"),
    ("Bringing", "command", "carry [Theme:the {t}] [Beneficiary:to {n}]"),
    ("Bringing", "command", "could [Agent:you] bring [Theme:the {t}] [Goal:to the {p}]"),
    ("Bringing", "command", "bring [Theme:the {t}] [Goal:{r} the {o}]"),
    ("Taking", "command", "take [Theme:the {t}]"),
    ("Taking", "command", "grab [Theme:the {t} {r} the {o}]"),
    ("Taking", "command", "pick up [Theme:the {t}]"),
    ("Taking", "command", "get [Theme:the {t}] [Source:from the {o}]"),
    ("Placing", "command", "put [Theme:the {t}] [Goal:on the {o}]"),
    ("Placing", "command", "place [Theme:the {t}] [Goal:in the {p}]"),
    ("Locating", "command", "find [Sought_entity:the {t}]"),
    ("Locating", "command", "look [Sought_entity:for the {t}] [Ground:in the {p}]"),
    ("Locating", "command", "search [Sought_entity:for {n}]"),
    ("Locating", "command", "find [Sought_entity:the {o}] [Ground:in the {p}]"),
    ("Cotheme", "command", "follow [Cotheme:me]"),
    ("Cotheme", "command", "follow [Cotheme:{n}]"),
    ("Cotheme", "command", "follow [Cotheme:me] [Goal:to the {p}]"),
    ("Cotheme", "command", "please follow [Cotheme:me] [Manner:slowly]"),
    ("Change_operational_state", "command", "turn [Operational_state:on] [Device:the {d}]"),
    ("Change_operational_state", "command", "switch [Operational_state:off] [Device:the {d}]"),
    ("Change_operational_state", "command", "activate [Device:the {d}]"),
    ("Closure", "command", "open [Container_portal:the door]"),
    ("Closure", "command", "close [Container_portal:the window]"),
    ("Perception_active", "command", "look [Phenomenon:at me]"),
    ("Perception_active", "command", "look [Phenomenon:at the {o}]"),
    ("Change_direction", "command", "turn [Direction:left]"),
    ("Change_direction", "command", "turn [Direction:right]"),
    ("Change_direction", "command", "turn [Direction:around]"),
    ("Memorize", "command", "memorize"),
    ("Memorize", "command", "memorize [Theme:this]"),
    ("Memorize", "command", "remember [Theme:the {o}]"),
    ("Forget", "command", "forget [Theme:the {o}]"),
    ("Forget", "command", "forget [Theme:the {o} {r} the {o2}]"),
    ("Update", "command", "update [Theme:the {o}]"),
    ("Home", "command", "go home"),
    ("Home", "command", "go back home"),
    ("Home", "command", "return home"),
    ("Get_closer", "command", "come closer"),
    ("Get_closer", "command", "get closer"),
    ("Get_closer", "command", "come here"),
    ("Stop", "command", "stop"),
    ("Stop", "command", "wait"),
    ("Stop", "command", "halt"),
    ("Yes", "confirm", "yes"),
    ("Yes", "confirm", "yes keep it"),
    ("Yes", "confirm", "correct"),
    ("No", "confirm", "no"),
    ("No", "confirm", "no remove it"),
    ("No", "confirm", "wrong"),
    ("Any", "which_place", "any"),
    ("Any", "which_place", "any one"),
    ("Any", "which_place", "it does not matter"),
    ("Specification", "which_place", "[Description:the one {r} the {o}]"),
    ("Specification", "which_place", "[Description:the {o} in the {p}]"),
    ("Being_in_category", "categorize", "[Item:this] is [Category:the {o}]"),
    ("Being_in_category", "categorize", "[Item:this] is [Category:a {o}]"),
    ("Being_in_category", "categorize", "[Item:it] is [Category:the {o}]"),
    ("Being_in_category", "categorize", "[Category:the {o}]"),
]

# Hand-written variants: the way people actually say things (politeness, fillers, other words).
VARIANTS = [
    ("Motion", "command", "robot could you please go [Goal:to the kitchen]"),
    ("Motion", "command", "hey robot go [Goal:to the meeting room] please"),
    ("Motion", "command", "i want you to go [Goal:to the fire extinguisher]"),
    ("Motion", "command", "go [Goal:to the socket close to the emergency door]"),
    ("Motion", "command", "please move [Goal:next to the printer]"),
    ("Motion", "command", "head [Goal:to the corridor]"),
    ("Motion", "command", "drive [Goal:into the storage room] [Manner:slowly]"),
    ("Motion", "command", "go [Goal:to the recycle bin in front of the desk]"),
    ("Motion", "command", "now go [Goal:to the bathroom]"),
    ("Motion", "command", "reach [Goal:the whiteboard]"),
    ("Motion", "command", "approach [Goal:the coffee machine]"),
    ("Bringing", "command", "please bring [Theme:the cup] [Goal:to the kitchen]"),
    ("Bringing", "command", "can [Agent:you] bring [Beneficiary:me] [Theme:a glass]"),
    ("Bringing", "command", "take [Theme:this book] [Goal:to the library]"),
    ("Bringing", "command", "bring [Theme:the newspaper] [Beneficiary:to maria]"),
    ("Bringing", "command", "fetch [Beneficiary:me] [Theme:the keys]"),
    ("Bringing", "command", "carry [Theme:the box] [Goal:into the storage room]"),
    ("Taking", "command", "grab [Theme:the bottle]"),
    ("Taking", "command", "please pick up [Theme:the pen]"),
    ("Taking", "command", "take [Theme:the mug on the table]"),
    ("Placing", "command", "put [Theme:the book] [Goal:on the table in the kitchen]"),
    ("Placing", "command", "put [Theme:it] [Goal:on the desk]"),
    ("Locating", "command", "where is the printer", None),
    ("Locating", "command", "find [Sought_entity:my phone]"),
    ("Locating", "command", "look [Sought_entity:for the keys] [Ground:in the living room]"),
    ("Locating", "command", "search [Ground:in the office] [Sought_entity:for the laptop]"),
    ("Cotheme", "command", "follow [Cotheme:me] please"),
    ("Cotheme", "command", "robot follow [Cotheme:me]"),
    ("Cotheme", "command", "come with [Cotheme:me]"),
    ("Cotheme", "command", "follow [Cotheme:that person]"),
    ("Change_operational_state", "command", "turn [Device:the light] [Operational_state:off]"),
    ("Change_operational_state", "command", "please switch [Operational_state:on] [Device:the television]"),
    ("Change_direction", "command", "please turn [Direction:left]"),
    ("Memorize", "command", "memorize [Theme:this object]"),
    ("Memorize", "command", "remember [Theme:this]"),
    ("Memorize", "command", "robot memorize"),
    ("Forget", "command", "forget [Theme:the cabinet in the meeting room]"),
    ("Forget", "command", "delete [Theme:the chair]"),
    ("Update", "command", "update [Theme:the position] of the printer", None),
    ("Home", "command", "go to your base"),
    ("Get_closer", "command", "come closer please"),
    ("Stop", "command", "stop please"),
    ("Stop", "command", "stop moving"),
    ("Yes", "confirm", "yeah"),
    ("Yes", "confirm", "that is right"),
    ("No", "confirm", "nope"),
    ("Any", "which_place", "whichever"),
    ("Specification", "which_place", "[Description:the one close to the emergency door]"),
    ("Being_in_category", "categorize", "[Item:this] is [Category:my desk]"),
    ("Being_in_category", "categorize", "[Item:that] is [Category:the fire extinguisher]"),
]

MARK = re.compile(r"\[([A-Za-z_]+):([^\]]+)\]")


def expand(template: str, rng: random.Random) -> str:
    o, o2 = rng.sample(OBJECTS, 2)
    return template.format(p=rng.choice(PLACES), o=o, o2=o2, t=rng.choice(THINGS), d=rng.choice(DEVICES),
                           n=rng.choice(PEOPLE), r=rng.choice(RELS))


def entry(frame: str, context: str, marked: str) -> dict:
    elements = [{"type": m.group(1), "text": m.group(2)} for m in MARK.finditer(marked)]
    text = MARK.sub(lambda m: m.group(2), marked)
    return {"text": text, "context": context, "frames": [{"name": frame, "elements": elements}]}


def corpus(seed: int = 0, per_template: int = 5) -> list[dict]:
    rng = random.Random(seed)
    out, seen = [], set()
    for frame, context, template in TEMPLATES:
        n = per_template if "{" in template else 1
        for _ in range(n):
            e = entry(frame, context, expand(template, rng))
            if e["text"] not in seen:
                seen.add(e["text"])
                out.append(e)
    for v in VARIANTS:
        frame, context, marked = v[:3]
        if len(v) > 3:  # a variant whose frame elements are not marked: skip (kept for reading)
            continue
        e = entry(frame, context, marked)
        if e["text"] not in seen:
            seen.add(e["text"])
            out.append(e)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "knowbot" / "language" / "data" / "commands.yaml"))
    a = ap.parse_args()
    doc = {"about": "Commands for the robot's behaviours (tools/make_corpus.py): templates filled with the "
                    "built-in worlds' vocabulary, seed 0, and hand-written variants.",
           "commands": corpus()}
    Path(a.out).write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=120))
    print(f"{len(doc['commands'])} commands -> {a.out}")


if __name__ == "__main__":
    main()
