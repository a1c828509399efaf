"""A robot's primitive catalogue: the functions an Instruction Graph may call, their parameter types and
the values each type admits (thesis §4.2.1: on a manipulator ``set_arm_angle`` takes an *Arm* in
{left, right} and an *Angle* in a range).

The catalogue is a JSON file::

    {"robot": "baxter",
     "types": {"Arm": {"values": ["left", "right"]},
               "Angle": {"min": 0, "max": 180, "unit": "degrees"},
               "Count": {"min": 1, "max": 10, "integer": true},
               "Message": {"text": true, "max_length": 60}},
     "primitives": {"set_arm_angle": {"kind": "action", "params": [["arm", "Arm"], ["angle", "Angle"]],
                                      "says": "set my {arm} arm to {angle} degrees"},
                    "detect_landmark": {"kind": "sensing", "params": [["landmark", "Landmark"]]}}}

``kind`` is ``action`` (Do, DoUntil) or ``sensing`` (a boolean for Conditional and Loop); ``says`` is
what the robot tells the user when it demonstrates the step.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from knowbot.errors import KnowbotError

DATA = Path(__file__).resolve().parent / "data"
BAXTER = DATA / "baxter_primitives.json"


def check_object(raw: Any, allowed: Iterable[str], what: str, *, path: str | None, field: str | None) -> dict:
    """``raw`` as a JSON object with no keys but ``allowed``. \\raises KnowbotError naming the entry."""
    if not isinstance(raw, dict):
        raise KnowbotError(f"{what} is a JSON object", path=path, field=field)
    bad = set(raw) - set(allowed)
    if bad:
        raise KnowbotError(f"unknown keys {sorted(bad)}", path=path, field=field)
    return raw


@dataclass(frozen=True)
class ParamType:
    """The values a parameter type admits: a finite set, a numeric range, or text.

    Attributes:
        name: the type's name (``Arm``).
        values: the admitted values when the type is finite, else None.
        minimum, maximum: the range of a numeric type (inclusive).
        integer: a numeric type admits integers only.
        text: the type is free text (non-empty, at most ``max_length`` characters).
        unit: a unit shown to users (``degrees``).
    """
    name: str
    values: tuple[Any, ...] | None = None
    minimum: float | None = None
    maximum: float | None = None
    integer: bool = False
    text: bool = False
    max_length: int = 200
    unit: str = ""

    def problem(self, value: Any) -> str | None:
        """Why ``value`` is not of this type, or None when it is."""
        if self.values is not None:
            if isinstance(value, bool) or value not in self.values:
                return f"{value!r} is not a {self.name} (one of {', '.join(map(str, self.values))})"
            return None
        if self.text:
            if not isinstance(value, str) or not value.strip():
                return f"{value!r} is not a {self.name} (non-empty text)"
            if len(value) > self.max_length:
                return f"a {self.name} has at most {self.max_length} characters, this one {len(value)}"
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return f"{value!r} is not a {self.name} (a number)"
        if self.integer and not float(value).is_integer():
            return f"{value!r} is not a {self.name} (an integer)"
        lo = -math.inf if self.minimum is None else self.minimum
        hi = math.inf if self.maximum is None else self.maximum
        if not lo <= value <= hi:
            return f"{value!r} is outside {self.name}'s range [{self.minimum:g}, {self.maximum:g}]"
        return None

    def parse(self, word: str) -> Any:
        """Reads a value typed by a user (``"80"``, ``"left"``). \\raises KnowbotError when it is not of the type."""
        value: Any = word
        if self.values is not None:
            for v in self.values:
                if str(v).lower() == word.lower():
                    value = v
                    break
        elif not self.text:
            try:
                value = int(word) if self.integer else float(word)
            except ValueError:
                raise KnowbotError(f"{word!r} is not a {self.name} (a number)") from None
            if isinstance(value, float) and value.is_integer():
                value = int(value)
        p = self.problem(value)
        if p:
            raise KnowbotError(p)
        return value

    def describe(self) -> str:
        if self.values is not None:
            return "{" + ", ".join(map(str, self.values)) + "}"
        if self.text:
            return f"text (at most {self.max_length} characters)"
        kind = "integer" if self.integer else "number"
        return f"{kind} in [{self.minimum:g}, {self.maximum:g}]" + (f" {self.unit}" if self.unit else "")


@dataclass(frozen=True)
class Primitive:
    """One function of the robot: ``kind`` ``action`` or ``sensing``, parameters as (name, type) pairs."""
    name: str
    kind: str
    params: tuple[tuple[str, str], ...]
    says: str = ""

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(n for n, _ in self.params)

    def sentence(self, params: Mapping[str, Any]) -> str:
        """What the robot says when it performs this primitive with these parameters."""
        text = self.says or (self.name.replace("_", " ") + "".join(f" {params.get(n, '?')}" for n in self.param_names))
        try:
            return text.format(**{n: _show(params.get(n, "?")) for n in self.param_names})
        except (KeyError, IndexError, ValueError):
            return text


def _show(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


@dataclass(frozen=True)
class Catalogue:
    """A robot's primitives and parameter types.

    Example::

        cat = Catalogue.load()                       # the Baxter-like catalogue shipped with knowbot
        cat.check_params("set_arm_angle", {"arm": "left", "angle": 80})
    """
    robot: str
    types: Mapping[str, ParamType]
    primitives: Mapping[str, Primitive]
    path: str | None = field(default=None, compare=False)

    @classmethod
    def load(cls, path: str | Path | None = None) -> "Catalogue":
        """Reads a catalogue (the shipped Baxter-like one by default). \\raises KnowbotError on a bad file."""
        p = Path(path) if path is not None else BAXTER
        try:
            doc = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise KnowbotError(f"cannot read the primitive catalogue ({e})", path=str(p)) from None
        return cls.from_dict(doc, path=str(p))

    @classmethod
    def from_dict(cls, doc: Any, path: str | None = None) -> "Catalogue":
        """Builds a catalogue from its JSON form. \\raises KnowbotError naming the bad entry."""
        check_object(doc, ("robot", "types", "primitives", "description"), "a catalogue", path=path, field=None)
        types: dict[str, ParamType] = {}
        for name, t in (doc.get("types") or {}).items():
            fld = f"types.{name}"
            check_object(t, ("values", "min", "max", "integer", "text", "max_length", "unit"), "a type",
                         path=path, field=fld)
            if "values" in t:
                if not isinstance(t["values"], list) or not t["values"]:
                    raise KnowbotError("'values' is a non-empty list", path=path, field=fld)
                types[name] = ParamType(name, values=tuple(t["values"]), unit=str(t.get("unit", "")))
            elif t.get("text"):
                types[name] = ParamType(name, text=True, max_length=int(t.get("max_length", 200)))
            else:
                lo, hi = t.get("min"), t.get("max")
                if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (lo, hi)) or lo > hi:
                    raise KnowbotError("a numeric type has 'min' <= 'max' (or 'values', or 'text': true)",
                                       path=path, field=fld)
                types[name] = ParamType(name, minimum=lo, maximum=hi, integer=bool(t.get("integer", False)),
                                        unit=str(t.get("unit", "")))
        prims: dict[str, Primitive] = {}
        for name, pr in (doc.get("primitives") or {}).items():
            fld = f"primitives.{name}"
            check_object(pr, ("kind", "params", "says", "description"), "a primitive", path=path, field=fld)
            kind = pr.get("kind", "action")
            if kind not in ("action", "sensing"):
                raise KnowbotError(f"kind is 'action' or 'sensing', not {kind!r}", path=path, field=fld)
            params = []
            for item in pr.get("params", []):
                if not (isinstance(item, list) and len(item) == 2 and all(isinstance(x, str) for x in item)):
                    raise KnowbotError("params is a list of [name, type] pairs", path=path, field=fld)
                if item[1] not in types:
                    raise KnowbotError(f"parameter {item[0]!r} has unknown type {item[1]!r}", path=path, field=fld)
                params.append((item[0], item[1]))
            if len({n for n, _ in params}) != len(params):
                raise KnowbotError("two parameters share a name", path=path, field=fld)
            prims[name] = Primitive(name, kind, tuple(params), str(pr.get("says", "")))
        if not prims:
            raise KnowbotError("the catalogue has no primitives", path=path)
        return cls(str(doc.get("robot", "robot")), types, prims, path)

    def primitive(self, name: str) -> Primitive:
        """The primitive called ``name``. \\raises KnowbotError naming the known ones when it is not there."""
        p = self.primitives.get(name)
        if p is None:
            raise KnowbotError(f"{self.robot} has no primitive {name!r} (known: {', '.join(sorted(self.primitives))})")
        return p

    def check_params(self, name: str, params: Mapping[str, Any]) -> None:
        """Checks a call's parameters: every one given, none unknown, each of its type.
        \\raises KnowbotError naming the parameter."""
        prim = self.primitive(name)
        missing = [n for n in prim.param_names if n not in params]
        if missing:
            raise KnowbotError(f"{name} needs {', '.join(missing)}")
        extra = [n for n in params if n not in prim.param_names]
        if extra:
            raise KnowbotError(f"{name} has no parameter {', '.join(map(repr, extra))} "
                               f"(its parameters: {', '.join(prim.param_names) or 'none'})")
        for n, t in prim.params:
            p = self.types[t].problem(params[n])
            if p:
                raise KnowbotError(f"{name}: {n}: {p}")

    def param_type(self, name: str, param: str) -> ParamType:
        """The type of one parameter of a primitive."""
        for n, t in self.primitive(name).params:
            if n == param:
                return self.types[t]
        raise KnowbotError(f"{name} has no parameter {param!r}")

    def positional(self, name: str, values: Sequence[Any]) -> dict[str, Any]:
        """Parameters given in order (``["left", 80]``) as a dict. \\raises KnowbotError on a wrong count."""
        names = self.primitive(name).param_names
        if len(values) != len(names):
            raise KnowbotError(f"{name} takes {len(names)} parameter(s) ({', '.join(names) or 'none'}), "
                               f"got {len(values)}")
        return dict(zip(names, values))
