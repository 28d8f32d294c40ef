"""The results table: one row per run, in CSV, and every run's JSON beside it.

A sweep's folder holds

* `runs.jsonl` — the journal: one line per finished run, appended (and flushed) the
  moment it finishes, in the order runs finish: `{"row", "key", "params", "json"}`
  where `json` is the object the command prints with `--json` (`osdag simulate`,
  `execute`, `compare`), or `{"row", "key", "params", "error"}` for a run that failed.
  It is what `--resume` reads: a sweep stopped by Ctrl-C, a crash or a lost machine
  goes on where it was. When the sweep ends (Ctrl-C included) it is rewritten in row
  order.
* `results.csv` — the table, in row order: `row`, `key`, `run`, `plan` (or `case`),
  one column per axis the file crosses, then the measures (`status` — ok or error —,
  `complete`, `success`, `makespan`, `lower_bound`, `gap`, `retried`, and a few per
  kind of run) and `error`. Nothing in it depends on where or when a run ran (no wall
  times), so a sweep run serially, on a pool or on Ray gives the same bytes.
  `results.parquet` too when pyarrow is installed.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any, Iterable

from osdag.files.atomic import write_files
from osdag.files.save import finite

JOURNAL, TABLE, PARQUET = "runs.jsonl", "results.csv", "results.parquet"
#: the measure columns every kind of run fills (where it has them), in this order
MEASURES = ("status", "complete", "success", "makespan", "lower_bound", "gap", "retried")


def cell(v: Any) -> str:
    """A value as the CSV writes it: booleans as true/false, None as empty, floats by
    their shortest exact text.

    >>> [cell(x) for x in (True, None, 0.1, 3, "a")]
    ['true', '', '0.1', '3', 'a']
    """
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v, sort_keys=True)
    return str(v)


def _line(rec: dict) -> str:
    """One JSON line, strict (a non-finite number, which JSON has not, as null)."""
    try:
        return json.dumps(rec, ensure_ascii=False, allow_nan=False) + "\n"
    except ValueError:
        return json.dumps(finite(rec), ensure_ascii=False, allow_nan=False) + "\n"


def journal_line(row: dict, outcome: dict) -> str:
    params = {k: v for k, v in row.items() if k not in ("row", "key")}
    rec: dict[str, Any] = {"row": row["row"], "key": row["key"], "params": params}
    if "error" in outcome:
        rec["error"] = outcome["error"]
    else:
        rec["json"] = outcome["result"]
    return _line(rec)


def _table_row(rec: dict, measures) -> dict[str, Any]:
    row = {"row": rec["row"], "key": rec["key"], **rec["params"]}
    if "error" in rec:
        row.update(status="error", error=rec["error"])
    else:
        row.update(status="ok", **measures(rec["params"]["run"], rec["json"]))
    return row


def record_of(measures, row: dict, outcome: dict) -> dict[str, Any]:
    """A finished run as the engine keeps it: its journal line (text) and its table row.
    Worked out where the run ran, so the sweep's own process only writes text."""
    params = {k: v for k, v in row.items() if k not in ("row", "key")}
    rec = {"row": row["row"], "key": row["key"], "params": params, **(
        {"error": outcome["error"]} if "error" in outcome else {"json": outcome["result"]})}
    return {"row": row["row"], "key": row["key"], "ok": "error" not in outcome, "line": _line(rec),
            "table": _table_row(rec, measures)}


def record_from_journal(measures, rec: dict, row: int | None = None) -> dict[str, Any]:
    """A journal record read back (`--resume`), as `record_of` gives it; `row`: its
    number in the grid now (a grown grid numbers rows anew)."""
    if row is not None and row != rec.get("row"):
        rec = dict(rec, row=row)
    return {"row": rec["row"], "key": rec["key"], "ok": "error" not in rec, "line": _line(rec),
            "table": _table_row(rec, measures) if "params" in rec else {}}


def read_journal(folder: Path) -> dict[str, dict]:
    """key → the last record of each run in `folder`'s journal (a torn last line, as a
    killed sweep may leave, is skipped)."""
    path = Path(folder) / JOURNAL
    out: dict[str, dict] = {}
    if not path.is_file():
        return out
    with open(path, encoding="utf-8") as f:
        for line in f:
            try:
                rec = json.loads(line)
            except ValueError:
                continue
            if isinstance(rec, dict) and isinstance(rec.get("key"), str):
                out[rec["key"]] = rec
    return out


class Journal:
    """The append-only journal of one sweep run."""

    def __init__(self, folder: Path):
        self.path = Path(folder) / JOURNAL
        self.path.parent.mkdir(parents=True, exist_ok=True)
        torn = False
        if self.path.exists() and self.path.stat().st_size:
            with open(self.path, "rb") as f:  # a run killed mid-write leaves a line without its end
                f.seek(-1, 2)
                torn = f.read(1) != b"\n"
        self._f = open(self.path, "a", encoding="utf-8")
        if torn:
            self._f.write("\n")

    def add(self, line: str) -> None:
        self._f.write(line)
        self._f.flush()

    def close(self) -> None:
        self._f.close()


def columns(target: str, axes: Iterable[str], extra: Iterable[str] = ()) -> list[str]:
    return ["row", "key", "run", target, *axes, *MEASURES, *extra, "error"]


def table_rows(records: list[dict], cols: list[str]) -> list[dict[str, Any]]:
    """The table rows of records (`record_of`), in row order, with the columns `cols`."""
    return [{c: rec["table"].get(c) for c in cols} for rec in sorted(records, key=lambda r: r["row"])]


def csv_text(rows: list[dict[str, Any]], cols: list[str]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([cell(r[c]) for c in cols])
    return buf.getvalue()


def _parquet(rows: list[dict[str, Any]], cols: list[str]):
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None

    def write(f) -> None:
        pq.write_table(pa.table({c: [cell(r[c]) for r in rows] for c in cols}), f)

    return write


def write_tables(folder: Path, records: list[dict], rows: list[dict[str, Any]], cols: list[str],
                 kept: Iterable[str] = ()) -> list[Path]:
    """`results.csv` (and `.parquet` where pyarrow is) of the table `rows`, and the
    journal: the lines of `records` in the order given, then the `kept` lines (runs of
    an earlier grid, kept as they were)."""
    folder = Path(folder)
    items: list[tuple[Path, Any]] = [
        (folder / TABLE, csv_text(rows, cols)),
        (folder / JOURNAL, "".join(r["line"] for r in records) + "".join(kept)),
    ]
    pq = _parquet(rows, cols)
    if pq is not None:
        items.append((folder / PARQUET, pq))
    return write_files(items, what="sweep results")
