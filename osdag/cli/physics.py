"""The physics commands: `osdag execute` and `osdag calibrate`.

`register(app)` adds them to the main typer app; sapien is imported only when one of
them runs. Bad input is a clear message on stderr and a non-zero exit, no traceback.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from osdag.cli.exits import INPUT, SHORT, USAGE, fail
from osdag.cli.simulate import in_range
from osdag.errors import printable


def _load(path: Path, allow_outside: bool = False):
    """The plan, checked as `osdag simulate` checks it; else its problems and exit 1."""
    from osdag.cli.app import load_valid_plan

    return load_valid_plan(path, allow_outside=allow_outside)


def _check_policy(name: str) -> str:
    from osdag.cli.app import check_policy

    return check_policy(name)


def _serve_address(value: Optional[str]) -> Optional[str]:
    from osdag.cli.app import serve_address

    return serve_address(value)


def _need_sapien() -> None:
    try:
        import sapien  # noqa: F401
    except ImportError:
        fail("physics needs the sapien extra: pip install 'osdag[sapien]'", INPUT)


def execute_cmd(
    plan: Path = typer.Argument(..., help="the plan file"),
    policy: str = typer.Option("online", "--policy", "-p", callback=_check_policy,
                               help="Scheduling policy: online, fixed, sequential, … (osdag policies lists them)."),
    json_out: bool = typer.Option(False, "--json", help="print the schedule as JSON"),
    seed: int = typer.Option(0, "--seed", callback=in_range("seed", "--seed"), help="seed of the fault injection"),
    faults: float = typer.Option(0.0, "--faults", help="probability that a pick attempt fails"),
    drops: float = typer.Option(0.0, "--drops", help="probability that a place/handoff drops its object"),
    max_retries: int = typer.Option(3, "--max-retries", help="retries of a failed task"),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="print every start and outcome"),
    record: Optional[Path] = typer.Option(None, "--record", help="save camera frames (PNG) and a GIF "
                                          "of the run into this folder (needs a render device)"),
    fps: float = typer.Option(10.0, "--fps", help="frames per simulated second for --record"),
    ask_humans: bool = typer.Option(False, "--ask-humans", help="Show the tasks of `kind: human` "
                                    "robots on the terminal and ask the person done/failed when "
                                    "each is due (simulated time); the arms go on meanwhile."),
    serve: Optional[str] = typer.Option(None, "--serve", metavar="[HOST:PORT]", callback=_serve_address, help="Show the run "
                                        "live in the browser at HOST:PORT (default 127.0.0.1:8765; "
                                        ":0 picks a free port), with the latest rendered frame where "
                                        "a render device exists; people (kind: human) answer on their "
                                        "worker pages (implies --ask-humans). Off loopback every "
                                        "request needs the token printed at start."),
    allow_outside: bool = typer.Option(False, "--allow-outside", help="Read files the plan names "
                                       "outside its workspace."),
) -> None:
    """Run PLAN in the SAPIEN physics simulator: real motions, verified outcomes.

    Live:  osdag execute plans/human-robot.yaml --serve   (then open the printed address)
    """

    if not 0.0 <= faults <= 1.0:
        fail(f"--faults must be a probability in [0, 1], not {faults}", USAGE)
    if not 0.0 <= drops <= 1.0:
        fail(f"--drops must be a probability in [0, 1], not {drops}", USAGE)
    if max_retries < 0:
        fail("--max-retries must be >= 0", USAGE)
    if fps <= 0:
        fail(f"--fps must be > 0, not {fps}", USAGE)
    p = _load(plan, allow_outside)
    people = [r.id for r in p.scene.robots if r.kind == "human"]
    humans = None
    if serve is not None and people:
        ask_humans = True  # the worker pages ask them
    if people and not ask_humans:
        fail(f"robot {people[0]} is a person (kind: human): run with --ask-humans", USAGE, file=plan)
    if ask_humans:
        if not people:
            fail("--ask-humans: the scene has no robot of kind human", USAGE, file=plan)
        from osdag.run.human import TerminalHumans

        humans = TerminalHumans(p, sys.stdin, sys.stderr if json_out else sys.stdout)
    _need_sapien()
    live = None
    if serve is not None:
        from osdag.errors import OsdagError
        from osdag.live.session import open_live

        try:
            live = open_live(p, serve, mode="physics", policy=policy)
        except OsdagError as e:
            fail(e, USAGE)
        humans = live.people or humans
    from osdag.errors import OsdagError
    from osdag.physics.execute import execute, summary

    if record is not None:
        from osdag.physics.render import render_available

        if not render_available():
            fail("--record needs a render device (a GPU, or Mesa lavapipe: scripts/install-lavapipe.sh); "
                  "none was found", USAGE)

    def ev(kind, t, tid, text):
        typer.echo(f"{t:8.2f} s  {kind:<6} task {tid}: {text}", err=json_out)

    try:
        res = execute(p, policy, seed=seed, faults=faults, drops=drops, max_retries=max_retries,
                      on_event=ev if verbose else None, record=record, fps=fps, humans=humans,
                      **({"feed": live.feed} if live is not None else {}))
    except OsdagError as e:  # e.g. a robot model that cannot be loaded
        if live is not None:
            live.close()
        fail(e, INPUT)  # an input the physics cannot use
    except BaseException:
        if live is not None:
            live.close()
        raise
    sched = res.schedule
    if json_out:
        from osdag.cli.simulate import critical_path_ids
        from osdag.files.save import json_text

        # the object of `simulate`, physics' keys added; no lower_bound/gap: a bound of the
        # dry run's duration models is no bound on physics' time
        out = {**sched.to_json(), "critical_path": critical_path_ids(p, sched)}
        sys.stdout.write(json_text(out, indent=None) + "\n")
    else:
        what = {t.id: t.label() for t in p.tasks}  # "pick red_cube", "place red_cube → red_bowl"
        for t in sched.tasks:
            typer.echo(printable(f"task {t.id:>3}  {t.robot:<10} {t.start:8.2f} → {t.end:8.2f}  {t.status:<7} "
                                 f"{what.get(t.id, '')}").rstrip())
        typer.echo(summary(sched))
        typer.echo(f"wall {res.wall_seconds:.1f} s, {res.real_time_factor:.1f}× real time")
    if record is not None:
        gif = res.gif
        typer.echo(f"recorded {len(res.frames)} frames in {record}" + (f", {gif}" if gif else
                   " (no GIF: Pillow is not installed)"), err=True)
    if live is not None:
        live.end(sched.to_json())
    raise typer.Exit(0 if sched.extra.get("success") else SHORT)


def calibrate_cmd(
    plans: List[Path] = typer.Argument(..., help="plan files to measure (e.g. plans/task*.yaml)"),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="Folder for skills/*.yaml [default calibrated]."),
    out_old: Optional[Path] = typer.Option(None, "--out", hidden=True, help="Old spelling of --output."),
    policy: str = typer.Option("online", "--policy", "-p", callback=_check_policy,
                               help="Scheduling policy of the measured runs (osdag policies lists them)."),
    allow_outside: bool = typer.Option(False, "--allow-outside", help="Read files the plans name "
                                       "outside their workspace."),
    workers: int = typer.Option(1, "--workers", "-w", min=1, max=4096,
                                help="Run the plans on this many local processes (the same fits)."),
) -> None:
    """Measure each skill in physics and write its fitted duration model as a skill manifest.

    Every task done at its first attempt is one sample (less any wait for a work zone
    another arm held). Per skill, a non-negative least-squares fit of base +
    per_metre·metres [+ per_carry_metre·carry + per_radian·turn + per_lift_metre·lift
    + per_heading_radian·heading + per_depth_metre·depth (a place: the destination's
    floor below its rim) + per_fold_metre·(fold_within − metres), each only
    where it cuts the leave-one-out error], with its spread (noise_pct, for
    `simulate --noise calibrated`) and, for pick/place/handoff, the share of the task
    spent over a shared zone (zone: the dry run then waits there as physics does). A
    skill with too few samples gets no manifest. Then: osdag simulate PLAN --skills OUT
    """
    if output is not None and out_old is not None and output != out_old:
        fail("give the folder once: --output (or its old spelling --out)", USAGE)
    out = output or out_old or Path("calibrated")
    seen: dict[Path, Path] = {}
    for p in plans:  # the same file once (as the user wrote its path: the workspace checks see that)
        seen.setdefault(p.resolve(), p)
    if len(seen) < len(plans):  # a plan twice would be its own leave-one-out sample
        typer.echo(f"note: {len(plans) - len(seen)} repeated plan file(s) left out: each plan is measured once",
                   err=True)
    ps = [_load(p, allow_outside) for p in seen.values()]
    from osdag.errors import OsdagError
    from osdag.files.atomic import check_target, inputs_of

    # a --output that would overwrite an input (or a link, a device) fails now, not after
    # the runs, naming every such file
    inputs = [f for p in ps for f in inputs_of(p)]
    refused = []
    for name in sorted({n for p in ps for n in p.scene.skills}):
        try:
            check_target(out / "skills" / f"{name}.yaml", inputs, "skill manifest")
        except OsdagError as e:
            refused += e.problems
    if refused:
        fail(OsdagError(refused))
    _need_sapien()
    from osdag.physics.calibrate import calibrate, table

    try:
        res = calibrate(ps, out, policy=policy, workers=workers)
    except OsdagError as e:
        fail(e, USAGE)
    typer.echo(table(res))
    written = sorted(k for k, f in res["fits"].items() if f.model is not None)
    typer.echo(f"wrote {', '.join(f'{out}/skills/{k}.yaml' for k in written) or 'no manifest'}")


def register(app: typer.Typer) -> None:
    """Add `execute` and `calibrate` to the osdag app."""
    app.command("execute")(execute_cmd)
    app.command("calibrate")(calibrate_cmd)
