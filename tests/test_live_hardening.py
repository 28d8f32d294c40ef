"""The live view against a hostile web (issue 24): DNS rebinding, bad bodies, big bodies,
early answers from a second device.

The app through Starlette's TestClient (which raises any exception the app lets escape,
so a 500 fails the test); the real server on 127.0.0.1 where a socket matters (a body
cut off while it is read, the server's log).
"""

from __future__ import annotations

import json
import logging
import socket
import threading
import time

import pytest

from osdag.files.load import load_plan
from osdag.run.events import Feed, Stale

from conftest import ROOT

pytest.importorskip("starlette")
pytest.importorskip("httpx")
from starlette.testclient import TestClient  # noqa: E402

from osdag.live.server import MAX_BODY, allowed_hosts, create_app, is_loopback_host  # noqa: E402
from osdag.live.session import LiveServer  # noqa: E402

HUMAN = ROOT / "plans" / "human-robot.yaml"
ANSWER = {"robot": "worker", "task": 3, "attempt": 1, "verdict": "done"}


@pytest.fixture(scope="module")
def plan():
    return load_plan(HUMAN)


def asked(plan, task: int = 3) -> Feed:
    """A feed with `task` on the worker's screen (not yet due)."""
    from osdag.core.dispatch import Start

    feed = Feed(plan)
    feed.ask(Start(plan.by_id[task], "worker", 0.0, 3.65))
    return feed


def client(feed, host="127.0.0.1:8765"):
    return TestClient(create_app(feed), base_url=f"http://{host}")


# -- DNS rebinding ---------------------------------------------------------------------


@pytest.mark.parametrize("host", ["127.evil.example:8765", "127.0.0.1.evil.example:8765",
                                  "localhost.evil.example:8765", "127.0.0.1:9999", "127.0.0.2:8765",
                                  "127.0.0.1", "evil.example"])
def test_a_host_the_server_was_not_started_for_is_refused(plan, host):
    feed = asked(plan)
    c = client(feed, host=host)
    r = c.get("/api/state")
    assert r.status_code == 403 and "only its loopback address" in r.text
    assert "127.0.0.1:8765" in r.text  # it says which hosts it serves
    r = c.post("/api/answer", json=ANSWER, headers={"origin": f"http://{host}"})
    assert r.status_code == 403
    assert feed.answers == {}


def test_the_hosts_are_the_loopback_names_and_the_bound_address_with_the_port(plan):
    assert allowed_hosts("127.0.0.1", 8765) == {"127.0.0.1:8765", "localhost:8765", "[::1]:8765"}
    assert "127.0.0.5:81" in allowed_hosts("127.0.0.5", 81)
    assert "localhost" in allowed_hosts("127.0.0.1", 80)  # a browser leaves out port 80
    c = TestClient(create_app(Feed(plan), host="127.0.0.5", port=81), base_url="http://127.0.0.5:81")
    assert c.get("/api/state").status_code == 200
    assert not is_loopback_host("127.evil.example") and is_loopback_host("127.0.0.9")


def test_origin_is_checked_against_the_same_list(plan):
    feed = asked(plan)
    c = client(feed)
    for origin in ("http://127.0.0.1.evil.example:8765", "http://127.0.0.1:9999", "null",
                   "file://", "http://localhost.evil.example:8765"):
        r = c.post("/api/answer", json=ANSWER, headers={"origin": origin})
        assert r.status_code == 403 and "cross-origin" in r.text, origin
    assert feed.answers == {}
    # the page opened as localhost posts to the same server: one of its own names
    r = c.post("/api/answer", json=ANSWER, headers={"origin": "http://localhost:8765"})
    assert r.status_code == 200 and r.json()["recorded"] is True


# -- bad bodies ------------------------------------------------------------------------


@pytest.mark.parametrize("raw, why", [
    ("[" * 30_000 + "]" * 30_000, "nests"),
    ('{"a":' * 9_000 + "1" + "}" * 9_000, "nests"),
    ('{"robot": "worker", "task": Infinity, "attempt": 1, "verdict": "done"}', "Infinity"),
    ('{"robot": "worker", "task": NaN, "attempt": 1, "verdict": "done"}', "NaN"),
    ('{"robot": "worker", "task": 1e400, "attempt": 1, "verdict": "done"}', "whole numbers"),
    ('{"robot": "worker", "task": 3.5, "attempt": 1, "verdict": "done"}', "whole numbers"),
    ('{"robot": "worker", "task": true, "attempt": 1, "verdict": "done"}', "whole numbers"),
    ('{"robot": "worker", "task": 99999999999999999999999, "attempt": 1, "verdict": "done"}', "whole numbers"),
    ('{"robot": ["worker"], "task": 3, "attempt": 1, "verdict": "done"}', "robot and verdict text"),
    ('{"robot": "worker", "task": 3, "attempt": 1, "verdict": {"x": 1}}', "robot and verdict text"),
    ('{"robot": "worker", "task": 3, "attempt": 1, "verdict": "failed", "reason": [1]}', "reason must be text"),
    ("\xff\xfe", "not UTF-8"),
    ('"just text"', "must be a JSON object"),
])
def test_a_bad_body_is_a_400_with_a_reason(plan, raw, why):
    feed = asked(plan)
    c = client(feed)  # raises here if the app lets any exception out (a 500)
    data = raw.encode("latin-1") if raw.startswith("\xff") else raw.encode()
    assert len(data) <= MAX_BODY
    r = c.post("/api/answer", content=data, headers={"content-type": "application/json"})
    assert r.status_code == 400, r.text
    assert why in r.json()["error"]
    assert feed.answers == {}


def test_a_body_over_the_limit_is_refused_by_its_length(plan):
    feed = asked(plan)
    c = client(feed)
    big = json.dumps(dict(ANSWER, reason="x" * (MAX_BODY + 1))).encode()
    r = c.post("/api/answer", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413 and f"{MAX_BODY:,} bytes" in r.json()["error"]
    assert feed.answers == {}


def raw_post(port: int, head: str, body_parts, pause: float = 0.0) -> tuple[bytes, int]:
    """POST by hand on a socket; (the response, the bytes it managed to send)."""
    sent = 0
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(head.encode())
        try:
            for part in body_parts:
                s.sendall(part)
                sent += len(part)
                if pause:
                    time.sleep(pause)
        except (BrokenPipeError, ConnectionResetError):
            pass
        s.settimeout(10)
        out = b""
        try:
            while chunk := s.recv(65536):
                out += chunk
        except (ConnectionResetError, socket.timeout):
            pass
    return out, sent


def test_the_real_server_cuts_off_a_big_body_while_reading_and_logs_no_traceback(plan, caplog):
    feed = asked(plan)
    server = LiveServer(feed, "127.0.0.1", 0).start()
    host = f"127.0.0.1:{server.port}"
    try:
        with caplog.at_level(logging.DEBUG):
            # a Content-Length of 300 MB: refused before a byte of it is read
            out, _ = raw_post(server.port, f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n"
                              "Content-Type: application/json\r\nContent-Length: 314572800\r\n\r\n", [b"{"])
            assert out.startswith(b"HTTP/1.1 413")
            # chunked, no length: counted while it arrives and cut off at the limit
            chunk = b"%x\r\n%s\r\n" % (16384, b" " * 16384)
            out, sent = raw_post(server.port, f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n"
                                 "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
                                 (chunk for _ in range(2000)))  # 32 MB offered
            assert out.startswith(b"HTTP/1.1 413"), out[:200]
            # deep nesting and Infinity through the real server: 400s
            for body in (b"[" * 30_000 + b"]" * 30_000,
                         b'{"robot": "worker", "task": Infinity, "attempt": 1, "verdict": "done"}'):
                out, _ = raw_post(server.port, f"POST /api/answer HTTP/1.1\r\nHost: {host}\r\n"
                                  f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n"
                                  "Connection: close\r\n\r\n", [body])
                assert out.startswith(b"HTTP/1.1 400"), out[:200]
    finally:
        server.stop()
    logged = "\n".join(r.getMessage() + (str(r.exc_info) if r.exc_info else "") for r in caplog.records)
    assert "Traceback" not in logged and "Exception" not in logged and "Error" not in logged, logged
    assert feed.answers == {}


# -- early answers: pending, shown, withdrawable ---------------------------------------


def test_an_early_answer_is_pending_on_every_page_and_can_be_withdrawn(plan):
    feed = asked(plan, task=3)
    c = client(feed)
    # a second device, a page that already shows task 3, presses Done before it is due
    r = c.post("/api/answer", json=ANSWER)
    assert r.status_code == 200 and r.json()["answer"]["early"] is True
    s = c.get("/api/state").json()  # every page reads this: the answer is shown as pending
    assert s["prompts"]["worker"]["answer"]["pending"] is True
    assert [(a["task"], a["pending"], a["early"]) for a in s["answers"]] == [(3, True, True)]
    # the person withdraws it: the task waits for a new answer
    r = c.post("/api/withdraw", json={"robot": "worker", "task": 3, "attempt": 1})
    assert r.status_code == 200 and r.json()["withdrawn"]["verdict"] == "done"
    s = c.get("/api/state").json()
    assert s["prompts"]["worker"]["answer"] is None and s["answers"] == []
    assert c.post("/api/withdraw", json={"robot": "worker", "task": 3, "attempt": 1}).status_code == 409

    from osdag.core.dispatch import Start

    got = []
    t = threading.Thread(target=lambda: got.append(feed.await_answer(
        Start(plan.by_id[3], "worker", 0.0, 3.65), 3.65)), daemon=True)
    t.start()
    time.sleep(0.3)
    assert got == []  # due now, and nobody has answered: the run waits
    assert feed.snapshot()["prompts"]["worker"]["due_now"] is True
    r = c.post("/api/answer", json=dict(ANSWER, verdict="failed", reason="the cube slipped"))
    assert r.status_code == 200 and r.json()["answer"]["early"] is False
    t.join(5)
    assert got == ["worker reported the task failed: the cube slipped"]
    # booked: it can no longer be withdrawn
    r = c.post("/api/withdraw", json={"robot": "worker", "task": 3, "attempt": 1})
    assert r.status_code == 409 and "already booked" in r.json()["error"]
    assert feed.snapshot()["answers"][0]["pending"] is False


def test_withdraw_is_guarded_like_an_answer(plan):
    feed = asked(plan)
    feed.answer("worker", 3, 1, "done")
    c = client(feed, host="127.0.0.1.evil.example:8765")
    assert c.post("/api/withdraw", json={"robot": "worker", "task": 3, "attempt": 1}).status_code == 403
    c = client(feed)
    r = c.post("/api/withdraw", json={"robot": "worker", "task": 3, "attempt": 1},
               headers={"origin": "http://evil.example"})
    assert r.status_code == 403
    r = c.post("/api/withdraw", content=b'{"robot": "worker", "task": Infinity, "attempt": 1}',
               headers={"content-type": "application/json"})
    assert r.status_code == 400
    with pytest.raises(Stale):
        feed.withdraw("someone", 3, 1)
    assert feed.answers[(3, 1)]["pending"] is True
