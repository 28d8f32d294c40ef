"""Where the runs run: in this process, in a pool of local worker processes, or on Ray.

Every backend takes the same three things — a job (a module-level function
`job(context, row) -> dict`, so any process can import it by name), a context (plain
data every run shares, e.g. the workspace root) and the rows — and yields
`(row number, outcome)` as runs finish, in whatever order they finish. An outcome is
`{"result": {...}}` or `{"error": "what went wrong"}`: a failing run is one row's
failure and the sweep goes on (`call`). With `finish(row, outcome)` (a module-level
function, or a `functools.partial` of one) the worker turns each outcome into what the
caller keeps, and that is yielded instead (the sweep engine: the journal line and the
table row, so its own process only writes text).

* `Serial` — one after the other, here: for debugging, and the reference the others
  must equal.
* `Pool` — `workers` local processes (default: the cores), each in a session of its
  own (see `Pool`). Rows go out in contiguous
  chunks (one row at a time for slow kinds of run, up to 250 for dry runs, so the
  overhead per run stays a fraction of a millisecond); the workers ignore Ctrl-C, and
  the sweep's Ctrl-C ends them at once. A worker that dies (killed, a crash in C) is
  its runs' error; the rest go on on a fresh pool.
* `Ray` — the same chunks as Ray tasks (`ray` is an extra, imported only here, only
  when used): `address=None` starts a local Ray with `workers` CPUs, an address
  (`HOST:PORT` of `ray start --head`) joins that cluster. The workspace is shipped to
  every worker as Ray's `working_dir`, so the machines need OSDAG and its extras
  installed, not the files.
"""

from __future__ import annotations

import math
import os
import signal
from typing import Any, Callable, Iterable, Iterator

Job = Callable[[dict, dict], dict]
Outcome = dict[str, Any]


def call(job: Job, context: dict, row: dict) -> Outcome:
    """`job(context, row)` as an outcome: its result, or the reason it failed (an
    OsdagError's problems as they print, any other error as `Type: message`)."""
    from osdag.errors import OsdagError

    try:
        return {"result": job(context, row)}
    except OsdagError as e:
        return {"error": "; ".join(str(p) for p in e.problems)[:2000] or str(e)}
    except Exception as e:  # noqa: BLE001 — a run's crash is that run's failure, not the sweep's
        return {"error": f"{type(e).__name__}: {e}"[:2000]}


def run_chunk(job: Job, context: dict, rows: list[dict], finish=None) -> list[tuple[int, Any]]:
    """A few rows, one after the other (what a worker is sent); `finish(row, outcome)`,
    when given, turns each outcome into what the caller keeps (done in the worker: the
    sweep's journal line and table row)."""
    out = []
    for r in rows:
        _mark(r["row"])
        o = call(job, context, r)
        out.append((r["row"], o if finish is None else finish(r, o)))
    _mark(-1)
    return out


#: in a pool's worker: (the pool's shared array of [pid, row now] per worker, this worker's slot)
_TRACK: tuple | None = None


def _mark(row: int) -> None:
    """Tell the pool which row this worker runs now (so a crash is that row's)."""
    if _TRACK is not None:
        _TRACK[0][2 * _TRACK[1] + 1] = row


def _die_with(parent: int) -> None:
    """End this worker when the sweep's process ends, however it ends (kill -9 too):
    Linux's parent-death signal. A worker in a session of its own is out of reach of a
    signal to the sweep's process group, and an idle one would wait for work forever."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the process group's signals still reach it
        return
    if os.getppid() != parent:  # the parent ended before the signal was set
        os._exit(1)


def _start_worker(track, counter, own_session: bool = True, parent: int | None = None) -> None:
    global _TRACK
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the sweep's process handles Ctrl-C
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # ends when the pool closes, whatever the parent set
    if parent is not None:
        _die_with(parent)
    if own_session:
        os.setsid()
    with counter.get_lock():
        slot = counter.value
        counter.value += 1
    if 2 * slot + 1 < len(track):
        track[2 * slot], track[2 * slot + 1] = os.getpid(), -1
        _TRACK = (track, slot)


def _died(row: dict, why: str, finish):
    """The outcome of a run whose worker was lost."""
    return {"error": why} if finish is None else finish(row, {"error": why})


def chunks(rows: list[dict], size: int) -> list[list[dict]]:
    return [rows[i:i + size] for i in range(0, len(rows), size)]


def chunk_size(n: int, workers: int, slow: bool) -> int:
    """One row at a time for slow runs (physics, models: the load stays balanced); else
    about eight chunks per worker, at most 250 rows each.

    >>> chunk_size(24, 2, slow=True), chunk_size(2000, 2, slow=False), chunk_size(10, 4, slow=False)
    (1, 125, 1)
    """
    if slow:
        return 1
    return max(1, min(250, math.ceil(n / max(1, workers * 8))))


class Serial:
    name = "serial"
    workers = 1

    def map(self, job: Job, context: dict, rows: list[dict], *, slow: bool = False,
            finish=None) -> Iterator[tuple[int, Any]]:
        for r in rows:
            yield from run_chunk(job, context, [r], finish)

    def close(self) -> None:
        pass


class Pool:
    """`workers` local processes (`concurrent.futures`, forked: they start in ms).

    `own_sessions` (the default): each worker in a session of its own, as Ray's workers
    are. Linux's autogroup scheduling (on in most desktop and server kernels) shares a
    busy CPU between sessions, not processes: a pool in the sweep's session gets one
    session's share however many workers it has (on a 2-core machine with other work,
    24 physics runs on 2 workers: 0.93× serial in the sweep's session, 1.46× in their
    own). The workers end with the sweep's process (`_die_with`), also when it is
    killed."""

    name = "pool"

    def __init__(self, workers: int | None = None, *, own_sessions: bool = True):
        self.workers = workers or os.cpu_count() or 1
        self.own_sessions = own_sessions
        self._ex = None
        self._inner: Pool | None = None  # the fresh pool after a worker died (closed with this one)

    def map(self, job: Job, context: dict, rows: list[dict], *, slow: bool = False,
            finish=None) -> Iterator[tuple[int, Any]]:
        import multiprocessing as mp
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
        from concurrent.futures.process import BrokenProcessPool

        ctx = mp.get_context("fork")
        track = ctx.Array("q", [0, -1] * self.workers, lock=False)
        self._ex = ProcessPoolExecutor(self.workers, mp_context=ctx, initializer=_start_worker,
                                       initargs=(track, ctx.Value("i", 0), self.own_sessions, os.getpid()))
        pending = {self._ex.submit(run_chunk, job, context, part, finish): part
                   for part in chunks(rows, chunk_size(len(rows), self.workers, slow))}
        procs: dict = {}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            procs.update(getattr(self._ex, "_processes", None) or {})
            lost: list[dict] = []
            for f in done:
                part = pending.pop(f)
                try:
                    yield from f.result()
                except BrokenProcessPool:  # a worker died (killed, out of memory, a crash in C)
                    lost += part
            if not lost:
                continue
            lost += [r for part in pending.values() for r in part]
            pending.clear()
            self.close()
            # the row a worker that died was running (the others the pool ended: SIGTERM)
            dead = {track[i + 1] for i in range(0, len(track), 2)
                    if track[i] in procs and procs[track[i]].exitcode not in (0, None, -signal.SIGTERM)}
            culprits = [r for r in lost if r["row"] in dead] or lost[:1]  # unknown: the first lost row
            for r in culprits:
                yield r["row"], _died(r, "the worker process died during this run", finish)
            rest = [r for r in lost if r not in culprits]
            if rest:  # pure rows: run again on a fresh pool
                self._inner = Pool(self.workers, own_sessions=self.own_sessions)
                yield from self._inner.map(job, context, rest, slow=slow, finish=finish)
            return
        self.close()

    def close(self) -> None:
        inner, self._inner = self._inner, None
        if inner is not None:  # Ctrl-C after a crash: the fresh pool's workers end too
            inner.close()
        ex, self._ex = self._ex, None
        if ex is None:
            return
        procs = list((getattr(ex, "_processes", None) or {}).values())
        ex.shutdown(wait=False, cancel_futures=True)
        for p in procs:  # Ctrl-C: what runs now is dropped, not waited for
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        for p in procs:  # one that outlived SIGTERM (stuck in C code): killed, not left running
            if p.is_alive():
                p.kill()
                p.join(timeout=5)


def local(workers: int | None) -> "Serial | Pool":
    """In this process (`workers` 1 or None) or on a pool of that many local processes."""
    return Serial() if not workers or workers <= 1 else Pool(workers)


def run_all(job: Job, context: dict, rows: list[dict], *, workers: int | None = 1,
            slow: bool = True) -> dict[int, Any]:
    """Every row's result, row number → result, in this process or on `workers` local
    processes (`local`): a loop of runs that all must succeed (`osdag calibrate`, the
    physics benchmarks). The first run that fails raises an `OsdagError` with its
    message (the pool is ended at once)."""
    from osdag.errors import OsdagError, Problem

    backend = local(workers)
    got: dict[int, Any] = {}
    try:
        for i, o in backend.map(job, context, rows, slow=slow):
            if "error" in o:
                raise OsdagError(Problem(None, o["error"]))  # the message names its file
            got[i] = o["result"]
    finally:
        backend.close()
    return got


def _excludes(root: str, extra: Iterable[str]) -> list[str]:
    out = [".git", ".venv", "venv", "__pycache__", "*.pyc", ".pytest_cache", "node_modules"]
    for e in extra:
        rel = os.path.relpath(e, root)
        if not rel.startswith(".."):
            out.append(rel)
    return out


class Ray:
    """Ray tasks: a local cluster (`address=None`) or the one at `address`."""

    name = "ray"

    def __init__(self, address: str | None = None, workers: int | None = None, *, root: str | None = None,
                 exclude: Iterable[str] = ()):
        try:
            import ray  # noqa: F401
        except ImportError:
            from osdag.errors import OsdagError, Problem

            raise OsdagError(Problem(None, "--ray needs the ray extra: pip install 'osdag[ray]'")) from None
        self.address = address
        self.workers = workers or os.cpu_count() or 1
        self.root = root
        self.exclude = list(exclude)
        self._refs: list = []

    def _init(self):
        import ray

        if ray.is_initialized():
            return ray
        env = {}
        if self.root is not None:  # every worker gets the workspace (plans, scenes, skills)
            env = {"working_dir": self.root, "excludes": _excludes(self.root, self.exclude)}
        kw: dict[str, Any] = dict(runtime_env=env or None, include_dashboard=False, log_to_driver=False,
                                  configure_logging=False)
        if self.address is None:
            ray.init(num_cpus=self.workers, **kw)
        else:
            ray.init(address=self.address, **kw)
            self.workers = int(ray.cluster_resources().get("CPU", self.workers))
        return ray

    def map(self, job: Job, context: dict, rows: list[dict], *, slow: bool = False,
            finish=None) -> Iterator[tuple[int, Any]]:
        ray = self._init()
        task = ray.remote(num_cpus=1, max_retries=0)(run_chunk)
        ctx = dict(context, root=".") if self.root is not None else context
        size = chunk_size(len(rows), self.workers, slow)
        self._refs = [task.remote(job, ctx, part, finish) for part in chunks(rows, size)]
        parts = dict(zip(self._refs, chunks(rows, size)))
        while self._refs:
            done, self._refs = ray.wait(self._refs, num_returns=1)
            for ref in done:
                try:
                    yield from ray.get(ref)
                except Exception as e:  # noqa: BLE001 — the task's worker died or was lost
                    why = f"ray: {type(e).__name__}: {(str(e).splitlines() or [''])[0][:300]}"
                    for r in parts[ref]:
                        yield r["row"], _died(r, why, finish)
        self.close()

    def close(self) -> None:
        try:
            import ray
        except ImportError:
            return
        if self._refs:
            for ref in self._refs:
                try:
                    ray.cancel(ref, force=True)
                except Exception:  # noqa: BLE001 — already finished or gone
                    pass
            self._refs = []
        if ray.is_initialized():
            ray.shutdown()
