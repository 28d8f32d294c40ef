"""The paper's makespan table, reproduced on the shipped scenarios.

For each plan, the online / fixed / sequential dry-run makespans and the reduction
that online scheduling gives over the fixed order, beside the paper's Table 2 (which
reports Task 4 and Task 5: with and without online scheduling).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from osdag.analysis.compare import incomplete_reason
from osdag.files.load import load_plan
from osdag.run.sim import simulate

#: Table 2 of the paper: makespan (s) with / without online scheduling.
PAPER_TABLE2 = {"task4": (15.2, 22.7), "task5": (26.0, 41.6)}
POLICIES = ("online", "fixed", "sequential")


@dataclass(frozen=True)
class BenchRow:
    """One scenario. `incomplete`: policy → why its run did not finish every task (its
    makespan is then only when it stopped, and no reduction is worked out from it)."""

    plan: str
    file: str
    makespans: dict[str, float]
    paper: tuple[float, float] | None
    incomplete: dict[str, str] = field(default_factory=dict)

    @property
    def reduction(self) -> float | None:
        """1 - online / fixed: the share of the fixed-order makespan online saves; None
        when either run did not finish."""
        if "online" in self.incomplete or "fixed" in self.incomplete:
            return None
        f = self.makespans["fixed"]
        return 1.0 - self.makespans["online"] / f if f else 0.0


def scenario_files(folder: Path | str = "plans") -> list[Path]:
    return sorted(Path(folder).glob("task*.y*ml")) + sorted(Path(folder).glob("task*.json"))


def bench(files: list[Path], plans=None) -> list[BenchRow]:
    """One row per scenario file; `plans`, when given, are those files already loaded."""
    rows = []
    for i, f in enumerate(files):
        plan = plans[i] if plans is not None else load_plan(f)
        runs = {p: simulate(plan, p) for p in POLICIES}
        rows.append(BenchRow(plan.name, str(f), {p: s.makespan for p, s in runs.items()},
                             PAPER_TABLE2.get(f.stem),
                             {p: incomplete_reason(s) for p, s in runs.items() if not s.complete}))
    return rows


def format_table(rows: list[BenchRow]) -> str:
    head = f"{'scenario':<30} {'online':>8} {'fixed':>8} {'sequential':>10} {'reduction':>9}   paper (online / w/o online)"
    out = [head, "-" * len(head)]
    notes = []
    for r in rows:
        m = r.makespans
        paper = (
            f"{r.paper[0]:.1f} / {r.paper[1]:.1f} s  ({1 - r.paper[0] / r.paper[1]:.0%})"
            if r.paper else "—"
        )
        cell = {p: ("stuck" if p in r.incomplete else f"{m[p]:.1f}s") for p in POLICIES}
        red = "—" if r.reduction is None else f"{r.reduction:.0%}"
        out.append(
            f"{r.plan:<30} {cell['online']:>8} {cell['fixed']:>8} {cell['sequential']:>10} "
            f"{red:>9}   {paper}"
        )
        notes += [f"{r.plan}: {p} did not finish ({why})" for p, why in r.incomplete.items()]
    return "\n".join(out + notes)
