"""Physics on layouts nobody tuned: success, recoveries, makespan, real-time factor, false done.

Families of plans (each layout a plan of its own; none of them was tuned on):

* shipped — the five plans in plans/ (task1..task5) as they are;
* shift — every object but drawers moved by up to 5 cm (`osdag.physics.layouts.perturbed`);
* rotate — the whole layout (robots, objects, handoff points) turned 15–45° about the
  robots' middle: the cubes keep their world yaw, so each arm meets them turned;
* near-reach — each picked object pushed out along its picker's radial by 3–10 cm,
  to at most 0.78 m from the base (the manifests' reach is 0.85 m);
* shared — two arms, one or two bowls in the middle that both arms fill (a shared
  zone), cubes near each arm, everything drawn at random;
* cups+cutlery — the original authors' Task 3, shrunk to a Panda's reach: fruit onto
  a plate, a cup and a spoon into a drawer, then the drawer closed (random layout).

A layout is run only if `osdag validate` would accept it (schema, roll-forward, the
scene geometry check and reach by IK); the table says how many were drawn and refused.
Every plan runs fault-free and with faults P (each pick's hand opens mid-lift with
probability P; `--drops Q` also each carry's), seeds 0..S-1.

Columns: P (fault probability), plans, refused (layouts drawn that validate refused),
runs, success (every task done and the goal holding in the final physics poses),
faults (failed attempts with an injected fault, per run), mean recoveries per run (executor recovery picks), mean retries, mean
makespan (simulated s), real-time factor (simulated ÷ wall seconds, over the family),
false done (a task reported done that the final physics state contradicts — see
`benchmarks/physics_faults.false_dones` — plus runs reported successful with a goal
unmet), planned moves (RRT-Connect) / all joint moves.

Run: python benchmarks/physics_robust.py [--layouts 3] [--seeds 2] [--faults 0.2]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import random
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from osdag.core.validate import validate  # noqa: E402
from osdag.files.load import load_plan  # noqa: E402
from osdag.model import Goal, Plan, SceneObject, Task  # noqa: E402
from osdag.physics.footprint import scene_problems  # noqa: E402
from osdag.physics.layouts import perturbed  # noqa: E402
from physics_faults import false_dones  # noqa: E402

PLANS = sorted(ROOT.glob("plans/task*.yaml"))
#: at most this far (m) from its picker's base is a near-reach object pushed
NEAR_REACH = 0.78


def accepted(plan: Plan) -> bool:
    """Whether `osdag validate` accepts the plan (reach by IK included)."""
    from osdag.physics.reach import reach_problems

    return not validate(plan) and not scene_problems(plan.scene) and not reach_problems(plan)


def _with_scene(plan: Plan, name: str, **changes) -> Plan:
    return dataclasses.replace(plan, name=name, scene=dataclasses.replace(plan.scene, **changes))


def rotated(plan: Plan, seed: int) -> Plan:
    rng = random.Random(seed)
    a = rng.choice((-1, 1)) * rng.uniform(math.radians(15), math.radians(45))
    rs = plan.scene.robots
    cx = sum(r.base[0] for r in rs) / len(rs)
    cy = sum(r.base[1] for r in rs) / len(rs)
    c, s = math.cos(a), math.sin(a)

    def turn(p):
        x, y = p[0] - cx, p[1] - cy
        return (cx + c * x - s * y, cy + s * x + c * y, p[2])
    return _with_scene(
        plan, f"{plan.name}@{math.degrees(a):+.0f}deg",
        robots=tuple(dataclasses.replace(r, base=turn(r.base)) for r in rs),
        objects=tuple(dataclasses.replace(o, position=turn(o.position)) for o in plan.scene.objects),
        handoffs=tuple(dataclasses.replace(h, position=turn(h.position)) for h in plan.scene.handoffs))


def near_reach(plan: Plan, seed: int) -> Plan:
    rng = random.Random(seed)
    picker = {t.object: t.robot for t in plan.tasks if t.action == "pick" and isinstance(t.robot, str)}
    robots = {r.id: r for r in plan.scene.robots}
    objs = []
    for o in plan.scene.objects:
        r = robots.get(picker.get(o.id, ""))
        if r is None:
            objs.append(o)
            continue
        dx, dy = o.position[0] - r.base[0], o.position[1] - r.base[1]
        d = math.hypot(dx, dy) or 1.0
        new = min(d + rng.uniform(0.03, 0.10), max(d, NEAR_REACH))
        objs.append(dataclasses.replace(o, position=(r.base[0] + dx / d * new, r.base[1] + dy / d * new,
                                                     o.position[2])))
    return _with_scene(plan, f"{plan.name}^near{seed}", objects=tuple(objs))


def _robots(template: Plan):
    return template.scene.robots[:2]


def shared(template: Plan, seed: int) -> Plan:
    """Two arms (task1's), one or two bowls between them that both fill."""
    rng = random.Random(seed)
    a, b = _robots(template)
    nb = rng.choice((1, 2))
    bowls = [SceneObject(f"bowl{k}", "bowl", (rng.uniform(-0.25, 0.25) + (0.3 * k - 0.15) * (nb - 1),
                                              rng.uniform(-0.06, 0.06), 0.03)) for k in range(nb)]
    cubes, tasks, goal = [], [], []
    colors = ["red", "green", "blue", "yellow"]
    for k, r in enumerate((a, a, b, b)):
        side = -1 if r is a else 1
        # in the arm's own half, 28–50 cm from its base (where a Panda grasps well)
        ang, dist = rng.uniform(-1.1, 1.1), rng.uniform(0.28, 0.5)
        x, y = r.base[0] + dist * math.sin(ang), r.base[1] - side * dist * math.cos(ang)
        cid = f"{colors[k]}_cube"
        cubes.append(SceneObject(cid, "cube", (x, y, 0.02), color=colors[k]))
        bowl = bowls[k % nb].id
        n = len(tasks)
        tasks += [Task(n + 1, r.id, "pick", cid, None, ()),
                  Task(n + 2, r.id, "place", cid, bowl, (n + 1,))]
        goal.append(Goal(cid, inside=bowl))
    scene = dataclasses.replace(template.scene, name=f"shared{seed}", objects=tuple(bowls + cubes),
                                goal=tuple(goal), handoffs=(), source=None)
    return Plan(f"shared~{seed}", scene, tuple(tasks))


def cups_cutlery(template: Plan, seed: int) -> Plan:
    """Fruit (an apple, an orange) onto a plate, a cup and a spoon into a drawer, the
    drawer closed (task3's arms). (A banana 14 cm long and an apple do not fit side by
    side on an 18 cm plate: the second set-down pushed the first off.)"""
    rng = random.Random(seed)
    a, b = _robots(template)
    drawer = SceneObject("drawer", "drawer", (0.55 + rng.uniform(-0.03, 0.03), rng.uniform(-0.05, 0.05), 0.15),
                         state={"open": False})
    plate = SceneObject("plate", "plate", (rng.uniform(-0.35, -0.15), rng.uniform(-0.08, 0.08), 0.012))
    objs = [drawer, plate,
            SceneObject("apple", "apple", (rng.uniform(-0.1, 0.15), rng.uniform(0.25, 0.35), 0.035), color="red"),
            SceneObject("orange", "orange", (rng.uniform(-0.45, -0.25), rng.uniform(0.25, 0.35), 0.03)),
            SceneObject("cup", "cup", (rng.uniform(0.0, 0.2), rng.uniform(-0.35, -0.25), 0.045)),
            SceneObject("spoon", "spoon", (rng.uniform(-0.3, -0.15), rng.uniform(-0.38, -0.28), 0.01))]
    T = Task
    tasks = (T(1, a.id, "open", "drawer", None, ()),
             T(2, b.id, "pick", "apple", None, ()), T(3, b.id, "place", "apple", "plate", (2,)),
             T(4, b.id, "pick", "orange", None, ()), T(5, b.id, "place", "orange", "plate", (3, 4)),
             T(6, a.id, "pick", "cup", None, ()), T(7, a.id, "place", "cup", "drawer", (1, 6)),
             T(8, a.id, "pick", "spoon", None, (7,)), T(9, a.id, "place", "spoon", "drawer", (8,)),
             T(10, a.id, "close", "drawer", None, (9,)))
    goal = (Goal("apple", inside="plate"), Goal("orange", inside="plate"), Goal("cup", inside="drawer"),
            Goal("spoon", inside="drawer"), Goal("drawer", state={"open": False}))
    scene = dataclasses.replace(template.scene, name=f"cups{seed}", objects=tuple(objs), goal=goal,
                                handoffs=(), source=None)
    return Plan(f"cups+cutlery~{seed}", scene, tasks)


def families(n: int):
    """(family name, plans accepted, layouts drawn) for each family."""
    shipped = [load_plan(p) for p in PLANS]
    t1 = next(p for p in shipped if p.name.startswith("task1"))
    t3 = next(p for p in shipped if p.name.startswith("task3"))
    out = [("shipped", shipped, len(shipped))]
    for name, make, bases in (("shift", lambda p, k: perturbed(p, k), shipped),
                              ("rotate", rotated, shipped), ("near-reach", near_reach, shipped),
                              ("shared", shared, [t1]), ("cups+cutlery", cups_cutlery, [t3])):
        plans, drawn = [], 0
        for bi, base in enumerate(bases):
            per = n if len(bases) > 1 else n * 3
            k = 0
            got = 0
            while got < per and k < per * 4:
                k += 1
                drawn += 1
                try:
                    p = make(base, 100 + k + 1000 * bi)
                except ValueError:
                    continue
                if accepted(p):
                    plans.append(p)
                    got += 1
        out.append((name, plans, drawn))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--layouts", type=int, default=2, help="layouts per shipped plan and family (x3 for "
                    "the generated families)")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--faults", type=float, default=0.2)
    ap.add_argument("--drops", type=float, default=0.0)
    ap.add_argument("-v", "--verbose", action="store_true", help="print every failed run's reasons")
    a = ap.parse_args()
    from osdag.physics.execute import execute

    print(f"layouts {a.layouts} per plan, seeds 0..{a.seeds - 1}, faults P = {a.faults}, drops Q = {a.drops}")
    head = (f"{'family':<13} {'P':>4} {'plans':>5} {'refused':>7} {'runs':>4} {'success':>8} "
            f"{'faults':>6} {'recov.':>6} {'retries':>7} {'makespan':>8} {'RTF':>6} {'false done':>10} {'planned':>9}")
    print(head)
    print("-" * len(head))
    three = []
    for fam, plans, drawn in families(a.layouts):
        for p_fault in (0.0, a.faults):
            runs = ok = false = injected = 0
            recs, retries, spans, sim, wall = [], [], [], 0.0, 0.0
            planned = moves = 0
            failed = []
            for plan in plans:
                for seed in range(a.seeds):
                    res = execute(plan, seed=seed, faults=p_fault, drops=a.drops if p_fault else 0.0)
                    runs += 1
                    ok += res.success
                    false += false_dones(plan, res)
                    outs = res.outcomes
                    recs.append(sum(len(o.get("recoveries", [])) for o in outs))
                    injected += sum(1 for o in outs for f in o["failures"] if f.get("fault"))
                    retries.append(sum(max(0, o["attempts"] - 1) for o in outs))
                    spans.append(res.makespan)
                    sim += res.makespan
                    wall += res.wall_seconds
                    m = res.world.motion
                    planned += m.planned
                    moves += m.planned + m.straight + m.unplanned
                    if len(plan.scene.robots) == 3:
                        three.append((res.makespan, res.wall_seconds))
                    if not res.success:
                        why = [f"task {o['id']}: {o.get('reason') or o['failures'][-1]['reason']}"
                               for o in outs if o["status"] == "failed"] or res.schedule.unmet_goals
                        failed.append(f"{plan.name} seed {seed}: {why[0] if why else '?'}")
            if not runs:
                print(f"{fam:<13} {p_fault:>4.2f} {len(plans):>5} {drawn - len(plans):>7}    0")
                continue
            print(f"{fam:<13} {p_fault:>4.2f} {len(plans):>5} {drawn - len(plans):>7} {runs:>4} "
                  f"{100 * ok / runs:>7.1f}% {injected / runs:>6.2f} {statistics.mean(recs):>6.2f} {statistics.mean(retries):>7.2f} "
                  f"{statistics.mean(spans):>7.1f}s {sim / max(wall, 1e-9):>5.1f}x {false:>10} "
                  f"{planned:>4}/{moves:<4}", flush=True)
            if a.verbose:
                for f in failed:
                    print(f"    {f}")
    if three:
        s, w = sum(x for x, _ in three), sum(y for _, y in three)
        print(f"three arms (task2 and its layouts): {len(three)} runs, real-time factor {s / w:.1f}x")


if __name__ == "__main__":
    main()
