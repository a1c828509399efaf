"""The one SWI-Prolog engine, on a dedicated thread fed by a queue (DESIGN.md build notes).

pyswip is not thread-safe and every Python thread that touches it leaks a Prolog engine, so exactly one
thread ever calls Prolog: :class:`PrologEngine` starts it, initialises Prolog there and runs requests
from a queue. Requests and replies cross the boundary as **JSON text** handed to Prolog as a *string*
and parsed there by ``library(http/json)``: user words and labels arrive as JSON strings, never as
Prolog source, so no label or utterance can run Prolog code.
"""
from __future__ import annotations

import ctypes
import json
import queue
import threading
from concurrent.futures import Future
from pathlib import Path
from typing import Any

from knowbot.errors import KnowbotError

def _prolog_dir() -> Path:
    """prolog/ of the source tree (editable installs), else the copy installed inside the package."""
    here = Path(__file__).resolve()
    for d in (here.parents[2] / "prolog", here.parents[1] / "prolog"):
        if (d / "knowbot_api.pl").is_file():
            return d
    raise KnowbotError(f"the knowledge base's Prolog files (knowbot_api.pl) are not in {here.parents[2] / 'prolog'} "
                       f"or {here.parents[1] / 'prolog'}: reinstall knowbot")


PROLOG_DIR = _prolog_dir()


class PrologEngine:
    """The process's Prolog engine. Use :func:`engine` to get it; it starts on first use.

    Only :meth:`call` crosses to Prolog: it sends one JSON request to ``knowbot_api:handle/2`` and
    returns the decoded JSON reply. A reply ``{"error": ...}`` raises :class:`KnowbotError`.
    """

    def __init__(self) -> None:
        self._queue: queue.SimpleQueue = queue.SimpleQueue()
        self._ready: Future = Future()
        self._thread = threading.Thread(target=self._serve, name="knowbot-prolog", daemon=True)
        self._thread.start()
        self._ready.result()  # re-raises a start-up failure here

    # -- the Prolog thread -------------------------------------------------------------------
    def _serve(self) -> None:
        try:
            self._start()
        except BaseException as e:  # reported to the caller of __init__
            self._ready.set_exception(KnowbotError(f"SWI-Prolog could not start through pyswip: {e}"))
            return
        self._ready.set_result(True)
        while True:
            text, fut = self._queue.get()
            if fut.set_running_or_notify_cancel():
                try:
                    fut.set_result(self._call_now(text))
                except BaseException as e:
                    fut.set_exception(e)

    def _start(self) -> None:
        import atexit
        import sys

        exit_before = sys.exit
        import pyswip  # noqa: F401  (initialises Prolog in this thread)
        from pyswip import core

        # pyswip replaces sys.exit and registers a PL_cleanup at exit that runs on the main thread,
        # not this one (and prints a warning); the process's exit frees everything anyway.
        sys.exit = exit_before
        atexit.unregister(core.cleanupProlog)

        self._core = core
        lib = core._lib
        self._get_nchars = lib.PL_get_nchars
        self._get_nchars.argtypes = [ctypes.c_size_t, ctypes.POINTER(ctypes.c_size_t),
                                     ctypes.POINTER(ctypes.c_char_p), ctypes.c_uint]
        self._get_nchars.restype = ctypes.c_int
        self._put_chars = lib.PL_put_chars
        self._put_chars.argtypes = [ctypes.c_size_t, ctypes.c_int, ctypes.c_size_t, ctypes.c_char_p]
        self._put_chars.restype = ctypes.c_int
        self._rep_utf8 = core.REP_UTF8
        self._pl_string = core.PL_STRING
        self._pl_atom = core.PL_ATOM
        self._cvt = core.CVT_STRING | core.CVT_ATOM | core.REP_UTF8
        # consult the API module (it loads the rest of prolog/)
        pred = core.PL_predicate(b"consult", 1, b"user")
        fid = core.PL_open_foreign_frame()
        t = core.PL_new_term_refs(1)
        path = str(PROLOG_DIR / "knowbot_api.pl").encode()
        self._put_chars(t, self._pl_atom | self._rep_utf8, len(path), path)
        ok = core.PL_call_predicate(None, core.PL_Q_CATCH_EXCEPTION, pred, t)
        core.PL_discard_foreign_frame(fid)
        if not ok:
            raise RuntimeError(f"consulting {PROLOG_DIR / 'knowbot_api.pl'} failed")
        self._handle = core.PL_predicate(b"handle", 2, b"knowbot_api")

    def _call_now(self, text: bytes) -> bytes:
        core = self._core
        fid = core.PL_open_foreign_frame()
        try:
            t = core.PL_new_term_refs(2)
            self._put_chars(t, self._pl_string | self._rep_utf8, len(text), text)
            if not core.PL_call_predicate(None, core.PL_Q_CATCH_EXCEPTION, self._handle, t):
                raise KnowbotError("the knowledge base failed to answer (knowbot_api:handle/2 failed)")
            n = ctypes.c_size_t()
            s = ctypes.c_char_p()
            if not self._get_nchars(t + 1, ctypes.byref(n), ctypes.byref(s), self._cvt):
                raise KnowbotError("the knowledge base answered something that is not text")
            return ctypes.string_at(s, n.value)
        finally:
            core.PL_discard_foreign_frame(fid)

    # -- any thread --------------------------------------------------------------------------
    def call(self, op: str, **args: Any) -> Any:
        """Sends ``{"op": op, ...args}`` and returns the reply's ``result``."""
        request = json.dumps({"op": op, **args}, ensure_ascii=False, allow_nan=False).encode("utf-8")
        if threading.current_thread() is self._thread:
            reply = self._call_now(request)
        else:
            fut: Future = Future()
            self._queue.put((request, fut))
            reply = fut.result()
        doc = json.loads(reply.decode("utf-8"))
        if "error" in doc:
            err = doc["error"]
            raise KnowbotError(err.get("message", str(err)), path=err.get("path"), field=err.get("field"))
        return doc.get("result")


_ENGINE: PrologEngine | None = None
_ENGINE_LOCK = threading.Lock()


def engine() -> PrologEngine:
    """The process's Prolog engine (the one global mutable state DESIGN.md allows)."""
    global _ENGINE
    with _ENGINE_LOCK:
        if _ENGINE is None:
            _ENGINE = PrologEngine()
        return _ENGINE
