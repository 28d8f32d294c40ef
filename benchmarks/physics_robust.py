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
  a plate, a cup and a spoon into a drawer, then the drawer closed (random layout);

and, written for issue 27 before any change was tuned on them (arms sharing space,
hands near walls):

* crossing2 / crossing3 — every arm (task1's two, task2's three) carries a cube from
  its own side to a bowl on the next arm's side, all at once: the carries cross;
* walls — a cube, an apple and a banana lying 0.5–2.5 cm outside a box's or a bowl's
  wall, sorted into them by two arms;
* crowded — five things (fruit, a banana, cubes) into one box from both arms;
* diag-drawer — a drawer pulled out diagonally (35–55° off the arms' axis), a banana
  and a cube put in, closed;
* near-base — things 18–22 cm from their picker's base (the Panda folds there);

and, for issue 27's second round, written before any tuning on it:

* idle-arm — one of task1's arms sorts three things into a box and a bowl in the
  middle of the table, right under where the other, idle arm parks its hand (both
  hands park 4–5 cm from the middle at 40 cm): the idle arm is in the way and has
  no task of its own that would move it.

Held-out draw: `--first-layout 300` was first run only for the final measurement of
issue 27's second round (the draws 100 and 200 were looked at while tuning).

A layout is run only if `osdag validate` would accept it (schema, roll-forward, the
scene geometry check and reach by IK); the table says how many were drawn and refused.
Every plan runs fault-free (once: the seed draws only the faults) and with faults P
(each pick's hand opens mid-lift with probability P; `--drops Q` also each carry's),
seeds 0..S-1.

Columns: P (fault probability), plans, refused (layouts drawn that validate refused),
runs, success (every task done and the goal holding in the final physics poses),
faults (failed attempts with an injected fault, per run), mean recoveries per run (executor recovery picks), mean retries, mean
makespan (simulated s), real-time factor (simulated ÷ wall seconds, over the family),
false done (a task reported done that the final physics state contradicts — see
`benchmarks/physics_faults.false_dones` — plus runs reported successful with a goal
unmet), planned moves (RRT-Connect) / all joint moves.

RTF: the family's simulated over wall seconds, then the median and the lowest per run;
cRTF: simulated seconds per CPU second of this process (`time.process_time`, the world's
build included), median and lowest per run — what a loaded machine does not change.
The last lines: success over every family, fault-free and faulted, and the real-time
factor per run (median, lowest) over all.

Run: python benchmarks/physics_robust.py [--layouts 3] [--seeds 2] [--faults 0.2]
     [--families all|old|new|crossing2,walls,...] [--first-layout 100]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from osdag.core.validate import validate  # noqa: E402
from osdag.files.load import load_plan  # noqa: E402
from osdag.model import Goal, Plan, SceneObject, Task  # noqa: E402
from osdag.physics.footprint import scene_problems  # noqa: E402
from osdag.physics.layouts import perturbed  # noqa: E402
from osdag.sweep.backends import local  # noqa: E402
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


def _base_dir(r, target):
    """Unit vector from robot `r`'s base toward the point `target` (x, y)."""
    dx, dy = target[0] - r.base[0], target[1] - r.base[1]
    d = math.hypot(dx, dy) or 1.0
    return dx / d, dy / d


def _pick_place(tasks, robot, oid, dest, after=()):
    n = len(tasks)
    tasks += [Task(n + 1, robot, "pick", oid, None, tuple(after)),
              Task(n + 2, robot, "place", oid, dest, (n + 1,))]
    return n + 2


def crossing(template: Plan, seed: int) -> Plan:
    """Carries that cross: every arm picks a cube on its own side and puts it into a
    bowl on the next arm's side, all at once (two arms: task1's, facing each other;
    three: task2's). The wrists meet over the middle unless the arms wait or detour."""
    rng = random.Random(seed)
    rs = template.scene.robots
    cx = sum(r.base[0] for r in rs) / len(rs)
    cy = sum(r.base[1] for r in rs) / len(rs)
    colors = ["red", "green", "blue", "yellow", "purple", "orange"]
    objs, tasks, goal = [], [], []

    def free(x, y, r):
        return all(math.hypot(x - o.position[0], y - o.position[1]) > r + (0.09 if o.kind == "bowl" else 0.03) + 0.05
                   for o in objs)
    for k, r in enumerate(rs):
        nxt = rs[(k + 1) % len(rs)]
        ux, uy = _base_dir(r, (cx, cy))
        for _ in range(100):  # the cube: 28–42 cm out, up to 0.6 rad off the line to the middle
            a = math.atan2(uy, ux) + rng.uniform(-0.6, 0.6)
            d = rng.uniform(0.28, 0.42)
            x, y = r.base[0] + d * math.cos(a), r.base[1] + d * math.sin(a)
            if free(x, y, 0.03):
                break
        cube = SceneObject(f"{colors[k]}_cube", "cube", (x, y, 0.02), color=colors[k])
        objs.append(cube)
        vx, vy = _base_dir(nxt, (cx, cy))
        for _ in range(100):  # the bowl: on the next arm's side of the middle, 12–20 cm from it
            e, side = rng.uniform(0.12, 0.20), rng.uniform(-0.10, 0.10)
            x, y = cx - vx * e - vy * side, cy - vy * e + vx * side
            if free(x, y, 0.09) and math.hypot(x - r.base[0], y - r.base[1]) < NEAR_REACH:
                break
        bowl = SceneObject(f"{colors[k]}_bowl", "bowl", (x, y, 0.03), color=colors[k])
        objs.append(bowl)
        _pick_place(tasks, r.id, cube.id, bowl.id)
        goal.append(Goal(cube.id, inside=bowl.id))
    scene = dataclasses.replace(template.scene, name=f"cross{len(rs)}-{seed}", objects=tuple(objs),
                                goal=tuple(goal), handoffs=(), source=None)
    return Plan(f"crossing{len(rs)}~{seed}", scene, tuple(tasks))


def near_walls(template: Plan, seed: int) -> Plan:
    """Hands near walls: a box and a bowl, and things lying 0.5–2.5 cm outside their
    walls (a cube, an apple, a banana along the wall), sorted into them by two arms."""
    rng = random.Random(seed)
    a, b = _robots(template)
    box = SceneObject("box", "box", (rng.uniform(0.10, 0.30), rng.uniform(-0.08, 0.08), 0.05))
    bowl = SceneObject("bowl", "bowl", (rng.uniform(-0.35, -0.15), rng.uniform(-0.08, 0.08), 0.03))
    bh, wh = 0.14, 0.09

    def beside(c, half, r_half, side_y):
        """A point `r_half` + a gap outside container `c`'s wall on side `side_y` (±1),
        somewhere along that wall."""
        gap = rng.uniform(0.005, 0.025)
        return (c.position[0] + rng.uniform(-half + 0.03, half - 0.03), c.position[1] + side_y * (half + gap + r_half))
    objs = [box, bowl]
    tasks, goal = [], []
    x, y = beside(box, bh, 0.02, -1)
    objs.append(SceneObject("red_cube", "cube", (x, y, 0.02), color="red"))
    _pick_place(tasks, a.id, "red_cube", "bowl")
    x, y = beside(bowl, wh, 0.035, -1)
    objs.append(SceneObject("apple", "apple", (x, y, 0.035), color="red"))
    _pick_place(tasks, a.id, "apple", "box", after=(2,))
    # the banana lies along x: its end toward the box's +x wall (the fingers close across it)
    gap = rng.uniform(0.005, 0.025)
    objs.append(SceneObject("banana", "banana", (box.position[0] + bh + gap + 0.07,
                                                 box.position[1] + rng.uniform(0.0, bh - 0.03), 0.018),
                            color="yellow"))
    _pick_place(tasks, b.id, "banana", "box", after=(4,))
    x, y = beside(bowl, wh, 0.02, 1)
    objs.append(SceneObject("green_cube", "cube", (x, y, 0.02), color="green"))
    _pick_place(tasks, b.id, "green_cube", "bowl", after=(2,))
    goal = [Goal("red_cube", inside="bowl"), Goal("apple", inside="box"), Goal("banana", inside="box"),
            Goal("green_cube", inside="bowl")]
    scene = dataclasses.replace(template.scene, name=f"walls{seed}", objects=tuple(objs), goal=tuple(goal),
                                handoffs=(), source=None)
    return Plan(f"walls~{seed}", scene, tuple(tasks))


def crowded(template: Plan, seed: int) -> Plan:
    """A crowded destination: five things (an apple, an orange, a banana, two cubes)
    into one box from both arms, in turn; the last go where the first left room."""
    rng = random.Random(seed)
    a, b = _robots(template)
    box = SceneObject("box", "box", (rng.uniform(-0.10, 0.10), rng.uniform(-0.05, 0.05), 0.05))
    things = [("apple", "apple", 0.035, a), ("red_cube", "cube", 0.02, a), ("orange", "orange", 0.03, b),
              ("banana", "banana", 0.018, b), ("blue_cube", "cube", 0.02, a)]
    objs, tasks, goal = [box], [], []
    used = [(box.position[0], box.position[1], 0.16)]
    last = {}
    for oid, kind, hz, r in things:
        side = -1 if r is a else 1
        for _ in range(50):
            ang, dist = rng.uniform(-1.0, 1.0), rng.uniform(0.30, 0.50)
            x, y = r.base[0] + dist * math.sin(ang), r.base[1] - side * dist * math.cos(ang)
            if all(math.hypot(x - u, y - v) > rr + 0.08 for u, v, rr in used):
                break
        used.append((x, y, 0.0))
        objs.append(SceneObject(oid, kind, (x, y, hz)))
        end = _pick_place(tasks, r.id, oid, "box", after=(last[r.id],) if r.id in last else ())
        last[r.id] = end
        goal.append(Goal(oid, inside="box"))
    scene = dataclasses.replace(template.scene, name=f"crowded{seed}", objects=tuple(objs), goal=tuple(goal),
                                handoffs=(), source=None)
    return Plan(f"crowded~{seed}", scene, tuple(tasks))


def diagonal_drawer(template: Plan, seed: int) -> Plan:
    """A drawer in a corner whose tray pulls out diagonally (toward the arms' middle,
    35–55° off their axis), opened by the arm near it, a banana and a cube put in, closed
    (task3's arms; the other arm's cube goes into a bowl meanwhile)."""
    rng = random.Random(seed)
    a, b = _robots(template)
    sgn = rng.choice((-1, 1))
    ang = sgn * rng.uniform(math.radians(35), math.radians(55))
    dist = rng.uniform(0.48, 0.56)
    cx = (a.base[0] + b.base[0]) / 2
    cy = (a.base[1] + b.base[1]) / 2
    drawer = SceneObject("drawer", "drawer", (cx + dist * math.cos(ang), cy + dist * math.sin(ang), 0.15),
                         state={"open": False})
    near = b if ang > 0 else a
    far = a if near is b else b
    sb = 1 if near is b else -1
    objs = [drawer,
            SceneObject("banana", "banana", (rng.uniform(-0.35, -0.15), near.base[1] - sb * rng.uniform(0.28, 0.38),
                                             0.018), color="yellow"),
            SceneObject("red_cube", "cube", (rng.uniform(-0.05, 0.10), near.base[1] - sb * rng.uniform(0.30, 0.40),
                                             0.02), color="red"),
            SceneObject("blue_cube", "cube", (rng.uniform(-0.1, 0.2), far.base[1] + sb * rng.uniform(0.28, 0.38),
                                              0.02), color="blue"),
            SceneObject("bowl", "bowl", (rng.uniform(-0.4, -0.25), far.base[1] + sb * rng.uniform(0.3, 0.4), 0.03))]
    T = Task
    tasks = (T(1, near.id, "open", "drawer", None, ()),
             T(2, near.id, "pick", "banana", None, (1,)), T(3, near.id, "place", "banana", "drawer", (2,)),
             T(4, near.id, "pick", "red_cube", None, (3,)), T(5, near.id, "place", "red_cube", "drawer", (4,)),
             T(6, near.id, "close", "drawer", None, (5,)),
             T(7, far.id, "pick", "blue_cube", None, ()), T(8, far.id, "place", "blue_cube", "bowl", (7,)))
    goal = (Goal("banana", inside="drawer"), Goal("red_cube", inside="drawer"), Goal("drawer", state={"open": False}),
            Goal("blue_cube", inside="bowl"))
    scene = dataclasses.replace(template.scene, name=f"diagonal{seed}", objects=tuple(objs), goal=goal,
                                handoffs=(), source=None)
    return Plan(f"diag-drawer~{seed}", scene, tasks)


def near_base(template: Plan, seed: int) -> Plan:
    """Objects 18–22 cm from their picker's base (where the Panda folds), put into a
    bowl 35–50 cm out; two arms."""
    rng = random.Random(seed)
    a, b = _robots(template)
    objs, tasks, goal = [], [], []
    for k, (r, oid, kind, hz) in enumerate(((a, "red_cube", "cube", 0.02), (b, "apple", "apple", 0.035),
                                            (a, "banana", "banana", 0.018), (b, "green_cube", "cube", 0.02))):
        side = -1 if r is a else 1
        for _ in range(100):
            ang, dist = rng.uniform(-1.2, 1.2), rng.uniform(0.18, 0.22)
            x, y = r.base[0] + dist * math.sin(ang), r.base[1] - side * dist * math.cos(ang)
            if all(math.hypot(x - o.position[0], y - o.position[1]) > 0.10 for o in objs):
                break
        objs.append(SceneObject(oid, kind, (x, y, hz)))
    bowls = [SceneObject("bowl_a", "bowl", (rng.uniform(-0.30, -0.05), a.base[1] + rng.uniform(0.35, 0.45), 0.03)),
             SceneObject("bowl_b", "bowl", (rng.uniform(0.05, 0.30), b.base[1] - rng.uniform(0.35, 0.45), 0.03))]
    last = {}
    for o, r, bowl in zip(objs, (a, b, a, b), ("bowl_a", "bowl_b", "bowl_a", "bowl_b")):
        last[r.id] = _pick_place(tasks, r.id, o.id, bowl, after=(last[r.id],) if r.id in last else ())
        goal.append(Goal(o.id, inside=bowl))
    scene = dataclasses.replace(template.scene, name=f"nearbase{seed}", objects=tuple(bowls + objs),
                                goal=tuple(goal), handoffs=(), source=None)
    return Plan(f"near-base~{seed}", scene, tuple(tasks))


def idle_arm(template: Plan, seed: int) -> Plan:
    """One arm works under the other's parked hand: arm_a (or arm_b, drawn) puts a cube,
    an apple and a cube into a box and a bowl, all of them in the middle band of the
    table (|y| < 0.16 m from the middle line), while the other arm has no task."""
    rng = random.Random(seed)
    a, b = _robots(template)
    worker = rng.choice((a, b))
    cy = (a.base[1] + b.base[1]) / 2
    objs: list = []

    def spot(rad):
        for _ in range(200):
            x, y = rng.uniform(-0.32, 0.32), cy + rng.uniform(-0.16, 0.16)
            if all(math.hypot(x - o.position[0], y - o.position[1]) >
                   rad + (0.14 if o.kind == "box" else 0.09 if o.kind == "bowl" else 0.035) + 0.04 for o in objs):
                return x, y
        raise ValueError("no room")
    x, y = spot(0.14)
    objs.append(SceneObject("box", "box", (x, y, 0.05)))
    x, y = spot(0.09)
    objs.append(SceneObject("bowl", "bowl", (x, y, 0.03)))
    things = (("red_cube", "cube", 0.02, "bowl"), ("apple", "apple", 0.035, "box"), ("blue_cube", "cube", 0.02, "box"))
    tasks, goal, last = [], [], ()
    for oid, kind, hz, dest in things:
        x, y = spot(0.035)
        objs.append(SceneObject(oid, kind, (x, y, hz)))
        last = (_pick_place(tasks, worker.id, oid, dest, after=last),)
        goal.append(Goal(oid, inside=dest))
    scene = dataclasses.replace(template.scene, name=f"idle{seed}", objects=tuple(objs), goal=tuple(goal),
                                handoffs=(), source=None)
    return Plan(f"idle-arm~{seed}", scene, tuple(tasks))


OLD_FAMILIES = ("shipped", "shift", "rotate", "near-reach", "shared", "cups+cutlery")
NEW_FAMILIES = ("crossing2", "crossing3", "walls", "crowded", "diag-drawer", "near-base", "idle-arm")


def families(n: int, only=OLD_FAMILIES + NEW_FAMILIES, first: int = 100):
    """(family name, plans accepted, layouts drawn) for each family in `only`; the
    generated layouts are drawn with seeds from `first` + 1 on."""
    shipped = [load_plan(p) for p in PLANS]
    t1 = next(p for p in shipped if p.name.startswith("task1"))
    t2 = next(p for p in shipped if p.name.startswith("task2"))
    t3 = next(p for p in shipped if p.name.startswith("task3"))
    out = [("shipped", shipped, len(shipped))] if "shipped" in only else []
    for name, make, bases in (("shift", lambda p, k: perturbed(p, k), shipped),
                              ("rotate", rotated, shipped), ("near-reach", near_reach, shipped),
                              ("shared", shared, [t1]), ("cups+cutlery", cups_cutlery, [t3]),
                              # issue 27: shared space and walls (written before any tuning on them)
                              ("crossing2", crossing, [t1]), ("crossing3", crossing, [t2]),
                              ("walls", near_walls, [t1]), ("crowded", crowded, [t1]),
                              ("diag-drawer", diagonal_drawer, [t3]), ("near-base", near_base, [t1]),
                              ("idle-arm", idle_arm, [t1])):
        if name not in only:
            continue
        plans, drawn = [], 0
        for bi, base in enumerate(bases):
            per = n if len(bases) > 1 else n * 3
            k = 0
            got = 0
            while got < per and k < per * 4:
                k += 1
                drawn += 1
                try:
                    p = make(base, first + k + 1000 * bi)
                except ValueError:
                    continue
                if accepted(p):
                    plans.append(p)
                    got += 1
        out.append((name, plans, drawn))
    return out


def robust_run(context: dict, row: dict) -> dict:
    """One physics run of the table (a sweep job): what its columns need of it."""
    from osdag.physics.execute import execute

    plan = row["plan"]
    c0 = time.process_time()
    res = execute(plan, seed=row["seed"], faults=row["faults"], drops=row["drops"])
    cpu = time.process_time() - c0
    outs = res.outcomes
    m = res.world.motion
    why = None
    if not res.success:
        why = [f"task {o['id']}: {o.get('reason') or o['failures'][-1]['reason']}"
               for o in outs if o["status"] == "failed"] or list(res.schedule.unmet_goals)
    return {"success": res.success, "false": false_dones(plan, res), "cpu": cpu,
            "recs": sum(len(o.get("recoveries", [])) for o in outs),
            "injected": sum(1 for o in outs for f in o["failures"] if f.get("fault")),
            "retries": sum(max(0, o["attempts"] - 1) for o in outs),
            "makespan": res.makespan, "wall": res.wall_seconds,
            "planned": m.planned, "moves": m.planned + m.straight + m.unplanned, "why": why}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--layouts", type=int, default=2, help="layouts per shipped plan and family (x3 for "
                    "the generated families)")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--faults", type=float, default=0.2)
    ap.add_argument("--drops", type=float, default=0.0)
    ap.add_argument("--families", default="all", help="comma-separated families to run (all; old: "
                    + ",".join(OLD_FAMILIES) + "; new: " + ",".join(NEW_FAMILIES) + ")")
    ap.add_argument("--first-layout", type=int, default=100, help="the generated layouts' seeds start "
                    "after this (another value: layouts nobody has run)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every failed run's reasons")
    ap.add_argument("--workers", type=int, default=1, help="runs on this many local processes (the sweep "
                    "engine's pool; the same runs; the RTF columns time each run in its own process: use no "
                    "more workers than idle cores)")
    a = ap.parse_args()

    print(f"layouts {a.layouts} per plan, seeds 0..{a.seeds - 1}, faults P = {a.faults}, drops Q = {a.drops}")
    head = (f"{'family':<13} {'P':>4} {'plans':>5} {'refused':>7} {'runs':>4} {'success':>8} "
            f"{'faults':>6} {'recov.':>6} {'retries':>7} {'makespan':>8} {'RTF':>6} {'med':>5} {'min':>5} "
            f"{'cRTF med':>8} {'min':>5} {'false done':>10} {'planned':>9}")
    print(head)
    print("-" * len(head))
    three = []
    every = {False: [], True: []}  # fault-free / faulted: (success, real-time factor, plan, CPU RTF)
    false_total = 0
    only = (OLD_FAMILIES + NEW_FAMILIES if a.families == "all" else OLD_FAMILIES if a.families == "old"
            else NEW_FAMILIES if a.families == "new" else tuple(a.families.split(",")))
    unknown = [f for f in only if f not in OLD_FAMILIES + NEW_FAMILIES]
    if unknown:
        ap.error(f"unknown family {unknown[0]!r} (known: {', '.join(OLD_FAMILIES + NEW_FAMILIES)})")
    # every run of every family first (the sweep engine runs them: --workers), each
    # family's lines printed as soon as its runs are in
    groups: list[tuple] = []  # (family, P, plans, drawn, its rows)
    rows: list[dict] = []
    for fam, plans, drawn in families(a.layouts, only, a.first_layout):
        for p_fault in (0.0, a.faults):
            mine = []
            for plan in plans:
                # fault-free, the seed changes nothing (it draws only the faults): one run
                for seed in range(a.seeds if p_fault else 1):
                    mine.append(len(rows))
                    rows.append({"row": len(rows), "plan": plan, "seed": seed, "faults": p_fault,
                                 "drops": a.drops if p_fault else 0.0})
            groups.append((fam, p_fault, plans, drawn, mine))

    def report(fam, p_fault, plans, drawn, recs_of) -> int:
        runs = ok = false = injected = 0
        recs, retries, spans, sim, wall, rtfs, crtfs = [], [], [], 0.0, 0.0, [], []
        planned = moves = 0
        failed = []
        for row, r in recs_of:
            plan = row["plan"]
            crtfs.append(r["makespan"] / max(r["cpu"], 1e-9))
            runs += 1
            ok += r["success"]
            false += r["false"]
            recs.append(r["recs"])
            injected += r["injected"]
            retries.append(r["retries"])
            spans.append(r["makespan"])
            sim += r["makespan"]
            wall += r["wall"]
            rtfs.append(r["makespan"] / max(r["wall"], 1e-9))
            every[p_fault > 0].append((r["success"], rtfs[-1], plan.name, crtfs[-1]))
            planned += r["planned"]
            moves += r["moves"]
            if len(plan.scene.robots) == 3:
                three.append((r["makespan"], r["wall"]))
            if not r["success"]:
                why = r["why"]
                failed.append(f"{plan.name} seed {row['seed']}: {why[0] if why else '?'}")
        if not runs:
            print(f"{fam:<13} {p_fault:>4.2f} {len(plans):>5} {drawn - len(plans):>7}    0")
            return 0
        print(f"{fam:<13} {p_fault:>4.2f} {len(plans):>5} {drawn - len(plans):>7} {runs:>4} "
              f"{100 * ok / runs:>7.1f}% {injected / runs:>6.2f} {statistics.mean(recs):>6.2f} {statistics.mean(retries):>7.2f} "
              f"{statistics.mean(spans):>7.1f}s {sim / max(wall, 1e-9):>5.1f}x {statistics.median(rtfs):>4.1f}x "
              f"{min(rtfs):>4.1f}x {statistics.median(crtfs):>7.1f}x {min(crtfs):>4.1f}x {false:>10} "
              f"{planned:>4}/{moves:<4}", flush=True)
        if a.verbose:
            for f in failed:
                print(f"    {f}")
        return false

    got: dict[int, dict] = {}
    shown = 0
    backend = local(a.workers)
    try:
        for i, o in backend.map(robust_run, {}, rows, slow=True):
            if "error" in o:
                raise SystemExit(f"{rows[i]['plan'].name} seed {rows[i]['seed']}: {o['error']}")
            got[i] = o["result"]
            while shown < len(groups) and all(k in got for k in groups[shown][4]):
                fam, p_fault, plans, drawn, mine = groups[shown]
                false_total += report(fam, p_fault, plans, drawn, [(rows[k], got[k]) for k in mine])
                shown += 1
    finally:
        backend.close()
    while shown < len(groups):  # families with no runs
        fam, p_fault, plans, drawn, mine = groups[shown]
        false_total += report(fam, p_fault, plans, drawn, [])
        shown += 1
    if three:
        s, w = sum(x for x, _ in three), sum(y for _, y in three)
        print(f"three arms (task2 and its layouts): {len(three)} runs, real-time factor {s / w:.1f}x")
    for faulted, name in ((False, "fault-free"), (True, f"faults P = {a.faults}")):
        runs = every[faulted]
        if runs:
            print(f"all families, {name}: {sum(r[0] for r in runs)}/{len(runs)} succeeded "
                  f"({100 * sum(r[0] for r in runs) / len(runs):.1f} %)")
    allr = every[False] + every[True]
    if allr:
        worst = min(allr, key=lambda r: r[1])
        cworst = min(allr, key=lambda r: r[3])
        print(f"real-time factor per run (wall): median {statistics.median(r[1] for r in allr):.1f}x, "
              f"lowest {worst[1]:.1f}x ({worst[2]}); false done {false_total}")
        print(f"real-time factor per run (CPU seconds of this process): median "
              f"{statistics.median(r[3] for r in allr):.1f}x, lowest {cworst[3]:.1f}x ({cworst[2]})")


if __name__ == "__main__":
    main()
