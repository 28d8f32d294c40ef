"""The same small model served over HTTP (`--backend openai`) and embedded (`llamacpp`).

    python benchmarks/llm_server.py                     # goals mode, five scenarios, 1 trial each
    python benchmarks/llm_server.py --trials 3 --only task1,task3 --modes goals,tasks

Starts `python -m osdag.llm.serve` (llama-cpp-python's server, extra buffer types off) on a
free loopback port with the packaged Gemma 3 270M, plans every scenario through it with
the `openai` backend (structured output negotiated: this server takes `json_object` with
the schema), then with the embedded backend (the choice decoder) on the same model, and
prints per scenario and mode: valid plans that reach the goal (SR, k/N), mean attempts,
reasoning time (RT, all attempts, mean) and seconds per answer. The server is stopped at
the end. Not a test: it prints numbers.
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from osdag.llm.backends import LlamaCppBackend, OpenAIBackend, packaged_gguf  # noqa: E402
from osdag.llm.evaluate import evaluate, find_scenarios  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(gguf: Path, log: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = dict(os.environ, PYTHONPATH=str(ROOT), OMP_WAIT_POLICY="PASSIVE")
    with log.open("wb") as f:
        proc = subprocess.Popen([sys.executable, "-m", "osdag.llm.serve", "--model", str(gguf),
                                 "--model_alias", "gemma", "--port", str(port), "--n_ctx", "2048"],
                                stdout=f, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    url = f"http://127.0.0.1:{port}/v1"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            sys.exit(f"the server exited: {log.read_text()[-2000:]}")
        try:
            with urllib.request.urlopen(url + "/models", timeout=2):
                return proc, url
        except OSError:
            time.sleep(0.3)
    proc.kill()
    sys.exit("the server did not come up within 120 s")


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--attempts", type=int, default=2)
    ap.add_argument("--modes", default="goals")
    ap.add_argument("--only", default=None, help="comma-separated scenarios, e.g. task1,task3")
    ap.add_argument("--temperature", type=float, default=0.0)
    ap.add_argument("--max-tokens", type=int, default=200, help="served: the most tokens an answer may have")
    a = ap.parse_args()

    scs = find_scenarios(ROOT / "examples" / "scenes", ROOT / "plans", a.only.split(",") if a.only else None)
    modes = tuple(m for m in a.modes.split(",") if m)
    gguf = packaged_gguf()
    served: list[OpenAIBackend] = []

    def openai_backend(trial: int):
        be = OpenAIBackend("gemma", base_url=url, api_key="x", max_tokens=a.max_tokens, timeout=600,
                           temperature=a.temperature, seed=trial)
        served.append(be)
        return be

    def embedded_backend(trial: int):
        return LlamaCppBackend("gemma-3-270m-q4_k_m", temperature=a.temperature, seed=trial)

    with tempfile.TemporaryDirectory() as tmp:
        os.environ["XDG_CACHE_HOME"] = tmp  # the negotiated rung: remembered for this run only
        proc, url = start_server(gguf, Path(tmp) / "server.log")
        try:
            t0 = time.perf_counter()
            rows_served = evaluate(scs, openai_backend, modes=modes, trials=a.trials, attempts=a.attempts)
            wall_served = time.perf_counter() - t0
        finally:
            stop(proc)
    from osdag.llm.serve import extra_bufts

    extra_bufts(False)  # this CPU faults in llama.cpp's AMX path otherwise
    t0 = time.perf_counter()
    rows_embedded = evaluate(scs, embedded_backend, modes=modes, trials=a.trials, attempts=a.attempts)
    wall_embedded = time.perf_counter() - t0
    rungs = sorted({b.structured_output for b in served if b.structured_output})

    print(f"Gemma 3 270M Q4_K_M, temperature {a.temperature:g}, {a.trials} trial(s), <= {a.attempts} attempts; "
          f"served: max_tokens {a.max_tokens}, structured output {', '.join(rungs) or '—'}")
    head = f"{'scenario':<9} {'mode':<6} | {'served SR':>9} {'att':>4} {'RT s':>6} {'s/answer':>8} | " \
           f"{'embedded SR':>11} {'att':>4} {'RT s':>6} {'s/answer':>8}"
    print(head)
    print("-" * len(head))
    for s, e in zip(rows_served, rows_embedded):
        cells = []
        for r in (s, e):
            d = r.as_dict()
            per = sum(r.rt) / sum(r.attempts) if sum(r.attempts) else 0.0
            cells.append((f"{r.successes}/{r.trials}", d["attempts"], d["RT"], per))
        (a1, b1, c1, d1), (a2, b2, c2, d2) = cells
        print(f"{s.scenario:<9} {s.mode:<6} | {a1:>9} {b1:>4.1f} {c1:>6.1f} {d1:>8.1f} | "
              f"{a2:>11} {b2:>4.1f} {c2:>6.1f} {d2:>8.1f}")
    print(f"wall: served {wall_served:.0f} s, embedded {wall_embedded:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
