"""The summary: per axis and value, what the runs came to.

For every axis the sweep crosses with more than one value, and for the plans (or
cases), each value's runs are summarised: `runs`, `errors` (runs that failed to run),
`success_rate` (over the runs that ran), and over the runs that finished with a
makespan, its `mean`, spread (`sd`, the sample standard deviation; 0 for one run),
`min`, `max`, and the mean `gap` to the lower bound where the runs have one. The same
rows go to `summary.csv`, print as a table, and draw as `summary.png` (one panel per
axis: the mean makespan with ±sd bars, the success rate written on each bar) where
matplotlib is installed.
"""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

from osdag.sweep.table import cell, csv_text

COLUMNS = ["axis", "value", "runs", "errors", "success_rate", "mean", "sd", "min", "max", "gap"]
SUMMARY_CSV, SUMMARY_PNG = "summary.csv", "summary.png"


def _num(v: Any) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def group(rows: list[dict], axis: str, value: Any) -> dict[str, Any]:
    """The summary row of the table rows whose `axis` is `value`."""
    ran = [r for r in rows if r["status"] == "ok"]
    spans = [m for r in ran if r.get("complete") and (m := _num(r.get("makespan"))) is not None]
    gaps = [g for r in ran if r.get("complete") and (g := _num(r.get("gap"))) is not None]
    ok = [r for r in ran if r.get("success")]
    r6 = lambda x: round(x, 6)  # noqa: E731
    return {
        "axis": axis, "value": value, "runs": len(rows), "errors": len(rows) - len(ran),
        "success_rate": r6(len(ok) / len(ran)) if ran else None,
        "mean": r6(statistics.fmean(spans)) if spans else None,
        "sd": r6(statistics.stdev(spans)) if len(spans) > 1 else (0.0 if spans else None),
        "min": r6(min(spans)) if spans else None, "max": r6(max(spans)) if spans else None,
        "gap": r6(statistics.fmean(gaps)) if gaps else None,
    }


def summarise(rows: list[dict], axes: list[str]) -> list[dict[str, Any]]:
    """The summary rows: every run (`axis: all`), then each axis of more than one value
    (the plan or case first), its values in the order the grid met them. Not the seed:
    seeds are the replicates each value's spread is over."""
    out = [group(rows, "all", "")] if rows else []
    for axis in axes:
        if axis == "seed":
            continue
        values = list(dict.fromkeys(cell(r.get(axis)) for r in rows))
        if len(values) < 2:
            continue
        for v in values:
            out.append(group([r for r in rows if cell(r.get(axis)) == v], axis, v))
    return out


def text_table(summary: list[dict]) -> str:
    """The summary as a fixed-width table for the terminal."""
    head = ["axis", "value", "runs", "err", "success", "mean", "sd", "min", "max", "gap"]
    lines = [f"{head[0]:<10} {head[1]:<26} {head[2]:>5} {head[3]:>4} {head[4]:>8} {head[5]:>9} "
             f"{head[6]:>8} {head[7]:>9} {head[8]:>9} {head[9]:>7}"]

    def f(x, spec):
        return "—" if x is None else format(x, spec)

    def pct(x, spec):
        return "—" if x is None else format(100 * x, spec) + "%"

    for s in summary:
        value = str(s["value"])
        value = value if len(value) <= 26 else "…" + value[-25:]
        lines.append(f"{s['axis']:<10} {value:<26} {s['runs']:>5} {s['errors']:>4} "
                     f"{pct(s['success_rate'], '.1f'):>8} {f(s['mean'], '9.3f'):>9} {f(s['sd'], '8.3f'):>8} "
                     f"{f(s['min'], '9.3f'):>9} {f(s['max'], '9.3f'):>9} {pct(s['gap'], '.1f'):>7}")
    if any(s["errors"] for s in summary):  # a reader took 100 % with errors for all of them
        lines.append("success is over the runs that ran; err counts the runs that failed to run "
                     "(their messages are in results.csv)")
    return "\n".join(lines)


def summary_csv(summary: list[dict]) -> str:
    return csv_text(summary, COLUMNS)


def plot(summary: list[dict], title: str):
    """A function drawing `summary.png` into a binary file, or None without matplotlib
    (or with nothing but the `all` row to draw)."""
    axes = list(dict.fromkeys(s["axis"] for s in summary if s["axis"] != "all"))
    if not axes:
        return None
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None

    def draw(f) -> None:
        fig, panels = plt.subplots(len(axes), 1, figsize=(8, 2.6 * len(axes)), squeeze=False)
        for ax, name in zip(panels[:, 0], axes):
            rows = [s for s in summary if s["axis"] == name]
            labels = [str(s["value"])[-24:] for s in rows]
            means = [s["mean"] or 0.0 for s in rows]
            sds = [s["sd"] or 0.0 for s in rows]
            bars = ax.bar(range(len(rows)), means, yerr=sds, capsize=3, color="#4c72b0")
            for b, s in zip(bars, rows):
                sr = s["success_rate"]
                ax.annotate("—" if sr is None else f"{100 * sr:.0f}%", (b.get_x() + b.get_width() / 2, b.get_height()),
                            ha="center", va="bottom", fontsize=8, xytext=(0, 2), textcoords="offset points")
            ax.set_xticks(range(len(rows)), labels, rotation=20 if len(rows) > 4 else 0, fontsize=8)
            ax.set_ylabel("makespan (s)")
            ax.set_title(f"{name} (bars: mean ± sd; text: success rate)", fontsize=9)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        fig.savefig(f, format="png", dpi=100)
        plt.close(fig)

    return draw


def outputs(folder: Path, summary: list[dict], title: str) -> list[tuple[Path, Any]]:
    """(path, content) of the summary files, for one atomic write with the tables."""
    items: list[tuple[Path, Any]] = [(Path(folder) / SUMMARY_CSV, summary_csv(summary))]
    draw = plot(summary, title)
    if draw is not None:
        items.append((Path(folder) / SUMMARY_PNG, draw))
    return items
