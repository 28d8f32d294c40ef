"""Checking a file: every problem of a plan or a scene file in one pass, in file order.

`osdag validate` reads a plan with `load_plan` and validates what it returns; only when
the loader refuses the file (it stops at the first stage that fails) do the stages below
run, each going on as far as it can, with the loader's own limit and value problems kept:

1. YAML: a syntax error gets its line, column and a hint in plain words; tabs in the
   indentation are each reported, then the text is read again with them expanded, so
   the problems behind a tab are found too;
2. the JSON Schema: every error, each with its task and line; a quoted id or
   dependency is read as the number it spells so the checks below still see the task;
3. the scene it names (its path normalised, the `scene:` line and column given);
4. the model checks of `osdag.core.validate` (references with "did you mean", cycles,
   the roll-forward, handoffs, and — for `osdag validate` — the scene's goal).

Problems come back sorted by file (the checked file first) and line, each with a
column where one can be pointed at. Nothing here raises for bad input.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
from pathlib import Path
from typing import Any

import yaml

from osdag.errors import OsdagError, Problem
from osdag.model import Plan, Scene, Task

TAB_HINT = "tabs are not allowed in YAML: indent with spaces"


# -- YAML ---------------------------------------------------------------------------------


def _yaml_hint(problem: str, context: str, line_text: str) -> str | None:
    p = f"{problem} {context}"
    if "\t" in line_text or "'\\t'" in p:
        return TAB_HINT
    if "mapping values are not allowed" in p:
        return "a value that holds ': ' needs quotes, or this line is indented too far"
    if "could not find expected ':'" in p:
        return "a key needs ': ' (a colon and a space) after it"
    if "expected ',' or ']'" in p or "expected ',' or '}'" in p:
        return "a [list] or {mapping} on one line needs commas between items and its closing bracket"
    if "expected '-' indicator" in p or "expected <block end>" in p or "expected key" in p:
        return "check the indentation: the entries of one list or mapping start in the same column"
    if "quoted scalar" in p or "end of stream" in p:
        return "a quote is not closed"
    if "undefined alias" in p:
        return "an alias *name needs an anchor &name earlier in the file"
    return None


def yaml_problem(text: str, file: str) -> Problem | None:
    """The first YAML syntax error of `text`, with line, column and a hint (None if it parses)."""
    try:
        yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
        return None
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line = mark.line + 1 if mark else None
        col = mark.column + 1 if mark else None
        lines = text.splitlines()
        line_text = lines[line - 1] if line and line <= len(lines) else ""
        what = (e.problem or "").strip() or str(e).splitlines()[0]
        ctx = f" ({e.context.strip()})" if e.context else ""
        return Problem(file, f"YAML syntax error: {what}{ctx}", line=line, column=col,
                       hint=_yaml_hint(what, e.context or "", line_text), code="yaml")
    except yaml.YAMLError as e:  # noqa: BLE001 — unmarked: no place to point at
        return Problem(file, f"YAML syntax error: {e}", code="yaml")


def _tab_problems(text: str, file: str) -> list[Problem]:
    out = []
    for i, ln in enumerate(text.splitlines(), 1):
        lead = ln[:len(ln) - len(ln.lstrip(" \t"))]
        if "\t" in lead:
            out.append(Problem(file, "a tab in the indentation", line=i, column=lead.index("\t") + 1,
                               hint=TAB_HINT, code="yaml-tab"))
    return out


def _expand_tabs(text: str, width: int) -> str:
    out = []
    for ln in text.split("\n"):
        body = ln.lstrip(" \t")
        out.append(ln[:len(ln) - len(body)].expandtabs(width) + body)
    return "\n".join(out)


def read_data(path: Path, kind: str) -> tuple[Any, str | None, list[Problem]]:
    """The file's data (None when it cannot be read), its text, and the problems found."""
    from osdag.files.document import parse_yaml, read_document
    from osdag.files.paths import read_text

    file = str(path)
    try:
        return read_document(path, kind), read_text(path, kind), []
    except OsdagError as e:
        first = e.problems
    if not any(p.message.startswith("YAML syntax error") for p in first):
        past = _past_yaml11(path, kind) if path.suffix.lower() != ".json" else None
        return past or (None, None, first)
    text = read_text(path, kind)  # it was read once already: a regular file, within the cap
    tabs = _tab_problems(text, file)
    syntax = yaml_problem(text, file)
    if tabs:
        for width in (2, 4, 8):
            try:
                data = parse_yaml(_expand_tabs(text, width), file)
            except OsdagError:
                continue
            if isinstance(data, dict):
                return data, _expand_tabs(text, width), tabs  # go on: find what lies behind
    if tabs and syntax is not None and syntax.line in {t.line for t in tabs}:
        return None, text, tabs  # the tab is the syntax error: said once
    return None, text, tabs + [syntax or first[0]]


def _past_yaml11(path: Path, kind: str) -> tuple[Any, str, list[Problem]] | None:
    """(data, text, problems) for a file refused for its YAML 1.1 values (`on`, `010`):
    each such value with its line, column and task, the data read as YAML 1.2 reads them
    so the checks after it still run; None where it cannot be read that way."""
    from osdag.files.document import parse_yaml_quirks
    from osdag.files.paths import read_text

    try:  # a missing file or a directory: read_document's problem stands (said by the caller)
        text = read_text(path, kind)
    except OsdagError:
        return None
    try:
        data, quirks = parse_yaml_quirks(text, str(path))
    except OsdagError:
        return None
    if not quirks or not isinstance(data, dict) or "osdag" not in data:
        return None
    return data, text, _in_tasks(data, quirks)


def _in_tasks(data: dict, problems: list[Problem]) -> list[Problem]:
    """`problems` each with the task whose lines it stands in (a task runs from its line to
    the next task's, the last one to the next top-level key after `tasks:`)."""
    tasks = data.get("tasks")
    if not isinstance(tasks, list):
        return problems
    starts = [(t.line, _int(t.get("id"))) for t in tasks if isinstance(t, dict) and getattr(t, "line", None)]
    keys = getattr(data, "key_lines", {})
    after = [ln for ln in keys.values() if ln > keys.get("tasks", 0)]
    end = min(after, default=None)
    out = []
    for p in problems:
        tid = None
        if p.line is not None and (end is None or p.line < end):
            for line, i in starts:
                if line <= p.line:
                    tid = i
        out.append(dataclasses.replace(p, task=tid) if p.task is None and tid is not None else p)
    return out


# -- pointing at a column --------------------------------------------------------------


def _locate(text: str | None, p: Problem, start: int | None = None) -> Problem:
    """Give `p` a column (and a line, from `start` on) where the token it quotes stands."""
    if text is None or p.column is not None:
        return p
    m = re.search(r"'([^']+)'|^duplicate task id (\d+)\b|^(\S+) takes |^depends on task (\d+),", p.message)
    if not m:
        return p
    token = next(g for g in m.groups() if g)
    lines = text.splitlines()
    first = p.line or start
    if first is None:
        return p
    for i in range(first - 1, min(len(lines), first + 12)):
        if p.line is not None and i > first - 1 and re.match(r"\s*-\s", lines[i]):
            break  # the next task: not this one's (its token is not this problem's)
        k = _find_token(lines[i], token)
        if k is not None:
            return dataclasses.replace(p, line=i + 1, column=k + 1)
    return p


def _find_token(line: str, token: str) -> int | None:
    for m in re.finditer(re.escape(token), line):
        a, b = m.start(), m.end()
        if (a == 0 or not (line[a - 1].isalnum() or line[a - 1] in "_-")) and (
                b == len(line) or not (line[b].isalnum() or line[b] in "_-")):
            return a
    return None


def _key_line(text: str | None, key: str) -> tuple[int | None, int | None]:
    """Line and column of the value of a top-level `key:` (YAML or JSON)."""
    if text is None:
        return None, None
    for i, ln in enumerate(text.splitlines(), 1):
        m = re.match(rf'\s*"?{key}"?\s*:\s*', ln)
        if m:
            return i, m.end() + 1
    return None, None


# -- schema hints ---------------------------------------------------------------------


def _schema_hints(problems: list[Problem]) -> list[Problem]:
    out = []
    # a misspelled key makes the right one missing: that follow-on is said at the
    # misspelled key's line (where the fix goes), not at the task's first line
    unknown = {(p.file, p.task, m.group(1)): p for p in problems if p.task is not None
               for m in [re.match(r"unknown field '([^']+)'$", p.message)] if m}
    for i, p in enumerate(problems):
        m = re.match(r"missing required field '([^']+)'$", p.message)
        if m and p.task is not None:
            close = [(key, q) for (f, t, key), q in unknown.items() if f == p.file and t == p.task
                     and difflib.SequenceMatcher(None, key, m.group(1)).ratio() >= 0.6]
            if close:
                key, q = close[0]
                problems[i] = dataclasses.replace(p, line=q.line, hint=f"'{key}' on this line is not a field: "
                                                                      f"did you mean {m.group(1)}?")
    for p in problems:
        hint = p.hint  # an unknown key's "did you mean" comes with it (`files.load`)
        m = re.match(r"'(\w+)' must be integer, not \"(-?\d+)\"", p.message)
        if m:
            hint = f"write the number without quotes: {m.group(1)}: {m.group(2)}"
        if p.message == "missing required field 'dependencies'":
            hint = hint or "write dependencies: [] for a task that waits on none"
        out.append(dataclasses.replace(p, hint=hint, code=p.code or "schema") if hint or not p.code else p)
    return out


# -- a lenient reading of tasks --------------------------------------------------------


def _int(v: Any) -> int | None:
    if isinstance(v, bool):
        return None
    if isinstance(v, int):
        return v
    if isinstance(v, float) and v.is_integer():  # 2.0: the loader says it must be 2; read as 2
        return int(v)
    if isinstance(v, str) and re.fullmatch(r"\s*\d+\s*", v):
        return int(v)
    return None


def _tasks(data: dict, file: str, problems: list[Problem]) -> list[Task]:
    """The tasks that can be read at all, even past schema errors (reported already);
    what the schema cannot say (a float id, a duration out of range: the loader's
    `task_value_problems`, for each task that follows the schema) goes to `problems`."""
    from osdag.files.load import task_follows_schema, task_value_problems

    out = []
    for t in data.get("tasks") or [] if isinstance(data.get("tasks"), list) else []:
        if not isinstance(t, dict):
            continue
        follows = task_follows_schema(t)
        if follows:
            problems += task_value_problems(t, file, getattr(t, "line", None))
        tid = _int(t.get("id"))
        robot = t.get("robot")
        if isinstance(robot, list) and all(isinstance(r, str) for r in robot) and robot:
            robot = tuple(robot)
        ok = (tid is not None and isinstance(robot, (str, tuple)) and isinstance(t.get("action"), str)
              and isinstance(t.get("object"), str))
        if not ok:
            continue
        deps = t.get("dependencies") if isinstance(t.get("dependencies"), list) else []
        dest = t.get("destination") if isinstance(t.get("destination"), str) else None
        dur = t.get("duration")
        if not follows and isinstance(dur, float) and not math.isfinite(dur):  # else said above
            problems.append(Problem(file, f"'duration' must be a finite number, not {dur}",
                                    line=getattr(t, "line", None), task=tid, code="schema"))
        dur = float(dur) if isinstance(dur, (int, float)) and not isinstance(dur, bool) and math.isfinite(dur) else None
        out.append(Task(tid, robot, t["action"], t["object"], dest,
                        tuple(d for d in map(_int, deps) if d is not None), dur, getattr(t, "line", None)))
    return out


# -- plans and scenes -----------------------------------------------------------------


def check_scene(path: Path | str, *, allow_outside: bool = False,
                workspace=None) -> tuple[Scene | None, list[Problem]]:
    """Every problem of a scene file (and the manifests it names); the paths it names stay
    inside `workspace` (default: the scene's own, `osdag.files.paths`) unless `allow_outside`."""
    from osdag.core.validate import scene_problems
    from osdag.files.load import load_scene, schema_problems

    path = Path(path)
    try:  # the loader first, as for a plan: limits before any work, its checks, its words
        scene = load_scene(path, workspace=workspace, allow_outside=allow_outside)
    except OsdagError as e:
        refused = e.problems
        if any(p.code == "limit" for p in refused):
            return None, _sorted(refused, path)
        from osdag.files.paths import Workspace

        try:  # as the loader: a scene linked out of the workspace is not read
            (workspace or Workspace.of(path, allow_outside)).check(path, "the scene")
        except OsdagError as outside:
            return None, _sorted(outside.problems, path)
        data, text, problems = read_data(path, "scene")
        if data is None:
            return None, _sorted(problems, path)
        problems += _schema_hints(schema_problems(data, "scene", str(path), path))
        # the schema's problems with hints where it is the schema that refused, else the loader's
        return None, _sorted(_one_per_yaml11_value([_locate(text, p) for p in problems or refused]), path)
    text = None
    try:
        from osdag.files.paths import read_text

        text = read_text(path, "scene")
    except OsdagError:  # read a moment ago: changed since, leave the problems unlocated
        pass
    goal_line, _ = _key_line(text, "goal")
    found = [_locate(text, p, goal_line if p.message.startswith("goal") else None)
             for p in scene_problems(scene)]
    return scene, _sorted(found, path)


def check_plan(path: Path | str, *, goal: bool = True,
               allow_outside: bool = False) -> tuple[Plan | None, list[Problem]]:
    """Every problem of a plan file, its scene's and its manifests' included, and the plan
    as far as it could be read (its scene loaded; None when it could not be): a plan
    with problems is returned too, for what can still be shown (the reach matrix).

    One path: the plan is read by the loader (`osdag.files.load.load_plan`) and the plan
    it returns is validated. Only when the loader refuses the file do the stages of this
    module run, to report every schema and model problem in one pass; the problems only
    the loader finds (limits, values) are kept, in its words, and a file over a limit is
    not looked at further.

    `goal`: also check that the plan's rolled-forward end state meets the scene's goal.
    The paths it names stay inside its workspace (`osdag.files.paths`) unless `allow_outside`.
    """
    from osdag.core.validate import validate
    from osdag.files.load import load_plan
    from osdag.files.paths import Workspace

    path = Path(path)
    try:
        plan = load_plan(path, allow_outside=allow_outside)
    except OsdagError as e:
        refused = e.problems
    else:
        found = validate(plan, goal=goal)
        return plan, _located(found, plan)
    ws = Workspace.of(path, allow_outside)
    try:  # the plan itself first, as the loader: a link out of the workspace is not read
        ws.check(path, "the plan")
    except OsdagError as e:
        return None, _sorted(e.problems, path)
    if any(p.code == "limit" for p in refused):  # a count over `osdag.files.limits`: no more work
        return None, _sorted(refused, path)
    if (other := not_a_plan(path)) is not None:  # a scene or a manifest: not a plan's missing fields
        return None, [other]
    # the stages below find the rest again with the loader's own functions, in its words
    # (`load.task_value_problems`, `load_scene`), so nothing is matched by its text
    # the stages look for less than the loader in places (e.g. a handoff naming an unknown
    # robot is the loader's): never call a file the loader refused valid
    plan, found = _check_plan_stages(path, ws, goal, allow_outside)
    return plan, found or _sorted(refused, path)


def _located(problems: list[Problem], plan: Plan) -> list[Problem]:
    """`problems` of a loaded plan, with columns in the plan and lines of the scene's goal."""
    from osdag.files.paths import read_text

    texts: dict[str, str | None] = {}
    for src in (plan.source, plan.scene.source):
        if src is not None:
            try:
                texts[str(src)] = read_text(src)
            except OsdagError:  # it was read a moment ago: changed since, leave it unlocated
                texts[str(src)] = None
    sfile = str(plan.scene.source) if plan.scene.source is not None else None
    goal_line, _ = _key_line(texts.get(sfile), "goal")
    out = []
    for p in problems:
        if p.file in texts:
            start = goal_line if p.file == sfile and p.message.startswith("goal") else None
            p = _locate(texts[p.file], p, start)
        out.append(p)
    return _sorted(out, plan.source or Path("<plan>"))


def _check_plan_stages(path: Path, ws, goal: bool,
                       allow_outside: bool) -> tuple[Plan | None, list[Problem]]:
    """The stages of the module docstring, for a plan the loader refused."""
    from osdag.core.validate import validate
    from osdag.files.load import schema_problems

    file = str(path)
    data, text, problems = read_data(path, "plan")
    if data is None:
        return None, _sorted(problems, path)
    problems += _schema_hints(schema_problems(data, "plan", file, path))
    ref, key = data.get("scene"), "scene"
    if not isinstance(ref, str):
        ref, key = _misspelt_scene(data, problems, path)
    if not isinstance(ref, str):
        return None, _sorted([_locate(text, p) for p in problems + _sceneless(data, file, path, problems)], path)
    spath = Path(os.path.normpath(path.parent / ref))
    line, col = _key_line(text, key)
    if key != "scene":  # said, so the problems of the scene below are read for what they are
        problems.append(Problem(file, f"the scene that '{key}' names is read for the checks of the tasks "
                                      f"({ref})", line=line, column=col, code="scene-guess",
                                hint=f"rename '{key}' to scene"))
    try:
        ws.check(spath, "scene", file, ref, line)
    except OsdagError as e:
        return None, _sorted([_locate(text, p) for p in problems] + e.problems, path)
    if not spath.exists():  # a FIFO or a device exists: the safe reader names it below
        hint = None
        if spath.parent.is_dir():
            have = sorted(f.name for f in spath.parent.iterdir() if f.suffix in (".yaml", ".yml", ".json"))
            close = difflib.get_close_matches(spath.name, have, n=1, cutoff=0.6)
            hint = (f"did you mean {close[0]}?" if close else
                    f"{spath.parent} has: {', '.join(have[:10])}" if have else None)
        else:
            hint = f"there is no folder {spath.parent} (paths are relative to the plan's folder)"
        shown = f"scene {ref} not found" + (f" (no file {spath})" if str(spath) != ref else "")
        problems.append(Problem(file, shown, line=line, column=col, hint=hint,
                                code="missing-file"))
        return None, _sorted([_locate(text, p) for p in problems], path)
    scene, scene_probs = check_scene(spath, workspace=ws, allow_outside=allow_outside)
    if scene is None:
        return None, _sorted([_locate(text, p) for p in problems] + scene_probs, path)
    plan = Plan(name=str(data.get("name") or path.stem), scene=scene, tasks=tuple(_tasks(data, file, problems)),
                instruction=data.get("instruction") if isinstance(data.get("instruction"), str) else None,
                provenance=dict(data["provenance"]) if isinstance(data.get("provenance"), dict) else None,
                source=path, scene_ref=ref)
    if plan.tasks:  # validate() includes the scene's own problems: scene_probs are among them
        problems += _located(validate(plan, goal=goal and not problems), plan)
    else:
        problems += scene_probs
    return plan, _sorted(_one_per_yaml11_value([_locate(text, p) if p.file == file else p for p in problems]),
                         path)


def _one_per_yaml11_value(problems: list[Problem]) -> list[Problem]:
    """Without the follow-ons of a YAML 1.1 value (`robot: on` read on as the robot "on"):
    its own line says what to write; what it was read as is no one's intent."""
    quirks = [p for p in problems if p.code == "yaml11"]
    if not quirks:
        return problems
    at = {(p.file, p.line, p.column) for p in quirks}
    said = {(p.file, p.line, f'"{v}"') for p in quirks
            for v in [p.message.split("' ", 1)[0].strip("'")]}  # the message starts with 'value'

    def follows(p: Problem) -> bool:  # at the value, or a schema line quoting it ("'duration' must be …")
        return (p.file, p.line, p.column) in at or any((f, ln) == (p.file, p.line) and v in p.message
                                                       for f, ln, v in said)
    return [p for p in problems if p.code == "yaml11" or not follows(p)]


def _misspelt_scene(data: dict, problems: list[Problem], path: Path) -> tuple[str | None, str]:
    """A top-level key the schema took for a misspelt `scene:` (`scen:`), naming a file
    that exists: (its value, the key); else (None, "scene")."""
    for p in problems:
        m = re.match(r"unknown field '([^']+)'$", p.message)
        if m and p.task is None and "did you mean scene?" in (p.hint or ""):
            ref = data.get(m.group(1))
            if isinstance(ref, str) and Path(os.path.normpath(path.parent / ref)).is_file():
                return ref, m.group(1)
    return None, "scene"


def _sceneless(data: dict, file: str, path: Path, problems: list[Problem]) -> list[Problem]:
    """For a plan with no scene to read: the checks that need none (`validate.graph_problems`)."""
    from osdag.core.validate import graph_problems

    tasks = tuple(_tasks(data, file, problems))
    if not tasks:
        return []
    plan = Plan(name=path.stem, scene=Scene(name="", robots=(), objects=(), skills={}),
                tasks=tasks, source=path)
    return graph_problems(plan)


def _top_keys(path: Path) -> set[str]:
    from osdag.files.paths import read_text

    try:  # a regular file only (never a FIFO or a device), within the size cap
        head = read_text(path)[:200_000]
    except OsdagError:
        return set()  # read_document then says why
    return set(re.findall(r'^"?(\w+)"?\s*:', head, flags=re.M)) | set(re.findall(r'"(\w+)"\s*:', head))


def looks_like_scene(path: Path, keys: set[str] | None = None) -> bool:
    """A file that lists robots or objects and no tasks is a scene (`keys`: its
    `_top_keys`, when read already)."""
    keys = _top_keys(path) if keys is None else keys
    return "tasks" not in keys and ("robots" in keys or "objects" in keys)


#: the other kinds of OSDAG file, by the keys only they have, and what to do with one
_OTHER_KINDS = (
    ("a scene", {"robots"}, "a plan is wanted here: write one for it with `osdag plan --from-goal --scene {f}` "
                            "(or an instruction), or check the scene with `osdag validate {f}`"),
    ("a scene", {"objects"}, "a plan is wanted here: write one for it with `osdag plan --from-goal --scene {f}` "
                             "(or an instruction), or check the scene with `osdag validate {f}`"),
    ("a sweep", {"run"}, "run it with `osdag sweep {f}` (its format: `osdag schema sweep`)"),
    ("a robot manifest", {"reach", "skills"}, "a scene names it under robots: (manifest: {f}); "
                                              "its format: `osdag schema robot`"),
    ("a skill manifest", {"needs_destination"}, "a robot manifest lists it under skills:; "
                                                "its format: `osdag schema skill`"),
)


def not_a_plan(path: Path, keys: set[str] | None = None) -> Problem | None:
    """For a file that is some other kind of OSDAG file (a scene, a sweep, a manifest)
    given where a plan is wanted: one problem saying what it is and what to run (`keys`:
    its `_top_keys`, when read already)."""
    keys = _top_keys(path) if keys is None else keys
    if not keys or "tasks" in keys or "scene" in keys:
        return None
    for what, has, todo in _OTHER_KINDS:
        if has <= keys:
            return Problem(str(path), f"this is {what}, not a plan", hint=todo.format(f=path),
                           code="not-a-plan")
    return None


def check_file(path: Path | str, *, goal: bool = True,
               allow_outside: bool = False) -> tuple[str, Plan | Scene | None, list[Problem]]:
    """('plan' or 'scene', the plan or scene when valid, every problem) for a file."""
    path = Path(path)
    keys = _top_keys(path)  # read once for both questions
    if looks_like_scene(path, keys):
        return ("scene", *check_scene(path, allow_outside=allow_outside))
    if (other := not_a_plan(path, keys)) is not None:  # a sweep or a manifest
        return ("plan", None, [other])
    return ("plan", *check_plan(path, goal=goal, allow_outside=allow_outside))


def with_columns(problems: list[Problem], path: Path | str | None) -> list[Problem]:
    """`problems` with columns where they point at a token of the file `path` (read once)."""
    if path is None or not problems:
        return problems
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return problems
    return [_locate(text, p) if p.file == str(path) else p for p in problems]


def _sorted(problems: list[Problem], first: Path) -> list[Problem]:
    """File order: the checked file first, then the others as met; by line and column."""
    files: dict[str | None, int] = {str(first): 0}
    for p in problems:
        files.setdefault(p.file, len(files))
    # no de-duplication by text: each stage reports a problem once (a manifest that robots
    # share is read once by `load_scene`)
    return sorted(problems, key=lambda p: (files[p.file], p.line is None, p.line or 0, p.column or 0))
