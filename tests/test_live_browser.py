"""The live view in a real browser: headless Chromium (Debian's package) driven by Playwright.

`osdag simulate plans/human-robot.yaml --serve 127.0.0.1:0` runs as a user would start
it; the run page and the worker page are open (the worker's on two "devices"); the
worker clicks Done for each task; the DAG and the Gantt must reach the final state, the
page must show the `--json` figures, and the process must report success.

Skips, with the reason, only where no Chromium or no Playwright is installed (CI installs
Debian's chromium: .ci/run). The browser is the system one: nothing is downloaded.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import threading

import pytest

from conftest import ROOT

pytest.importorskip("starlette")
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright's Python API is not installed")

CHROMIUM = os.environ.get("OSDAG_CHROMIUM") or next(
    (p for p in (shutil.which("chromium"), shutil.which("chromium-browser"), "/usr/bin/chromium")
     if p and os.path.exists(p)), None)
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium installed (apt-get install chromium)")

WORKER_TASKS = (3, 4, 7, 8)


@contextlib.contextmanager
def serving(speed: str):
    """The CLI serving a dry run of the human-robot plan at `speed`; yields (process, url,
    stderr lines) and stops it with Ctrl-C afterwards."""
    p = subprocess.Popen([sys.executable, "-m", "osdag", "simulate", "plans/human-robot.yaml",
                          "--serve", "127.0.0.1:0", "--speed", speed, "--json"], cwd=ROOT, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
    lines: list[str] = []
    started = threading.Event()

    def read():
        for line in p.stderr:
            lines.append(line)
            if line.startswith("live view:"):
                started.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert started.wait(30), "".join(lines)
        url = re.search(r"live view: (\S+)", "".join(lines)).group(1)
        assert url.startswith("http://127.0.0.1:")
        yield p, url, lines
    finally:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


@pytest.fixture
def served():
    """The CLI serving a dry run of the human-robot plan; yields (process, url, stderr lines)."""
    with serving("8") as got:
        yield got


def test_a_worker_answers_in_the_browser_and_the_run_page_follows(served):
    proc, url, lines = served
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            one = browser.new_context()
            run = one.new_page()
            run.goto(url)
            worker = one.new_page()
            worker.goto(url + "worker/worker")
            other = browser.new_context().new_page()  # the same person's second device
            other.goto(url + "worker/worker")
            # the run page draws the whole plan at once: 8 nodes, 7 of them not done
            run.wait_for_selector("#dag .node[data-task='8']")
            assert run.locator("#dag .node").count() == 8
            for n, tid in enumerate(WORKER_TASKS):
                current = f"#current-box[data-task='{tid}']"
                worker.wait_for_selector(current)
                worker.wait_for_selector("#done:enabled")
                assert worker.inner_text("#current").replace("\u2014", "-") == \
                    f"Task {tid} - " + {3: "pick green_cube", 4: "place green_cube \u2192 green_bowl",
                                        7: "pick yellow_cube", 8: "place yellow_cube \u2192 yellow_bowl"}[tid]
                other.wait_for_selector(current)  # the second device shows the same task
                if n == 1:  # a reload shows the same state
                    worker.reload()
                    worker.wait_for_selector(current)
                    worker.wait_for_selector("#done:enabled")
                    assert "Task 3" in worker.inner_text("#answered")
                worker.click("#done")
                # the second device's page, stale now, posts Done for the same attempt:
                # accepted as the same answer, and nothing happens twice
                reply = other.evaluate("""async (tid) => {
                    const r = await fetch('/api/answer', {method: 'POST', headers: {'Content-Type': 'application/json'},
                        body: JSON.stringify({robot: 'worker', task: tid, attempt: 1, verdict: 'done'})});
                    return [r.status, await r.json()]; }""", tid)
                assert reply[0] == 200 and reply[1]["recorded"] is False, reply
                if n > 0:  # and a page still showing the previous task is refused or a no-op
                    prev = other.evaluate("""async (tid) => {
                        const r = await fetch('/api/answer', {method: 'POST', headers: {'Content-Type': 'application/json'},
                            body: JSON.stringify({robot: 'worker', task: tid, attempt: 1, verdict: 'failed', reason: 'x'})});
                        return r.status; }""", WORKER_TASKS[n - 1])
                    assert prev == 409
            # the end: every node done, one done bar per task, the result as --json says
            run.wait_for_selector("#status:has-text('finished: success')", timeout=30000)
            states = run.eval_on_selector_all("#dag .node", "ns => ns.map(n => [+n.dataset.task, n.dataset.state])")
            assert sorted(states) == [[i, "done"] for i in range(1, 9)]
            bars = run.eval_on_selector_all("#gantt rect[data-task]",
                                            "rs => rs.map(r => [+r.dataset.task, r.dataset.status])")
            assert sorted(bars) == [[i, "done"] for i in range(1, 9)]
            assert run.inner_text("#figures tr[data-key='makespan'] td") == "14.5 s"
            assert run.inner_text("#figures tr[data-key='complete'] td") == "yes"
            assert run.inner_text("#blocked") == "nothing is blocked"
            page_json = json.loads(run.inner_text("#json") or run.evaluate(
                "() => document.getElementById('json').textContent"))
            worker.wait_for_selector("#current:has-text('The run is over.')")
            assert worker.inner_text("#answered").count(": done") == 4
        finally:
            browser.close()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=15)
    assert proc.returncode == 0, "".join(lines)
    printed = json.loads(out)
    assert printed == page_json  # the page shows what --json prints
    assert printed["complete"] is True and printed["makespan"] == pytest.approx(14.481485, abs=1e-6)
    # the same schedule as the plain dry run: the person took the model's time for each task
    plain = subprocess.run([sys.executable, "-m", "osdag", "simulate", "plans/human-robot.yaml", "--json"],
                           cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert plain.returncode == 0
    assert printed["tasks"] == json.loads(plain.stdout)["tasks"]
    told = "".join(lines)
    assert re.findall(r"\] worker: task (\d) done", told) == ["3", "4", "7", "8"]  # the terminal hears too
    assert "Traceback" not in told


def test_failed_asks_for_a_reason_and_the_task_is_tried_again(served):
    proc, url, lines = served
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page()
            page.goto(url + "worker/worker")
            page.wait_for_selector("#current-box[data-task='3'][data-attempt='1']")
            page.wait_for_selector("#failed:enabled")
            page.click("#failed")
            page.click("#send-failed")  # no reason yet: the page asks for one, sends nothing
            assert "please say what went wrong" in page.inner_text("#error")
            page.fill("#reason", "the cube rolled off the table")
            page.click("#send-failed")
            page.wait_for_selector("#current-box[data-task='3'][data-attempt='2']")
            for tid in WORKER_TASKS:
                page.wait_for_selector(f"#current-box[data-task='{tid}']:not([data-attempt='1'])"
                                       if tid == 3 else f"#current-box[data-task='{tid}']")
                page.wait_for_selector("#done:enabled")
                page.click("#done")
            page.wait_for_selector("#current:has-text('The run is over.')", timeout=30000)
            assert "failed (attempt 1)" not in page.inner_text("#answered")  # attempt 1 is shown plain
            assert "Task 3 — pick green_cube: failed — the cube rolled off the table" in page.inner_text("#answered")
        finally:
            browser.close()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=15)
    assert proc.returncode == 0, "".join(lines)
    js = json.loads(out)
    assert js["complete"] is True
    assert js["retried"][0]["id"] == 3
    assert js["retried"][0]["reason"] == "worker reported the task failed: the cube rolled off the table"


def test_an_early_done_is_pending_on_every_page_and_can_be_withdrawn():
    """Done pressed before the task is due (a second device, a page one task ahead): every
    page shows it as a pending early answer, and the person withdraws it before the run
    books it; the task then waits for a new answer."""
    with serving("0.02") as (p, url, lines):
        with sync_api.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            try:
                run = browser.new_page()
                run.goto(url)
                device = browser.new_context().new_page()
                device.goto(url + "worker/worker")
                device.wait_for_selector("#current-box[data-task='3']")
                device.wait_for_selector("#done:enabled")
                assert "Due now" not in device.inner_text("#due")  # 3.65 s at 1/50 speed: minutes away
                device.click("#done")
                device.wait_for_selector("#pending-box:not(.hidden)")
                assert "Pending early answer: done" in device.inner_text("#note")
                run.wait_for_selector("#workers:has-text('pending early answer: done')")
                device.click("#withdraw")
                device.wait_for_selector("#pending-box.hidden", state="attached")
                device.wait_for_selector("#done:enabled")
                run.wait_for_selector("#workers:not(:has-text('pending early answer'))")
                # taken back: the run has no answer to book when the task is due
                state = device.evaluate("async () => (await fetch('/api/state')).json()")
                assert state["answers"] == [] and state["prompts"]["worker"]["answer"] is None
                assert "Task 3" not in device.inner_text("#answered")
            finally:
                browser.close()
    assert "Traceback" not in "".join(lines)
