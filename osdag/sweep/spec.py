"""A sweep file: what to run, over which plans or cases, and the axes to cross.

Read like every other OSDAG file (`osdag.files`): YAML or JSON, the safe loader, the
JSON Schema `schemas/sweep.schema.json` (line-numbered problems, "did you mean"), then
the checks the schema cannot make — an axis that does not apply to the kind of run, a
plan pattern that matches nothing, a path outside the workspace. Every problem names
the file, its line and the key; `load_sweep` raises one `OsdagError` listing them all.
"""

from __future__ import annotations

import dataclasses
import glob
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from osdag.errors import FileError, OsdagError, Problem
from osdag.files.document import LineDict, read_document
from osdag.files.load import schema_problems
from osdag.files.paths import Workspace

#: what a run can be, and the axes each kind reads (in the order table columns take)
AXES = {
    "simulate": ("policy", "durations", "layout", "noise", "faults", "seed"),
    "execute": ("policy", "layout", "faults", "drops", "seed"),
    "compare": ("durations", "layout", "seed"),
    "eval": ("arm", "backend", "seed"),
}
#: an axis left out of the file takes this one value
DEFAULTS: dict[str, Any] = {"policy": "online", "durations": None, "layout": 0.0, "noise": 0.0,
                            "faults": 0.0, "drops": 0.0, "seed": 0, "arm": "reader", "backend": "llamacpp"}
#: the settings each kind reads
SETTINGS = {
    "simulate": ("max_retries", "time_limit"),
    "execute": ("max_retries",),
    "compare": ("policies", "time_limit"),
    "eval": ("attempts",),
}
#: at most this many runs in one sweep
MAX_RUNS = 1_000_000


@dataclass(frozen=True)
class Sweep:
    """A sweep file, checked. `plans` are workspace-relative paths (text), `axes` the
    values of every axis its kind reads (one value for those the file leaves out)."""

    name: str
    run: str
    source: Path
    root: Path  # the workspace: every path of a row is relative to it
    plans: tuple[str, ...] = ()
    cases: tuple[str, ...] = ()
    split: str = "test"
    axes: dict[str, tuple] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)
    output: Path | None = None
    description: str | None = None

    @property
    def crossed(self) -> tuple[str, ...]:
        """The axes the file sets (those the tables and the summary show)."""
        return tuple(a for a in AXES[self.run] if a in self.given)

    given: tuple[str, ...] = ()

    @property
    def size(self) -> int:
        n = len(self.plans) if self.run != "eval" else max(1, len(self.cases))
        for v in self.axes.values():
            n *= len(v)
        return n


def _seeds(v: Any) -> Sequence[int]:
    """A list of seeds, or {from, count} as a range: its size is known before it is
    expanded (a count of 10^8 is refused at once, not after building 10^8 seeds)."""
    if isinstance(v, dict):
        return range(int(v["from"]), int(v["from"]) + int(v["count"]))
    return tuple(int(x) for x in v)


def _line(d: Any, key: str) -> int | None:
    return d.key_line(key) if isinstance(d, LineDict) else None


def _plans(patterns: list[str], sweep_file: Path, ws: Workspace, data: Any) -> tuple[list[str], list[Problem]]:
    """Each pattern's files, relative to the workspace root, in pattern then name order."""
    out: list[str] = []
    probs: list[Problem] = []
    line = _line(data, "plans")
    base = sweep_file.parent
    for pat in patterns:
        full = str(base / pat)
        found = sorted(glob.glob(full)) if glob.has_magic(pat) else ([full] if os.path.isfile(full) else [])
        if not found:
            probs.append(Problem(str(sweep_file), f"plans: {pat!r} matches no file" if glob.has_magic(pat)
                                 else f"plans: no such plan {pat}", line=line))
            continue
        for f in found:
            try:
                real = ws.check(f, "plan", str(sweep_file), pat, line)
            except FileError as e:
                probs += e.problems
                continue
            rel = os.path.relpath(real, ws.root)
            if rel not in out:
                out.append(rel)
    return out, probs


def load_sweep(path: Path | str, *, allow_outside: bool = False) -> Sweep:
    """The sweep file at `path`, checked; an `OsdagError` listing every problem."""
    path = Path(path)
    file = str(path)
    ws = Workspace.of(path, allow_outside)
    data = read_document(path, "sweep")
    problems = schema_problems(data, "sweep", file)
    if problems:
        raise FileError(sorted(problems, key=lambda p: (p.line is None, p.line or 0)))
    kind = data["run"]
    axes_in = data.get("axes") or {}
    for a in axes_in:
        if a.startswith("x-") or a in AXES[kind]:
            continue
        where = [k for k, v in AXES.items() if a in v]
        problems.append(Problem(file, f"axis {a!r} does not apply to run: {kind} (it is an axis of "
                                      f"{' and '.join(where)}; {kind} reads: {', '.join(AXES[kind])})",
                                line=_line(axes_in, a)))
    settings = {k: v for k, v in (data.get("settings") or {}).items() if not k.startswith("x-")}
    for k in settings:
        if k not in SETTINGS[kind]:
            problems.append(Problem(file, f"setting {k!r} does not apply to run: {kind} "
                                          f"(it reads: {', '.join(SETTINGS[kind]) or 'none'})",
                                    line=_line(data.get("settings"), k)))
    plans: list[str] = []
    if kind == "eval":
        if "plans" in data:
            problems.append(Problem(file, "run: eval plans the benchmark's cases itself: give `cases` "
                                          "(ids or categories), not `plans`", line=_line(data, "plans")))
    else:
        for k in ("cases", "split"):
            if k in data:
                problems.append(Problem(file, f"{k!r} belongs to run: eval (run: {kind} reads `plans`)",
                                        line=_line(data, k)))
        if "plans" not in data:
            problems.append(Problem(file, f"run: {kind} needs `plans`: plan files or patterns, relative "
                                          "to this file", line=getattr(data, "line", None)))
        else:
            plans, bad = _plans(data["plans"], path, ws, data)
            problems += bad
    axes: dict[str, tuple] = {}
    for a in AXES[kind]:
        if a not in axes_in:
            axes[a] = (DEFAULTS[a],)
        elif a == "seed":
            axes[a] = _seeds(axes_in[a])
        elif a == "durations":
            vals = []
            for v in axes_in[a]:
                if v is None:
                    vals.append(None)
                    continue
                folder = path.parent / v
                if not folder.is_dir():
                    problems.append(Problem(file, f"axes.durations: no such folder of skill manifests {v}",
                                            line=_line(axes_in, a)))
                    continue
                try:
                    vals.append(os.path.relpath(ws.check(folder, "skills folder", file, v, _line(axes_in, a)),
                                                ws.root))
                except FileError as e:
                    problems += e.problems
            axes[a] = tuple(vals)
        else:
            axes[a] = tuple(axes_in[a])
        if not isinstance(axes[a], range) and len(set(map(repr, axes[a]))) != len(axes[a]):
            problems.append(Problem(file, f"axes.{a}: a value is given twice", line=_line(axes_in, a)))
    if "policy" in axes_in or "policies" in settings:
        from osdag.policies.registry import names

        known = names()
        for p in list(axes.get("policy", ())) + list(settings.get("policies", ())):
            if p not in known:
                import difflib

                close = difflib.get_close_matches(p, known, n=1)
                problems.append(Problem(file, f"unknown policy {p!r} (osdag policies lists them: "
                                              f"{', '.join(known)})",
                                        line=_line(axes_in, "policy") or _line(data, "settings"),
                                        hint=f"did you mean {close[0]}?" if close else None))
    output = None
    if "output" in data:  # results are written there: a sweep from a pull request may not aim outside
        try:
            output = ws.check(path.parent / str(data["output"]), "output folder", file, str(data["output"]),
                              _line(data, "output"))
        except OsdagError as e:
            problems.extend(e.problems)
    if problems:
        raise FileError(sorted(problems, key=lambda p: (p.line is None, p.line or 0)))  # in file order
    sw = Sweep(name=data["name"], run=kind, source=path, root=ws.root, plans=tuple(plans),
               cases=tuple(data.get("cases", ())), split=data.get("split", "test"), axes=axes,
               settings=settings, output=output,
               description=data.get("description"), given=tuple(a for a in AXES[kind] if a in axes_in))
    if sw.size > MAX_RUNS:
        raise FileError(Problem(file, f"the grid has {sw.size:,} runs, over the limit of {MAX_RUNS:,}",
                                line=_line(data, "axes")))
    return dataclasses.replace(sw, axes={a: tuple(v) for a, v in sw.axes.items()})  # a range, expanded
