"""How fast the embedded model runs here, with llama.cpp's extra buffer types off and on.

    python benchmarks/llm_speed.py                 # 1 and 2 threads, 3 repeats each
    python benchmarks/llm_speed.py --threads 2 --repeats 5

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
    from osdag.llm.planner import make_plan
    from osdag.files.load import load_scene

    class Backend(LlamaCppBackend):
        session = "llm_speed:ProbeSession" if extra_bufts else "osdag.llm.embedded:LlamaSession"

    be = Backend("gemma-3-270m-q4_k_m", gguf=path, threads=threads, temperature=0.0)
    sc = load_scene(ROOT / "examples" / "scenes" / "task1.yaml")
    be.count_tokens("start")  # a fresh worker with the model loaded, nothing cached
    t0 = time.perf_counter()
    make_plan("Put each cube into the bowl of the same colour.", sc, be, attempts=1)
    seconds = time.perf_counter() - t0
    worker.close_all()
    return seconds


class ProbeSession(LlamaSession):
    """The session with extra buffer types on (llama.cpp's default), for the table."""

    def __init__(self, path, n_ctx=4096, threads=1):
        super().__init__(path, n_ctx, threads, 0, True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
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
