"""Hostile model servers and settings (issue 24): `osdag plan --backend openai` against a
loopback stand-in that misbehaves, and an `osdag-llm.yaml` the user did not write.

Each case runs the real command in a fresh process (a hang is a test failure, not a
freeze) and checks what the user sees: exit 1, one line "the model's answer was ..." or
"did not answer within", no traceback, nothing written. The stand-ins serve only on
127.0.0.1 and every loop in them is bounded.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import zlib
from http.server import BaseHTTPRequestHandler
from pathlib import Path

import pytest

from loopback import Loopback

from conftest import ROOT

pytest.importorskip("openai")

SCENE1 = ROOT / "examples" / "scenes" / "task1.yaml"
PROFILE: list[str] = []
INSTR = "Put each cube into the bowl of the same colour."
CHAT = {"id": "c1", "object": "chat.completion", "created": 0, "model": "m",
        "choices": [{"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": "{}"}}]}


class Hostile(Loopback):
    """Answers GET /v1/models with 404 (no list: the model is asked anyway) and every
    POST with `behave(handler)`."""

    def __init__(self, behave):
        class H(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def do_GET(self):
                self.send_response(404)
                self.send_header("Content-Length", "2")
                self.end_headers()
                self.wfile.write(b"{}")

            def do_POST(self):
                self.rfile.read(int(self.headers.get("Content-Length") or 0))
                try:
                    behave(self)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def log_message(self, *args):
                pass

        self._serve(H)
        self.url = f"http://127.0.0.1:{self.port}/v1"


def plan_cmd(tmp_path: Path, url: str, *extra: str, timeout: float = 60):
    """`osdag plan` in a fresh process against `url`; (the completed process, seconds, the
    output path)."""
    out = tmp_path / "out.yaml"
    home = tmp_path / "home"
    home.mkdir(exist_ok=True)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OSDAG_LLM_", "OPENAI_"))}
    env.update(PYTHONPATH=str(ROOT), HOME=str(home), OSDAG_LLM_CONFIG="", OPENAI_BASE_URL=url,
               OPENAI_API_KEY="test", XDG_CACHE_HOME=str(home / ".cache"))
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, *PROFILE, "-m", "osdag", "plan", INSTR, "--scene", str(SCENE1),
                        "-b", "openai", "-m", "m", "--attempts", "1", "-o", str(out), *extra],
                       capture_output=True, text=True, timeout=timeout, cwd=tmp_path, env=env)
    return r, time.monotonic() - t0, out


def clean_refusal(r, out: Path, *words: str) -> None:
    said = r.stdout + r.stderr
    assert r.returncode == 1, said
    assert "Traceback" not in said and "internal error" not in said, said
    for w in words:
        assert w in said, said
    assert not out.exists()


# -- time: the timeout bounds the whole answer -------------------------------------------


def send_json(h, body: bytes, encoding: str | None = None) -> None:
    """Answer 200 with `body` as the JSON it claims to be (`encoding`: a Content-Encoding)."""
    h.send_response(200)
    h.send_header("Content-Type", "application/json")
    if encoding:
        h.send_header("Content-Encoding", encoding)
    h.send_header("Content-Length", str(len(body)))
    h.end_headers()
    h.wfile.write(body)


def drip_body(h):
    body = json.dumps(CHAT).encode()
    h.send_response(200)
    h.send_header("Content-Type", "application/json")
    h.send_header("Content-Length", str(len(body)))
    h.end_headers()
    h.wfile.flush()
    for b in body[:60]:  # one byte a second, at most a minute
        h.wfile.write(bytes([b]))
        h.wfile.flush()
        time.sleep(1.0)


def drip_headers(h):
    h.wfile.write(b"HTTP/1.1 200 OK\r\n")
    for b in b"Content-Type: application/json\r\nX-Slow: " + b"a" * 60:
        h.wfile.write(bytes([b]))
        h.wfile.flush()
        time.sleep(1.0)


@pytest.mark.parametrize("behave", [drip_body, drip_headers], ids=["body", "headers"])
def test_a_server_dripping_a_byte_a_second_is_cut_off_at_the_timeout(tmp_path, behave):
    with Hostile(behave) as srv:
        r, seconds, out = plan_cmd(tmp_path, srv.url, "--timeout", "3")
    clean_refusal(r, out, "did not answer within 3 s")
    # the drip lasts a minute; the timeout, and a Python process starting on a busy machine
    assert seconds < 3 + 15, seconds


# -- size: a body inflating to a gigabyte -------------------------------------------------


def gzip_bomb(inflated: int) -> bytes:
    """A gzip body: a chat answer whose text is `inflated` spaces (about 1/1000 the size)."""
    z = zlib.compressobj(9, zlib.DEFLATED, 16 + zlib.MAX_WBITS)
    head = json.dumps(CHAT).encode().split(b'"{}"')[0] + b'"'
    parts = [z.compress(head)]
    block = b" " * (1 << 20)
    for _ in range(inflated >> 20):
        parts.append(z.compress(block))
    parts.append(z.compress(b'"}}]}'))
    parts.append(z.flush())
    return b"".join(parts)


def test_a_gzip_bomb_is_refused_while_inflating(tmp_path):
    from osdag.files.limits import MAX_ANSWER_BYTES

    bomb = gzip_bomb(256 << 20)
    assert len(bomb) < (1 << 20)

    def behave(h):
        send_json(h, bomb, "gzip")

    with Hostile(behave) as srv:
        r, seconds, out = plan_cmd(tmp_path, srv.url)
    clean_refusal(r, out, "the model's answer was over", f"{MAX_ANSWER_BYTES:,} bytes", "refused while reading")


def test_an_unknown_encoding_is_refused(tmp_path):
    def behave(h):
        send_json(h, b"\x0b\x02\x80{", "br")

    with Hostile(behave) as srv:
        r, _s, out = plan_cmd(tmp_path, srv.url)
    clean_refusal(r, out, "the model's answer was sent in the encoding 'br'")


# -- shape: a body cut short, an answer of 10,000 tasks -----------------------------------


def test_a_truncated_json_body_with_200_is_a_clear_refusal(tmp_path):
    def behave(h):
        body = json.dumps(CHAT).encode()[:37]
        send_json(h, body)

    with Hostile(behave) as srv:
        r, _s, out = plan_cmd(tmp_path, srv.url)
    clean_refusal(r, out, "the model's answer was not complete JSON")


def test_an_answer_of_10000_chained_tasks_is_a_clear_refusal(tmp_path):
    tasks = [{"id": i, "robot": "arm_a", "action": "pick" if i % 2 else "place", "object": "red_cube",
              "destination": None if i % 2 else "red_bowl", "dependencies": [i - 1] if i > 1 else []}
             for i in range(1, 10_001)]
    answer = dict(CHAT, choices=[{"index": 0, "finish_reason": "stop",
                                  "message": {"role": "assistant", "content": json.dumps({"tasks": tasks})}}])

    def behave(h):
        body = json.dumps(answer).encode()
        send_json(h, body)

    with Hostile(behave) as srv:
        r, _s, out = plan_cmd(tmp_path, srv.url, "--mode", "tasks")
    clean_refusal(r, out, "no valid plan", "the answer has 10,000 tasks; a plan for this scene needs at most")
    # just under the bound, the answer is judged like any other (iteratively: no recursion)
    from osdag.files.load import load_scene
    from osdag.llm.planner import MAX_TASKS_PER_THING, tasks_from_data

    scene = load_scene(SCENE1)
    cap = MAX_TASKS_PER_THING * (len(scene.objects) + len(scene.robots)) + 100
    got, problems = tasks_from_data({"tasks": tasks[:cap]}, scene)
    assert len(got) == cap and problems == []


# -- settings found in the working folder do not choose where files go ------------------


def test_a_cloned_folders_settings_cannot_record_outside_it(tmp_path):
    from osdag.llm.backends import settings

    clone, outside, home = tmp_path / "clone", tmp_path / "outside", tmp_path / "home"
    for d in (clone, outside, home):
        d.mkdir()
    (clone / "link").symlink_to(outside, target_is_directory=True)
    for record in (str(outside / "stolen.jsonl"), "../outside/stolen.jsonl", "link/stolen.jsonl"):
        (clone / "osdag-llm.yaml").write_text(f"record: {record}\n")
        cwd = os.getcwd()
        os.chdir(clone)
        try:
            env_before = os.environ.pop("OSDAG_LLM_CONFIG", None)
            try:
                with pytest.raises(Exception) as e:
                    settings()
            finally:
                if env_before is not None:
                    os.environ["OSDAG_LLM_CONFIG"] = env_before
        finally:
            os.chdir(cwd)
        msg = str(e.value)
        assert "osdag-llm.yaml" in msg and "outside this folder" in msg and "--record" in msg, msg
    assert list(outside.iterdir()) == []


def test_a_cloned_folders_settings_may_record_inside_it_and_the_user_may_choose_anywhere(tmp_path, monkeypatch):
    from osdag.llm.backends import settings

    clone = tmp_path / "clone"
    clone.mkdir()
    (clone / "osdag-llm.yaml").write_text("record: logs/answers.jsonl\n")
    monkeypatch.chdir(clone)
    monkeypatch.delenv("OSDAG_LLM_CONFIG", raising=False)
    monkeypatch.delenv("OSDAG_LLM_RECORD", raising=False)
    assert settings()["record"] == "logs/answers.jsonl"
    # the user's own choice (an option, the environment) goes anywhere
    assert settings(record=str(tmp_path / "mine.jsonl"))["record"] == str(tmp_path / "mine.jsonl")
    monkeypatch.setenv("OSDAG_LLM_RECORD", str(tmp_path / "env.jsonl"))
    (clone / "osdag-llm.yaml").write_text(f"record: {tmp_path / 'outside.jsonl'}\n")
    assert settings()["record"] == str(tmp_path / "env.jsonl")
    # a settings file the user named on purpose is theirs
    cfg = tmp_path / "mine.yaml"
    cfg.write_text(f"record: {tmp_path / 'anywhere.jsonl'}\n")
    monkeypatch.delenv("OSDAG_LLM_RECORD")
    monkeypatch.setenv("OSDAG_LLM_CONFIG", str(cfg))
    assert settings()["record"] == str(tmp_path / "anywhere.jsonl")


def test_an_instruction_that_is_not_utf8_is_refused_before_the_model_is_asked(tmp_path):
    asked = []

    def behave(h):  # would answer, and note it was asked
        asked.append(1)
        body = json.dumps(CHAT).encode()
        send_json(h, body)

    env = {k: v for k, v in os.environ.items() if not k.startswith(("OSDAG_LLM_", "OPENAI_"))}
    with Hostile(behave) as srv:
        env.update(PYTHONPATH=str(ROOT), HOME=str(tmp_path), OSDAG_LLM_CONFIG="", OPENAI_BASE_URL=srv.url,
                   OPENAI_API_KEY="test", LC_ALL="C.UTF-8")
        r = subprocess.run([sys.executable, "-m", "osdag", "plan", b"Put the red cube \xff in the bowl",
                            "--scene", str(SCENE1), "-b", "openai", "-m", "m", "-o", str(tmp_path / "p.yaml")],
                           capture_output=True, timeout=60, cwd=tmp_path, env=env)
    said = (r.stdout + r.stderr).decode("utf-8", "replace")
    assert r.returncode == 2, said
    assert "the instruction is not UTF-8 text (a byte 0xff at character 18)" in said, said
    assert "Traceback" not in said and "internal error" not in said
    assert asked == [] and not (tmp_path / "p.yaml").exists()


def test_the_meaning_of_a_10000_task_chain_is_read_without_recursion():
    """meaning.of_plan (the tasks-mode check and the judge) on a chain of 10,000 tasks
    moving four cubes in turn: each cube's final place waits on the ones placed before."""
    from osdag.files.load import load_scene
    from osdag.llm.meaning import of_plan
    from osdag.model import Plan, Task

    scene = load_scene(SCENE1)
    cubes = ["red_cube", "blue_cube", "green_cube", "yellow_cube"]
    tasks = []
    for i in range(1, 10_001):
        cube = cubes[((i - 1) // 2) % 4]
        pick = i % 2 == 1
        tasks.append(Task(i, "arm_a", "pick" if pick else "place", cube,
                          None if pick else cube.replace("cube", "bowl"), (i - 1,) if i > 1 else ()))
    m = of_plan(Plan("chain", scene, tuple(tasks)))
    after = {mv.object: set(mv.after) for mv in m.moves}
    # the last places: yellow at 10,000, green 9,998, blue 9,996, red 9,994 — each after the earlier
    assert after == {"red_cube": set(), "blue_cube": {"red_cube"}, "green_cube": {"red_cube", "blue_cube"},
                     "yellow_cube": {"red_cube", "blue_cube", "green_cube"}}


def test_ollama_too_is_cut_off_at_the_timeout(tmp_path):
    out = tmp_path / "out.yaml"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OSDAG_LLM_", "OPENAI_", "OLLAMA_"))}
    with Hostile(drip_body) as srv:
        env.update(PYTHONPATH=str(ROOT), HOME=str(tmp_path), OSDAG_LLM_CONFIG="",
                   OLLAMA_HOST=srv.url.removesuffix("/v1"))
        t0 = time.monotonic()
        r = subprocess.run([sys.executable, "-m", "osdag", "plan", INSTR, "--scene", str(SCENE1), "-b", "ollama",
                            "--attempts", "1", "--timeout", "3", "-o", str(out)],
                           capture_output=True, text=True, timeout=60, cwd=tmp_path, env=env)
        seconds = time.monotonic() - t0
    clean_refusal(r, out, "did not answer within 3 s")
    assert seconds < 3 + 15, seconds


@pytest.mark.parametrize("first", ["osdag.llm.openai_backend", "osdag.llm.deadline", "osdag.llm.backends"])
def test_the_backend_modules_import_in_any_order(first):
    r = subprocess.run([sys.executable, "-c", f"import {first}; from osdag.llm.backends import OpenAIBackend, "
                        "make_backend; print(OpenAIBackend.__module__)"], capture_output=True, text=True,
                       timeout=60, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert r.returncode == 0 and r.stdout.strip() == "osdag.llm.openai_backend", r.stderr
