"""Work zones in the dry run (a skill model's `zone`), the heading and fold terms, and
what calibration takes from physics for them; expected times worked out by hand."""

from __future__ import annotations

import dataclasses
import math

import pytest

from osdag.core.world import World, motion_of
from osdag.core.zones import stand_groups, zone_of
from osdag.model import DurationModel, Handoff, Plan, Robot, Scene, SceneObject, Skill, Task
from osdag.run.sim import simulate

SKILLS = ("pick", "place", "handoff")


def scene(place_zone=None, handoffs=(), pick=DurationModel(2.0), b_base=(0.0, 0.4, 0.0)):
    a = Robot("a", "manipulator", (0.0, -0.4, 0.0), 1.0, SKILLS)
    b = Robot("b", "manipulator", b_base, 1.0, SKILLS)
    objs = (SceneObject("bowl", "bowl", (0.0, 0.0, 0.03)),
            SceneObject("ca", "cube", (0.3, -0.3, 0.02)), SceneObject("cb", "cube", (0.3, 0.3, 0.02)))
    skills = {
        "pick": Skill("pick", False, pick, ("hand_empty", "object_reachable"), ("grasp",)),
        "place": Skill("place", True, DurationModel(3.0, zone=place_zone),
                       ("holding_object", "destination_reachable"), ("release",)),
        "handoff": Skill("handoff", True, DurationModel(3.0, zone=place_zone),
                         ("holding_object", "destination_reachable"), ("release",)),
    }
    return Scene("s", (a, b), objs, skills, tuple(handoffs))


def both_into_the_bowl(sc) -> Plan:
    return Plan("p", sc, (Task(1, "a", "pick", "ca"), Task(2, "a", "place", "ca", "bowl", (1,)),
                          Task(3, "b", "pick", "cb"), Task(4, "b", "place", "cb", "bowl", (3,))))


def ends(s):
    return {t.id: (t.start, t.end) for t in s.tasks}


def test_without_zones_both_places_overlap():
    s = simulate(both_into_the_bowl(scene()))
    assert ends(s)[2] == (2.0, 5.0) and ends(s)[4] == (2.0, 5.0) and s.makespan == 5.0


def test_a_zone_for_the_whole_task_makes_the_second_robot_wait_inside_its_task():
    # both places start at 2 (after 2 s picks); a's holds the bowl 2..5; b's starts at 2,
    # waits 3 s and works 5..8
    s = simulate(both_into_the_bowl(scene(place_zone=(0.0, 1.0))))
    assert ends(s) == {1: (0.0, 2.0), 2: (2.0, 5.0), 3: (0.0, 2.0), 4: (2.0, 8.0)}
    assert s.makespan == 8.0


def test_a_zone_window_waits_only_for_the_shared_part():
    # zone from 50 % to 90 % of a 3 s place: a asks at 3.5 and frees it at 4.7; b asks at
    # 3.5 too, waits 1.2 s, and ends at 2 + 1.2 + 3 = 6.2
    s = simulate(both_into_the_bowl(scene(place_zone=(0.5, 0.9))))
    assert ends(s)[2] == (2.0, 5.0)
    assert ends(s)[4] == (2.0, pytest.approx(6.2))


def test_a_zone_already_free_when_asked_costs_nothing():
    # b's pick takes 4 s: its place asks at 4 + 1.5 = 5.5, after a's freed the bowl at 4.7
    p = both_into_the_bowl(scene(place_zone=(0.5, 0.9)))
    tasks = tuple(t if t.id != 3 else Task(3, "b", "pick", "cb", duration=4.0) for t in p.tasks)
    s = simulate(Plan("p", p.scene, tasks))
    assert ends(s)[4] == (4.0, 7.0)


def test_a_robot_never_waits_for_itself():
    sc = scene(place_zone=(0.0, 1.0))
    p = Plan("p", sc, (Task(1, "a", "pick", "ca"), Task(2, "a", "place", "ca", "bowl", (1,)),
                       Task(3, "a", "pick", "cb"), Task(4, "a", "place", "cb", "bowl", (3,))))
    # a reaches cb? 0.3, 0.3 from (0, -0.4): 0.76 m, within 1 m
    assert simulate(p).makespan == 10.0  # 2 + 3 + 2 + 3, no wait


def test_handoff_points_closer_than_half_a_metre_share_one_zone():
    near = scene(handoffs=(Handoff("a", "b", (0.2, 0.0, 0.25)), Handoff("b", "a", (-0.2, 0.0, 0.25))))
    far = scene(handoffs=(Handoff("a", "b", (0.3, 0.0, 0.25)), Handoff("b", "a", (-0.3, 0.0, 0.25))))
    g = stand_groups(near)
    assert g[(0.2, 0.0)] == g[(-0.2, 0.0)] == "stand@-0.200,0.000"
    g = stand_groups(far)
    assert g[(0.3, 0.0)] != g[(-0.3, 0.0)]
    w = World.initial(near)
    assert zone_of(Task(1, "a", "handoff", "ca", "b"), "a", w) == zone_of(Task(2, "b", "handoff", "cb", "a"), "b", w)
    assert zone_of(Task(3, "a", "place", "ca", "bowl"), "a", w) == "bowl"
    assert zone_of(Task(4, "a", "pick", "ca"), "a", w) is None  # on the table, not a stand


def test_two_handoffs_over_one_stand_wait_for_each_other():
    # a hands ca to b while b hands cb to a, over stands 40 cm apart: one zone, so the
    # second handoff (b's, asked at 2 like a's) waits until 5 and ends at 8
    sc = scene(place_zone=(0.0, 1.0),
               handoffs=(Handoff("a", "b", (0.2, 0.0, 0.25)), Handoff("b", "a", (-0.2, 0.0, 0.25))))
    p = Plan("p", sc, (Task(1, "a", "pick", "ca"), Task(2, "a", "handoff", "ca", "b", (1,)),
                       Task(3, "b", "pick", "cb"), Task(4, "b", "handoff", "cb", "a", (3,))))
    s = simulate(p)
    assert ends(s)[2] == (2.0, 5.0) and ends(s)[4] == (2.0, 8.0)


def test_a_pick_from_a_stand_takes_its_zone():
    sc = scene(handoffs=(Handoff("a", "b", (0.2, 0.0, 0.25)),))
    w = World.initial(sc)
    w.apply(("grasp",), "a", Task(1, "a", "pick", "ca"))
    w.apply(("release",), "a", Task(2, "a", "handoff", "ca", "b"))
    # the stand a handed it over on (with b's default midpoint stand, 20 cm away: one zone)
    z = zone_of(Task(3, "b", "pick", "ca"), "b", w)
    assert z is not None and z == zone_of(Task(2, "a", "handoff", "ca", "b"), "a", w)


def test_heading_is_the_turn_from_the_rest_heading_and_fold_counts_close_in():
    # robot a at (0, -0.4) reaches everything in `scene`; seen from its base the bowl is
    # at 90°, ca at atan(0.1/0.3) = 18.435° and cb at atan(0.7/0.3) = 66.801°. The widest
    # empty angle runs from 90° round to 378.435°; its middle, 234.218°, is the arm's
    # back, so it rests facing 54.218°, and ca is 35.782° = 0.62451 rad from there
    sc = scene()
    m = motion_of(Task(1, "a", "pick", "ca"), sc.robot("a"), World.initial(sc), False)
    assert m.heading == pytest.approx(math.radians(35.782), abs=1e-4)
    model = DurationModel(1.0, per_heading_radian=2.0, per_fold_metre=5.0, fold_within=0.4)
    d = math.dist((0.0, -0.4, 0.0), (0.3, -0.3, 0.02))  # 0.31686 m
    assert m.metres == pytest.approx(d)
    assert model.seconds(m.metres, heading=m.heading) == pytest.approx(1 + 2 * m.heading + 5 * (0.4 - d))
    assert model.seconds(0.5) == 1.0  # beyond the fold radius: no fold term


def test_a_place_into_a_box_counts_its_depth_a_handoff_none():
    # a box's floor lies 2·0.05 − 0.01 = 0.09 m below its rim, a bowl's 2·0.03 − 0.01 =
    # 0.05 m (osdag.shapes): with 10 s per metre of depth a place into the box takes
    # 0.4 s longer than the same place into a bowl at the same spot
    sc = scene()
    box = SceneObject("box", "box", (0.0, 0.0, 0.05))
    sc = Scene("s", sc.robots, sc.objects + (box,), sc.skills)
    w = World.initial(sc)
    w.apply(("grasp",), "a", Task(1, "a", "pick", "ca"))
    into = {d: motion_of(Task(2, "a", "place", "ca", d), sc.robot("a"), w, True) for d in ("bowl", "box")}
    assert into["bowl"].depth == pytest.approx(0.05) and into["box"].depth == pytest.approx(0.09)
    assert motion_of(Task(2, "a", "handoff", "ca", "b"), sc.robot("a"), w, True).depth == 0.0
    assert motion_of(Task(1, "a", "pick", "ca"), sc.robot("a"), World.initial(sc), False).depth == 0.0
    from osdag.core.world import duration_of

    place = dataclasses.replace(sc.skills["place"], duration=DurationModel(3.0, per_depth_metre=10.0))
    sc2 = dataclasses.replace(sc, skills={**sc.skills, "place": place})
    w2 = World.initial(sc2)
    w2.apply(("grasp",), "a", Task(1, "a", "pick", "ca"))
    secs = {d: duration_of(Task(2, "a", "place", "ca", d), sc2.robot("a"), w2, sc2) for d in ("bowl", "box")}
    assert secs == pytest.approx({"bowl": 3.5, "box": 3.9})
    # the lower bounds' relaxation keeps the depth: the scene fixes it
    from osdag.core.world import least_duration

    assert least_duration(Task(2, "a", "place", "ca", "box"), sc2.robot("a"), sc2) == pytest.approx(3.9)
    assert least_duration(Task(2, "a", "handoff", "ca", "b"), sc2.robot("a"), sc2) == pytest.approx(3.0)


def drawer_scene() -> Scene:
    """`scene` with a drawer at (-0.3, -0.3) that robot a opens (1 s), and a pick of
    1 s + 2 s per radian of heading."""
    sc = scene(pick=DurationModel(1.0, per_heading_radian=2.0))
    a = Robot("a", "manipulator", (0.0, -0.4, 0.0), 1.0, SKILLS + ("open",))
    return Scene("s", (a,) + sc.robots[1:], sc.objects + (SceneObject("drawer", "drawer", (-0.3, -0.3, 0.2)),),
                 {**sc.skills, "open": Skill("open", False, DurationModel(1.0), (), ("open",))})


def test_after_an_open_the_pick_turns_from_the_handle_not_from_rest():
    # physics ends an open/close with the hand at the handle, not back at rest, so the
    # next task's heading is the turn from there. Seen from a's base (0, -0.4) the drawer
    # at (-0.3, -0.3) is at atan2(0.1, -0.3) = 161.565°, ca at 18.435°: 143.130° apart
    sc = drawer_scene()
    turn = math.radians(143.130)
    after_open = simulate(Plan("p", sc, (Task(1, "a", "open", "drawer"), Task(2, "a", "pick", "ca", None, (1,)))))
    assert ends(after_open)[2] == pytest.approx((1.0, 2.0 + 2 * turn), abs=1e-4)
    # a place ends back at rest: a pick after it turns from the rest heading again
    w = World.initial(sc)
    w.apply(("open",), "a", Task(1, "a", "open", "drawer"))
    assert w.copy().hand_at == {"a": (-0.3, -0.3, 0.2)}  # a roll-forward's copy keeps it
    w.apply(("grasp",), "a", Task(2, "a", "pick", "ca"))
    w.apply(("release",), "a", Task(3, "a", "place", "ca", "bowl"))
    from_rest = motion_of(Task(4, "a", "pick", "cb"), sc.robot("a"), w, False).heading
    assert from_rest == pytest.approx(motion_of(Task(4, "a", "pick", "cb"), sc.robot("a"), World.initial(sc), False).heading)


def test_a_bound_takes_the_pick_at_its_quickest_start_whatever_order_rolled_forward():
    # the same open and pick, now independent: the roll-forward opens first (the pick
    # then turns 143.130° from the handle), but picking first turns only from rest, a
    # smaller turn, so the bound (robot a's load: the open's 1 s and the pick's least)
    # must count that one
    from osdag.policies.bounds import lower_bounds

    sc = drawer_scene()
    plan = Plan("p", sc, (Task(1, "a", "open", "drawer"), Task(2, "a", "pick", "ca")))
    from_rest = motion_of(Task(2, "a", "pick", "ca"), sc.robot("a"), World.initial(sc), False).heading
    assert from_rest < math.radians(143.130)
    assert lower_bounds(plan)["robot_load"] == pytest.approx(1.0 + 1.0 + 2 * from_rest)


def test_zone_windows_and_waits_taken_from_physics_outcomes():
    from osdag.physics.calibrate import Sample, zone_window

    got = [Sample("place", "p", i, (0.4, 0.3, 1.0, 0.03, 0.5), 4.0, (0.1 * i, 0.9)) for i in range(1, 4)]
    assert zone_window("place", got) == (0.2, 0.9)  # the medians
    assert zone_window("place", got[:2]) is None  # too few samples with a zone
    assert zone_window("open", got) is None  # open takes no zone in physics


def test_samples_leave_out_the_zone_wait():
    from osdag.core.schedule import Schedule, ScheduledTask
    from osdag.physics.calibrate import samples_of

    p = both_into_the_bowl(scene())
    sched = Schedule("p", "online", [ScheduledTask(4, "b", 2.0, 8.0)])
    sched.extra = {"outcomes": [{"id": 4, "robot": "b", "status": "done", "attempts": 1, "seconds": 6.0,
                                 "waited": 3.0, "zone": [0.5, 5.5], "metres": 0.4, "carry": 0.3,
                                 "turn": 1.0, "lift": 0.03, "heading": 0.2}]}
    (s,) = samples_of(p, sched)
    # 6 s less the 3 s wait; asked 0.5 s in (of 3 s working), let go 5.5 − 3 = 2.5 s in
    assert s.seconds == 3.0 and s.zone == pytest.approx((0.5 / 3, 2.5 / 3))


def test_a_later_task_done_before_a_booked_window_begins_does_not_wait():
    # a's place takes 10 s from 2: over the bowl from 7 to 10 (zone 50 %..80 %); b's 3 s
    # place starts at 2.5 and is over the bowl from 4.0 to 4.9: no overlap, no wait
    p = both_into_the_bowl(scene(place_zone=(0.5, 0.8)))
    tasks = {t.id: t for t in p.tasks}
    tasks[2] = Task(2, "a", "place", "ca", "bowl", (1,), 10.0)
    tasks[3] = Task(3, "b", "pick", "cb", duration=2.5)
    s = simulate(Plan("p", p.scene, tuple(tasks.values())))
    assert ends(s)[2] == (2.0, 12.0) and ends(s)[4] == (2.5, 5.5)


def test_a_retried_task_books_its_zone_again():
    # a's first place (2..5) fails; b's place waited for it (2..8); a's retry starts at 5,
    # comes to the bowl at once, waits for b until 8 and ends at 11
    p = both_into_the_bowl(scene(place_zone=(0.0, 1.0)))
    failed = []

    def outcome(start, now):
        if start.task.id == 2 and not failed:
            failed.append(now)
            return "dropped"
        return None
    s = simulate(p, outcome=outcome, max_retries=1)
    assert failed == [5.0]
    assert ends(s)[4] == (2.0, 8.0) and ends(s)[2] == (5.0, 11.0) and s.makespan == 11.0


def test_noisy_durations_scale_the_zone_windows():
    # every duration doubled: picks 4 s, places 6 s; b's place waits the 6 s a's takes
    s = simulate(both_into_the_bowl(scene(place_zone=(0.0, 1.0))), perturb=lambda st: 2 * st.duration)
    assert ends(s)[2] == (4.0, 10.0) and ends(s)[4] == (4.0, 16.0)


@pytest.mark.parametrize("zone", [(0.0, 1.0), (0.5, 0.9), (0.2, 0.4)])
def test_the_timed_roll_forward_waits_as_the_dry_run_does(zone):
    from osdag.core.rollforward import roll_forward

    p = both_into_the_bowl(scene(place_zone=zone))
    assert roll_forward(p, timed=True).end == {t.id: t.end for t in simulate(p).tasks}


def test_least_duration_with_a_fold_is_a_lower_bound_everywhere():
    from osdag.core.world import least_duration

    # 1 s, plus 5 s per metre nearer than 2 m, on a robot that reaches 1 m: at 0 m 11 s,
    # at 1 m 6 s, at 2 m (out of reach, but a bound must hold there too) 1 s
    sk = Skill("work", False, DurationModel(1.0, per_fold_metre=5.0, fold_within=2.0))
    r = Robot("r", "manipulator", (0.0, 0.0, 0.0), 1.0, ("work",))
    sc = Scene("s", (r,), (SceneObject("o", "station", (1.5, 0.0, 0.0)),), {"work": sk})
    least = least_duration(Task(1, "r", "work", "o"), r, sc)
    assert least == 1.0
    assert sk.duration.seconds(1.5) == 3.5 >= least


@pytest.mark.parametrize("field, says", [
    ("zone: 3", "'duration.zone' must be true, false, or {from: SHARE, to: SHARE} with shares from 0 to 1, not 3"),
    ("zone: {from: 0.1, to: 1.5}", "'duration.zone' must be true, false, or {from: SHARE, to: SHARE}"),
    ("zone: {from: 0.9, to: 0.2}", "duration.zone: 'from' (0.9) must not be after 'to' (0.2)"),
    ("per_fold_metre: 2", "duration.per_fold_metre needs duration.fold_within"),
    ("per_heading_radian: -1", "must be ≥ 0"),
    ("per_depth_metre: -0.5", "'per_depth_metre' must be ≥ 0, not -0.5"),
])
def test_bad_zone_and_term_fields_are_refused_with_the_file_named(tmp_path, field, says):
    from osdag.errors import OsdagError
    from osdag.files.load import load_skill

    f = tmp_path / "place.yaml"
    f.write_text(f"osdag: 1\nname: place\nneeds_destination: true\nduration: {{base: 1, {field}}}\n"
                 "preconditions: []\neffects: []\n")
    with pytest.raises(OsdagError) as e:
        load_skill(f)
    assert says in str(e.value) and str(f) in str(e.value)


def test_a_manifest_with_zone_true_works_over_the_whole_task(tmp_path):
    from osdag.files.load import load_skill

    f = tmp_path / "place.yaml"
    f.write_text("osdag: 1\nname: place\nneeds_destination: true\n"
                 "duration: {base: 3, zone: true, per_fold_metre: 1, fold_within: 0.3}\n"
                 "preconditions: []\neffects: []\n")
    d = load_skill(f).duration
    assert d.zone == (0.0, 1.0) and d.per_fold_metre == 1.0 and d.fold_within == 0.3
