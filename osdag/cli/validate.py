"""`osdag validate`: every problem of plans and scenes, for people (stderr) or CI.

The checking itself is `osdag.cli.check` (the file's stages) and `osdag.core.validate`
(the model); here the command adds the physical checks (`--for`), the reach matrix
and the output formats (text, json, and github/sarif from `osdag.analysis.export`).
Registered on the app by `register(app)`, imported when the command runs.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import typer

from osdag.cli import exits
from osdag.cli.app import _one_of, allow_outside_option, usage_error
from osdag.errors import OsdagError, Problem, counted, printable

__all__ = ["validate", "register", "VALIDATE_FORMATS", "VALIDATE_TARGETS"]

VALIDATE_FORMATS = ("text", "json", "github", "sarif")
#: what `validate --for` checks a plan for; the first is the default
VALIDATE_TARGETS = ("physics", "dry-run")

_validate_format = _one_of("format", VALIDATE_FORMATS)
_validate_target = _one_of("target", VALIDATE_TARGETS)


def validate(
    ctx: typer.Context,
    files: list[Path] = typer.Argument(..., help="Plan or scene files (.yaml, .yml or .json); a file "
                                       "with robots/objects and no tasks is checked as a scene."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing when valid."),
    reach: bool = typer.Option(False, "--reach", help="Also print the reachability matrix R "
                               "(distance from each robot base to each object and handoff point), "
                               "for an invalid file too when its scene could be read."),
    fmt: str = typer.Option("text", "--format", "-f", callback=_validate_format,
                            help="text (problems on stderr), json, github (workflow annotations) "
                            "or sarif (code scanning), the last three on stdout."),
    as_json: bool = typer.Option(False, "--json", help="The same as --format json."),
    target: str = typer.Option(VALIDATE_TARGETS[0], "--for", callback=_validate_target,
                               help="What the exit status is for: physics (the default: every check; "
                               "the plan runs in physics and in the dry run) or dry-run (what `osdag "
                               "simulate` needs: a problem that matters only in physics — the scene's "
                               "geometry, reach by IK — is printed as a warning and does not fail)."),
    no_goal: bool = typer.Option(False, "--no-goal", help="Do not judge a plan by its scene's goal "
                                 "(a plan made for another instruction than the scene's goal, e.g. by "
                                 "`osdag plan`): every other check still runs."),
    allow_outside: bool = allow_outside_option(),
) -> None:
    """Check plans or scenes: every problem at once, in file order, with a fix hint.

    Each problem names the file, line and column, the task, what is wrong and how to
    fix it:  plans/p.yaml:12:12: task 7: unknown robot 'arm_x' …; did you mean arm_b?
    Checks YAML and the schema, that robots, skills, objects and destinations exist and
    fit, reachability, dependency ids and cycles, handoffs (a declared point, the right
    receiver), and rolls the plan forward symbolically to find tasks that can never
    run and a goal the plan never reaches; then what only physics needs (the scene's
    geometry; reach by IK with the physics extra), each such problem said "for physics".
    Exit status 0 when every file is valid for --for (default physics), 1 otherwise.

    \b
    In CI:  osdag validate plans/*.yaml --format github
            osdag validate plans/*.yaml --format sarif > osdag.sarif
            osdag validate plans/*.yaml --for dry-run    # physics-only problems warn
            osdag validate mine.yaml --no-goal          # a plan for your own instruction
    """
    from osdag.cli.check import check_file

    if as_json:
        # given on the command line (typer's click may be its own copy: compare by name)
        given = getattr(ctx.get_parameter_source("fmt"), "name", "DEFAULT") not in ("DEFAULT", "DEFAULT_MAP")
        if fmt not in ("text", "json") or (fmt == "text" and given):
            usage_error(f"--json and --format {fmt} ask for two outputs: give one")
        fmt = "json"
    if reach and fmt != "text":
        usage_error("--reach prints a table for people: leave out --format/--json")
    results = []
    for f in files:
        try:  # check_file raises for no bad input; were it to, this file's problem is one among the rest
            kind, obj, problems = check_file(f, goal=not no_goal, allow_outside=allow_outside)
        except OsdagError as e:
            kind, obj, problems = "plan", None, list(e.problems)
        phys, how = _physical_checks(kind, obj, plan_ok=not problems) if obj is not None else ([], None)
        phys = [dataclasses.replace(p, message="for physics: " + p.message, code=p.code or "physics")
                for p in phys]
        results.append((f, kind, obj, problems, phys, how))
    cautions = _policy_warnings(results)  # a valid plan that fixed/sequential cannot finish
    every = [p for r in results for p in r[3] + r[4]]
    warn = {i for i, p in enumerate(every) if target == "dry-run" and p.message.startswith("for physics: ")}
    failing = [p for i, p in enumerate(every) if i not in warn]
    if fmt == "json":
        typer.echo(json.dumps({"valid": not failing, "for": target, "files": [
            {"file": str(f), "kind": k, "valid": not ps and (target == "dry-run" or not ph)}
            for f, k, _, ps, ph, _ in results],
            "problems": [{**p.to_json(), "target": "physics" if p.message.startswith("for physics: ")
                          else "dry-run and physics", "fails": i not in warn}
                         for i, p in enumerate(every)],
            "warnings": [p.to_json() for p in cautions]}, indent=1))
    elif fmt in ("github", "sarif"):
        from osdag.analysis.export import github_annotation, sarif

        if fmt == "github":
            for i, p in enumerate(every):
                typer.echo(github_annotation(p, "warning" if i in warn else "error"))
            for p in cautions:
                typer.echo(github_annotation(p, "warning"))
        else:
            from osdag.shipped import VERSION as __version__

            n = len(every)
            typer.echo(json.dumps(sarif(every + cautions, __version__,
                                        warn | set(range(n, n + len(cautions)))), indent=1))
    else:
        for p in every:
            typer.echo(str(p), err=True)
        for p in cautions if not quiet else ():  # --quiet: nothing when valid (warnings stay in --json)
            typer.echo(str(p), err=True)
        for f, kind, obj, problems, phys, how in results:
            scene = (obj if kind == "scene" else obj.scene) if obj is not None else None
            if not problems and phys:
                verdict = ("passes" if target == "dry-run" else "fails: validate --for dry-run passes it")
                typer.echo(printable(f"{f}: the dry run is fine (osdag simulate runs it); for physics: "
                                     f"{counted(len(phys), 'problem')} above; --for {target} {verdict}"),
                           err=target == "physics")
            elif not problems and not quiet:
                if kind == "scene":
                    typer.echo(printable(f"{f}: valid scene — {counted(len(obj.robots), 'robot')}, "
                                         f"{counted(len(obj.objects), 'object')}, "
                                         f"{counted(len(obj.handoffs), 'handoff point')}, {counted(len(obj.goal), 'goal')}"))
                else:
                    from osdag.core.pools import pools

                    may = pools(obj)  # a pooled task: the robots that may do it
                    used = {r for t in obj.tasks for r in (may.get(t.id) if t.is_pooled else [t.robot])}
                    who = ", ".join(r for r in obj.scene.robot_ids if r in used)
                    pooled = sum(t.is_pooled for t in obj.tasks)
                    typer.echo(printable(f"{f}: valid — {counted(len(obj.tasks), 'task')} for "
                                         f"{counted(len(used), 'robot')} ({who})"
                                         + (f", {pooled} of them pooled" if pooled else "")
                                         + f", scene {obj.scene.name}"))
                    goal = ("goal not judged (--no-goal)" if no_goal else "goal" if obj.scene.goal
                            else "no goal (the scene has none)")
                    typer.echo(f"  checks: schema, references, dependencies, roll-forward, handoffs, {goal}, scene "
                               f"geometry (no overlaps, nothing in a drawer's travel); reach {how}")
            if reach and scene is not None and (problems or phys or not quiet):
                typer.echo(_reach_table(scene))
            elif reach and scene is None:
                typer.echo(printable(f"{f}: no reach matrix: the scene could not be read"), err=True)
    if failing:
        if fmt == "text" and len(every) > 1:
            typer.echo(counted(len(every), "problem") + (f" ({len(warn)} for physics only: warnings with --for "
                                                   "dry-run)" if warn else ""), err=True)
        raise typer.Exit(exits.INPUT)


def _policy_warnings(results) -> list[Problem]:
    """Warnings (never failures: online finishes the plan) for each valid plan that a
    shipped policy keeping to one order cannot finish (`osdag.policies.stuck`)."""
    from osdag.policies.stuck import stuck_policies

    out = []
    for f, kind, obj, problems, _phys, _how in results:
        if kind != "plan" or obj is None or problems:
            continue
        for w in stuck_policies(obj):
            out.append(Problem(str(f), "warning: " + w.message(), line=obj.by_id[w.task].line,
                               task=w.task, hint=w.hint(), code="stuck-policy"))
    return out


def _physical_checks(kind: str, obj, plan_ok: bool = True) -> tuple[list[Problem], str]:
    """The checks that need shapes or kinematics: the scene's geometry (pure Python:
    overlaps, objects in a drawer's travel; whatever else is wrong with the plan) and,
    for a plan with no other problem where the physics extra is installed, reach by the
    arms' IK for every grasp and set-down. The problems, and which reach check ran, in words."""
    from osdag.physics.footprint import scene_check
    from osdag.physics.handled import unhandled

    scene = obj if kind == "scene" else obj.scene
    skills = unhandled(obj) if kind == "plan" and plan_ok else []  # a skill physics has no motion for
    problems, how = _geometry_and_reach(kind, obj, scene, scene_check, plan_ok)
    return skills + problems, how


def _geometry_and_reach(kind, obj, scene, scene_check, plan_ok):
    try:
        problems = list(scene_check(scene))
    except (KeyError, ValueError, TypeError):
        if plan_ok:
            raise
        return [], "by radius"  # a scene whose own problems (said above) leave no geometry to check
    if problems or kind == "scene" or not plan_ok:
        return problems, "by radius"
    try:
        import pybullet_data  # noqa: F401
        import sapien  # noqa: F401
    except ImportError:
        return [], "by radius only (the IK check needs the physics extra: pip install 'osdag[sapien]')"
    from osdag.physics.reach import reach_problems

    try:
        return list(reach_problems(obj)), "by IK for every grasp and set-down the plan asks for (physics extra)"
    except OsdagError as e:  # a robot model that cannot be loaded
        return list(e.problems), "by IK (a robot model could not be loaded)"


def _reach_table(scene) -> str:
    """R as text: one row per object or handoff point, one column per robot."""
    from osdag.core.world import reach_matrix

    R = reach_matrix(scene)
    robots = list(scene.robot_ids)
    targets = list(dict.fromkeys(t for _, t in R))
    w = max(len(t) for t in targets)
    lines = [f"{'':<{w}}  " + "  ".join(f"{r:>10}" for r in robots)]
    for t in targets:
        cells = []
        for r in robots:
            if (r, t) in R:
                d, ok = R[(r, t)]
                cells.append(f"{d:>7.2f} m{'✓' if ok else '✗'}")
            else:
                cells.append(f"{'':>10}")
        lines.append(f"{t:<{w}}  " + "  ".join(cells))
    return printable("\n".join(lines))


def register(app: typer.Typer) -> None:
    """Add `validate` to the main app."""
    app.command("validate")(validate)
