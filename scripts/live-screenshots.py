"""Screenshots of the live view for the README: the run page and the worker page.

Runs `osdag simulate plans/human-robot.yaml --serve 127.0.0.1:0 --speed 4` and drives
Debian's Chromium (Playwright with the system browser) through it: the worker answers
Done for each task; the pictures are taken while the worker's third task is on screen
(docs/img/live-worker.png, docs/img/live-run.png).
With --physics it runs `osdag execute` instead (SAPIEN; the latest frame needs a render
device, e.g. Mesa lavapipe) and writes docs/img/live-physics.png at the end.

    python scripts/live-screenshots.py [--out docs/img] [--physics]
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "img")
    ap.add_argument("--chromium", default=os.environ.get("CHROMIUM", "/usr/bin/chromium"))
    ap.add_argument("--physics", action="store_true", help="run `osdag execute` (SAPIEN) instead")
    a = ap.parse_args()
    from playwright.sync_api import sync_playwright

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    cmd = (["execute", "plans/human-robot.yaml", "--serve", "127.0.0.1:0"] if a.physics else
           ["simulate", "plans/human-robot.yaml", "--serve", "127.0.0.1:0", "--speed", "4"])
    proc = subprocess.Popen([sys.executable, "-m", "osdag", *cmd], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines: list[str] = []
    got = threading.Event()

    def read():
        for line in proc.stderr:
            lines.append(line)
            if "live view:" in line:
                got.set()

    threading.Thread(target=read, daemon=True).start()
    try:
        if not got.wait(30):
            raise SystemExit("the live view did not start: " + "".join(lines))
        url = re.search(r"live view: (\S+)", "".join(lines)).group(1)
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=a.chromium, args=ARGS)
            run = b.new_page(viewport={"width": 1200, "height": 1000})
            run.goto(url)
            worker = b.new_page(viewport={"width": 900, "height": 620})
            worker.goto(url + "worker/worker")
            for n, tid in enumerate((3, 4, 7, 8)):
                worker.wait_for_selector(f"#current-box[data-task='{tid}']", timeout=120000)
                worker.wait_for_selector("#done:enabled")
                if n == 2 and not a.physics:
                    run.wait_for_timeout(1500)
                    worker.screenshot(path=str(a.out / "live-worker.png"))
                    run.screenshot(path=str(a.out / "live-run.png"), full_page=True)
                worker.click("#done")
            run.wait_for_selector("#result-box:not(.hidden)", timeout=120000)
            if a.physics:
                run.wait_for_timeout(1000)  # the last frame loads
                run.screenshot(path=str(a.out / "live-physics.png"), full_page=True)
            b.close()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(10)
    print(f"wrote {a.out}/" + ("live-physics.png" if a.physics else "live-worker.png, live-run.png"))


if __name__ == "__main__":
    main()
