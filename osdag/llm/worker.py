"""A worker process that hosts one object and runs its methods on request.

Native code (llama.cpp) can die in ways Python cannot catch: a segmentation fault, an
illegal instruction, a general protection fault in a CPU feature the machine reports
but does not allow. Run in this process, that takes the command line (or the test
suite) down with it. So the object that owns the native state runs in a child process
instead, and the parent talks to it over a pair of pipes:

    host = worker.host("osdag.llm.embedded:LlamaSession", (path, 4096, 2, 0))
    tokens = host.call("chat_tokens", messages)      # runs LlamaSession.chat_tokens there

* The host is generic: `target` is `"module:Class"`, built in the child with `args`;
  every public method of that class is an operation, called by name with plain
  picklable arguments and returning a plain picklable result. Adding an operation is
  adding a method to the class; nothing here changes.
* One worker per (target, args), kept between calls (the model loads once) and
  replaced after it dies: a crash becomes `WorkerDied` (with the signal's name), a
  request past its time limit becomes `WorkerTimeout` (and the worker is killed), and
  the next call starts a fresh worker.
* An exception raised by an operation comes back as that exception (when it pickles;
  otherwise as `WorkerError` with its type and message); the worker lives on.
* The worker exits when the parent does: its requests pipe closes (end of file), and a
  watchdog thread notices when its parent process is gone while a request runs.

Requests and replies are pickled, with an 8-byte length in front, on pipes private to
the two processes (never on stdout/stderr, which native code may write to). The child
runs `python -m osdag.llm.worker` with the parent's `sys.path`, so it imports exactly
what the parent would. POSIX only (pipes with `select`).
"""

from __future__ import annotations

import atexit
import importlib
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any

__all__ = ["Worker", "WorkerDied", "WorkerError", "WorkerTimeout", "host", "close_all"]

_HEADER = struct.Struct("!Q")


class WorkerDied(RuntimeError):
    """The worker process ended while (or before) answering: `how` says how, in words
    ("died of SIGSEGV (segmentation fault)", "exited with status 3"); `stderr` is the
    end of what it wrote to stderr."""

    def __init__(self, how: str, *, returncode: int | None = None, stderr: str = ""):
        super().__init__(how)
        self.how = how
        self.returncode = returncode
        self.stderr = stderr


class WorkerTimeout(RuntimeError):
    """A request took longer than its limit; the worker was killed."""


class WorkerError(RuntimeError):
    """An operation raised an exception that could not be sent back as itself."""


# -- framing ---------------------------------------------------------------------------


def _write(fd: int, obj: Any) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    buf = memoryview(_HEADER.pack(len(data)) + data)
    while buf:
        n = os.write(fd, buf)
        buf = buf[n:]


def _read_exact(fd: int, n: int, deadline: float | None) -> bytes:
    parts: list[bytes] = []
    while n:
        if deadline is not None:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                raise TimeoutError
        chunk = os.read(fd, min(n, 1 << 20))
        if not chunk:
            raise EOFError
        parts.append(chunk)
        n -= len(chunk)
    return b"".join(parts)


def _read(fd: int, deadline: float | None = None) -> Any:
    (size,) = _HEADER.unpack(_read_exact(fd, _HEADER.size, deadline))
    return pickle.loads(_read_exact(fd, size, deadline))


def _describe_exit(code: int | None) -> str:
    if code is None:
        return "stopped answering"
    if code < 0:
        try:
            sig = signal.Signals(-code)
            text = signal.strsignal(sig) or ""
            return f"died of {sig.name}" + (f" ({text.lower()})" if text else "")
        except ValueError:
            return f"died of signal {-code}"
    return f"exited with status {code}"


def _picklable(exc: BaseException) -> BaseException:
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001 — any failure to round-trip: send words instead
        return WorkerError(f"{type(exc).__name__}: {exc}")


# -- the parent's side -----------------------------------------------------------------


class Worker:
    """One child process hosting `target(*args)`; `call(op, ...)` runs its method `op`."""

    def __init__(self, target: str, args: tuple = (), *, start_timeout: float | None = None):
        self.target = target
        self.args = tuple(args)
        self._lock = threading.Lock()
        self._proc: subprocess.Popen | None = None
        self._err = None
        self._to_child = self._from_child = -1
        self.info: Any = None
        self._start(start_timeout)

    # lifecycle

    def _start(self, timeout: float | None) -> None:
        req_r, req_w = os.pipe()
        rep_r, rep_w = os.pipe()
        env = dict(os.environ)
        paths = [p for p in sys.path if p]
        env["PYTHONPATH"] = os.pathsep.join(paths + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
        # llama.cpp's OpenMP threads spin while they wait; on a busy machine that costs
        # several times the work itself, so they sleep instead unless told otherwise
        env.setdefault("OMP_WAIT_POLICY", "PASSIVE")
        self._err = tempfile.TemporaryFile()
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "osdag.llm.worker", str(req_r), str(rep_w), str(os.getpid())],
                stdin=subprocess.DEVNULL, stdout=self._err, stderr=self._err,
                pass_fds=(req_r, rep_w), env=env, close_fds=True, start_new_session=False)
        finally:
            os.close(req_r)
            os.close(rep_w)
        self._to_child, self._from_child = req_w, rep_r
        try:
            self.info = self._exchange(("__init__", self.target, self.args), timeout)
        except BaseException:
            self.close()
            raise

    @property
    def pid(self) -> int | None:
        return self._proc.pid if self._proc is not None else None

    @property
    def alive(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def close(self, wait: float = 2.0) -> None:
        """Ask the worker to exit; kill it if it has not within `wait` seconds."""
        proc, self._proc = self._proc, None
        if proc is not None:
            if proc.poll() is None:
                try:
                    _write(self._to_child, ("__exit__",))
                except OSError:
                    pass
                try:
                    proc.wait(wait)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        for fd in (self._to_child, self._from_child):
            if fd >= 0:
                try:
                    os.close(fd)
                except OSError:
                    pass
        self._to_child = self._from_child = -1
        if self._err is not None:
            self._err.close()
            self._err = None

    def kill(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            self._proc.kill()
        self.close(wait=5.0)

    # requests

    def call(self, op: str, *args: Any, timeout: float | None = None, **kwargs: Any) -> Any:
        """Run `op(*args, **kwargs)` on the hosted object; its result, or its exception.

        Raises WorkerDied when the worker is (or goes) dead, WorkerTimeout after
        `timeout` seconds with no answer (the worker is killed then)."""
        with self._lock:
            if not self.alive:
                raise self._died()
            return self._exchange((op, args, kwargs), timeout)

    def _exchange(self, msg: tuple, timeout: float | None) -> Any:
        deadline = time.monotonic() + timeout if timeout else None
        try:
            _write(self._to_child, msg)
            status, value = _read(self._from_child, deadline)
        except TimeoutError:
            self.kill()
            raise WorkerTimeout(f"no answer within {timeout:g} s") from None
        except (EOFError, OSError):
            raise self._died() from None
        except Exception as e:  # noqa: BLE001 — a reply this side cannot unpickle
            raise WorkerError(f"the answer to {msg[0]!r} cannot be read here: {type(e).__name__}: {e}") from None
        except BaseException:  # Ctrl-C while it works: its answer would come to the next call
            self.kill()
            raise
        if status == "ok":
            return value
        raise value

    def _died(self) -> WorkerDied:
        proc = self._proc
        code = None
        if proc is not None:
            try:
                code = proc.wait(5.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                code = proc.wait()
        tail = ""
        if self._err is not None:
            try:
                self._err.seek(0)
                tail = self._err.read()[-4000:].decode("utf-8", "replace")
            except (OSError, ValueError):
                pass
        self.close(wait=0.0)
        return WorkerDied(_describe_exit(code), returncode=code, stderr=tail)


_WORKERS: dict[tuple, Worker] = {}
_REGISTRY_LOCK = threading.Lock()


def host(target: str, args: tuple = (), *, start_timeout: float | None = None) -> Worker:
    """The live worker for `target(*args)`, started (or restarted) when there is none."""
    key = (target, tuple(args))
    with _REGISTRY_LOCK:
        w = _WORKERS.get(key)
        if w is not None and w.alive:
            return w
        if w is not None:
            w.close(wait=0.0)
        if not _WORKERS:
            atexit.register(close_all)
        _WORKERS.pop(key, None)
        w = Worker(target, args, start_timeout=start_timeout)  # raises: nothing registered
        _WORKERS[key] = w
        return w


def close_all() -> None:
    """Stop every worker this process started (also run at exit)."""
    with _REGISTRY_LOCK:
        while _WORKERS:
            _key, w = _WORKERS.popitem()
            w.close()


# -- the child's side ------------------------------------------------------------------


def _watch_parent(parent: int) -> None:
    """Exit at once when the parent is gone (it died while a request ran here)."""
    while True:
        time.sleep(1.0)
        if os.getppid() != parent:
            os._exit(0)


def _build(target: str, args: tuple) -> Any:
    module, _, name = target.partition(":")
    obj = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj(*args)


def _child_main(argv: list[str]) -> int:
    req, rep, parent = int(argv[0]), int(argv[1]), int(argv[2])
    import faulthandler

    faulthandler.enable()  # a native crash leaves its Python stack in the parent's tail
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    obj = None
    while True:
        try:
            msg = _read(req)
        except EOFError:  # the parent closed its end, or died
            return 0
        op = msg[0]
        if op == "__exit__":
            return 0
        try:
            if op == "__init__":
                obj = _build(msg[1], msg[2])
                info = getattr(obj, "info", None)
                value = info() if callable(info) else None
            else:
                _, args, kwargs = msg
                if op.startswith("_") or not callable(getattr(obj, op, None)):
                    raise AttributeError(f"{type(obj).__name__} has no operation {op!r}")
                value = getattr(obj, op)(*args, **kwargs)
            reply = ("ok", value)
        except BaseException as e:  # noqa: BLE001 — every failure goes back to the caller
            reply = ("raise", _picklable(e))
        try:
            _write(rep, reply)
        except (pickle.PicklingError, TypeError, AttributeError) as e:
            _write(rep, ("raise", WorkerError(f"the result of {op!r} cannot be sent back: {e}")))
        except OSError:  # the parent is gone
            return 0


if __name__ == "__main__":
    # run as osdag.llm.worker, not __main__, so that what it pickles names that module
    from osdag.llm.worker import _child_main as _main

    sys.exit(_main(sys.argv[1:]))
