"""How fast the embedded model runs here, with llama.cpp's extra buffer types off and on,
and how long `osdag plan` takes with it on the benchmark's cases.

    python benchmarks/llm_speed.py                 # 1 and 2 threads, 3 repeats each
    python benchmarks/llm_speed.py --threads 2 --repeats 5
    python benchmarks/llm_speed.py --plans         # plan time over the dev+test cases, 2 threads
    python benchmarks/llm_speed.py --plans --split dev --threads 1
    python benchmarks/llm_speed.py --plans --fresh 10  # and 10 cases as fresh `osdag plan` runs

`--plans` (issue 23's target: median plan time ≤ 1 s, max ≤ 5 s with the embedded
model on 2 cores): every case of the splits is planned as `osdag eval`'s model arm
plans it (`evaluate.planner_for("model")`: the reader, the model asked only about real
unresolved nouns; a question is an answer too), with the model loaded once beforehand
(its load time is a row of its own: a fresh `osdag plan` process pays it once). Per
case: wall seconds, and CPU seconds of this process and of the model's worker process
together. The table: median, p90, max of both, the load average before and after (the
machine may be shared: wall time is an upper bound there, CPU seconds are not).

For each setting of the model parameter `use_extra_bufts` (off: OSDAG's choice, see
docs/llm.md; on: llama.cpp's default) and each thread count, in a fresh worker process
(`osdag/llm/worker.py`, so a crash is a row of the table, not the end of the script):

* prompt: a 256-token prompt evaluated as one batch, tokens/s (llama-bench's "pp");
* generation: 64 tokens evaluated one at a time after it, tokens/s ("tg": the cost of
  one decoding step, without sampling);
* goals answer: one attempt of `osdag plan` for Task 1 in goals mode with the choice
  decoder, seconds (the model loaded, the prompt not cached: a fresh worker each time).

Median of the repeats. The machine is shared: the load average is printed with the
table. Needs the `llm` extra. Not a test: it prints numbers.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from osdag.llm import worker  # noqa: E402
from osdag.llm.backends import LLMError, LlamaCppBackend, packaged_gguf  # noqa: E402
from osdag.llm.embedded import LlamaSession  # noqa: E402


class Probe(LlamaSession):
    """The embedded session with one more operation, timing raw evaluation (the worker
    hosts it by name, `llm_speed:Probe`: adding an operation is adding a method)."""

    def speed(self, n_prompt: int = 256, n_gen: int = 64, seed: int = 0) -> dict:
        import random

        rng = random.Random(seed)
        vocab = self.llm.n_vocab()
        prompt = [rng.randrange(1000, vocab) for _ in range(n_prompt)]
        self.llm.reset()
        t0 = time.perf_counter()
        self.llm.eval(prompt)
        t1 = time.perf_counter()
        for _ in range(n_gen):
            self.llm.eval([rng.randrange(1000, vocab)])
        t2 = time.perf_counter()
        return {"pp": n_prompt / (t1 - t0), "tg": n_gen / (t2 - t1)}


def goals_answer_seconds(path: Path, threads: int, extra_bufts: bool) -> float:
    from osdag.llm.answerer import Answerer
    from osdag.llm.planner import make_plan
    from osdag.files.load import load_scene

    class Backend(LlamaCppBackend):
        session = "llm_speed:ProbeSession" if extra_bufts else "osdag.llm.embedded:LlamaSession"

    be = Backend("gemma-3-270m-q4_k_m", gguf=path, threads=threads, temperature=0.0)
    sc = load_scene(ROOT / "examples" / "scenes" / "task1.yaml")
    be.count_tokens("start")  # a fresh worker with the model loaded, nothing cached
    t0 = time.perf_counter()
    make_plan("Put each cube into the bowl of the same colour.", sc, Answerer.model(be, attempts=1))
    seconds = time.perf_counter() - t0
    worker.close_all()
    return seconds


class ProbeSession(LlamaSession):
    """The session with extra buffer types on (llama.cpp's default), for the table."""

    def __init__(self, path, n_ctx=4096, threads=1):
        super().__init__(path, n_ctx, threads, 0, True)


def _cpu_of(pid: int | None) -> float:
    """CPU seconds (user + system) of process `pid` so far (Linux /proc; else 0)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, TypeError):
        return 0.0


def _q(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, max(0, round(q * (len(xs) - 1))))]


def plan_times(splits: list[str], threads: int, verbose: bool = False, fresh: int = 0) -> int:
    """The `--plans` table: plan time per case with the embedded model (module doc)."""
    from osdag.errors import NeedsAnswer
    from osdag.llm.bench import load_splits
    from osdag.llm.evaluate import planner_for

    path = packaged_gguf()
    cases = load_splits(ROOT / "benchmarks" / "instructions", splits)
    be = LlamaCppBackend("gemma-3-270m-q4_k_m", gguf=path, threads=threads, temperature=0.0)
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    be.count_tokens("start")  # the model loaded (a fresh worker)
    load_s = time.perf_counter() - t0
    pid = next((w.pid for w in worker._WORKERS.values() if w.alive), None)
    run = planner_for("model", lambda trial: be)
    rows = []
    for c in cases:
        c0, w0, t0 = time.process_time(), _cpu_of(pid), time.perf_counter()
        try:
            res = run(c, 0)
            how = "plan" if res.ok else "refused"
        except NeedsAnswer:
            how = "question"
        wall = time.perf_counter() - t0
        cpu = time.process_time() - c0 + _cpu_of(pid) - w0
        rows.append((c.id, c.split, wall, cpu, how))
        if verbose:
            print(f"{c.split:<5} {c.id:<28} {wall:6.2f} s wall {cpu:6.2f} s CPU  {how}", flush=True)
    load1 = os.getloadavg()
    worker.close_all()
    from importlib.metadata import version

    walls, cpus = [r[2] for r in rows], [r[3] for r in rows]
    print(f"Plan time, model arm, Gemma 3 270M Q4_K_M ({path.name}), llama-cpp-python "
          f"{version('llama-cpp-python')}, {threads} threads, {os.cpu_count()} CPUs; "
          f"{len(rows)} cases ({'+'.join(splits)}); "
          f"load average {load0[0]:.1f} before, {load1[0]:.1f} after")
    head = f"{'':<22} {'median':>8} {'p90':>8} {'max':>8} {'total':>9}"
    print(head)
    print("-" * len(head))
    for name, xs in (("wall seconds", walls), ("CPU seconds", cpus)):
        print(f"{name:<22} {statistics.median(xs):>8.3f} {_q(xs, 0.9):>8.3f} {max(xs):>8.3f} {sum(xs):>9.1f}")
    print(f"{'model load (once)':<22} {load_s:>8.3f}")
    kinds = {k: sum(1 for r in rows if r[4] == k) for k in ("plan", "question", "refused")}
    print("answers: " + ", ".join(f"{v} {k}" for k, v in kinds.items()))
    slow = sorted(rows, key=lambda r: -r[2])[:3]
    print("slowest: " + ", ".join(f"{r[0]} ({r[1]}) {r[2]:.2f} s" for r in slow))
    ok = statistics.median(walls) <= 1.0 and max(walls) <= 5.0
    print(f"target (median <= 1 s, max <= 5 s, wall): {'met' if ok else 'NOT met'}")
    if fresh:
        fresh_processes(cases[:: max(1, len(cases) // fresh)][:fresh], threads)
    return 0


def fresh_processes(cases, threads: int) -> None:
    """What a user waits for: `osdag plan` as a new process per case (Python start,
    imports, the model loaded, the plan), wall and CPU seconds (its worker included)."""
    import resource
    import subprocess

    env = dict(os.environ, OSDAG_LLM_THREADS=str(threads), PYTHONPATH=str(ROOT))
    walls, cpus, codes = [], [], []
    for c in cases:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-m", "osdag", "plan", c.instruction, "--scene", str(c.scene.source),
                            "--backend", "llamacpp", "--method", "read", "--no-input"],
                           capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
        walls.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
        codes.append(p.returncode)
    print(f"fresh `osdag plan` processes ({len(cases)} cases, spread over the list; exit codes "
          f"{dict(sorted((k, codes.count(k)) for k in set(codes)))}):")
    for name, xs in (("wall seconds", walls), ("CPU seconds", cpus)):
        print(f"{name:<22} {statistics.median(xs):>8.3f} {_q(xs, 0.9):>8.3f} {max(xs):>8.3f} {sum(xs):>9.1f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", default=None, help="comma-separated thread counts [1,2; --plans: 2]")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--plans", action="store_true", help="plan time over the benchmark's cases instead")
    ap.add_argument("--split", default="dev,test", help="--plans: the splits (comma-separated)")
    ap.add_argument("-v", "--verbose", action="store_true", help="--plans: a line per case")
    ap.add_argument("--fresh", type=int, default=0, metavar="N",
                    help="--plans: also time N cases (spread over the list) as fresh `osdag plan` processes")
    a = ap.parse_args()
    if a.plans:
        return plan_times([s for s in a.split.split(",") if s], int((a.threads or "2").split(",")[0]), a.verbose,
                          a.fresh)
    a.threads = a.threads or "1,2"
    path = packaged_gguf()
    threads = [int(t) for t in a.threads.split(",") if t]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    head = f"{'extra buffer types':<19} {'threads':>7} {'prompt tok/s':>12} {'gen tok/s':>10} {'goals answer':>12}"
    rows = []
    for extra in (False, True):
        for n in threads:
            w = None
            try:
                w = worker.Worker("llm_speed:Probe", (str(path), 1024, n, 0, extra), start_timeout=300)
                runs = [w.call("speed", seed=i, timeout=600) for i in range(a.repeats)]
                w.close()
                ans = statistics.median(goals_answer_seconds(path, n, extra) for _ in range(a.repeats))
                worker.close_all()
                pp = statistics.median(r["pp"] for r in runs)
                tg = statistics.median(r["tg"] for r in runs)
                rows.append(f"{'on' if extra else 'off (chosen)':<19} {n:>7} {pp:>12.0f} {tg:>10.1f} {ans:>11.2f}s")
            except (worker.WorkerDied, worker.WorkerTimeout, LLMError) as e:
                how = e.how if isinstance(e, worker.WorkerDied) else str(e)
                if "died of " in how:
                    how = how[how.index("died of ") + 8:].split(" inside")[0]
                rows.append(f"{'on' if extra else 'off (chosen)':<19} {n:>7} {'crashed: ' + how:>36}")
                worker.close_all()
                if w is not None:
                    w.close(wait=0)
    from importlib.metadata import version

    print(f"Gemma 3 270M Q4_K_M ({path.name}), llama-cpp-python {version('llama-cpp-python')}, "
          f"{os.cpu_count()} CPUs (load {load:.1f}), median of {a.repeats}")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
