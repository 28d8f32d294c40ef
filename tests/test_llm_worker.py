"""The worker host: a crash in the hosted object (a real fault in native code, or a
signal) is a clean exception in the caller, the next call gets a fresh worker, and the
worker never outlives the process that started it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from osdag.llm import worker

pytestmark = pytest.mark.skipif(os.name != "posix", reason="the worker host is POSIX only")
TESTS = Path(__file__).resolve().parent


@pytest.fixture
def echo():
    w = worker.host("worker_targets:Echo", ("t",))
    yield w
    worker.close_all()


def gone(pid: int, within: float = 10.0) -> bool:
    """Whether process `pid` has exited (a zombie no one reaped counts as exited)."""
    end = time.monotonic() + within
    while time.monotonic() < end:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.1)
    return False


def test_calls_run_in_one_process_that_keeps_its_state(echo):
    a = echo.call("echo", 1)
    b = echo.call("echo", "two", twice=True)
    assert a == {"x": 1, "calls": 1, "pid": echo.pid}
    assert b == {"x": ["two", "two"], "calls": 2, "pid": echo.pid}
    assert echo.pid != os.getpid() and echo.info == {"pid": echo.pid, "tag": "t"}
    assert worker.host("worker_targets:Echo", ("t",)) is echo  # one worker per target and args
    assert worker.host("worker_targets:Echo", ("u",)) is not echo


@pytest.mark.parametrize("how, op, args", [
    ("SIGSEGV", "segfault", ()),                      # a real fault in native code
    ("SIGSEGV", "kill", (int(signal.SIGSEGV),)),
    ("SIGKILL", "kill", (int(signal.SIGKILL),)),
])
def test_a_crash_is_a_clean_error_and_the_next_call_gets_a_fresh_worker(echo, how, op, args):
    first = echo.pid
    echo.call("echo", 0)
    with pytest.raises(worker.WorkerDied, match=f"died of {how}") as e:
        echo.call(op, *args)
    assert e.value.returncode == -getattr(signal, how)
    assert not echo.alive and gone(first)
    with pytest.raises(worker.WorkerDied):  # a dead handle stays dead ...
        echo.call("echo", 1)
    fresh = worker.host("worker_targets:Echo", ("t",))  # ... and the registry replaces it
    assert fresh is not echo and fresh.pid != first
    assert fresh.call("echo", 5) == {"x": 5, "calls": 1, "pid": fresh.pid}


def test_a_native_fault_leaves_its_python_stack_for_debugging(echo):
    with pytest.raises(worker.WorkerDied) as e:
        echo.call("segfault")
    assert "Segmentation fault" in e.value.stderr and "in segfault" in e.value.stderr


def test_exceptions_come_back_as_themselves_and_the_worker_lives_on(echo):
    pid = echo.pid
    with pytest.raises(ValueError, match="no such cube"):
        echo.call("fail", "no such cube")
    with pytest.raises(worker.WorkerError, match="cannot be sent back"):
        echo.call("unsendable")
    with pytest.raises(AttributeError, match="no operation '_private'"):
        echo.call("_private")
    with pytest.raises(AttributeError, match="no operation 'nope'"):
        echo.call("nope")
    assert echo.call("echo", 3)["pid"] == pid


def test_a_request_past_its_limit_kills_the_worker(echo):
    pid = echo.pid
    t0 = time.monotonic()
    with pytest.raises(worker.WorkerTimeout, match="no answer within 0.5 s"):
        echo.call("sleep", 30, timeout=0.5)
    assert time.monotonic() - t0 < 10 and gone(pid)
    assert worker.host("worker_targets:Echo", ("t",)).call("sleep", 0.01, timeout=30) == 0.01


def test_a_target_that_cannot_be_built_is_an_error_and_no_worker_stays():
    with pytest.raises(ModuleNotFoundError):
        worker.host("no_such_module_here:Thing")
    with pytest.raises(TypeError):
        worker.host("worker_targets:Echo", (1, 2, 3))
    assert not worker._WORKERS


PARENT = textwrap.dedent("""
    import sys, time
    sys.path.insert(0, {tests!r})
    from osdag.llm import worker
    w = worker.host("worker_targets:Echo")
    print(w.pid, flush=True)
    if sys.argv[1] == "busy":
        w.call("sleep", 60)
    elif sys.argv[1] == "idle":
        time.sleep(60)
""")


@pytest.mark.parametrize("mode", ["exit", "idle", "busy"])
def test_the_worker_exits_with_its_parent(tmp_path, mode):
    # exit: the parent ends normally; idle / busy: the parent is killed (SIGKILL, so no
    # clean-up runs in it) while its worker waits for a request / runs one
    script = tmp_path / "parent.py"
    script.write_text(PARENT.format(tests=str(TESTS)))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    parent = subprocess.Popen([sys.executable, str(script), mode], stdout=subprocess.PIPE, text=True, env=env)
    try:
        pid = int(parent.stdout.readline())
        if mode != "exit":
            assert not gone(pid, within=0.3)  # alive while its parent is
            parent.kill()
        parent.wait(30)
        assert gone(pid, within=10), f"worker {pid} outlived its parent ({mode})"
    finally:
        parent.kill()
        parent.wait()


def test_an_interrupted_call_stops_the_worker_so_no_stale_answer_remains(echo):
    import threading

    pid = echo.pid
    threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        echo.call("sleep", 30)
    assert gone(pid)  # its answer can never be read as the answer to another call
    fresh = worker.host("worker_targets:Echo", ("t",))
    assert fresh.call("echo", 7)["x"] == 7
