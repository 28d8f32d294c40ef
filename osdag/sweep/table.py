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


def journal_line(row: dict, outcome: dict) -> str:
    params = {k: v for k, v in row.items() if k not in ("row", "key")}
    rec: dict[str, Any] = {"row": row["row"], "key": row["key"], "params": params}
    if "error" in outcome:
        rec["error"] = outcome["error"]
    else:
        rec["json"] = outcome["result"]
    return json.dumps(finite(rec), ensure_ascii=False, allow_nan=False, sort_keys=False) + "\n"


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
        self._f = open(self.path, "a", encoding="utf-8")

    def add(self, row: dict, outcome: dict) -> None:
        self._f.write(journal_line(row, outcome))
        self._f.flush()

    def close(self) -> None:
        self._f.close()


def columns(target: str, axes: Iterable[str], extra: Iterable[str] = ()) -> list[str]:
    return ["row", "key", "run", target, *axes, *MEASURES, *extra, "error"]


def table_rows(records: list[dict], cols: list[str], measures) -> list[dict[str, Any]]:
    """Each journal record as a table row: its parameters, then `measures(kind, json)`."""
    out = []
    for rec in sorted(records, key=lambda r: r["row"]):
        row = {"row": rec["row"], "key": rec["key"], **rec["params"]}
        if "error" in rec:
            row.update(status="error", error=rec["error"])
        else:
            row.update(status="ok", **measures(rec["params"]["run"], rec["json"]))
        out.append({c: row.get(c) for c in cols})
    return out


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


def write_tables(folder: Path, records: list[dict], cols: list[str], measures, keep: int | None = None) -> list[Path]:
    """`results.csv` (and `.parquet` where pyarrow is) of the first `keep` records (all
    by default), and the journal of every record, in the order given."""
    folder = Path(folder)
    rows = table_rows(records[:keep], cols, measures)
    items: list[tuple[Path, Any]] = [
        (folder / TABLE, csv_text(rows, cols)),
        (folder / JOURNAL, "".join(json.dumps(finite(r), ensure_ascii=False, allow_nan=False) + "\n"
                                   for r in records)),
    ]
    pq = _parquet(rows, cols)
    if pq is not None:
        items.append((folder / PARQUET, pq))
    return write_files(items, what="sweep results")
