"""A deadline for a whole answer: `within(seconds, what, fn)` runs `fn` in a worker thread
and stops waiting at the deadline, so an HTTP server that drips a byte a second (each
read within its own timeout) still costs at most `seconds`. The thread is a daemon: it
ends with its socket, or with the process."""

from __future__ import annotations

import threading
from typing import Any

from osdag.llm.backends import LLMError

__all__ = ["within"]


def within(seconds: float, what: str, fn):
    """`fn()` in a worker thread, waited for at most `seconds`: its result, or its
    exception re-raised here; LLMError (`what` did not answer) past the deadline."""
    box: dict[str, Any] = {}

    def run():
        try:
            box["value"] = fn()
        except BaseException as e:  # noqa: BLE001 — handed to the caller's thread
            box["error"] = e

    t = threading.Thread(target=run, name="osdag-answer", daemon=True)
    t.start()
    t.join(seconds)
    if t.is_alive():
        raise LLMError(f"{what} did not answer within {seconds:g} s (the timeout bounds the whole "
                       f"answer; --timeout or OSDAG_LLM_TIMEOUT sets it)")
    if "error" in box:
        raise box["error"]
    return box["value"]
