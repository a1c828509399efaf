"""A progress display for long operations, on stderr, only when it helps.

Lines appear once the operation has run for more than ``delay`` seconds (so quick runs stay quiet),
and only on a terminal unless ``KNOWBOT_PROGRESS=1`` forces them (``0`` silences them).
"""
from __future__ import annotations

import os
import sys
import time
from typing import TextIO


class Progress:
    """Reports steps of a long operation.

    Args:
        title: what is running, e.g. ``"map build intel.png"``.
        total: number of steps, if known.
        delay: seconds before the first line is shown.
        stream: where to write (stderr by default).
    """

    def __init__(self, title: str, total: int | None = None, *, delay: float = 1.0,
                 stream: TextIO | None = None) -> None:
        self.title = title
        self.total = total
        self.delay = delay
        self.stream = stream if stream is not None else sys.stderr
        forced = os.environ.get("KNOWBOT_PROGRESS")
        if forced is not None:
            self.enabled = forced not in ("0", "")
        else:
            self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.perf_counter()
        self.done = 0
        self._pending: list[str] = []
        self._shown = False

    def step(self, name: str) -> None:
        """Marks one step as finished."""
        self.done += 1
        elapsed = time.perf_counter() - self.start
        count = f"{self.done}/{self.total}" if self.total else str(self.done)
        line = f"[{self.title}] {count} {name} ({elapsed:.1f} s)"
        if not self.enabled:
            return
        if not self._shown and elapsed < self.delay:
            self._pending.append(line)
            return
        if not self._shown:
            self._shown = True
            for old in self._pending:
                print(old, file=self.stream)
            self._pending.clear()
        print(line, file=self.stream, flush=True)
