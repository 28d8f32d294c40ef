"""A second, deliberately naive implementation of the FORMATS.md policies.

It shares no code with `osdag.core.dispatch`: at every event time it rescans every robot and
every task from scratch (O(n²) and proud of it), with its own one-hand world model for
pick / place / handoff / work. Tests compare the real dispatcher against it.
"""

from __future__ import annotations

import heapq
import math


def kahn(tasks):
    ids = {t["id"] for t in tasks}
    deps = {t["id"]: set(d for d in t["deps"] if d in ids) for t in tasks}
    order, done = [], set()
    while len(order) < len(tasks):
        ready = sorted(i for i in deps if i not in done and deps[i] <= done)
        if not ready:
            break
        order.append(ready[0])
        done.add(ready[0])
    return order


def simulate(tasks, robots, policy, reach=None):
    """tasks: dicts id, robot, action (work|pick|place), object, deps, dur.

    robots: ids in scene order. reach: optional {(robot, object): bool} for picks.
    Returns {id: (start, end)} or raises RuntimeError when stuck.
    """
    by_id = {t["id"]: t for t in tasks}
    order = kahn(tasks)
    pos = {i: k for k, i in enumerate(order)}
    hand = {r: None for r in robots}
    held_by = {}
    busy_until = {r: 0.0 for r in robots}
    running = {}  # id -> (robot, end)
    done, start_end = set(), {}
    now = 0.0
    while len(done) < len(tasks):
        # complete everything that ends at `now`
        for tid, (r, end) in sorted(running.items()):
            if end <= now + 1e-12:
                t = by_id[tid]
                if t["action"] == "pick":
                    hand[r] = t["object"]
                    held_by[t["object"]] = r
                elif t["action"] == "place":
                    hand[r] = None
                    held_by.pop(t["object"], None)
                done.add(tid)
                del running[tid]
        def ok(t, r):
            if not all(d in done for d in t["deps"] if d in by_id):
                return False
            if t["action"] != "work" and any(by_id[x]["object"] == t["object"] for x in running):
                return False  # every skill but the bare `work` declares object_free
            if t["action"] == "pick":
                return hand[r] is None and t["object"] not in held_by and (
                    reach is None or reach.get((r, t["object"]), True))
            if t["action"] == "place":
                return hand[r] == t["object"]
            return True
        for r in robots:
            if any(rr == r for rr, _ in running.values()):
                continue
            if policy == "sequential" and running:
                break
            todo = [t for t in tasks if t["robot"] == r and t["id"] not in done and t["id"] not in running and t["id"] not in start_end]
            if policy == "online":
                cands = sorted((t for t in todo if ok(t, r)), key=lambda t: t["id"])
            elif policy == "fixed":
                todo.sort(key=lambda t: pos.get(t["id"], math.inf))
                cands = [todo[0]] if todo and ok(todo[0], r) else []
            else:  # sequential: the next task of the global order, if it is r's
                rest = [i for i in order if i not in done and i not in running and i not in start_end]
                cands = [by_id[rest[0]]] if rest and by_id[rest[0]]["robot"] == r and ok(by_id[rest[0]], r) else []
            if cands:
                t = cands[0]
                end = round(now + t["dur"], 9)
                running[t["id"]] = (r, end)
                start_end[t["id"]] = (now, end)
        if len(done) == len(tasks):
            break
        if not running:
            raise RuntimeError("stuck")
        now = min(end for _, end in running.values())
    return start_end
