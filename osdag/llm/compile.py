"""The goals → tasks compiler: a meaning representation becomes a dependency-annotated DAG.

The planner says only what must be true (`osdag.llm.meaning`: moves with their order,
objects left untouched, final open/closed states); everything a symbolic planner can
work out is worked out here, deterministically:

* **robots by reachability** — a move is carried by a chain of robots found on the reach
  graph: the first reaches the object and can grasp, each hands over to the next (both
  reach the handoff point), the last reaches the destination and can place. Among the
  shortest chains, the one that keeps the busiest robot least busy is taken (estimated
  from the skills' duration models), so independent work spreads over the team. A
  move's `via` fixes the chain; `handoff: true` asks for a chain of two robots or more,
  `handoff: false` for one robot (a problem in words when the layout cannot do that).
* **handoffs** — when no single robot reaches both ends: `handoff` with the receiving
  robot's id as destination, then the receiver's `pick` (at the handoff point) depends
  on it. `Compiled.routes` says which chain each move got.
* **opening and closing** — a destination whose `state.open` is false gets an `open`
  task first, and every place into it depends on it. At the end each object is left as
  the MR's `states` say (a close, or an open, after the last place into it); about an
  object it says nothing of, what OSDAG opened is closed again (the scene is left as it
  was found) and nothing else is touched.
* **containers that move** — a move of X (a cup, say) waits for every earlier move
  whose destination is X: X's pick depends on those places, so nothing is dropped
  into a container that has already left, and what is in it travels with it.
* **untouched objects** — never picked, opened or closed; a move of one is a problem.
* **dependencies** — each place depends on the pick of its object; a robot's next
  grasp (or open/close) depends on its previous release so its hand is empty; a move's
  final place depends on the final places of its `after` objects (the picks stay free,
  so a robot may fetch the next object while the previous one is still going in).

Dependencies only ever point from a later-made task to an earlier one and each robot's
hand is used in the order tasks are made, so the result is acyclic and cannot deadlock.

Moves are taken in their order, except that a move waits for the moves its `after`
names (a stable topological order). Problems that no compilation can fix (an unknown
object, an unreachable destination, an `after` cycle) are returned in words; small slips
are repaired and reported (a duplicate move, an `after` naming an object never moved).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from osdag.core.world import World
from osdag.model import Scene, Task, distance
from osdag.llm.ground import Grounding
from osdag.llm.meaning import Meaning, Move, parse


@dataclass
class Compiled:
    tasks: list[Task] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    repairs: list[str] = field(default_factory=list)
    routes: dict[str, list[str]] = field(default_factory=dict)  # object → robots carrying it
    meaning: Meaning | None = None


def _order_moves(moves: list[Move], out: Compiled) -> list[Move]:
    """Stable topological order of moves by `after` (earliest listed first)."""
    need = [
        {i for i, mi in enumerate(moves) if i != j and mi.object in mj.after}
        for j, mj in enumerate(moves)
    ]
    done: set[int] = set()
    ordered: list[Move] = []
    while len(done) < len(moves):
        for j in range(len(moves)):
            if j not in done and need[j] <= done:
                done.add(j)
                ordered.append(moves[j])
                break
        else:
            names = ", ".join(sorted({moves[j].object for j in range(len(moves)) if j not in done}))
            out.problems.append(f'the moves of {names} wait on each other in a cycle (their "after" lists)')
            return ordered
    return ordered


@dataclass
class _Seg:
    """One hand episode: a robot grasps `obj` at `start` and releases it (a place into
    `dest`, or a handoff to robot `dest`); or an open/close of `obj` (`action`)."""

    idx: int
    robot: str
    obj: str
    action: str  # release skill (place/handoff) or open/close skill
    dest: str | None
    point: Any  # where the release (or the open/close) happens
    start: Any = None  # where the grasp happens (None for open/close)
    pred: int | None = None  # segment whose release puts obj within reach
    waits: list[int] = field(default_factory=list)  # segments the release waits on
    grasp_waits: list[int] = field(default_factory=list)  # segments the grasp waits on
    final_of: str | None = None  # object whose last place this is
    secs: float = 0.0
    ids: tuple[int, ...] = ()  # task ids once emitted; last = the release


class _Builder:
    def __init__(self, scene: Scene, out: Compiled):
        self.scene = scene
        self.g = Grounding(scene)
        self.out = out
        self.load = {r.id: 0.0 for r in scene.robots}  # estimated busy seconds
        #: σ as the moves made so far leave it (`osdag.core.world`): where each object
        #: is, what is open; each segment's effects are applied as it is made
        self.world = World.initial(scene)
        self.segs: list[_Seg] = []
        self.open_seg: dict[str, int] = {}  # container → its open segment
        self.places_into: dict[str, list[int]] = {}  # container → place segments
        self.final_seg: dict[str, int] = {}  # object → segment of its latest release

    # -- helpers -----------------------------------------------------------------------

    def _secs(self, rid: str, action: str | None, point) -> float:
        sk = self.scene.skills.get(action or "")
        r = self.scene.robot(rid)
        if sk is None:
            return 0.0
        return sk.duration.seconds(distance(r.base, point)) * r.speed

    def seg(self, **kw) -> _Seg:
        s = _Seg(idx=len(self.segs), **kw)
        grasp = self.g.pick_skill(s.robot)
        s.secs = self._secs(s.robot, s.action, s.point)
        if s.start is not None:
            s.secs += self._secs(s.robot, grasp, s.start)
        self.load[s.robot] += s.secs
        self.segs.append(s)
        return s

    def reaches(self, rid: str, point) -> bool:
        return self.scene.robot(rid).reaches(point)

    def point_of(self, oid: str):
        """Where `oid` is now (inside a container: where the container is)."""
        return self.world.position(oid)

    def did(self, rid: str, effects: tuple[str, ...], obj: str, dest: str | None = None) -> None:
        """Make the world as `rid` doing `effects` on `obj` (into `dest`) leaves it."""
        self.world.apply(effects, rid, Task(0, rid, "", obj, dest))

    # -- routing -----------------------------------------------------------------------

    def routes(self, obj: str, dest: str, min_len: int = 1, max_len: int | None = None) -> list[list[str]]:
        """The shortest chains of robots (of `min_len` to `max_len` robots) that carry
        `obj` from where it is to `dest`."""
        src = self.point_of(obj)
        starts = [r for r in self.load if self.g.pick_skill(r) and self.reaches(r, src)]
        if dest in self.load:  # a robot: it must receive the object by handoff
            ends = {g for g, rc in self.g.handoff_edges.items() if dest in rc}
        else:
            dp = self.point_of(dest)
            ends = {r for r in self.load if self.g.place_skill(r) and self.reaches(r, dp)}
        frontier = [[s] for s in starts]
        while frontier and (max_len is None or len(frontier[0]) <= max_len):
            hits = [p for p in frontier if p[-1] in ends and len(p) >= min_len]
            if hits:
                return hits
            frontier = [
                p + [r]
                for p in frontier
                for r in self.g.handoff_edges.get(p[-1], ())
                if r not in p
            ]
        return []

    def check_via(self, obj: str, dest: str, via: tuple[str, ...]) -> str | None:
        """Why the chain `via` cannot carry `obj` to `dest` (None when it can)."""
        first, last = via[0], via[-1]
        if not self.g.pick_skill(first) or not self.reaches(first, self.point_of(obj)):
            who = [r for r in self.load if self.g.pick_skill(r) and self.reaches(r, self.point_of(obj))]
            can = [r for r in who if first in self.g.handoff_edges.get(r, ())]
            return f"{first} cannot pick up {obj} where it is" + (
                f" ({obj} is reached by {', '.join(who)}" + (f", which could hand it to {first})" if can else
                                                            f"; no handoff point joins it to {first})")
                if who else "")
        for a, b in zip(via, via[1:]):
            if b not in self.g.handoff_edges.get(a, ()):
                return f"{a} cannot hand {obj} to {b} (not both reach the handoff point)"
        if not self.g.place_skill(last) or not self.reaches(last, self.point_of(dest)):
            return f"{last} cannot reach {dest} to put {obj} there"
        return None

    def why_unroutable(self, obj: str, dest: str) -> str:
        src = self.point_of(obj)
        who_obj = [r for r in self.load if self.g.pick_skill(r) and self.reaches(r, src)]
        if not who_obj:
            return f"no robot can move {obj}: no robot that can pick reaches it"
        if dest in self.load:
            return f"no robot can hand {obj} to {dest}"
        dp = self.point_of(dest)
        who_dst = [r for r in self.load if self.g.place_skill(r) and self.reaches(r, dp)]
        if not who_dst:
            return f"no robot can put {obj} into {dest}: no robot that can place reaches {dest}"
        return (
            f"no robot can bring {obj} to {dest}: {obj} is reached by {', '.join(who_obj)}, "
            f"{dest} by {', '.join(who_dst)}, and no chain of handoffs joins them"
        )

    def choose(self, routes: list[list[str]], obj: str, dest: str) -> list[str]:
        order = list(self.scene.robot_ids)

        def cost(route):
            load = dict(self.load)
            p = self.point_of(obj)
            for i, r in enumerate(route):
                load[r] += self._secs(r, self.g.pick_skill(r), p)
                if i + 1 < len(route):
                    p = self.scene.handoff_point(r, route[i + 1])
                    load[r] += self._secs(r, self.g.handoff_skill(r), p)
                elif dest not in load:
                    load[r] += self._secs(r, self.g.place_skill(r), self.point_of(dest))
            return (max(load[r] for r in route), sum(load[r] for r in route), [order.index(r) for r in route])

        return min(routes, key=cost)

    # -- phase 1: segments ---------------------------------------------------------------

    def ensure_open(self, container: str, prefer: str) -> int | None | bool:
        """The segment that opens `container` (None: open already; False: cannot)."""
        if self.world.is_open(container) is not False:
            return self.open_seg.get(container)
        p = self.point_of(container)
        cands = [r for r in self.load if self.g.open_skill(r) and self.reaches(r, p)]
        if not cands:
            self.out.problems.append(f"{container} is closed and no robot that can open it reaches it")
            return False
        rid = prefer if prefer in cands else min(cands, key=lambda r: self.load[r])
        s = self.seg(robot=rid, obj=container, action=self.g.open_skill(rid), dest=None, point=p)
        self.did(rid, ("open",), container)
        self.open_seg[container] = s.idx
        return s.idx

    def move(self, m: Move) -> None:
        obj, dest = m.object, m.destination
        if dest not in self.load and self.world.inside(dest, obj):
            self.out.problems.append(f"{obj} cannot go into {dest}: {dest} would be inside {obj}")
            return
        if m.via is not None:
            why = self.check_via(obj, dest, m.via)
            if why:
                self.out.problems.append(f"the move of {obj} into {dest} via {' -> '.join(m.via)}: {why}")
                return
            routes = [list(m.via)]
        elif m.handoff is True:
            routes = self.routes(obj, dest, min_len=2)
            if not routes:
                self.out.problems.append(f"{obj} cannot be handed over on its way to {dest}: "
                                         f"no two robots that hand over reach both ends")
                return
        elif m.handoff is False:
            routes = self.routes(obj, dest, max_len=1)
            if not routes:
                why = self.why_unroutable(obj, dest) if not self.routes(obj, dest) else \
                    f"no one robot reaches both {obj} and {dest}: it needs a handoff"
                self.out.problems.append(why)
                return
        else:
            routes = self.routes(obj, dest)
        if not routes:
            self.out.problems.append(self.why_unroutable(obj, dest))
            return
        route = self.choose(routes, obj, dest)
        self.out.routes[obj] = list(route)
        waits = [self.final_seg[a] for a in m.after if a in self.final_seg]
        if dest not in self.load:
            op = self.ensure_open(dest, route[-1])
            if op is False:
                return
            if op is not None:
                waits.append(op)
        pred = self.final_seg.get(obj)  # an object moved before: wait for that
        # a container moves only once what earlier moves put into it is in
        first_waits = list(self.places_into.get(obj, []))
        p = self.point_of(obj)
        for i, rid in enumerate(route):
            gw, first_waits = first_waits, []
            if i + 1 < len(route):
                hp = self.scene.handoff_point(rid, route[i + 1])
                s = self.seg(robot=rid, obj=obj, action=self.g.handoff_skill(rid),
                             dest=route[i + 1], point=hp, start=p, pred=pred, grasp_waits=gw)
                self.did(rid, ("grasp", "release"), obj, route[i + 1])
                pred, p = s.idx, hp
                continue
            if dest in self.load:
                act, dp = self.g.handoff_skill(rid), self.scene.handoff_point(rid, dest)
            else:
                act, dp = self.g.place_skill(rid), self.point_of(dest)
            s = self.seg(robot=rid, obj=obj, action=act, dest=dest, point=dp, start=p,
                         pred=pred, waits=waits, final_of=obj, grasp_waits=gw)
            self.final_seg[obj] = s.idx
            self.did(rid, ("grasp", "release"), obj, dest)
            if dest not in self.load:
                self.places_into.setdefault(dest, []).append(s.idx)

    def finish_states(self, states: dict[str, bool], restore: bool = True) -> None:
        """Leave each object as `states` says; with `restore`, close what was opened
        here and `states` says nothing about."""
        for o in self.scene.objects:
            c = o.id
            want = states.get(c)
            if want is None and restore and c in self.open_seg:
                want = False
            if want is None or self.world.is_open(c) is None or self.world.is_open(c) == want:
                continue
            if want:  # open it (nothing went in: it was never opened)
                self.ensure_open(c, prefer="")
                continue
            p = self.point_of(c)
            cands = [r for r in self.load if self.g.close_skill(r) and self.reaches(r, p)]
            if not cands:
                self.out.problems.append(f"no robot that can close {c} reaches it")
                continue
            op = self.open_seg.get(c)
            opener = self.segs[op].robot if op is not None else ""
            rid = opener if opener in cands else min(cands, key=lambda r: self.load[r])
            waits = ([op] if op is not None else []) + self.places_into.get(c, [])
            self.seg(robot=rid, obj=c, action=self.g.close_skill(rid), dest=None,
                     point=p, waits=waits)
            self.did(rid, ("close",), c)

    # -- phase 2: emit in estimated time order ---------------------------------------------

    def emit(self) -> None:
        """Give each robot its episodes in the order a greedy list schedule would run
        them (earliest estimated start first, ties by the order they were made), and
        write the tasks with their dependencies. A segment is emitted only after every
        segment it depends on, so dependencies point backwards and the hand chain of
        each robot follows emission order: acyclic and free of deadlock."""
        clock = {r: 0.0 for r in self.load}
        finish: dict[int, float] = {}
        last_free: dict[str, int | None] = {r: None for r in self.load}
        left = list(self.segs)
        next_id = 1
        while left:
            ready = [s for s in left
                     if (s.pred is None or s.pred in finish)
                     and all(w in finish for w in s.waits + s.grasp_waits)]
            if not ready:  # cannot happen: segments only wait on earlier ones
                raise AssertionError("compiler: no segment ready")

            def est(s: _Seg):
                t = clock[s.robot]
                if s.pred is not None:
                    t = max(t, finish[s.pred])
                t = max([t] + [finish[w] for w in s.grasp_waits])
                if s.start is None:
                    t = max([t] + [finish[w] for w in s.waits])
                return (t, s.idx)

            s = min(ready, key=est)
            t0 = est(s)[0]
            left.remove(s)
            rid = s.robot
            ids = []
            if s.start is not None:
                deps = [last_free[rid]] + ([self.segs[s.pred].ids[-1]] if s.pred is not None else [])
                deps += [self.segs[w].ids[-1] for w in s.grasp_waits]
                ids.append(next_id)
                self.out.tasks.append(Task(next_id, rid, self.g.pick_skill(rid), s.obj, None, _deps(deps)))
                next_id += 1
                deps = [ids[0]] + [self.segs[w].ids[-1] for w in s.waits]
            else:
                deps = [last_free[rid]] + [self.segs[w].ids[-1] for w in s.waits]
            ids.append(next_id)
            self.out.tasks.append(Task(next_id, rid, s.action, s.obj, s.dest, _deps(deps)))
            next_id += 1
            s.ids = tuple(ids)
            last_free[rid] = ids[-1]
            end = t0 + s.secs
            if s.start is not None and s.waits:
                end = max(end, max(finish[w] for w in s.waits) + self._secs(rid, s.action, s.point))
            finish[s.idx] = end
            clock[rid] = end


def _deps(ids) -> tuple[int, ...]:
    return tuple(sorted({i for i in ids if i is not None}))


def compile_meaning(m: Meaning, scene: Scene, *, restore: bool = True) -> Compiled:
    """Compile an MR into tasks for `scene` (`restore`: close again what was opened
    and the MR leaves unsaid)."""
    out = Compiled(meaning=m)
    for mv in m.moves:
        if mv.object in m.untouched:
            out.problems.append(f"{mv.object} must stay untouched, yet it is moved into {mv.destination}")
    if out.problems:
        return out
    moves = _order_moves(list(m.moves), out)
    b = _Builder(scene, out)
    for mv in moves:
        b.move(mv)
    b.finish_states(dict(m.states), restore)
    b.emit()
    return out


def compile_moves(data: Any, scene: Scene, *, close_opened: bool = True) -> Compiled:
    """Compile a goals-mode answer (`{"moves": [...]}`, an MR as JSON) into tasks."""
    m, problems, repairs = parse(data, scene)
    if problems:
        return Compiled(problems=problems, repairs=repairs, meaning=m)
    out = compile_meaning(m, scene, restore=close_opened)
    out.repairs[:0] = repairs
    return out


def compile_goal(scene: Scene) -> Compiled:
    """The scene's formal goal compiled (`osdag plan --from-goal`, the benchmark's
    reference plans). The judge's key, read on purpose; the LLM planner never calls it."""
    from osdag.llm.meaning import from_goal

    return compile_meaning(from_goal(scene), scene)
