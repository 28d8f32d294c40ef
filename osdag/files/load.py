"""Loading: YAML/JSON files → the model, refusing what is unsafe or malformed.

Every kind of file of FORMATS.md (plan, scene, robot manifest, skill manifest) is read
the same way:

1. the bytes, with a size limit (`OSDAG_MAX_FILE_BYTES`, default 128 MiB);
2. parsed: `.json` with the json module (fast for big generated plans), anything else
   with a safe YAML loader that refuses python tags, duplicate keys and alias-expansion
   bombs, and remembers the line of every mapping;
3. checked against its JSON Schema (`schemas/*.schema.json`, draft 2020-12);
4. turned into frozen dataclasses, with every path resolved relative to its file.

Whatever is wrong is raised as one `OsdagError` listing every problem found, each with
the file, the line where the loader knows it, and the task id. Whether the plan makes
sense (robots exist, objects are reachable, it can finish) is `osdag.core.validate`'s job.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from osdag.files.conform import conforms
from osdag.errors import FileError as OsdagError, Problem  # every error raised here is a FileError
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
from osdag.shipped import shipped

FORMAT_VERSION = 1
EXTENSIONS = (".yaml", ".yml", ".json")
MAX_FILE_BYTES = int(os.environ.get("OSDAG_MAX_FILE_BYTES", 128 * 1024 * 1024))
MAX_EXPANDED_NODES = 2_000_000  # nodes after alias expansion; a plan has ~8 per task


class LineDict(dict):
    """A mapping that remembers the line (1-based) it started on in its file."""

    line: int | None = None


# -- safe YAML --------------------------------------------------------------------------

_Base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_Base):  # type: ignore[misc, valid-type]
    pass


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    out = LineDict()
    out.line = node.start_mark.line + 1
    for knode, vnode in node.value:
        key = loader.construct_object(knode, deep=True)
        if not isinstance(key, str):
            raise yaml.constructor.ConstructorError(
                None, None, f"key {key!r} must be text (put it in quotes)", knode.start_mark
            )
        if key in out:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", knode.start_mark
            )
        out[key] = loader.construct_object(vnode, deep=deep)
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _expanded_size(node, memo: dict[int, int], limit: int) -> int:
    """Nodes the document has once every alias is expanded (memoised, so bombs are cheap)."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # a recursive alias counts once; the constructor refuses it later
    if isinstance(node, yaml.MappingNode):
        n = 1 + sum(
            _expanded_size(k, memo, limit) + _expanded_size(v, memo, limit) for k, v in node.value
        )
    elif isinstance(node, yaml.SequenceNode):
        n = 1 + sum(_expanded_size(v, memo, limit) for v in node.value)
    else:
        n = 1
    memo[key] = n
    if n > limit:
        raise _Bomb(n)
    return n


class _Bomb(Exception):
    pass


def _parse_yaml(text: str, file: str) -> Any:
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        try:
            _expanded_size(node, {}, MAX_EXPANDED_NODES)
        except _Bomb:
            raise OsdagError(
                Problem(
                    file,
                    f"aliases expand to more than {MAX_EXPANDED_NODES:,} nodes "
                    "(an alias-expansion bomb?); refused",
                )
            ) from None
        except RecursionError:
            raise OsdagError(Problem(file, "the document nests too deeply; refused")) from None
        return loader.construct_document(node)
    except yaml.constructor.ConstructorError as e:
        mark = e.problem_mark or e.context_mark
        line = mark.line + 1 if mark else None
        msg = e.problem or str(e)
        if "could not determine a constructor" in msg or "python/" in msg:
            tag = re.search(r"'(tag:[^']*|![^']*)'", msg)
            msg = (
                f"tag {tag.group(1) if tag else ''} is not allowed: only plain YAML data "
                "(python tags are refused)"
            )
        elif "found unconstructable recursive node" in msg:
            msg = "a recursive alias is not allowed"
        raise OsdagError(Problem(file, msg, line=line)) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark else None
        what = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise OsdagError(Problem(file, f"YAML syntax error: {what}", line=line)) from None
    except RecursionError:
        raise OsdagError(Problem(file, "the document nests too deeply; refused")) from None
    finally:
        loader.dispose()


class _DuplicateKey(Exception):
    pass


def _no_duplicate_keys(pairs):
    d = dict(pairs)
    if len(d) != len(pairs):
        seen = set()
        for k, _ in pairs:
            if k in seen:
                raise _DuplicateKey(k)
            seen.add(k)
    return d


def _json_key_line(text: str, key: str) -> int | None:
    """The line of the second occurrence of `"key":` (good enough to point at it)."""
    hits = [m.start() for m in re.finditer(re.escape(json.dumps(key)) + r"\s*:", text)]
    return text.count("\n", 0, hits[1]) + 1 if len(hits) > 1 else None


def read_document(path: Path | str, kind: str = "file") -> Any:
    """Read one YAML/JSON file into plain data; refuse unsafe or unreadable input."""
    path = Path(path)
    file = str(path)
    if path.suffix.lower() not in EXTENSIONS:
        raise OsdagError(
            Problem(file, f"a {kind} must be a .yaml, .yml or .json file")
        )
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise OsdagError(
                Problem(file, f"file is {size:,} bytes, over the limit of {MAX_FILE_BYTES:,}")
            )
        raw = path.read_bytes()
    except FileNotFoundError:
        raise OsdagError(Problem(file, f"no such {kind}")) from None
    except IsADirectoryError:
        raise OsdagError(Problem(file, f"is a directory, not a {kind}")) from None
    except PermissionError:
        raise OsdagError(Problem(file, f"cannot read this {kind}: permission denied")) from None
    except OSError as e:
        raise OsdagError(Problem(file, f"cannot read this {kind}: {e.strerror}")) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise OsdagError(Problem(file, f"not UTF-8 text (byte {e.start})")) from None
    if not text.strip():
        raise OsdagError(Problem(file, f"the {kind} is empty"))
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
        except _DuplicateKey as e:
            line = _json_key_line(text, e.args[0])
            raise OsdagError(Problem(file, f"duplicate key {e.args[0]!r}", line=line)) from None
        except json.JSONDecodeError as e:
            raise OsdagError(Problem(file, f"JSON syntax error: {e.msg}", line=e.lineno)) from None
        except RecursionError:
            raise OsdagError(Problem(file, "the document nests too deeply; refused")) from None
    else:
        data = _parse_yaml(text, file)
    if data is None:
        raise OsdagError(Problem(file, f"the {kind} is empty"))
    if not isinstance(data, dict):
        raise OsdagError(
            Problem(
                file,
                f"a {kind} must be a mapping (key: value), not a {type(data).__name__}",
                line=1,
            )
        )
    return data


# -- schemas ----------------------------------------------------------------------------


def schema_dir() -> Path:
    """Where the JSON Schemas are: inside the installed wheel, or the source tree."""
    return shipped("schemas")


def shipped_skills_dir() -> Path:
    return shipped("skills")


@lru_cache(maxsize=None)
def schema(kind: str) -> dict:
    """The JSON Schema of a kind of file: plan, scene, robot or skill."""
    return json.loads((schema_dir() / f"{kind}.schema.json").read_text())


@lru_cache(maxsize=None)
def validator(kind: str):
    import jsonschema

    return jsonschema.Draft202012Validator(schema(kind))


def json_task_lines(path: Path | str) -> dict[int, int]:
    """For JSON plans: the line of each `"id": N` (only computed when reporting)."""
    lines: dict[int, int] = {}
    path = Path(path)
    if path.suffix.lower() != ".json":
        return lines
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError:
        return lines
    for m in re.finditer(r'"id"\s*:\s*(\d+)', text):
        lines.setdefault(int(m.group(1)), text.count("\n", 0, m.start()) + 1)
    return lines


def with_task_lines(problems: list[Problem], path: Path | str | None) -> list[Problem]:
    """Problems of a JSON plan that name a task but no line get the line of its `"id"`."""
    if path is None or not any(p.line is None and p.task is not None for p in problems):
        return problems
    lines = json_task_lines(path)
    return [dataclasses.replace(p, line=lines.get(p.task))
            if p.line is None and p.task is not None else p for p in problems]


def _describe(err) -> str:
    """A jsonschema error in a user's words."""
    names = [str(p) for p in err.absolute_path if not isinstance(p, int)]
    where = names[-1] if names else ""
    v = err.validator
    if v == "required":
        missing = re.search(r"'([^']+)' is a required property", err.message)
        return f"missing required field '{missing.group(1) if missing else err.message}'"
    if v == "additionalProperties":
        allowed = set(err.schema.get("properties", {}))
        patterns = list(err.schema.get("patternProperties", {}))
        extra = sorted(
            k for k in err.instance
            if k not in allowed and not any(re.search(p, str(k)) for p in patterns)
        )
        return f"unknown field{'s' if len(extra) > 1 else ''} " + ", ".join(
            f"'{x}'" for x in extra
        )
    if v == "type":
        want = err.validator_value
        want = " or ".join(want) if isinstance(want, list) else want
        hint = ""
        if isinstance(err.instance, bool) and "string" in str(want):
            hint = " (YAML reads yes/no/on/off/true/false as booleans: put it in quotes)"
        return f"'{where or 'value'}' must be {want}, not {json.dumps(err.instance)[:40]}{hint}"
    if v == "const" and where.endswith("osdag"):
        return (
            f"unsupported format version osdag: {json.dumps(err.instance)} "
            f"(this release reads osdag: {FORMAT_VERSION})"
        )
    if v == "minItems" and err.validator_value == 1:
        return f"'{where}' must not be empty"
    if v in ("minimum", "exclusiveMinimum"):
        return f"'{where}' must be ≥ {err.validator_value}, not {err.instance}"
    if v == "pattern" and where == "name":
        return f"name {err.instance!r} must use only a-z, 0-9 and '-'"
    if v == "oneOf" and where == "robot":
        return f"'robot' must be a robot id, a list of robot ids, or 'any', not {json.dumps(err.instance)[:40]}"
    return f"'{where or 'document'}': {err.message}"


def schema_problems(data: dict, kind: str, file: str, path: Path | None = None) -> list[Problem]:
    """Problems of `data` against the `kind` schema, each with its task id and line."""
    if conforms(schema(kind), data):  # the fast path: no jsonschema needed
        return []
    errors = sorted(validator(kind).iter_errors(data), key=lambda e: list(map(str, e.path)))
    out = []
    for err in errors:
        line = getattr(data, "line", None)
        task = None
        obj: Any = data
        for p in err.absolute_path:
            try:
                obj = obj[p]
            except (KeyError, IndexError, TypeError):
                break
            if isinstance(obj, LineDict):
                line = obj.line
            if kind == "plan" and isinstance(p, int) and isinstance(obj, dict):
                tid = obj.get("id")
                task = tid if isinstance(tid, int) and not isinstance(tid, bool) else None
        out.append(Problem(file, _describe(err), line=line, task=task))
    return with_task_lines(out, path) if kind == "plan" else out


def _check(data: dict, kind: str, path: Path) -> None:
    problems = schema_problems(data, kind, str(path), path)
    if problems:
        raise OsdagError(problems)


def _vec(v) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _finite(data: dict, key: str, file: str, line, task=None) -> list[Problem]:
    v = data.get(key)
    if isinstance(v, float) and not math.isfinite(v):
        return [Problem(file, f"'{key}' must be a finite number, not {v}", line=line, task=task)]
    return []


# -- manifests and scenes ---------------------------------------------------------------


def find_manifest(folder: Path, name: str) -> Path | None:
    for ext in EXTENSIONS:
        p = folder / f"{name}{ext}"
        if p.is_file():
            return p
    return None


#: a skill manifest's duration terms after `base`, in `DurationModel`'s order
DURATION_TERMS = ("per_metre", "per_carry_metre", "per_radian", "per_lift_metre")


@lru_cache(maxsize=256)
def _load_skill_cached(path: Path, mtime: float) -> Skill:
    data = read_document(path, "skill manifest")
    _check(data, "skill", path)
    d = data["duration"]
    probs = _finite(d, "base", str(path), data.line if isinstance(data, LineDict) else None)
    for key in DURATION_TERMS + ("noise_pct",):
        probs += _finite(d, key, str(path), None)
    if probs:
        raise OsdagError(probs)
    noise = d.get("noise_pct")
    return Skill(
        name=data["name"],
        needs_destination=data["needs_destination"],
        duration=DurationModel(float(d["base"]), *(float(d.get(k, 0.0)) for k in DURATION_TERMS),
                               noise_pct=None if noise is None else float(noise)),
        preconditions=tuple(data["preconditions"]),
        effects=tuple(data["effects"]),
        source=path,
    )


def load_skill(path: Path | str) -> Skill:
    path = Path(path).resolve()
    try:
        mtime = path.stat().st_mtime
    except OSError:
        mtime = 0.0
    return _load_skill_cached(path, mtime)


def resolve_skill(name: str, robot_manifest: Path) -> Path | None:
    """`skills/NAME.yaml` beside the manifest's folder, else the skills OSDAG ships."""
    return find_manifest(robot_manifest.parent.parent / "skills", name) or find_manifest(
        shipped_skills_dir(), name
    )


def load_robot_manifest(path: Path | str) -> dict:
    path = Path(path)
    data = read_document(path, "robot manifest")
    _check(data, "robot", path)
    probs = _finite(data, "reach", str(path), data.line if isinstance(data, LineDict) else None)
    probs += _finite(data, "speed", str(path), None)
    if probs:
        raise OsdagError(probs)
    return data


def load_scene(path: Path | str) -> Scene:
    """Read a scene and every robot and skill manifest it names."""
    path = Path(path)
    file = str(path)
    data = read_document(path, "scene")
    _check(data, "scene", path)
    problems: list[Problem] = []
    skills: dict[str, Skill] = {}
    robots = []
    for r in data["robots"]:
        line = getattr(r, "line", None)
        mpath = (path.parent / r["manifest"]).resolve()
        try:
            m = load_robot_manifest(mpath)
        except OsdagError as e:
            if any("no such" in p.message for p in e.problems):
                problems.append(
                    Problem(file, f"robot {r['id']}: manifest {r['manifest']} not found", line=line)
                )
            else:
                problems.extend(e.problems)
            continue
        for s in m["skills"]:
            sp = resolve_skill(s, mpath)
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
                sk = load_skill(sp)
            except OsdagError as e:
                problems.extend(e.problems)
                continue
            if sk.name != s:
                problems.append(
                    Problem(
                        str(sp),
                        f"the file for skill {s!r} says name: {sk.name!r}; "
                        "a skill's name and its file name must match",
                    )
                )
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
        problems += _finite(r, "reach", file, line)
        model = m.get("model")
        robots.append(
            Robot(
                id=r["id"],
                kind=m["kind"],
                base=_vec(r["base"]),
                reach=float(r.get("reach", m["reach"])),
                skills=tuple(m["skills"]),
                speed=float(m.get("speed", 1.0)),
                manifest_name=m["name"],
                model=(mpath.parent / model).resolve() if model else None,
                source=mpath,
            )
        )
    objects = []
    for o in data["objects"]:
        if any(not math.isfinite(float(x)) for x in o["position"]):
            problems.append(
                Problem(file, f"object {o['id']}: position must be finite", line=getattr(o, "line", None))
            )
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


def plan_from_data(
    data: dict, *, source: Path | str | None = None, scene: Scene | None = None
) -> Plan:
    """Turn already-parsed plan data into a Plan; load its scene unless one is given."""
    file = str(source) if source is not None else "<plan>"
    src = Path(source) if source is not None else None
    if not isinstance(data, dict):
        raise OsdagError(Problem(file, "a plan must be a mapping (key: value)"))
    problems = schema_problems(data, "plan", file, src)
    if problems:
        raise OsdagError(problems)
    tasks = []
    for t in data["tasks"]:
        line = getattr(t, "line", None)
        dur = t.get("duration")
        if dur is not None:
            dur = float(dur)
            if not math.isfinite(dur):
                problems.append(Problem(file, f"'duration' must be a finite number, not {dur}",
                                        line=line, task=t["id"]))
        robot = t["robot"]
        tasks.append(
            Task(
                int(t["id"]),
                tuple(robot) if isinstance(robot, list) else robot,
                t["action"],
                t["object"],
                t.get("destination"),
                tuple(map(int, t["dependencies"])),
                dur,
                line,
            )
        )
    if problems:
        raise OsdagError(with_task_lines(problems, src))
    if scene is None:
        base = src.parent if src is not None else Path.cwd()
        spath = base / data["scene"]
        try:
            scene = load_scene(spath)
        except OsdagError as e:
            if len(e.problems) == 1 and e.problems[0].file == str(spath) and "no such" in e.problems[0].message:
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


def load_plan(path: Path | str, *, scene: Scene | None = None) -> Plan:
    """Read a plan file and the scene (and manifests) it names."""
    path = Path(path)
    data = read_document(path, "plan")
    return plan_from_data(data, source=path, scene=scene)


def override_skills(plan: Plan, folder: Path | str) -> Plan:
    """The plan with the scene's skills replaced by the manifests found in `folder`.

    `folder` holds NAME.yaml files (or a `skills/` subfolder of them), e.g. written by
    `osdag calibrate`; skills it does not have are kept as they were.
    """
    import dataclasses

    folder = Path(folder)
    if (folder / "skills").is_dir():
        folder = folder / "skills"
    if not folder.is_dir():
        raise OsdagError(Problem(str(folder), "no such folder of skill manifests"))
    skills = dict(plan.scene.skills)
    for name in list(skills):
        p = find_manifest(folder, name)
        if p is not None:
            skills[name] = load_skill(p)
    scene = dataclasses.replace(plan.scene, skills=skills)
    return dataclasses.replace(plan, scene=scene)
