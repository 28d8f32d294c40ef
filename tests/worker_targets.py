"""Objects for the worker tests to host (imported in the worker process, so they live in
a module of their own): an echo that can crash on request, and a stand-in for the
embedded model's session that answers without a model."""

from __future__ import annotations

import ctypes
import json
import os
import signal
import time


class Echo:
    def __init__(self, tag: str = "echo"):
        self.tag = tag
        self.calls = 0

    def info(self):
        return {"pid": os.getpid(), "tag": self.tag}

    def echo(self, x, *, twice: bool = False):
        self.calls += 1
        return {"x": [x, x] if twice else x, "calls": self.calls, "pid": os.getpid()}

    def segfault(self):
        ctypes.string_at(0)  # a real fault in native code: reading address 0

    def kill(self, sig: int = signal.SIGKILL):
        os.kill(os.getpid(), sig)

    def sleep(self, seconds: float):
        time.sleep(seconds)
        return seconds

    def fail(self, message: str):
        raise ValueError(message)

    def unsendable(self):
        return lambda: None  # a result that does not pickle


class FakeSession:
    """The surface of `osdag.llm.embedded.LlamaSession` the backend uses, with canned
    answers: a prompt that contains CRASH dies of SIGSEGV inside `decode`."""

    def __init__(self, path: str, n_ctx: int = 4096, threads: int = 1):
        with open(path, "rb") as f:
            if f.read(4) != b"GGUF":
                raise ValueError(f"not a GGUF file: {path}")
        self.path = path

    def info(self):
        return {"path": self.path, "pid": os.getpid(), "extra_bufts": False, "load_seconds": 0.0}

    def chat_tokens(self, messages):
        return list(json.dumps(messages).encode("utf-8"))

    def decode(self, prompt, schema, *, temperature=0.0, seed=0, max_tokens=768):
        if b"CRASH" in bytes(prompt):
            ctypes.string_at(0)
        answer = os.environ.get("FAKE_SESSION_ANSWER", "{}")
        return {"text": answer, "generated": len(answer), "evaluated": len(prompt), "error": None}

    def pid(self):
        return os.getpid()


def sweep_job(context, row):
    """A sweep job (osdag.sweep.backends): the row's square; the worker process dies on
    the row `context["crash"]`, as a crash in native code would end it."""
    if row["row"] == context.get("crash"):
        os._exit(3)
    time.sleep(context.get("sleep", 0.0))
    return {"square": row["row"] ** 2}
