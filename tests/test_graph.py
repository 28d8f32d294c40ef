"""Graph algorithms against networkx (a second method) on random DAGs."""

from __future__ import annotations

import random

import networkx as nx
import pytest

from osdag.core.graph import critical_path, find_cycle, tails, to_networkx, topological_order
from osdag.model import Plan, Scene, Task


def random_plan(rng: random.Random, n: int) -> tuple[Plan, dict[int, float]]:
    ids = rng.sample(range(1, 4 * n), n)
    tasks = []
    for k, i in enumerate(ids):
        deps = tuple(d for d in ids[:k] if rng.random() < 0.3)
        tasks.append(Task(i, "r", "work", f"o{i}", dependencies=deps))
    durs = {t.id: float(rng.randint(1, 9)) for t in tasks}
    return Plan("p", Scene("s", (), (), {}), tuple(tasks)), durs


@pytest.mark.parametrize("seed", range(20))
def test_critical_path_length_equals_networkx_longest_path(seed):
    rng = random.Random(seed)
    plan, durs = random_plan(rng, rng.randint(1, 25))
    g = to_networkx(plan)
    # a node-weighted longest path as an edge-weighted one: each edge weighs its head's
    # duration, and a source node points at every task
    for u, v in g.edges:
        g.edges[u, v]["w"] = durs[v]
    for n in list(g.nodes):
        g.add_edge("source", n, w=durs[n])
    longest = nx.dag_longest_path_length(g, weight="w")
    path = critical_path(plan.tasks, durs)
    assert all(b in g.successors(a) for a, b in zip(path, path[1:]))
    assert sum(durs[i] for i in path) == pytest.approx(max(tails(plan.tasks, durs).values()))
    assert sum(durs[i] for i in path) == pytest.approx(longest)


@pytest.mark.parametrize("seed", range(20))
def test_topological_order_is_the_smallest_id_first_order(seed):
    rng = random.Random(seed)
    plan, _ = random_plan(rng, rng.randint(1, 25))
    g = to_networkx(plan)
    assert topological_order(plan.tasks) == list(nx.lexicographical_topological_sort(g))
    assert find_cycle(plan.tasks) is None


def test_find_cycle_names_a_real_cycle():
    tasks = [Task(1, "r", "w", "x", dependencies=(3,)), Task(2, "r", "w", "x", dependencies=(1,)),
             Task(3, "r", "w", "x", dependencies=(2,)), Task(4, "r", "w", "x", dependencies=(1,))]
    cyc = find_cycle(tasks)
    assert cyc[0] == cyc[-1] and sorted(cyc[:-1]) == [1, 2, 3]
    g = to_networkx(Plan("p", Scene("s", (), (), {}), tuple(tasks)))
    assert all(g.has_edge(a, b) or g.has_edge(b, a) for a, b in zip(cyc, cyc[1:]))
