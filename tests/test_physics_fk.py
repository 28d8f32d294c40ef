"""The batched collision checks of the motion layer give the answers of the one-at-a-time
ones they replace (issue 27, round 3: speed without changing a run)."""

from __future__ import annotations

import math

import pytest

sapien = pytest.importorskip("sapien")
pytest.importorskip("pybullet_data")
import numpy as np  # noqa: E402

from osdag.model import Robot, Scene, SceneObject  # noqa: E402
from osdag.physics import motion, rrt, sweeps  # noqa: E402
from osdag.physics.build import build  # noqa: E402
from osdag.physics.fk import ChainFK  # noqa: E402

pytestmark = pytest.mark.physics
ARM = Robot("arm_a", "manipulator", (0.0, -0.5, 0.0), 0.85, ("pick", "place"))


@pytest.fixture(scope="module")
def world():
    return build(Scene("s", (ARM,), (SceneObject("box", "box", (0.45, -0.5, 0.05)),), {}))


def _postures(arm, n, seed):
    lims = np.array(arm.limits(), dtype=float)
    return np.random.default_rng(seed).uniform(lims[:, 0], lims[:, 1], (n, len(lims)))


def test_the_chain_gives_pinocchios_link_poses(world):
    """Every link's pose at 20 random postures, as SAPIEN's pinocchio model gives it
    (its poses are float32: within 1e-5)."""
    arm = world.arms["arm_a"]
    fk = ChainFK.for_arm(arm)
    assert fk is not None
    full = np.array([arm.seeded(q) for q in _postures(arm, 20, 1)])
    T = fk.poses(full, range(fk.n_links))
    for k, q in enumerate(full):
        arm.pin.compute_forward_kinematics(q)
        for i in range(fk.n_links):
            m = np.asarray(arm.pin.get_link_pose(i).to_transformation_matrix())
            assert np.abs(m - T[k, i]).max() < 1e-5


@pytest.mark.parametrize("kw", [{}, {"base_column": True}, {"fingers": False},
                                {"held": ((0.01, -0.02, -0.04), 0.035)}])
def test_spheres_along_a_path_are_the_spheres_of_each_posture(world, kw):
    arm = world.arms["arm_a"]
    body = motion.body_of(arm)
    qs = _postures(arm, 12, 2)
    C, R = body.spheres_many(qs, **kw)
    for k, q in enumerate(qs):
        c, r = body.spheres(q, **kw)
        assert np.array_equal(r, R) and c.shape == C[k].shape
        assert np.abs(c - C[k]).max() < 1e-6


def test_meets_is_the_brute_force_answer():
    """`sweeps._meets` (sorted blocks) against every pair's distance, on random sets
    some of which just touch and some just miss (a pair 1 mm inside or outside)."""
    rng = np.random.default_rng(3)
    answers = []
    for case in range(300):
        c = rng.uniform(-0.5, 0.5, (rng.integers(1, 400), 3))
        r = rng.uniform(0.01, 0.06, len(c))
        sc = rng.uniform(-0.5, 0.5, (rng.integers(1, 300), 3)) + rng.uniform(0.3, 1.5)
        sr = rng.uniform(0.01, 0.05, len(sc))
        if case % 3 == 0:  # one pair set exactly ± 1 mm off touching
            i, j = rng.integers(len(c)), rng.integers(len(sc))
            u = rng.normal(size=3)
            sc[j] = c[i] + u / np.linalg.norm(u) * (r[i] + sr[j] + (0.001 if case % 2 else -0.001))
        d = np.linalg.norm(c[:, None, :] - sc[None, :, :], axis=2)
        truth = bool((d < r[:, None] + sr[None, :]).any())
        assert sweeps._meets(c, r, sc, sr) == truth
        answers.append(truth)
    assert 30 < sum(answers) < 270  # both answers were asked


def test_collides_each_answers_as_collides_up_to_the_first_hit(world):
    arm = world.arms["arm_a"]
    body = motion.body_of(arm)
    scene = motion.move_scene(world, arm)
    qs = _postures(arm, 60, 4)
    C, r = body.spheres_many(qs)
    one = [scene.collides(*body.spheres(q)) for q in qs]
    each = scene.collides_each(C, r)
    first = one.index(True) if True in one else len(one)
    assert 0 < first < len(one) - 1  # some clear, then one that meets the box or the table
    assert list(each[:first + 1]) == one[:first + 1]


def test_an_edge_spends_one_check_a_posture_up_to_the_first_that_meets(world):
    """`rrt.edge_free` with a budget: the posture checks spent are those up to and
    including the first posture that meets something, as when checked one by one; a
    budget too small runs out (`OutOfChecks`) with none left."""
    arm = world.arms["arm_a"]
    body = motion.body_of(arm)
    scene = motion.move_scene(world, arm)
    a = np.asarray(arm.ik([0.45, -0.22, 0.07], 0.0)[arm.arm_idx], dtype=float)  # beside the box
    b = np.asarray(arm.ik([0.45, -0.5, 0.07], 0.0)[arm.arm_idx], dtype=float)  # inside it
    n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / rrt.CHECK_STEP)))
    hits = [scene.collides(*body.spheres(a + (b - a) * k / n)) for k in range(1, n + 1)]
    assert True in hits
    need = hits.index(True) + 1
    assert need > 2  # the first postures of the line are clear
    budget = [need + 5]
    assert not rrt.edge_free(body, scene, a, b, None, budget)
    assert budget == [5]
    budget = [need - 1]
    with pytest.raises(rrt.OutOfChecks):
        rrt.edge_free(body, scene, a, b, None, budget)
    assert budget == [0]
