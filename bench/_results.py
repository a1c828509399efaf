"""What every benchmark does at the end: the machine in the document, the JSON file, the targets line."""
from __future__ import annotations

import json
import platform
import sys
from pathlib import Path
from typing import Any


def finish(name: str, doc: dict[str, Any], out: str | None) -> int:
    """Writes ``{"benchmark": name, "python", "machine", **doc}`` to ``out`` (when given), prints the
    targets met; returns the exit status (0)."""
    full = {"benchmark": name, "python": sys.version.split()[0], "machine": platform.machine(), **doc}
    if out:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(json.dumps(full, indent=2))
    print("targets met:", full.get("met"))
    return 0
