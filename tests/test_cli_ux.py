"""The command line as a robotics engineer meets it (issue 11): consistent options,
usage errors for options that do nothing, pictures and exports people use, editor
schemas, and one validation pass that names every problem with a hint.

Each test runs the CLI (arguments in) and checks what a person sees: the exit status
AND the message, never only that it ran.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from osdag.cli.app import app

from conftest import ROOT

runner = CliRunner()
TASK1 = str(ROOT / "plans" / "task1.yaml")
TASK5 = str(ROOT / "plans" / "task5.yaml")
SCENE1 = str(ROOT / "examples" / "scenes" / "task1.yaml")


def run(*args, env=None, input=None):
    r = runner.invoke(app, [str(a) for a in args], env=env, input=input)
    # a crash is never a pass: CliRunner swallows exceptions, so look
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def sim_json(*args) -> dict:
    r = run("simulate", *args, "--json")
    return json.loads(r.stdout)


# -- item 3: options, names, usage errors ------------------------------------------------


def _commands():
    """Every command `osdag --help` lists (each built as when it runs: they are lazy)."""
    def walk(c, path):
        if hasattr(c, "list_commands"):
            ctx = c.make_context("osdag", [], resilient_parsing=True)
            for n in c.list_commands(ctx):
                sub = c.get_command(ctx, n)
                if sub is not None:  # an extension whose extra is not installed
                    yield from walk(sub, path + [n])
        else:
            yield " ".join(path), c

    return list(walk(typer.main.get_command(app), []))


def test_every_option_and_argument_has_help_text():
    missing = [(name, p.name) for name, c in _commands() for p in c.params
               if not getattr(p, "hidden", False) and not getattr(p, "help", None)]
    assert missing == []


def test_output_is_dash_o_or_dash_dash_output_in_every_command_that_writes():
    for name, c in _commands():
        opts = {o for p in c.params for o in p.opts}
        if "--output" in opts or "--out" in opts:
            out = next(p for p in c.params if "--output" in p.opts)
            assert "-o" in out.opts, name
        if "--model" in opts:
            assert "-m" in next(p for p in c.params if "--model" in p.opts).opts, name
        if "-m" in opts:  # -m is --model, except as a hidden old spelling
            p = next(p for p in c.params if "-m" in p.opts)
            assert "--model" in p.opts or p.hidden, name


def test_import_takes_output_and_keeps_the_old_out_spelling_hidden(tmp_path: Path):
    jss = ROOT / "tests" / "data" / "ft06.jss"
    r = run("import", "jssp", jss, "-o", tmp_path / "a")
    assert r.exit_code == 0 and (tmp_path / "a" / "plans" / "ft06.yaml").is_file(), r.output
    r = run("import", "jssp", jss, "--out", tmp_path / "b")  # scripts written before keep working
    assert r.exit_code == 0 and (tmp_path / "b" / "plans" / "ft06.yaml").is_file(), r.output
    help_text = run("import", "jssp", "--help").output
    assert "--output" in help_text and "--out " not in help_text
    r = run("import", "jssp", jss)
    assert r.exit_code == 2 and "Missing option '--output' / '-o'" in r.output


def test_import_stg_robots_is_dash_r_and_old_dash_m_still_works(tmp_path: Path):
    stg = ROOT / "tests" / "data" / "rand0000.stg"
    r = run("import", "stg", stg, "-r", "3", "-o", tmp_path / "a")
    assert r.exit_code == 0, r.output
    r2 = run("import", "stg", stg, "-m", "3", "--out", tmp_path / "b")
    assert r2.exit_code == 0, r2.output
    a = (tmp_path / "a" / "scenes").glob("*.yaml")
    b = (tmp_path / "b" / "scenes").glob("*.yaml")
    assert [f.read_text() for f in sorted(a)] == [f.read_text() for f in sorted(b)]


@pytest.mark.parametrize("args, message", [
    (["--noise", "5"], "--noise does nothing without --runs N"),
    (["--runs", "5"], "--runs needs --noise PCT"),
    (["--seed", "3"], "--seed belongs to a Monte Carlo run"),
    (["--histogram", "h.png"], "--histogram belongs to a Monte Carlo run"),
    (["--time-limit", "2"], "--time-limit applies to --policy optimal only"),
    (["--max-retries", "2"], "--max-retries applies to --ask-humans, --serve or --faults P above 0 only"),
])
def test_options_that_would_do_nothing_are_usage_errors(args, message):
    r = run("simulate", TASK1, *args)
    assert r.exit_code == 2
    assert message in r.output


def test_an_unknown_policy_is_a_usage_error_in_every_command():
    for cmd in (["simulate", TASK1, "-p", "fastest"], ["compare", TASK1, "-p", "online", "-p", "fastest"]):
        r = run(*cmd)
        assert r.exit_code == 2, cmd
        assert "unknown policy 'fastest'; choose one of: critical-path, fixed, online" in r.output


def test_an_unknown_graph_format_names_the_choices_in_plain_words():
    r = run("graph", TASK1, "-f", "png")
    assert r.exit_code == 2
    assert "unknown format 'png'; choose mermaid or dot" in r.output and "dot -Tpng" in r.output
    assert "Value error" not in r.output


def test_a_picture_with_the_wrong_extension_is_named_once_before_any_work(tmp_path: Path):
    bad = tmp_path / "line.jpg"
    r = run("simulate", TASK1, "--gantt", bad)
    assert r.exit_code == 2
    assert r.output.count("line.jpg") == 1 and "written as .png, .svg or .pdf" in r.output
    assert not bad.exists()


def test_monte_carlo_text_uses_the_json_words_and_numbers():
    js = sim_json(TASK5, "--noise", "10", "--runs", "30", "--seed", "2")["monte_carlo"]
    text = run("simulate", TASK5, "--noise", "10", "--runs", "30", "--seed", "2").output
    for word in ("mean", "p50", "p95", "minimum", "maximum"):
        assert f"{word} {js[word]:.2f} s" in text
    assert " min " not in text and " max " not in text


def test_help_documents_the_exit_statuses():
    r = run("--help")
    assert r.exit_code == 0
    flat = " ".join(r.output.split())
    assert "0 done" in flat and "1 problems in an input file" in flat and "2 usage" in flat
    assert "3 a run that ended short of its goal" in flat


def test_help_says_each_exit_status_once_as_the_one_table_does():
    """`osdag --help` (read as a person reads it) lists every status of exits.CODES with
    its meaning, in order, once; no other sentence of the help names exit codes, and the
    README and docs/formats.md list the same statuses."""
    from osdag.cli.exits import CODES

    flat = " ".join(run("--help").output.split())
    assert flat.count("Exit status:") == 1 and not re.search(r"Exit codes:? \d", flat)
    said = flat[flat.index("Exit status:"):]
    at = [said.index(f" {code} {' '.join(text.split())}") for code, text in CODES.items()]
    assert at == sorted(at)
    assert [int(n) for n in re.findall(r"(?:: |; )(\d+) ", said)] == list(CODES)
    readme = " ".join((ROOT / "README.md").read_text().split())
    line = readme[readme.index("Exit status: 0 done"):].split(".")[0]
    assert [int(n) for n in re.findall(r"(?:: |, )(\d+) ", line)] == [c for c in CODES if c != 130]
    doc = (ROOT / "docs" / "formats.md").read_text()
    table = doc[doc.index("## Exit codes"):].split("\n## ")[0]
    assert [int(n) for n in re.findall(r"^\| `(\d+)` \|", table, re.M)] == list(CODES)


# -- item 4: pictures and exports -------------------------------------------------------


def _lanes(text: str) -> list[str]:
    return [ln for ln in text.splitlines() if re.match(r"^\s*arm_[ab] [|#]", ln)]


def test_terminal_gantt_is_as_wide_as_the_terminal_labelled_and_has_a_legend():
    wide = run("simulate", TASK5, env={"COLUMNS": "200"}).output
    narrow = run("simulate", TASK5, env={"COLUMNS": "80"}).output
    assert [len(ln) for ln in _lanes(wide)] == [200, 200]
    assert [len(ln) for ln in _lanes(narrow)] == [80, 80]
    assert "|1 pick red_cube" in wide and "#5 pick yellow_cube" in wide  # id, action, object
    assert "|id action object---| a task" in wide and "on the critical path" in wide
    lanes = _lanes(wide)
    assert lanes[0].lstrip().startswith("arm_a") and lanes[1].lstrip().startswith("arm_b")  # scene order


def test_terminal_gantt_keeps_every_short_task_id():
    out = run("simulate", TASK5, "--policy", "fixed", env={"COLUMNS": "38"}).output
    chart = out.split("\n\n")[1].splitlines()
    assert "an id under a lane: a task too short to hold it" in chart[-1]
    body = "\n".join(chart[:-2])  # lanes and the id lines under them, not the axis or legend
    shown = [int(x) for x in re.findall(r"\d+", body)]
    assert sorted(shown) == list(range(1, 17))  # every id once
    assert "                              10   14" in chart  # under the bars of tasks 10 and 14


def test_the_critical_path_is_the_chain_that_sets_the_makespan():
    js = sim_json(TASK5, "--policy", "fixed")
    rows = {t["id"]: t for t in js["tasks"]}
    chain = js["critical_path"]
    assert rows[chain[0]]["start"] == 0.0 and rows[chain[-1]]["end"] == js["makespan"]
    for a, b in zip(chain, chain[1:]):  # each starts the moment the one before it ends
        assert rows[b]["start"] == pytest.approx(rows[a]["end"], abs=1e-9)
    text = run("simulate", TASK5, "--policy", "fixed").output
    assert f"critical path of this schedule ({js['makespan']:.2f} s" in text
    assert " → ".join(map(str, chain)) in text
    # the longest dependency chain is the plan's, whichever policy ran: 1 → 2 → 3 → 4 =
    # 2.81 + 3.09 + 3.19 + 2.81 = 11.90 (5 → 6 → 7 → 8 ties with it: smallest id first)
    assert "longest dependency chain (11.90 s, a lower bound on any schedule): 1 → 2 → 3 → 4" in text
    assert "longest dependency chain (11.90 s, a lower bound on any schedule): 1 → 2 → 3 → 4" in run(
        "simulate", TASK5, "--policy", "critical-path").output


def test_svg_gantt_has_action_object_labels_a_robot_key_and_the_critical_path(tmp_path: Path):
    pytest.importorskip("matplotlib")
    svg = tmp_path / "g.svg"
    r = run("simulate", TASK5, "--gantt", svg)
    assert r.exit_code == 0 and f"Gantt chart written to {svg}" in r.output
    text = svg.read_text()
    for word in ("1 pick red_cube", "arm_a", "arm_b", "critical path", "makespan"):
        assert word in text, word
    assert text.count('stroke: #dc143c') >= 8  # the 8 tasks on the chain, outlined in crimson


def test_compare_gantt_is_coloured_by_robot_with_a_key(tmp_path: Path):
    pytest.importorskip("matplotlib")
    svg = tmp_path / "c.svg"
    r = run("compare", TASK5, "-p", "online", "-p", "fixed", "--gantt", svg)
    assert r.exit_code == 0, r.output
    text = svg.read_text()
    assert "arm_a" in text and "arm_b" in text and "lower bound" in text and "critical path" in text
    # two colours for two robots, the same in both panels: tab10's first two
    fills = set(re.findall(r"fill: (#1f77b4|#ff7f0e)", text))
    assert fills == {"#1f77b4", "#ff7f0e"}


def test_monte_carlo_histogram(tmp_path: Path):
    pytest.importorskip("matplotlib")
    svg = tmp_path / "h.svg"
    r = run("simulate", TASK5, "--noise", "10", "--runs", "50", "--histogram", svg)
    assert r.exit_code == 0 and f"makespan histogram written to {svg}" in r.output
    text = svg.read_text()
    assert "p95" in text and "dry run (no noise) 22.57 s" in text and "makespan over 50 runs" in text


def test_trace_and_csv_exports_match_the_json_schedule(tmp_path: Path):
    trace, table = tmp_path / "t.json", tmp_path / "t.csv"
    r = run("simulate", TASK5, "--trace", trace, "--csv", table)
    assert r.exit_code == 0 and "ui.perfetto.dev" in r.output and f"CSV written to {table}" in r.output
    js = sim_json(TASK5)
    rows = {t["id"]: t for t in js["tasks"]}
    ev = json.loads(trace.read_text())["traceEvents"]
    names = {e["tid"]: e["args"]["name"] for e in ev if e["name"] == "thread_name"}
    assert sorted(names.values()) == ["arm_a", "arm_b"]
    xs = [e for e in ev if e["ph"] == "X"]
    assert len(xs) == 16
    for e in xs:
        t = rows[e["args"]["id"]]
        assert names[e["tid"]] == t["robot"]
        assert e["ts"] == pytest.approx(t["start"] * 1e6) and e["dur"] == pytest.approx((t["end"] - t["start"]) * 1e6)
    assert any(e["name"] == "2 handoff red_cube → arm_b" for e in xs)
    got = list(csv.DictReader(io.StringIO(table.read_text())))
    assert len(got) == 16
    for g in got:
        t = rows[int(g["id"])]
        assert (g["robot"], float(g["start"]), float(g["end"])) == (t["robot"], pytest.approx(t["start"]),
                                                                    pytest.approx(t["end"]))
    assert {int(g["id"]) for g in got if g["critical"] == "yes"} == set(js["critical_path"])


def _scene(tmp: Path, name: str = "task1.yaml") -> Path:
    """A copy of a shipped scene in `tmp`, marked a workspace (osdag.toml), so that a plan
    written there may name it (a plan may name no file outside its workspace); its robots
    are the ones OSDAG ships, which any plan may use."""
    (tmp / "osdag.toml").write_text("")
    (tmp / "scenes").mkdir(exist_ok=True)
    p = tmp / "scenes" / name
    p.write_text((ROOT / "examples" / "scenes" / name).read_text().replace("../../robots", str(ROOT / "robots")))
    return p


def _bad_plan(tmp: Path, body: str) -> Path:
    p = tmp / "bad.yaml"
    p.write_text(f"osdag: 1\nname: bad\nscene: {_scene(tmp)}\ntasks:\n{body}")
    return p


def test_graph_draws_an_invalid_plan_with_the_bad_tasks_and_edges_marked(tmp_path: Path):
    plan = _bad_plan(tmp_path, """\
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [3]}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
  - {id: 3, robot: arm_a, action: pick, object: blue_cube, dependencies: [2]}
  - {id: 4, robot: arm_b, action: pick, object: green_cube, dependencies: [9]}
""")
    r = run("graph", plan)
    assert r.exit_code == 1
    assert r.stdout.startswith("flowchart LR")
    assert 't9["9 · not in the plan"]' in r.stdout
    assert re.search(r"class [t\d,]*t4[t\d,]* bad", r.stdout)
    assert "linkStyle 0,1,2,3 stroke:#d62728" in r.stdout  # 3→1, 1→2, 2→3 (the cycle), 9→4
    assert "task 4: depends on task 9, which the plan does not have" in r.stderr
    d = run("graph", plan, "-f", "dot")
    assert d.exit_code == 1 and 't9 -> t4 [color="#d62728", penwidth=3, style=dashed];' in d.stdout


# -- item 5: schemas for editors ------------------------------------------------------------


def test_schema_prints_each_kind():
    for kind in ("plan", "scene", "robot", "skill", "sweep"):
        r = run("schema", kind)
        assert r.exit_code == 0
        assert json.loads(r.stdout) == json.loads((ROOT / "schemas" / f"{kind}.schema.json").read_text())
    r = run("schema", "robots")
    assert r.exit_code == 2 and "unknown kind 'robots'; choose one of: plan, scene, robot, skill, sweep" in r.output


def test_every_shipped_file_names_its_schema_for_the_yaml_language_server():
    kinds = {"plans": "plan", "examples/scenes": "scene", "robots": "robot", "skills": "skill",
             "examples/sweeps": "sweep"}
    for folder, kind in kinds.items():
        files = sorted((ROOT / folder).glob("*.yaml"))
        assert files
        for f in files:
            first = f.read_text().splitlines()[0]
            m = re.fullmatch(r"# yaml-language-server: \$schema=(\S+)", first)
            assert m, f
            target = (f.parent / m.group(1)).resolve()
            assert target == (ROOT / "schemas" / f"{kind}.schema.json").resolve(), f


# -- items 1 and 2: one validation pass, every problem, hints, goals, handoffs, CI -------

SCENES = ROOT / "examples" / "scenes"


def _plan(tmp: Path, tasks: str, scene: Path | str | None = None, name: str = "p.yaml") -> Path:
    scene = _scene(tmp) if scene is None else scene
    p = tmp / name
    p.write_text(f"osdag: 1\nname: p\nscene: {scene}\ntasks:\n{tasks}")
    return p


def _err_lines(r) -> list[str]:
    return [ln for ln in r.stderr.splitlines() if ln and not re.fullmatch(r"\d+ problems", ln)]


def test_one_pass_reports_a_quoted_id_a_robot_typo_and_an_unreachable_pick_in_file_order(tmp_path: Path):
    plan = _plan(tmp_path, """\
  - {id: 4, robot: arm_a, action: pick, object: green_cube, dependencies: []}
  - {id: "1", robot: arm_b, action: pick, object: yellow_cube, dependencies: []}
  - {id: 2, robot: arm_bb, action: pick, object: yellow_cube, dependencies: []}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    f = str(plan)
    assert _err_lines(r) == [
        f"{f}:5: task 4: can never run: robot arm_a cannot reach green_cube (0.87 m > 0.85 m)"  # √(0.35² + 0.8² + 0.02²)
        "; arm_b (0.40 m) reaches green_cube: write robot: arm_b",  # √(0.35² + 0.2² + 0.02²)
        f"{f}:6:6: 'id' must be integer, not \"1\"; write the number without quotes: id: 1",
        f"{f}:7:20: task 2: unknown robot 'arm_bb' (the scene has arm_a, arm_b); did you mean arm_b?",
    ]
    assert r.stderr.splitlines()[-1] == "3 problems"
    # arm_bb is as close to arm_b as to nothing else; arm_x is as close to arm_a as to arm_b
    assert "did you mean arm_a or arm_b?" in run("validate", _two_problem_plan(tmp_path)).stderr


def test_a_tab_and_a_typo_are_both_reported(tmp_path: Path):
    plan = tmp_path / "t.yaml"
    plan.write_text(f"osdag: 1\nname: t\nscene: {_scene(tmp_path)}\ntasks:\n  - id: 1\n"
                    "\trobot: arm_a\n    action: pick\n    object: red_cubee\n    dependencies: []\n")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert _err_lines(r) == [
        f"{plan}:6:1: a tab in the indentation; tabs are not allowed in YAML: indent with spaces",
        f"{plan}:8:13: task 1: unknown object 'red_cubee'; did you mean red_cube?",
    ]


def test_a_yaml_error_gets_a_column_and_a_hint_in_plain_words(tmp_path: Path):
    plan = tmp_path / "y.yaml"
    plan.write_text("osdag: 1\nname: y\ntasks:\n  - id: 1\n    robot: arm_a\n   action: pick\n")
    r = run("validate", plan)
    assert r.exit_code == 1
    (line,) = _err_lines(r)
    assert line.startswith(f"{plan}:6:4: YAML syntax error: ")
    assert line.endswith("check the indentation: the entries of one list or mapping start in the same column")


def test_an_unknown_object_lists_the_scene_and_a_near_miss_is_a_suggestion(tmp_path: Path):
    plan = _plan(tmp_path, """\
  - {id: 1, robot: arm_a, action: pick, object: hammer, dependencies: []}
  - {id: 2, robot: arm_a, action: pick, object: blue_cub, dependencies: []}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert (f"{plan}:5:49: task 1: unknown object 'hammer'; the scene has objects: red_cube, red_bowl, "
            "blue_cube, blue_bowl, green_cube, green_bowl, yellow_cube, yellow_bowl") in r.stderr
    assert f"{plan}:6:49: task 2: unknown object 'blue_cub'; did you mean blue_cube?" in r.stderr


def test_a_duplicate_id_is_not_also_a_task_that_depends_on_itself(tmp_path: Path):
    plan = _plan(tmp_path, """\
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: []}
  - {id: 1, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1]}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert _err_lines(r) == [f"{plan}:6:10: task 1: duplicate task id 1 (first on line 5); "
                             "give it an unused id, e.g. 2"]


def test_a_missing_scene_names_the_line_and_the_normalised_path(tmp_path: Path):
    (tmp_path / "plans").mkdir()
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "task1.yaml").write_text("x: 1\n")
    plan = _plan(tmp_path / "plans", "  - {id: 1, robot: a, action: pick, object: b, dependencies: []}\n",
                 scene="../scenes/tsak1.yaml")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert _err_lines(r) == [f"{plan}:3:8: scene ../scenes/tsak1.yaml not found (no file "
                             f"{tmp_path / 'scenes' / 'tsak1.yaml'}); did you mean task1.yaml?"]


def test_a_plan_that_misses_the_goal_is_not_valid_and_its_run_exits_3(tmp_path: Path):
    text = (ROOT / "plans" / "task3.yaml").read_text()
    plan = tmp_path / "task3.yaml"  # without its last task, close the drawer
    plan.write_text("\n".join(ln for ln in text.splitlines() if "id: 10," not in ln).replace(
        "../examples/scenes/task3.yaml", str(_scene(tmp_path, "task3.yaml"))) + "\n")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert _err_lines(r) == [f"{plan}: the plan ends with the goal unmet: drawer: open is True, goal False "
                             "(the goal of task3.yaml); add the tasks that reach it, or check the scene's goal"]
    s = run("simulate", plan)
    assert s.exit_code == 3
    assert f"{plan}: goal not reached: drawer: open is True, goal False" in s.stderr
    js = runner.invoke(app, ["simulate", str(plan), "--json"])
    assert js.exit_code == 3
    out = json.loads(js.stdout)
    assert out["goal_reached"] is False and out["unmet_goals"] == ["drawer: open is True, goal False"]
    assert sim_json(TASK1)["goal_reached"] is True and sim_json(TASK1)["unmet_goals"] == []


def test_the_next_holder_of_a_handed_over_object_must_be_its_receiver(tmp_path: Path):
    scene = tmp_path / "scene.yaml"
    scene.write_text((SCENES / "task2.yaml").read_text().replace("../../robots", str(ROOT / "robots"))
                     + "handoffs:\n  - {from: arm_a, to: arm_c, position: [0.2, -0.3, 0.2]}\n")
    plan = _plan(tmp_path, """\
  - {id: 1, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: handoff, object: blue_cube, destination: arm_c, dependencies: [1]}
  - {id: 3, robot: arm_b, action: pick, object: blue_cube, dependencies: [2]}
""", scene=scene)
    r = run("validate", plan)
    assert r.exit_code == 1
    assert (f"{plan}:7:20: task 3: arm_b takes blue_cube, but task 2 hands it to arm_c; "
            "did you mean robot: arm_c?") in r.stderr


def test_a_handoff_needs_a_declared_point_unless_the_scene_opts_into_midpoints(tmp_path: Path):
    scene = tmp_path / "scene.yaml"
    base = (SCENES / "task2.yaml").read_text().replace("../../robots", str(ROOT / "robots"))
    base = base.replace("handoff_defaults: true\n", "")  # the shipped scene opts in: not here
    scene.write_text(base)
    tasks = """\
  - {id: 1, robot: arm_a, action: pick, object: blue_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: handoff, object: blue_cube, destination: arm_c, dependencies: [1]}
  - {id: 3, robot: arm_c, action: pick, object: blue_cube, dependencies: [2]}
"""
    plan = _plan(tmp_path, tasks, scene=scene)
    r = run("validate", plan)
    assert r.exit_code == 1
    # the midpoint of the bases (-0.3, -0.55, 0) and (0.75, 0, 0), worked out by hand
    assert _err_lines(r) == [
        f"{plan}:6: task 2: no handoff point is declared from arm_a to arm_c (the scene declares: none); "
        "add to the scene's handoffs: {from: arm_a, to: arm_c, position: [0.225, -0.275, 0]} "
        "(or handoff_defaults: true to use the midpoint of the bases)"]
    scene.write_text(base + "handoff_defaults: true\n")
    r = run("validate", plan)
    assert r.exit_code == 1  # valid now, but the goal (six cubes sorted) is far from reached
    assert "no handoff point" not in r.stderr and "the plan ends with the goal unmet" in r.stderr


def test_validate_checks_a_scene_alone(tmp_path: Path):
    ok = run("validate", SCENE1)
    assert ok.exit_code == 0
    assert f"{SCENE1}: valid scene — 2 robots, 8 objects, 0 handoff points, 4 goals" in ok.stdout
    scene = tmp_path / "scene.yaml"
    scene.write_text((SCENES / "task1.yaml").read_text().replace("../../robots", str(ROOT / "robots"))
                     .replace("{object: red_cube, in: red_bowl}", "{object: red_cub, in: red_bowl}"))
    r = run("validate", scene)
    assert r.exit_code == 1
    assert _err_lines(r) == [f"{scene}:22:14: goal names unknown object 'red_cub'; did you mean red_cube?"]


def _two_problem_plan(tmp: Path) -> Path:
    return _plan(tmp, """\
  - {id: 1, robot: arm_x, action: pick, object: red_cube, dependencies: []}
  - {id: 2, robot: arm_a, action: pick, object: red_cub, dependencies: [1]}
""")


def test_validate_json_lists_every_problem_with_its_place():
    r = run("validate", TASK1, "--json")
    assert r.exit_code == 0
    assert json.loads(r.stdout) == {"valid": True, "for": "physics",
                                    "files": [{"file": TASK1, "kind": "plan", "valid": True}], "problems": [],
                                    "warnings": []}


def test_validate_json_on_a_bad_plan(tmp_path: Path):
    plan = _two_problem_plan(tmp_path)
    r = run("validate", plan, "--format", "json")
    assert r.exit_code == 1
    out = json.loads(r.stdout)
    assert out["valid"] is False and out["files"] == [{"file": str(plan), "kind": "plan", "valid": False}]
    assert [(p["line"], p["column"], p["task"], p["code"], p["message"], p["hint"]) for p in out["problems"]] == [
        (5, 20, 1, "unknown-robot", "unknown robot 'arm_x' (the scene has arm_a, arm_b)", "did you mean arm_a or arm_b?"),
        (6, 49, 2, "unknown-object", "unknown object 'red_cub'", "did you mean red_cube?"),
    ]


def test_validate_github_annotations(tmp_path: Path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _two_problem_plan(tmp_path)
    r = run("validate", "p.yaml", "--format", "github")
    assert r.exit_code == 1
    assert r.stdout.splitlines() == [
        "::error file=p.yaml,line=5,col=20,title=osdag unknown-robot::task 1: unknown robot 'arm_x' "
        "(the scene has arm_a, arm_b); did you mean arm_a or arm_b?",
        "::error file=p.yaml,line=6,col=49,title=osdag unknown-object::task 2: unknown object 'red_cub'; "
        "did you mean red_cube?",
    ]


def test_validate_sarif(tmp_path: Path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _two_problem_plan(tmp_path)
    r = run("validate", "p.yaml", "--format", "sarif")
    assert r.exit_code == 1
    sarif = json.loads(r.stdout)
    assert sarif["version"] == "2.1.0"
    run0 = sarif["runs"][0]
    assert run0["tool"]["driver"]["name"] == "osdag"
    assert {r["id"] for r in run0["tool"]["driver"]["rules"]} == {"unknown-robot", "unknown-object"}
    locs = [(x["ruleId"], x["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
             x["locations"][0]["physicalLocation"]["region"]) for x in run0["results"]]
    assert locs == [("unknown-robot", "p.yaml", {"startLine": 5, "startColumn": 20}),
                    ("unknown-object", "p.yaml", {"startLine": 6, "startColumn": 49})]


def test_validate_format_usage_errors():
    r = run("validate", TASK1, "--format", "xml")
    assert r.exit_code == 2 and "unknown format 'xml'; choose one of: text, json, github, sarif" in r.output
    r = run("validate", TASK1, "--json", "--format", "sarif")
    assert r.exit_code == 2 and "--json and --format sarif ask for two outputs" in r.output


def test_every_shipped_plan_and_scene_is_valid():
    files = sorted((ROOT / "plans").glob("*.yaml")) + sorted(SCENES.glob("*.yaml"))
    r = run("validate", *files, "--json")
    assert r.exit_code == 0, r.stdout
    assert json.loads(r.stdout)["valid"] is True and len(json.loads(r.stdout)["files"]) == len(files)


def test_exit_statuses_are_the_same_in_every_command(tmp_path: Path):
    bad = _plan(tmp_path, "  - {id: 1, robot: arm_z, action: pick, object: red_cube, dependencies: []}\n")
    for cmd in ("validate", "simulate", "graph", "compare", "execute"):
        r = run(cmd, bad)
        assert r.exit_code == 1, (cmd, r.output)  # a problem in an input file, named
        assert f"{bad}:5:20: task 1: unknown robot 'arm_z'" in r.output, cmd
    for cmd in ("simulate", "compare", "execute"):
        r = run(cmd, TASK1, "--policy", "fastest")
        assert r.exit_code == 2 and "unknown policy 'fastest'" in r.output, cmd  # usage
    r = run("simulate", TASK1, "--no-such-option")
    assert r.exit_code == 2 and "No such option: --no-such-option" in r.output


@pytest.mark.parametrize("args, message", [
    (["--mode", "goals", "--no-repair"], "--no-repair is for --mode tasks"),
    (["--show-prompt", "-o", "x.yaml"], "--show-prompt asks no model and writes no plan"),
    (["--mode", "goals", "--flat"], "--flat is for --mode tasks"),
])
def test_plan_options_that_would_do_nothing_are_usage_errors(args, message, tmp_path: Path, no_user_llm_settings):
    r = run("plan", "Put each cube into the bowl of its colour.", "--scene", SCENE1, *args)
    assert r.exit_code == 2 and message in r.output
    assert not (tmp_path / "x.yaml").exists()


def test_schema_errors_come_in_line_order(tmp_path: Path):
    plan = _plan(tmp_path, """\
  - {id: 1, robot: arm_a, action: pick, object: red_cube, dependencies: [], duration: -1}
  - {id: 2, robot: arm_a, action: place, object: red_cube, destination: red_bowl, dependencies: [1], robto: arm_a}
  - {id: 3, robot: arm_a, object: red_cube, dependencies: [2]}
""")
    r = run("validate", plan)
    assert r.exit_code == 1
    lines = _err_lines(r)
    assert [int(ln.split(":")[1]) for ln in lines] == sorted(int(ln.split(":")[1]) for ln in lines)
    assert [ln.split(": ", 1)[1] for ln in lines][:3] == [
        "task 1: 'duration' must be ≥ 0, not -1",
        "task 2: unknown field 'robto'; did you mean robot?",
        "task 3: missing required field 'action'",
    ]


def test_a_tab_that_hides_the_structure_is_one_clear_message(tmp_path: Path):
    plan = tmp_path / "t.yaml"
    plan.write_text("osdag: 1\nname: t\ntasks:\n\t- id: 1\n\t\t  robot: [a\n")
    r = run("validate", plan)
    assert r.exit_code == 1
    assert _err_lines(r)[0] == f"{plan}:4:1: a tab in the indentation; {'tabs are not allowed in YAML: indent with spaces'}"
    assert all("Traceback" not in ln for ln in _err_lines(r))


def test_out_of_reach_shows_enough_digits_to_tell_the_two_apart():
    # the reviewer's "0.85 m > 0.85 m": a distance just past the reach keeps its digits
    from osdag.core.world import too_far
    from osdag.model import Robot

    arm = Robot("arm_a", "manipulator", (0.0, 0.0, 0.0), 0.85, ("pick",))
    assert too_far(arm, "x", (0.852, 0.0, 0.0)) == "robot arm_a cannot reach x (0.852 m > 0.850 m)"
    assert too_far(arm, "x", (0.92, 0.0, 0.0)) == "robot arm_a cannot reach x (0.92 m > 0.85 m)"
    assert too_far(arm, "x", (0.85, 0.0, 0.0)) is None  # on the boundary: reached


# -- review 31 LOW: compare --time-limit and execute --seed take osdag.run.ranges' checks --

@pytest.mark.parametrize("cmd,flag,value,says", [
    ("compare", "--time-limit", "nan", "must be a finite number of seconds from 0.01 to 86400, not nan"),
    ("compare", "--time-limit", "inf", "must be a finite number of seconds from 0.01 to 86400"),
    ("compare", "--time-limit", "0.001", "must be a finite number of seconds from 0.01 to 86400"),
    ("execute", "--seed", "-1", "must be a whole number from 0 to 9,007,199,254,740,991, not -1"),
    ("execute", "--seed", "9007199254740992", "must be a whole number from 0 to 9,007,199,254,740,991"),
])
def test_compare_and_execute_check_their_settings_as_simulate_does(cmd, flag, value, says):
    r = run(cmd, TASK1, flag, value)
    assert r.exit_code == 2
    assert says in " ".join(r.output.split()), r.output
    assert says in " ".join(run("simulate", TASK1, "-p", "optimal" if flag == "--time-limit" else "online",
                                *(["--noise", "5", "--runs", "2"] if flag == "--seed" else []),
                                flag, value).output.split())
