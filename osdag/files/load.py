"""Loading: YAML/JSON files → the model, refusing what is unsafe or malformed.

Every kind of file of FORMATS.md (plan, scene, robot manifest, skill manifest) is read
the same way:

1. the path is confined to the plan's workspace (`osdag.files.paths`: the folder with
   `.git` or `osdag.toml` above the plan, plus the skills and robots OSDAG ships),
   unless `allow_outside`; only regular files are read, the size capped while reading;
2. parsed into JSON-typed data (`osdag.files.document`: YAML 1.1 quirks, non-JSON tags,
   non-finite numbers and control characters refused; nodes and nesting bounded while
   reading; a file without an `osdag:` key refused unread);
3. checked against its JSON Schema (`osdag.files.schemas`: draft 2020-12), in time
   linear in the file: only the items that fail the fast check are explained;
4. checked against `osdag.files.limits` (how many tasks, how long a duration, how far
   a position) and turned into frozen dataclasses, every path resolved relative to
   its file.

Whatever is wrong is raised as one `OsdagError` listing every problem found, each with
the file, the line where the loader knows it, and the task id. Whether the plan makes
sense (robots exist, objects are reachable, it can finish) is `osdag.core.validate`'s job.
"""

from __future__ import annotations

import math
import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

from osdag.errors import FileError as OsdagError, Problem, shown_path  # every error raised here is a FileError
from osdag.files.bulk import paused_gc
from osdag.files.conform import compile_schema
from osdag.files.document import (  # noqa: F401  (re-exported: the loader's public names)
    EXTENSIONS,
    LineDict,
    json_task_lines,
    read_document,
    with_task_lines,
)
from osdag.files.limits import (
    MAX_FILE_BYTES,  # noqa: F401
    MAX_METRES,
    MAX_OBJECTS,
    MAX_ROBOTS,
    MAX_SECONDS,
    MAX_SPEED,
    MAX_TASKS,
)
from osdag.files.paths import Workspace
from osdag.model import (
    DurationModel,
    Goal,
    Handoff,
    Plan,
    Robot,
    Scene,
    SceneObject,
    Skill,
    Task,
)
from osdag.files.schemas import (  # noqa: F401  (re-exported: the loader's public names)
    FORMAT_VERSION,
    _item_schema,
    schema,
    schema_dir,
    schema_problems,
    shipped_skills_dir,
    validator,
)

#: a skill name is also a file name: letters, digits, '-' and '_', nothing else
SKILL_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*\Z")


def _check(data: dict, kind: str, path: Path) -> None:
    problems = schema_problems(data, kind, str(path), path)
    if problems:
        raise OsdagError(problems)


# -- numbers in range -------------------------------------------------------------------


def _range(data: dict, key: str, lo: float, hi: float, file: str, line, task=None,
           label: str | None = None) -> list[Problem]:
    """A problem when `data[key]` (a number, by the schema) is not finite in [lo, hi]
    (at the key's own line where the file gives it)."""
    if isinstance(data, LineDict):
        line = data.key_line(key) or line
    v = data.get(key)
    if v is None or isinstance(v, bool) or not isinstance(v, (int, float)):
        return []
    if isinstance(v, float) and not math.isfinite(v):
        return [Problem(file, f"'{label or key}' must be a finite number, not {v}", line=line, task=task,
                        code="value")]
    if not lo <= v <= hi:
        return [Problem(file, f"'{label or key}' must be between {lo:g} and {hi:g}, not {v:g}",
                        line=line, task=task, code="value")]
    return []


def _point(v, key: str, file: str, line, what: str) -> list[Problem]:
    bad = [x for x in v if not (isinstance(x, (int, float)) and math.isfinite(x) and abs(x) <= MAX_METRES)]
    if bad:
        return [Problem(file, f"{what}: '{key}' coordinates must be finite, within ±{MAX_METRES:g} m "
                              f"(got {bad[0]})", line=line)]
    return []


def _count(items, limit: int, what: str, file: str) -> None:
    if isinstance(items, list) and len(items) > limit:
        raise OsdagError(Problem(file, f"{len(items):,} {what}, over the limit of {limit:,}", code="limit"))


def _vec(v) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


# -- manifests and scenes ---------------------------------------------------------------


def find_manifest(folder: Path, name: str) -> Path | None:
    for ext in EXTENSIONS:
        p = folder / f"{name}{ext}"
        if p.is_file():
            return p
    return None


#: a skill manifest's duration terms after `base`, in `DurationModel`'s order
DURATION_TERMS = ("per_metre", "per_carry_metre", "per_radian", "per_lift_metre", "per_heading_radian",
                  "per_depth_metre")


@lru_cache(maxsize=256)
def _load_skill_cached(path: Path, mtime: float) -> Skill:
    data = read_document(path, "skill manifest")
    _check(data, "skill", path)
    d = data["duration"]
    line = data.line if isinstance(data, LineDict) else None
    probs = _range(d, "base", 0.0, MAX_SECONDS, str(path), line, label="duration.base")
    for key in DURATION_TERMS:
        probs += _range(d, key, 0.0, MAX_SECONDS, str(path), line, label=f"duration.{key}")
    probs += _range(d, "noise_pct", 0.0, 1000.0, str(path), line, label="duration.noise_pct")
    probs += _range(d, "per_fold_metre", 0.0, MAX_SECONDS, str(path), line, label="duration.per_fold_metre")
    probs += _range(d, "fold_within", 0.0, 100.0, str(path), line, label="duration.fold_within")
    z = d.get("zone")
    at = d.key_line if isinstance(d, LineDict) else (lambda _k: line)
    if isinstance(z, dict) and z["from"] > z["to"]:
        probs.append(Problem(str(path), f"duration.zone: 'from' ({z['from']}) must not be after 'to' "
                                        f"({z['to']})", line=at("zone") or line))
    if d.get("per_fold_metre") and not d.get("fold_within"):
        probs.append(Problem(str(path), "duration.per_fold_metre needs duration.fold_within (the radius, "
                                        "in metres, inside which it counts)", line=at("per_fold_metre") or line))
    if not SKILL_NAME.match(data["name"]):
        probs.append(Problem(str(path), f"skill name {data['name'][:40]!r} must use only letters, "
                                        "digits, '-' and '_'", line=line))
    if probs:
        raise OsdagError(probs)
    noise = d.get("noise_pct")
    return Skill(
        name=data["name"],
        needs_destination=data["needs_destination"],
        duration=DurationModel(float(d["base"]), **{k: float(d.get(k, 0.0)) for k in DURATION_TERMS},
                               noise_pct=None if noise is None else float(noise),
                               zone=_zone(d.get("zone")),
                               per_fold_metre=float(d.get("per_fold_metre", 0.0)),
                               fold_within=float(d.get("fold_within", 0.0))),
        preconditions=tuple(data["preconditions"]),
        effects=tuple(data["effects"]),
        source=path,
    )


def _zone(v) -> tuple[float, float] | None:
    """A skill's `duration.zone` (true, false or {from, to}) as (from, to) shares."""
    if v is True:
        return (0.0, 1.0)
    if isinstance(v, dict):
        return (float(v["from"]), float(v["to"]))
    return None


def load_skill(path: Path | str) -> Skill:
    path = Path(path).resolve()
    try:
        mtime = path.stat().st_mtime
    except OSError:
        mtime = 0.0
    return _load_skill_cached(path, mtime)


def resolve_skill(name: str, robot_manifest: Path, workspace: Workspace | None = None) -> Path | None:
    """`skills/NAME.yaml` beside the manifest's folder, else the skills OSDAG ships.

    `name` must be a plain name (no '/', no '..'); the folder beside the manifest is
    looked into only when it lies in the workspace.
    """
    if not SKILL_NAME.match(name):
        return None
    beside = robot_manifest.parent.parent / "skills"
    if workspace is None or workspace.allow_outside or workspace.contains(beside.resolve()):
        found = find_manifest(beside, name)
        if found is not None and (workspace is None or workspace.allow_outside
                                  or workspace.contains(found.resolve())):
            return found
    return find_manifest(shipped_skills_dir(), name)


def load_robot_manifest(path: Path | str) -> dict:
    path = Path(path)
    data = read_document(path, "robot manifest")
    _check(data, "robot", path)
    line = data.line if isinstance(data, LineDict) else None
    probs = _range(data, "reach", 0.0, MAX_METRES, str(path), line)
    probs += _range(data, "speed", 1.0 / MAX_SPEED, MAX_SPEED, str(path), line)
    for s in data["skills"]:
        if not SKILL_NAME.match(s):
            probs.append(Problem(str(path), f"skill name {s[:40]!r} must use only letters, digits, "
                                            "'-' and '_' (it names the file skills/NAME.yaml)", line=line))
    if probs:
        raise OsdagError(probs)
    return data


def _robot(r: dict, m: dict, mpath: Path, model_path: Path | None) -> Robot:
    """A scene's robot entry `r` with its manifest `m` (read from `mpath`)."""
    return Robot(
        id=r["id"],
        kind=m["kind"],
        base=_vec(r["base"]),
        reach=float(r.get("reach", m["reach"])),
        skills=tuple(m["skills"]),
        speed=float(m.get("speed", 1.0)),
        manifest_name=m["name"],
        model=model_path,
        source=mpath,
    )


def load_scene(path: Path | str, *, workspace: Workspace | None = None,
               allow_outside: bool = False) -> Scene:
    """Read a scene and every robot and skill manifest it names.

    Every manifest, skill and model must lie in the workspace (by default the scene's
    own, see `osdag.files.paths`) unless `allow_outside`.
    """
    path = Path(path)
    file = str(path)
    ws = workspace or Workspace.of(path, allow_outside)
    ws.check(path, "the scene")
    data = read_document(path, "scene")
    _count(data.get("robots"), MAX_ROBOTS, "robots", file)
    _count(data.get("objects"), MAX_OBJECTS, "objects", file)
    _check(data, "scene", path)
    problems: list[Problem] = []
    skills: dict[str, Skill] = {}
    robots = []
    # robots that share a manifest: it is read, and its problems said, once
    loaded: dict[Path, tuple[dict, Path | None]] = {}
    failed: set[Path] = set()
    for r in data["robots"]:
        line = getattr(r, "line", None)
        problems += _range(r, "reach", 0.0, MAX_METRES, file, line, label=f"robot {r['id']}: reach")
        problems += _point(r["base"], "base", file, line, f"robot {r['id']}")
        try:
            mpath = ws.check(path.parent / r["manifest"], f"robot {r['id']}: manifest", file,
                             r["manifest"], line)
        except OsdagError as e:
            problems.extend(e.problems)
            continue
        if mpath in failed:
            continue
        if mpath in loaded:
            m, model_path = loaded[mpath]
            robots.append(_robot(r, m, mpath, model_path))
            continue
        try:
            m = load_robot_manifest(mpath)
        except OsdagError as e:
            if len(e.problems) == 1 and e.problems[0].message.startswith("no such"):
                problems.append(
                    Problem(file, f"robot {r['id']}: manifest {r['manifest']} not found", line=line)
                )
            else:
                problems.extend(e.problems)
                failed.add(mpath)
            continue
        for s in m["skills"]:
            sp = resolve_skill(s, mpath, ws)
            if sp is None:
                problems.append(
                    Problem(
                        str(mpath),
                        f"skill {s!r}: no file skills/{s}.yaml beside robots/ "
                        "and OSDAG ships no such skill",
                        line=getattr(m, "line", None),
                    )
                )
                continue
            try:
                sk = load_named_skill(sp, s)
            except OsdagError as e:
                problems.extend(e.problems)
                continue
            if sk.name in skills and skills[sk.name].source != sk.source:
                problems.append(
                    Problem(
                        file,
                        f"two different manifests for skill {s!r}: "
                        f"{skills[sk.name].source} and {sk.source}",
                        line=line,
                    )
                )
            skills[sk.name] = sk
        model = m.get("model")
        model_path = None
        if model:
            try:
                model_path = ws.check(mpath.parent / model, f"robot {r['id']}: model", str(mpath),
                                      model, getattr(m, "line", None))
            except OsdagError as e:
                problems.extend(e.problems)
                failed.add(mpath)
                continue
        loaded[mpath] = (m, model_path)
        robots.append(_robot(r, m, mpath, model_path))
    objects = []
    for o in data["objects"]:
        line = getattr(o, "line", None)
        problems += _point(o["position"], "position", file, line, f"object {o['id']}")
        problems += _range(o, "size", 0.0, MAX_METRES, file, line, label=f"object {o['id']}: size")
        if problems:
            continue
        objects.append(
            SceneObject(
                id=o["id"],
                kind=o["kind"],
                position=_vec(o["position"]),
                color=o.get("color"),
                state=dict(o.get("state") or {}),
            )
        )
    if problems:
        raise OsdagError(problems)
    rids = {r.id for r in robots}
    handoffs = []
    for h in data.get("handoffs") or []:
        line = getattr(h, "line", None)
        for end in ("from", "to"):
            if h[end] not in rids:
                problems.append(Problem(file, f"handoff {end}: unknown robot {h[end]!r}", line=line))
        if h.get("position") is not None:
            bad = _point(h["position"], "position", file, line, f"handoff {h['from']} → {h['to']}")
            if bad:
                problems += bad
                continue
            pos = _vec(h["position"])
        elif h["from"] in rids and h["to"] in rids:
            a = next(r.base for r in robots if r.id == h["from"])
            b = next(r.base for r in robots if r.id == h["to"])
            pos = tuple((x + y) / 2 for x, y in zip(a, b))
        else:
            continue
        handoffs.append(Handoff(h["from"], h["to"], pos))  # type: ignore[arg-type]
    goal = tuple(
        Goal(g["object"], inside=g.get("in"), state=dict(g["state"]) if "state" in g else None)
        for g in data.get("goal") or []
    )
    if problems:
        raise OsdagError(problems)
    return Scene(
        name=data["name"],
        robots=tuple(robots),
        objects=tuple(objects),
        skills=skills,
        handoffs=tuple(handoffs),
        goal=goal,
        source=path,
        handoff_defaults=bool(data.get("handoff_defaults", False)),
    )


# -- plans ------------------------------------------------------------------------------


def _plain_ids(t: dict, file: str, line) -> list[Problem]:
    """Task ids and dependencies are plain integers (the schema lets 2.0 through)."""
    out = []
    tid = t["id"]
    if type(tid) is not int:
        out.append(Problem(file, f"task id {tid!r} must be a plain integer (write {int(tid)})", line=line,
                           code="value"))
    bad = [d for d in t["dependencies"] if type(d) is not int]
    if bad:
        out.append(Problem(file, f"dependency {bad[0]!r} must be a plain integer task id", line=line,
                           task=tid if type(tid) is int else None, code="value"))
    return out


def task_follows_schema(t: Any) -> bool:
    """Does one task (an item of a plan's `tasks`) follow the plan schema?"""
    return compile_schema(_item_schema("plan", "tasks"))[0](t)


def task_value_problems(t: dict, file: str, line: int | None = None) -> list[Problem]:
    """What a task that follows the schema may still hold that the loader refuses: an id
    or a dependency that is a float (2.0), a duration past `limits.MAX_SECONDS`."""
    if type(t["id"]) is not int or not all(type(d) is int for d in t["dependencies"]):
        return _plain_ids(t, file, line)
    if t.get("duration") is not None:
        return _range(t, "duration", 0.0, MAX_SECONDS, file, line, task=t["id"])
    return []


def plan_from_data(
    data: dict, *, source: Path | str | None = None, scene: Scene | None = None,
    workspace: Workspace | None = None, allow_outside: bool = False,
) -> Plan:
    """Turn already-parsed plan data into a Plan; load its scene unless one is given.

    The scene must lie in the workspace (by default the plan's, see
    `osdag.files.paths`) unless `allow_outside`.
    """
    file = str(source) if source is not None else "<plan>"
    src = Path(source) if source is not None else None
    if not isinstance(data, dict):
        raise OsdagError(Problem(file, "a plan must be a mapping (key: value)"))
    _count(data.get("tasks"), MAX_TASKS, "tasks", file)
    problems = schema_problems(data, "plan", file, src)
    if problems:
        raise OsdagError(problems)
    tasks = []
    append = tasks.append
    for t in data["tasks"]:
        line = None if type(t) is dict else getattr(t, "line", None)  # a LineDict (YAML) knows its line
        tid, deps, dur = t["id"], t["dependencies"], t.get("duration")
        # what `task_value_problems` refuses, cleared in one test for the usual task
        if not (type(tid) is int and (dur is None or (type(dur) is float or type(dur) is int)
                                      and 0.0 <= dur <= MAX_SECONDS) and all(type(d) is int for d in deps)):
            bad = task_value_problems(t, file, line)
            if bad:
                problems += bad
                continue
        robot = t["robot"]
        append(Task(tid, tuple(robot) if isinstance(robot, list) else robot, t["action"], t["object"],
                    t.get("destination"), tuple(deps), float(dur) if dur is not None else None, line))
    if problems:
        raise OsdagError(with_task_lines(problems, src))
    if scene is None:
        base = src.parent if src is not None else Path.cwd()
        ws = workspace or Workspace.of(src if src is not None else base / "plan.yaml", allow_outside)
        spath = Path(os.path.normpath(base / data["scene"]))  # plans/../x.yaml is x.yaml, as said
        ws.check(spath, "scene", file, data["scene"], getattr(data, "line", None))
        try:
            scene = load_scene(spath, workspace=ws)
        except OsdagError as e:
            if (len(e.problems) == 1 and e.problems[0].file == str(spath)
                    and e.problems[0].message.startswith("no such")):
                raise OsdagError(Problem(file, f"scene {data['scene']} not found")) from None
            raise
    return Plan(
        name=data["name"],
        scene=scene,
        tasks=tuple(tasks),
        instruction=data.get("instruction"),
        provenance=dict(data["provenance"]) if data.get("provenance") else None,
        source=src,
        scene_ref=data["scene"],
    )


@paused_gc
def load_plan(path: Path | str, *, scene: Scene | None = None, allow_outside: bool = False) -> Plan:
    """Read a plan file and the scene (and manifests) it names.

    Every file the plan names must lie in its workspace (`osdag.files.paths`) unless
    `allow_outside`; a plan that is a link to a file outside it is refused too.
    """
    path = Path(path)
    ws = Workspace.of(path, allow_outside)
    ws.check(path, "the plan")
    data = read_document(path, "plan")
    return plan_from_data(data, source=path, scene=scene, workspace=ws)


def load_named_skill(path: Path, name: str) -> Skill:
    """`load_skill(path)`, refused unless the manifest's name is `name` (its file's)."""
    sk = load_skill(path)
    if sk.name != name:
        raise OsdagError(Problem(shown_path(str(path)), f"the file for skill {name!r} says name: {sk.name!r}; "
                                            "a skill's name and its file name must match"))
    return sk


def override_skills(plan: Plan, folder: Path | str) -> Plan:
    """The plan with the scene's skills replaced by the manifests found in `folder`.

    `folder` holds NAME.yaml files (or a `skills/` subfolder of them), e.g. written by
    `osdag calibrate`; skills it does not have are kept as they were. Each manifest's
    name must be its file's; the caller validates the plan again with them (`osdag
    simulate --skills`).
    """
    import dataclasses

    folder = Path(folder)
    if (folder / "skills").is_dir():
        folder = folder / "skills"
    if not folder.is_dir():
        raise OsdagError(Problem(str(folder), "is a file, not a folder of skill manifests (NAME.yaml files, "
                                              "e.g. osdag calibrate's OUT/skills)" if folder.exists()
                                 else "no such folder of skill manifests"))
    skills = dict(plan.scene.skills)
    for name in list(skills):
        p = find_manifest(folder, name)
        if p is not None:
            skills[name] = load_named_skill(p, name)
    scene = dataclasses.replace(plan.scene, skills=skills)
    return dataclasses.replace(plan, scene=scene)
