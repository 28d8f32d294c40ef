"""Evaluation: the paper's Table 1 columns over the five scenarios.

For each scenario (a scene with a `goal`, and the instruction of its plan file) and each
mode, `trials` independent plannings (seed = trial number) are scored:

* **SR** — success rate: the share of trials that produced a valid plan (within the
  attempt limit) whose online dry run finishes every task and reaches the scene's goal
  (and, where the instruction says "then" / "in that order", keeps that order);
* **SSE** — sub-goal success: the share of the scene's goal conditions that hold after
  the dry run of the trial's best checked plan (0 for a trial with none), averaged;
* **RT** — reasoning time: seconds spent waiting for the model, all attempts, averaged;
* **MS** — makespan of the successful plans in the online dry run, averaged;

plus the mean number of attempts per trial. `--no-grounding` drops the reach and skill
facts from the prompt and the feasibility constraints from the schema; `--flat` asks
for a task list without dependencies (run one after another, the paper's "w/o Graph").

`PAPER` holds the paper's Table 1 numbers to print beside ours, per scenario; entries
left None print as "—".
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..model import Scene
from .backends import Backend
from ..sim import simulate
from .planner import make_plan

#: scenario → {"SR", "SSE", "RT", "MS"} as reported by the paper (Table 1, OSDAG row).
# Each entry is meant for the OSDAG row of the paper's Table 1 (SR %, SSE, RT s, MS s,
# averaged over 10 trials). None are filled: no excerpt seen so far shows that table's
# numbers (it is published as an image), so every value stays None and prints "—".
PAPER: dict[str, dict[str, float | None]] = {
    f"task{i}": {"SR": None, "SSE": None, "RT": None, "MS": None} for i in range(1, 6)
}


@dataclass
class Scenario:
    name: str
    scene: Scene
    instruction: str


@dataclass
class Row:
    scenario: str
    mode: str
    trials: int
    successes: int = 0
    sse: list[float] = field(default_factory=list)
    rt: list[float] = field(default_factory=list)
    ms: list[float] = field(default_factory=list)
    attempts: list[int] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)

    @property
    def sr(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    def as_dict(self) -> dict:
        mean = lambda xs: round(statistics.fmean(xs), 3) if xs else None  # noqa: E731
        return {"scenario": self.scenario, "mode": self.mode, "trials": self.trials,
                "successes": self.successes, "SR": round(self.sr, 3), "SSE": mean(self.sse),
                "RT": mean(self.rt), "RT_max": round(max(self.rt), 3) if self.rt else None,
                "MS": mean(self.ms), "attempts": mean(self.attempts),
                "errors": self.errors[:3]}


def find_scenarios(scenes_dir: Path, plans_dir: Path, names: list[str] | None = None) -> list[Scenario]:
    """The scenarios `taskN`: `scenes_dir/taskN.yaml` (with a goal) and the instruction
    of `plans_dir/taskN.yaml`."""
    import yaml

    from ..load import load_scene

    out = []
    for sp in sorted(scenes_dir.glob("task*.yaml")):
        name = sp.stem
        if names and name not in names:
            continue
        pp = plans_dir / sp.name
        instruction = None
        if pp.is_file():
            data = yaml.safe_load(pp.read_text(encoding="utf-8")) or {}
            instruction = data.get("instruction")
        scene = load_scene(sp)
        if not scene.goal or not instruction:
            continue
        out.append(Scenario(name, scene, instruction))
    return out


def evaluate(
    scenarios: list[Scenario],
    make_backend: Callable[[int], Backend],
    *,
    modes: tuple[str, ...] = ("goals", "tasks"),
    trials: int = 10,
    attempts: int = 3,
    grounded: bool = True,
    flat: bool = False,
    progress: Callable[[str], None] | None = None,
) -> list[Row]:
    """Score every scenario × mode over `trials`; `make_backend(trial)` gives a backend
    seeded for that trial."""
    rows = []
    for sc in scenarios:
        for mode in modes:
            row = Row(sc.name, mode, trials)
            for trial in range(trials):
                backend = make_backend(trial)
                # a backend that cannot be asked (LLMError) stops the whole evaluation
                res = make_plan(sc.instruction, sc.scene, backend, mode=mode,
                                attempts=attempts, grounded=grounded, flat=flat,
                                name=f"{sc.name}-llm")
                row.rt.append(res.reasoning_seconds)
                row.attempts.append(len(res.attempts))
                # judged here, with the scene's goal the planner never saw
                unmet = simulate(res.plan, "online").unmet_goals if res.ok else None
                n_goals = sum((1 if g.inside else 0) + len(g.state or {}) for g in sc.scene.goal)
                row.sse.append(0.0 if unmet is None else 1 - len(unmet) / max(1, n_goals))
                if res.ok and not unmet:
                    row.successes += 1
                    if res.makespan is not None:
                        row.ms.append(res.makespan)
                if progress:
                    progress(f"{sc.name} {mode} trial {trial + 1}/{trials}: "
                             f"{'ok' if res.ok else 'failed'} after {len(res.attempts)} attempt(s), "
                             f"{res.reasoning_seconds:.1f} s")
            rows.append(row)
    return rows


def _f(x, fmt="{:.2f}") -> str:
    return "—" if x is None else fmt.format(x)


def table(rows: list[Row]) -> str:
    """The rows as a text table, ours beside the paper's."""
    head = (f"{'scenario':<9} {'mode':<6} {'SR':>6} {'SSE':>5} {'RT s':>6} {'MS s':>6} {'att':>4}"
            f" | {'paper SR':>8} {'SSE':>5} {'RT s':>6} {'MS s':>6}")
    lines = [head, "-" * len(head)]
    for r in rows:
        d = r.as_dict()
        p = PAPER.get(r.scenario, {})
        lines.append(
            f"{r.scenario:<9} {r.mode:<6} {r.successes:>3}/{r.trials:<2} {_f(d['SSE']):>5} "
            f"{_f(d['RT'], '{:.1f}'):>6} {_f(d['MS'], '{:.1f}'):>6} {_f(d['attempts'], '{:.1f}'):>4}"
            f" | {_f(p.get('SR')):>8} {_f(p.get('SSE')):>5} {_f(p.get('RT'), '{:.1f}'):>6} "
            f"{_f(p.get('MS'), '{:.1f}'):>6}"
        )
    if all(v is None for p in PAPER.values() for v in p.values()):
        lines.append("(paper columns: fill osdag/llm/evaluate.py PAPER from the paper's Table 1; "
                     "the issue quotes its reasoning time as 9–14 s)")
    return "\n".join(lines)
