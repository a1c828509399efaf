"""Writing Graphviz text to a file: ``.dot`` as it is, ``.svg`` / ``.png`` / ``.pdf`` through ``dot``
(shared by the renderers of plans and of instruction graphs)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from knowbot.errors import KnowbotError


def quote(s: str) -> str:
    """A Graphviz double-quoted string."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def write_graph(text: str, path: str | Path) -> Path:
    """Writes dot ``text`` to ``path`` in the format its suffix names.

    Raises:
        KnowbotError: an unknown suffix, ``dot`` missing or failing, the file not writable.
    """
    p = Path(path)
    fmt = p.suffix.lower().lstrip(".")
    if fmt in ("dot", "gv"):
        try:
            p.write_text(text, encoding="utf-8")
        except OSError as e:
            raise KnowbotError(f"cannot write: {e.strerror or e}", path=str(p)) from None
        return p
    if fmt not in ("svg", "png", "pdf"):
        raise KnowbotError(f"unknown output format {p.suffix!r}: use .dot, .svg or .png", path=str(p))
    exe = shutil.which("dot")
    if exe is None:
        raise KnowbotError("Graphviz 'dot' is not installed (apt-get install graphviz); write a .dot file instead",
                           path=str(p))
    try:
        r = subprocess.run([exe, f"-T{fmt}", "-o", str(p)], input=text.encode("utf-8"), capture_output=True,
                           timeout=120)
    except subprocess.TimeoutExpired:
        raise KnowbotError("Graphviz 'dot' took more than 120 s", path=str(p)) from None
    if r.returncode != 0:
        raise KnowbotError(f"Graphviz 'dot' failed: {r.stderr.decode(errors='replace').strip()}", path=str(p))
    return p
