"""The live view without a browser: the event feed, the web app's rules, the server.

The feed is checked against the dry run it follows (the same schedule as a run without
it); the app through Starlette's TestClient (no socket); the real server only on
127.0.0.1, stopped at the end of each test.
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time

import pytest

from osdag.files.load import load_plan
from osdag.run.events import Conflict, Feed, Stale
from osdag.run.human import FeedHumans
from osdag.run.sim import simulate

from conftest import ROOT

pytest.importorskip("starlette")
pytest.importorskip("httpx")
from starlette.testclient import TestClient  # noqa: E402

from osdag.live.server import create_app, is_loopback_host  # noqa: E402
from osdag.live.session import DEFAULT_ADDRESS, LiveServer, parse_address  # noqa: E402

HUMAN = ROOT / "plans" / "human-robot.yaml"
WORKER_TASKS = (3, 4, 7, 8)


@pytest.fixture(scope="module")
def plan():
    return load_plan(HUMAN)


def answering(feed: Feed, verdicts: dict[tuple[int, int], tuple[str, str | None]] | None = None,
              post=None):
    """A listener that answers each new prompt of `worker` (done unless `verdicts` says),
    through `post(robot, task, attempt, verdict, reason)` (default: the feed itself),
    from another thread, as a page would."""
    verdicts = verdicts or {}
    seen: set[tuple[int, int]] = set()
    post = post or feed.answer

    def on_change():
        p = feed.prompts.get("worker")
        if p is None or (p["task"], p["attempt"]) in seen:
            return
        key = (p["task"], p["attempt"])
        seen.add(key)
        v, why = verdicts.get(key, ("done", None))
        threading.Thread(target=post, args=("worker", *key, v, why)).start()

    feed.listen(on_change)
    return seen


def run_with_feed(plan, feed, **kw):
    people = FeedHumans(plan, feed)
    return simulate(plan, feed=feed, on_start=people.on_start, outcome=people.outcome, **kw)


# -- the feed follows the dry run ---------------------------------------------------------


def test_the_feed_shows_what_the_dry_run_did(plan):
    feed = Feed(plan, lower_bound=14.48)
    snaps: list[dict] = []
    feed.listen(lambda: snaps.append(feed.snapshot()))
    answering(feed)
    sched = run_with_feed(plan, feed)
    # answering "done" at once gives exactly the modelled run (the person takes the model's time)
    assert sched.to_json() == simulate(plan).to_json()
    feed.finish(sched.to_json())
    s = feed.snapshot()
    assert s["status"] == "finished" and s["result"]["complete"] is True
    assert {t["id"]: t["state"] for t in s["tasks"]} == {i: "done" for i in range(1, 9)}
    assert s["blocked"] == []
    bars = {b["id"]: b for b in s["bars"]}
    assert len(s["bars"]) == 8
    for t in sched.tasks:  # one bar per task, at the schedule's times, on its robot's lane
        assert (bars[t.id]["robot"], bars[t.id]["start"], bars[t.id]["end"], bars[t.id]["status"]) == \
            (t.robot, t.start, t.end, "done")
    assert s["makespan_so_far"] == pytest.approx(14.481485, abs=1e-6)
    assert [a["task"] for a in s["answers"]] == list(WORKER_TASKS)
    # at t = 0: arm_a runs 1 and the worker 3; 5 and 7 are ready but their robots are busy;
    # 2, 4, 6, 8 wait on their picks
    first = next(x for x in snaps if x["bars"] and len(x["bars"]) == 2 and x["blocked"])
    st = {t["id"]: t["state"] for t in first["tasks"]}
    assert st == {1: "running", 2: "waiting", 3: "running", 4: "waiting",
                  5: "ready", 6: "waiting", 7: "ready", 8: "waiting"}
    assert {b["id"]: b["reason"] for b in first["blocked"]} == {
        2: "waits on task 1", 4: "waits on task 3", 5: "arm_a is busy with task 1",
        6: "waits on task 5", 7: "worker is busy with task 3", 8: "waits on task 7"}
    versions = [x["version"] for x in snaps]
    assert versions == sorted(versions) and len(set(versions)) == len(versions)


def test_a_failed_answer_is_retried_with_the_persons_reason(plan):
    feed = Feed(plan)
    answering(feed, {(3, 1): ("failed", "the cube slipped")})
    sched = run_with_feed(plan, feed, max_retries=1)
    assert sched.complete
    assert [(r.id, r.note) for r in sched.retried] == [(3, "worker reported the task failed: the cube slipped")]
    s = feed.snapshot()
    three = [b for b in s["bars"] if b["id"] == 3]
    assert [(b["attempt"], b["status"]) for b in three] == [(1, "retried"), (2, "done")]
    assert three[1]["start"] == three[0]["end"]  # tried again at once: the worker is free
    assert [(a["task"], a["attempt"], a["verdict"]) for a in s["answers"]] == [
        (3, 1, "failed"), (3, 2, "done"), (4, 1, "done"), (7, 1, "done"), (8, 1, "done")]


def test_a_task_failed_for_good_cancels_what_depends_on_it(plan):
    feed = Feed(plan)
    answering(feed, {(7, 1): ("failed", "dropped it")})
    sched = run_with_feed(plan, feed, max_retries=0)
    assert not sched.complete
    st = {t["id"]: t["state"] for t in feed.snapshot()["tasks"]}
    assert st[7] == "failed" and st[8] == "cancelled"
    assert {b["id"]: b["reason"] for b in feed.snapshot()["blocked"]} == {8: "depends on failed task 7"}


def test_answers_count_once_per_task_and_attempt(plan):
    from osdag.core.dispatch import Start

    feed = Feed(plan)  # the feed alone: a prompt, as the executor would put it

    t3 = plan.by_id[3]
    start = Start(t3, "worker", 0.0, 3.65)
    assert feed.ask(start) == 1
    with pytest.raises(Stale):  # not the current task
        feed.answer("worker", 4, 1, "done")
    with pytest.raises(Stale):  # not the current attempt
        feed.answer("worker", 3, 2, "done")
    with pytest.raises(ValueError, match="needs a reason"):
        feed.answer("worker", 3, 1, "failed", "  ")
    with pytest.raises(ValueError, match="verdict"):
        feed.answer("worker", 3, 1, "maybe")
    assert feed.answer("worker", 3, 1, "done")[0] is True
    assert feed.answer("worker", 3, 1, "done")[0] is False  # the second click: nothing new
    with pytest.raises(Conflict):
        feed.answer("worker", 3, 1, "failed", "changed my mind")
    assert feed.await_answer(start, 3.65) is None  # done
    assert "worker" not in feed.prompts
    assert feed.answer("worker", 3, 1, "done")[0] is False  # a stale page: still nothing new
    assert len(feed.answers) == 1


# -- the web app ---------------------------------------------------------------------------


def client(feed, token=None, host="127.0.0.1:8765"):
    return TestClient(create_app(feed, token=token), base_url=f"http://{host}")


def test_loopback_only_answers_loopback_hosts(plan):
    feed = Feed(plan)
    for host in ("127.0.0.1:8765", "localhost:8765", "[::1]:8765"):
        assert client(feed, host=host).get("/api/state").status_code == 200
    r = client(feed, host="attacker.example:8765").get("/api/state")  # DNS rebinding
    assert r.status_code == 403 and "loopback" in r.text
    assert is_loopback_host("127.0.0.1") and is_loopback_host("::1") and is_loopback_host("localhost")
    assert not is_loopback_host("0.0.0.0") and not is_loopback_host("192.168.1.5")


def test_off_loopback_every_request_needs_the_token(plan):
    feed = Feed(plan)
    c = client(feed, token="s3cret-token", host="robots.lab:8765")
    for path in ("/", "/worker/worker", "/api/state", "/api/events", "/static/live.js", "/api/frame.png"):
        r = c.get(path)
        assert r.status_code == 401, path
        assert "token" in r.text
    assert c.get("/api/state?token=wrong").status_code == 401
    assert c.get("/api/state", headers={"authorization": "Bearer s3cret-token"}).status_code == 200
    assert c.get("/api/state", headers={"x-osdag-token": "s3cret-token"}).status_code == 200
    assert c.get("/api/state?token=s3cret-token").status_code == 200
    # a page opened with ?token=: a cookie, and the token leaves the address
    r = c.get("/worker/worker?token=s3cret-token", headers={"accept": "text/html"}, follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/worker/worker"
    cookie = r.headers["set-cookie"]
    assert "HttpOnly" in cookie and "SameSite=strict" in cookie.replace("Strict", "strict")
    r = c.get("/worker/worker")  # the client kept the cookie
    assert r.status_code == 200 and "Done" in r.text
    # the token in the query string is not enough for a POST
    c2 = client(feed, token="s3cret-token", host="robots.lab:8765")
    r = c2.post("/api/answer?token=s3cret-token", json={"robot": "worker", "task": 3, "attempt": 1,
                                                         "verdict": "done"})
    assert r.status_code == 401


def test_no_get_changes_anything(plan):
    from osdag.core.dispatch import Start

    feed = Feed(plan)
    feed.ask(Start(plan.by_id[3], "worker", 0.0, 3.65))
    before = feed.snapshot()
    c = client(feed)
    q = "?robot=worker&task=3&attempt=1&verdict=done"
    for path in ("/", "/worker/worker", "/api/state", "/api/result.json", "/api/frame.png",
                 "/static/run.js", "/api/answer" + q, "/" + q, "/worker/worker" + q, "/api/state" + q):
        r = c.get(path)
        assert r.status_code in (200, 404, 405), (path, r.status_code)
    assert c.get("/api/answer" + q).status_code == 405
    assert feed.snapshot() == before and feed.answers == {}


def test_posts_must_be_same_origin_json(plan):
    from osdag.core.dispatch import Start

    feed = Feed(plan)
    feed.ask(Start(plan.by_id[3], "worker", 0.0, 3.65))
    c = client(feed)
    body = {"robot": "worker", "task": 3, "attempt": 1, "verdict": "done"}
    r = c.post("/api/answer", data={k: str(v) for k, v in body.items()})  # an HTML form post
    assert r.status_code == 403 and "application/json" in r.text
    r = c.post("/api/answer", json=body, headers={"origin": "http://evil.example"})
    assert r.status_code == 403 and "cross-origin" in r.text
    r = c.post("/api/answer", json=body, headers={"sec-fetch-site": "cross-site"})
    assert r.status_code == 403
    assert feed.answers == {}
    r = c.post("/api/answer", json=body, headers={"origin": "http://127.0.0.1:8765",
                                                 "sec-fetch-site": "same-origin"})
    assert r.status_code == 200 and r.json()["recorded"] is True


def test_double_done_and_stale_pages_complete_a_task_once(plan):
    """Every answer is posted twice through the app (a double click), plus stale posts."""
    feed = Feed(plan)
    c = client(feed)
    replies: list[tuple[int, int, int, bool | None]] = []

    lock = threading.Lock()

    def post(robot, task, attempt, verdict, reason):
        def send(t, a):
            r = c.post("/api/answer", json={"robot": robot, "task": t, "attempt": a,
                                            "verdict": verdict, "reason": reason})
            with lock:
                replies.append((task, t, a, r.status_code, r.json().get("recorded")))

        if task == 4:  # while task 4 is the worker's: a page still showing task 3, one ahead
            send(3, 1)
            send(8, 1)
        send(task, attempt)
        send(task, attempt)  # the double click

    answering(feed, post=post)
    sched = run_with_feed(plan, feed, max_retries=3)
    assert sched.to_json() == simulate(plan).to_json()
    assert all(t.attempts == 1 for t in sched.tasks) and sched.retried == []
    for _ in range(100):  # the last double click may still be on its way
        if len(replies) == 10:
            break
        time.sleep(0.05)
    assert sorted(replies) == sorted([
        (3, 3, 1, 200, True), (3, 3, 1, 200, False),
        (4, 3, 1, 200, False), (4, 8, 1, 409, None), (4, 4, 1, 200, True), (4, 4, 1, 200, False),
        (7, 7, 1, 200, True), (7, 7, 1, 200, False),
        (8, 8, 1, 200, True), (8, 8, 1, 200, False)])
    assert len(feed.answers) == 4


def test_bad_answers_are_clear(plan):
    from osdag.core.dispatch import Start

    feed = Feed(plan)
    feed.ask(Start(plan.by_id[3], "worker", 0.0, 3.65))
    c = client(feed)
    r = c.post("/api/answer", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 400 and "not JSON" in r.json()["error"]
    r = c.post("/api/answer", json={"robot": "worker", "task": 3})
    assert r.status_code == 400 and "needs robot, task, attempt and verdict" in r.json()["error"]
    r = c.post("/api/answer", json={"robot": "worker", "task": 3, "attempt": 1, "verdict": "failed"})
    assert r.status_code == 400 and "reason" in r.json()["error"]
    r = c.post("/api/answer", json={"robot": "worker", "task": 4, "attempt": 1, "verdict": "done"})
    assert r.status_code == 409 and "not worker's current task" in r.json()["error"]


def test_pages_and_files(plan):
    feed = Feed(plan)
    c = client(feed)
    r = c.get("/")
    assert r.status_code == 200 and "/static/run.js" in r.text
    assert "script-src 'self'" in r.headers["content-security-policy"]
    assert "http" not in r.text.replace("http-equiv", "")  # nothing from the network
    r = c.get("/worker/arm_a")
    assert r.status_code == 404 and "no person 'arm_a'" in r.text and "worker" in r.text
    assert c.get("/api/result.json").status_code == 404
    assert c.get("/api/frame.png").status_code == 404
    feed.finish({"plan": "x", "makespan": 1.0, "complete": True, "tasks": []})
    assert c.get("/api/result.json").json() == {"plan": "x", "makespan": 1.0, "complete": True, "tasks": []}
    feed.frame(b"\x89PNG fake")
    r = c.get("/api/frame.png")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png" and r.content == b"\x89PNG fake"
    for f in ("live.js", "run.js", "worker.js", "live.css"):
        text = c.get(f"/static/{f}").text
        assert "http://" not in text.replace("http://www.w3.org/2000/svg", "") and "https://" not in text


# -- the server, for real, on 127.0.0.1 -----------------------------------------------------


def test_the_event_stream_sends_each_new_state_and_the_server_stops(plan):
    import httpx

    feed = Feed(plan)
    server = LiveServer(feed, "127.0.0.1", 0).start()
    try:
        assert server.token is None and server.url == f"http://127.0.0.1:{server.port}/"
        with httpx.Client(timeout=10) as h:
            with h.stream("GET", server.url + "api/events") as r:
                assert r.headers["content-type"].startswith("text/event-stream")
                lines = r.iter_lines()

                def next_state():
                    for line in lines:
                        if line.startswith("data: "):
                            return json.loads(line[6:])

                first = next_state()
                assert first["version"] == feed.version and first["status"] == "starting"
                feed.tick(2.5, every=0.0)
                second = next_state()
                assert second["version"] > first["version"] and second["now"] == 2.5
        t0 = time.monotonic()
    finally:
        server.stop()
    assert time.monotonic() - t0 < 5
    with pytest.raises(httpx.HTTPError):
        httpx.get(server.url + "api/state", timeout=2)


def test_a_busy_port_is_a_clear_message():
    from osdag.errors import OsdagError

    feed = Feed(load_plan(HUMAN))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        port = s.getsockname()[1]
        with pytest.raises(OsdagError, match=f"cannot listen on 127.0.0.1:{port}: .*another port"):
            LiveServer(feed, "127.0.0.1", port)


def test_addresses():
    from osdag.cli.app import SERVE_DEFAULT

    assert SERVE_DEFAULT == DEFAULT_ADDRESS
    assert parse_address("") == ("127.0.0.1", 8765)
    assert parse_address(":0") == ("127.0.0.1", 0)
    assert parse_address("localhost") == ("localhost", 8765)
    assert parse_address("0.0.0.0:9000") == ("0.0.0.0", 9000)
    for bad in ("1.2.3.4:http", "::1", "[::1", "h:99999"):
        with pytest.raises(ValueError):
            parse_address(bad)


def test_the_core_and_the_dry_run_never_import_the_web_parts():
    code = ("import sys, osdag.cli.app, osdag.run.sim, osdag.run.events, osdag.run.human, "
            "osdag.core.dispatch; print([m for m in ('starlette', 'uvicorn', 'osdag.live', "
            "'osdag.live.server') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


# -- the command line ------------------------------------------------------------------------


def cli(*args, timeout=60):
    return subprocess.run([sys.executable, "-m", "osdag", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT, timeout=timeout, stdin=subprocess.DEVNULL)


def test_cli_refuses_what_does_not_fit():
    r = cli("simulate", HUMAN, "--speed", "3")
    assert r.returncode == 2 and "--speed paces a live run: use it with --serve" in r.stderr
    r = cli("simulate", HUMAN, "--serve", "127.0.0.1:http")
    assert r.returncode != 0 and "Traceback" not in r.stderr
    r = cli("simulate", HUMAN, "--serve", "127.0.0.1:99999")
    # a bad option value: a usage error, exit 2, as every other (review-newuser-31 D; it was 1)
    assert r.returncode == 2 and "'--serve': '127.0.0.1:99999': the port must be a number" in r.stderr
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        port = s.getsockname()[1]
        r = cli("simulate", HUMAN, "--serve", f"127.0.0.1:{port}")
    assert r.returncode == 1 and f"--serve: cannot listen on 127.0.0.1:{port}" in r.stderr
    assert "Traceback" not in r.stderr


def test_cli_serves_a_dry_run_until_interrupted():
    """No person in task1: the run goes by itself; the page stays up until SIGINT."""
    import signal

    import httpx

    p = subprocess.Popen([sys.executable, "-m", "osdag", "simulate", "plans/task1.yaml", "--serve",
                          "127.0.0.1:0", "--speed", "40", "--json"], cwd=ROOT, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    try:
        first = p.stderr.readline()
        assert first.startswith("live view: http://127.0.0.1:"), first
        url = first.split()[-1]
        line = p.stderr.readline()
        assert "the run is over; the live view stays at" in line, line
        res = httpx.get(url + "api/result.json", timeout=5).json()
    finally:
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=15)
    assert p.returncode == 0, err
    printed = json.loads(out)
    assert printed == res  # the page shows exactly what --json prints
    assert printed["makespan"] == pytest.approx(11.230219, abs=1e-6) and printed["complete"] is True


@pytest.mark.physics
def test_physics_publishes_to_the_same_feed_and_people_answer_through_the_app(plan):
    pytest.importorskip("sapien")
    pytest.importorskip("pybullet_data")
    from osdag.physics.execute import execute
    from osdag.physics.render import render_available

    feed = Feed(plan, mode="physics")
    c = client(feed)
    answering(feed, post=lambda robot, task, attempt, verdict, reason: c.post(
        "/api/answer", json={"robot": robot, "task": task, "attempt": attempt, "verdict": verdict}))
    people = FeedHumans(plan, feed)
    sched = execute(plan, humans=people, feed=feed).schedule
    assert sched.extra["success"] is True
    s = feed.snapshot()
    assert {t["id"]: t["state"] for t in s["tasks"]} == {i: "done" for i in range(1, 9)}
    rows = sched.by_id()
    for b in s["bars"]:  # the bars are physics' own times
        assert b["status"] == "done" and (b["start"], b["end"]) == (rows[b["id"]].start, rows[b["id"]].end)
    assert len(s["bars"]) == 8 and [a["task"] for a in s["answers"]] == list(WORKER_TASKS)
    assert s["now"] == pytest.approx(sched.makespan, abs=0.05)
    if render_available():  # the latest frame is a picture of the final scene
        r = c.get("/api/frame.png")
        assert r.status_code == 200 and r.content[:8] == b"\x89PNG\r\n\x1a\n" and s["frame"] >= 2
    else:
        assert s["frame"] is None
