"""The task graph: dependencies as a DAG, and the plain algorithms over it.

Functions here take a plan (or its tasks) and return plain values; none of them
mutates anything. They are written over dicts rather than a networkx graph so that a
100,000-task plan is handled in well under a second; `to_networkx` gives the same graph
as a `networkx.DiGraph` for anyone who wants that library's algorithms.

>>> from osdag.model import Task
>>> ts = [Task(3, "a", "work", "x", dependencies=(1,)), Task(1, "a", "work", "x"),
...       Task(2, "b", "work", "y")]
>>> topological_order(ts)
[1, 2, 3]
"""

from __future__ import annotations

import heapq
from typing import Iterable, Mapping, Sequence

from osdag.model import Plan, Task


def successors(tasks: Iterable[Task]) -> dict[int, list[int]]:
    """id → ids of the tasks that depend on it (dependencies naming no task are ignored)."""
    tasks = list(tasks)
    out: dict[int, list[int]] = {t.id: [] for t in tasks}
    for t in tasks:
        for d in t.dependencies:
            if d in out:
                out[d].append(t.id)
    return out


def topological_order(tasks: Iterable[Task], succ: dict[int, list[int]] | None = None) -> list[int]:
    """Kahn's algorithm with a min-heap: always the smallest ready id first.

    This is the order FORMATS.md uses for the `fixed` and `sequential` policies. Tasks on
    a cycle (or depending on one) are left out; `find_cycle` names it. `succ`: the
    tasks' `successors`, when the caller has them.
    """
    tasks = list(tasks)
    return _kahn(tasks, successors(tasks) if succ is None else succ)


def _kahn(tasks: list[Task], succ: dict[int, list[int]]) -> list[int]:
    """`topological_order` given the tasks' `successors`."""
    ids = succ
    missing = {t.id: len({d for d in t.dependencies if d in ids}) if len(t.dependencies) > 1
               else (1 if t.dependencies and t.dependencies[0] in ids else 0) for t in tasks}
    heap = [tid for tid, n in missing.items() if n == 0]
    heapq.heapify(heap)
    order = []
    while heap:
        tid = heapq.heappop(heap)
        order.append(tid)
        for s in succ[tid]:
            missing[s] -= 1
            if missing[s] == 0:
                heapq.heappush(heap, s)
    return order


def find_cycle(tasks: Iterable[Task]) -> list[int] | None:
    """One dependency cycle as a list of ids [a, b, ..., a], or None when acyclic.

    >>> from osdag.model import Task
    >>> find_cycle([Task(1, "a", "w", "x", dependencies=(2,)),
    ...             Task(2, "a", "w", "x", dependencies=(1,))])
    [1, 2, 1]
    """
    tasks = list(tasks)
    deps = {t.id: [d for d in t.dependencies if d != t.id] for t in tasks}
    for t in tasks:
        if t.id in t.dependencies:
            return [t.id, t.id]
    color: dict[int, int] = {}  # 1 = on the stack, 2 = finished
    for root in sorted(deps):
        if root in color:
            continue
        stack = [(root, iter(deps[root]))]
        path = [root]
        color[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next((d for d in it if d in deps), None)
            if nxt is None:
                stack.pop()
                path.pop()
                color[node] = 2
            elif color.get(nxt) == 1:
                cyc = path[path.index(nxt):] + [nxt]
                # report it in dependency direction, smallest id first
                cyc = cyc[:-1][::-1]
                i = cyc.index(min(cyc))
                cyc = cyc[i:] + cyc[:i]
                return cyc + [cyc[0]]
            elif nxt not in color:
                color[nxt] = 1
                path.append(nxt)
                stack.append((nxt, iter(deps[nxt])))
    return None


def tails(tasks: Sequence[Task], durations: Mapping[int, float],
          succ: dict[int, list[int]] | None = None) -> dict[int, float]:
    """Longest path from each task to the end of the plan, its own duration included
    (`succ`: the tasks' `successors`, when the caller has them)."""
    tasks = list(tasks)
    succ = successors(tasks) if succ is None else succ
    out: dict[int, float] = {}
    for tid in reversed(_kahn(tasks, succ)):
        after = succ[tid]
        out[tid] = durations[tid] + (max([out[s] for s in after]) if after else 0.0)
    return out


def critical_path(tasks: Sequence[Task], durations: Mapping[int, float]) -> list[int]:
    """The ids on one longest dependency chain, first to last (ties: smallest id)."""
    if not tasks:
        return []
    succ = successors(tasks)
    tl = tails(tasks, durations, succ)
    by_id = {t.id: t for t in tasks}
    starts = [t.id for t in tasks if not any(d in by_id for d in t.dependencies)]
    node = min(starts, key=lambda i: (-tl[i], i))
    path = [node]
    while succ[node]:
        node = min(succ[node], key=lambda i: (-tl[i], i))
        path.append(node)
    return path


def to_networkx(plan: Plan):
    """The plan as a `networkx.DiGraph`: nodes are task ids with the task as `task`."""
    import networkx as nx

    g = nx.DiGraph(name=plan.name)
    for t in plan.tasks:
        g.add_node(t.id, task=t)
    for t in plan.tasks:
        for d in t.dependencies:
            g.add_edge(d, t.id)
    return g


# -- pictures of the graph ------------------------------------------------------------

PALETTE = ("#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2",
           "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac")


def mermaid_text(s: str) -> str:
    r"""Text safe inside a mermaid `["..."]` label: quotes, brackets, markup, `#`, `;` and
    control characters become entity codes, so no id can end the label and start a node,
    an edge or a `click` line.

    >>> mermaid_text('a"] --> x\nclick x "javascript:alert(1)"')
    'a#34;#93; --#62; x#10;click x #34;javascript:alert(1)#34;'
    """
    return "".join(f"#{ord(c)};" if c in _MERMAID_SPECIAL or not c.isprintable() else c for c in s)


_MERMAID_SPECIAL = frozenset('"#;<>&`[]{}|\\')


def dot_text(s: str) -> str:
    r"""Text safe inside a DOT double-quoted string: backslashes and quotes escaped, line
    breaks and other control characters written out as text, so a label can never close
    its string and add attributes (a `URL="javascript:..."`).

    >>> print(dot_text('a", URL="javascript:x'))
    a\", URL=\"javascript:x
    """
    out = []
    for c in s:
        if c in '\\"':
            out.append("\\" + c)
        elif c == "\n":
            out.append("\\n")
        elif not c.isprintable():
            out.append(f"\\\\x{ord(c):02x}")
        else:
            out.append(c)
    return "".join(out)


def _robot_label(t: Task) -> str:
    return t.robot if isinstance(t.robot, str) else "|".join(t.robot)


def _lanes(plan: Plan) -> dict[str, str]:
    lanes: dict[str, str] = {}
    for t in sorted(plan.tasks, key=lambda t: t.id):
        lanes.setdefault(_robot_label(t), PALETTE[len(lanes) % len(PALETTE)])
    return lanes


def to_mermaid(plan: Plan, critical: Sequence[int] = ()) -> str:
    """A mermaid flowchart: one colour per robot, the critical path drawn thick.

    >>> from osdag.model import Task, Plan, Scene
    >>> p = Plan("p", Scene("s", (), (), {}), (Task(1, "a", "pick", "cube"),
    ...          Task(2, "a", "place", "cube", "bowl", (1,))))
    >>> print(to_mermaid(p, critical=[1, 2]))  # doctest: +NORMALIZE_WHITESPACE
    flowchart LR
      t1["1 · a: pick cube"]
      t2["2 · a: place cube → bowl"]
      t1 ==> t2
      classDef r0 fill:#4e79a7,color:#fff,stroke:#333
      class t1,t2 r0
      classDef critical stroke:#d62728,stroke-width:3px
      class t1,t2 critical
    """
    crit = list(critical)
    crit_edges = set(zip(crit, crit[1:]))
    lanes = _lanes(plan)
    lines = ["flowchart LR"]
    tasks = sorted(plan.tasks, key=lambda t: t.id)
    for t in tasks:
        lines.append(f'  t{t.id}["{t.id} · {mermaid_text(_robot_label(t))}: {mermaid_text(t.label())}"]')
    for t in tasks:
        for d in t.dependencies:
            arrow = "==>" if (d, t.id) in crit_edges else "-->"
            lines.append(f"  t{d} {arrow} t{t.id}")
    for i, (robot, colour) in enumerate(lanes.items()):
        members = ",".join(f"t{t.id}" for t in tasks if _robot_label(t) == robot)
        lines.append(f"  classDef r{i} fill:{colour},color:#fff,stroke:#333")
        lines.append(f"  class {members} r{i}")
    if crit:
        lines.append("  classDef critical stroke:#d62728,stroke-width:3px")
        lines.append("  class " + ",".join(f"t{i}" for i in crit) + " critical")
    return "\n".join(lines)


def to_dot(plan: Plan, critical: Sequence[int] = ()) -> str:
    """Graphviz DOT: one cluster (lane) and colour per robot, the critical path in red.

    Node ids are `t` and the task's integer id; every text from the plan is escaped
    (`dot_text`), as in `to_mermaid` (`mermaid_text`).
    """
    crit = list(critical)
    crit_edges = set(zip(crit, crit[1:]))
    lanes = _lanes(plan)
    tasks = sorted(plan.tasks, key=lambda t: t.id)
    out = [f'digraph "{dot_text(plan.name)}" {{', "  rankdir=LR;",
           '  node [shape=box, style="rounded,filled", fontcolor=white];']
    for i, (robot, colour) in enumerate(lanes.items()):
        out.append(f'  subgraph "cluster_{i}" {{ label="{dot_text(robot)}"; color="{colour}";')
        for t in tasks:
            if _robot_label(t) == robot:
                pen = ', penwidth=3, color="#d62728"' if t.id in crit else ""
                out.append(f'    t{t.id} [label="{t.id}: {dot_text(t.label())}", fillcolor="{colour}"{pen}];')
        out.append("  }")
    for t in tasks:
        for d in t.dependencies:
            style = ' [color="#d62728", penwidth=3]' if (d, t.id) in crit_edges else ""
            out.append(f"  t{d} -> t{t.id}{style};")
    out.append("}")
    return "\n".join(out)


def bad_edges(tasks: Sequence[Task]) -> set[tuple[int, int]]:
    """Dependency edges (dependency, task) that make a plan invalid: a task depending on
    itself, on a task the plan does not have, or an edge of a dependency cycle."""
    tasks = list(tasks)
    ids = {t.id for t in tasks}
    out = {(d, t.id) for t in tasks for d in t.dependencies if d == t.id or d not in ids}
    real = {(d, t.id) for t in tasks for d in t.dependencies}
    cyc = find_cycle(tasks) or []
    for a, b in zip(cyc, cyc[1:]):
        out |= {(a, b), (b, a)} & real
    return out


def mark_invalid(text: str, fmt: str, bad_tasks: Iterable[int], edges: Iterable[tuple[int, int]],
                 missing: Iterable[int] = ()) -> str:
    """Mark, in a drawing from `to_mermaid` or `to_dot`, the tasks that have problems
    (red, dashed), the dependency edges that are wrong (red, dashed) and the tasks
    depended on but missing from the plan (an empty red node)."""
    bad, edges, missing = sorted(set(bad_tasks)), set(edges), sorted(set(missing))
    lines = text.split("\n")
    if fmt == "mermaid":
        arrows = [ln.strip() for ln in lines if " --> " in ln or " ==> " in ln]
        idx = [i for i, ln in enumerate(arrows)
               if tuple(int(x.strip()[1:]) for x in ln.replace("==>", "-->").split(" --> ")) in edges]
        for m in missing:
            lines.append(f'  t{m}["{m} · not in the plan"]')
        if bad or missing:
            lines.append("  classDef bad fill:#fff0f0,color:#d62728,stroke:#d62728,"
                         "stroke-width:3px,stroke-dasharray:5 5")
            lines.append("  class " + ",".join(f"t{i}" for i in bad + missing) + " bad")
        if idx:
            lines.append("  linkStyle " + ",".join(map(str, idx))
                         + " stroke:#d62728,stroke-width:3px,stroke-dasharray:5 5")
        return "\n".join(lines)
    if fmt != "dot":
        raise ValueError(f"unknown graph format {fmt!r}")
    out = []
    for ln in lines[:-1]:  # the last line closes the graph
        s = ln.strip()
        if " -> " in s and s.startswith("t"):
            d, t = (int(x) for x in s.split(" [")[0].rstrip(";").replace("t", "").split(" -> "))
            if (d, t) in edges:
                ln = f'  t{d} -> t{t} [color="#d62728", penwidth=3, style=dashed];'
        out.append(ln)
    for m in missing:
        out.append(f'  t{m} [label="{m}: not in the plan", style=dashed, color="#d62728", fontcolor="#d62728"];')
    for b in bad:
        out.append(f'  t{b} [color="#d62728", penwidth=3, style="rounded,filled,dashed", fillcolor="#fff0f0", '
                   'fontcolor="#d62728"];')
    out.append(lines[-1])
    return "\n".join(out)
