"""Writing files: plans (and any manifest) as tidy, diff-friendly YAML or JSON.

Keys come out in one stable order (the order of FORMATS.md), so two generated plans
diff line by line in a pull request. Writes go through `osdag.files.atomic`: atomic,
the mode kept, never over an input of the command, a link or a device.

JSON is strict JSON, here and for every `--json` output (`json_text`): a number that
is not finite — which no valid input produces — is written as `null`, never as the
`NaN` or `Infinity` that JSON readers reject.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable

import yaml

from osdag.files.atomic import write_file
from osdag.model import Plan, Task

TASK_KEYS = ("id", "robot", "action", "object", "destination", "dependencies", "duration")
PROVENANCE_KEYS = (
    "backend", "model", "mode", "created", "attempts", "reasoning_seconds",
    "prompt_sha256", "prompt_tokens", "completion_tokens", "repairs",
)


def task_to_data(t: Task) -> dict[str, Any]:
    out: dict[str, Any] = {
        "id": t.id,
        "robot": list(t.robot) if isinstance(t.robot, tuple) else t.robot,
        "action": t.action,
        "object": t.object,
        "destination": t.destination,
        "dependencies": list(t.dependencies),
    }
    if t.duration is not None:
        out["duration"] = t.duration
    return out


def _ordered(d: dict[str, Any], first: tuple[str, ...]) -> dict[str, Any]:
    out = {k: d[k] for k in first if k in d}
    out.update((k, d[k]) for k in sorted(d) if k not in out)
    return out


def plan_to_data(plan: Plan, scene_ref: str | None = None) -> dict[str, Any]:
    """The plan as plain data in FORMATS.md order; `scene_ref` is the `scene:` path."""
    ref = scene_ref or plan.scene_ref
    if ref is None:
        raise ValueError("plan_to_data needs the scene path (scene_ref)")
    out: dict[str, Any] = {"osdag": 1, "name": plan.name}
    if plan.instruction:
        out["instruction"] = plan.instruction
    out["scene"] = ref
    out["tasks"] = [task_to_data(t) for t in sorted(plan.tasks, key=lambda t: t.id)]
    if plan.provenance:
        out["provenance"] = _ordered(dict(plan.provenance), PROVENANCE_KEYS)
    return out


class _Dumper(yaml.SafeDumper):
    pass


def _short_lists(dumper, data):
    # [1, 2] and [0.1, 0.2, 0.0] on one line; lists of mappings in block style
    flow = all(isinstance(x, (int, float, str)) and not isinstance(x, bool) for x in data) and len(data) <= 8
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _short_lists)
_Dumper.add_representer(tuple, _short_lists)


def finite(data: Any) -> Any:
    """`data` with every non-finite float replaced by None (JSON has no NaN, no infinity).

    >>> finite({"a": [1.0, float("inf")], "b": float("nan")})
    {'a': [1.0, None], 'b': None}
    """
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: finite(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite(v) for v in data]
    return data


def json_text(data: Any, indent: int | None = 1) -> str:
    """Strict JSON text (non-finite numbers as null), for files and for `--json`."""
    try:
        return json.dumps(data, indent=indent, allow_nan=False, ensure_ascii=False)
    except ValueError:
        return json.dumps(finite(data), indent=indent, allow_nan=False, ensure_ascii=False)


def dumps(data: Any, fmt: str = "yaml") -> str:
    if fmt == "json":
        return json_text(data) + "\n"
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)


def write_document(data: Any, path: Path | str, *, inputs: Iterable[Path | str] = ()) -> Path:
    """Write `data` as YAML (or JSON for `.json`) atomically; return the path."""
    path = Path(path)
    return write_text(dumps(data, "json" if path.suffix.lower() == ".json" else "yaml"), path,
                      inputs=inputs)


def write_text(text: str, path: Path | str, *, inputs: Iterable[Path | str] = (),
               what: str = "output") -> Path:
    """Write `text` to `path` through `osdag.files.atomic.write_file`."""
    return write_file(path, text, inputs=inputs, what=what)


def scene_reference(plan_path: Path | str, scene_path: Path | str, allow_outside: bool = False) -> str:
    """The `scene:` a plan written to `plan_path` needs to name `scene_path`: the path
    relative to the plan's folder. Raises FileError when the scene lies outside the
    workspace the plan would have there (`osdag.files.paths`: reading the plan would then
    need --allow-outside), unless `allow_outside`; a caller may refuse or warn with it."""
    from osdag.errors import FileError, Problem
    from osdag.files.paths import Workspace

    plan_path, scene_path = Path(plan_path), Path(scene_path)
    ws = Workspace.of(plan_path, allow_outside)
    real = Path(os.path.realpath(scene_path))
    if not allow_outside and not ws.contains(real):
        how = ("" if ws.marked else ", the folder above the plan's (no .git or osdag.toml above it)")
        raise FileError(Problem(str(plan_path), f"this plan names its scene {scene_path} outside its workspace "
                                                f"{ws.root}{how}: reading it needs --allow-outside",
                                hint="write the plan inside the scene's project (e.g. its plans/ folder), or put "
                                     "an osdag.toml in a folder above both"))
    return os.path.relpath(real, Path(os.path.realpath(plan_path.parent if str(plan_path.parent) else ".")))


def stdout_file() -> Path | None:
    """The regular file standard output is redirected to (`osdag plan ... > p.yaml`), where
    the system says which (Linux: /proc/self/fd/1); None for a terminal, a pipe, or elsewhere."""
    import stat

    try:
        if not stat.S_ISREG(os.fstat(1).st_mode):
            return None
        target = Path(os.readlink("/proc/self/fd/1"))
    except OSError:
        return None
    try:  # the name must still be the file written to (not deleted, not replaced)
        same = os.path.samestat(os.stat(target), os.fstat(1))
    except OSError:
        return None
    return target if same and target.is_absolute() else None


def printed_scene_reference(scene_path: Path | str) -> tuple[str, str | None]:
    """The `scene:` of a plan printed on standard output, and a note for the user or None.

    Redirected to a file the system names, the reference is from that file's folder, as
    `-o` writes it, so the saved plan reads wherever it was saved. Otherwise it is the
    path as given (from the current folder); on a terminal the note says so, since a
    plan copied elsewhere would not find its scene."""
    target = stdout_file()
    if target is not None:
        return os.path.relpath(os.path.realpath(scene_path), os.path.realpath(target.parent)), None
    ref = str(Path(scene_path))
    note = None
    if os.isatty(1):
        note = (f"note: the plan names its scene as {ref}, from this folder: save it here, or write it "
                "with -o PLAN, which names the scene from the plan's own folder")
    return ref, note


def write_plan(plan: Plan, path: Path | str, scene_path: Path | str | None = None, *,
               inputs: Iterable[Path | str] = ()) -> Path:
    """Write a plan file; its `scene:` is made relative to the plan's folder."""
    path = Path(path)
    ref = plan.scene_ref
    if scene_path is not None or ref is None:
        sp = Path(scene_path) if scene_path is not None else plan.scene.source
        if sp is None:
            raise ValueError("the plan's scene has no file to point to")
        ref = os.path.relpath(Path(sp).resolve(), path.resolve().parent)
    elif plan.source is not None and Path(plan.source).resolve().parent != path.resolve().parent:
        # the same scene, seen from the new folder
        ref = os.path.relpath((Path(plan.source).parent / ref).resolve(), path.resolve().parent)
    return write_document(plan_to_data(plan, ref), path, inputs=inputs)
