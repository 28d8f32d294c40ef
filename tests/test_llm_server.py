"""The openai backend against a real OpenAI-compatible server, as a user runs it.

The server is llama-cpp-python's own (`python -m osdag.llm.serve`: `llama_cpp.server` with
llama.cpp's extra buffer types off, which this CPU needs), on 127.0.0.1 with a free port,
serving the packaged Gemma 3 270M under the name `gemma`. `osdag` runs as a separate
process, as a user would start it. What is checked:

* `osdag plan --backend openai` in both modes: the server refuses `json_schema` (its 500
  names the response format), takes `json_object` with the schema; the plan's provenance
  says `structured_output: json_object_schema`, and a second process asks that way at once
  (remembered in ~/.cache/osdag);
* `osdag eval` on two benchmark scenarios through the server, judged again from its
  recorded answers with no model: the same scores;
* a timeout, a wrong model name (which this server answers happily: the client checks the
  server's model list) and a server killed mid-request: one clear sentence naming the
  endpoint, exit 1, no plan file.

Answers are kept short (`--max-tokens`) and the context small: the server decodes under a
grammar at about 0.15 s a token on two busy cores. The fixture stops the server (SIGTERM,
then SIGKILL after 10 s: uvicorn waits for a request that is still being written).
"""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "examples" / "scenes"
SCENE1 = SCENES / "task1.yaml"
ONE_CUBE = ROOT / "tests" / "data" / "scenes" / "one-cube.yaml"
INSTR = "Put each cube into the bowl of the same colour."
CUBES = ("red_cube", "blue_cube", "green_cube", "yellow_cube")
REFUSED = '"POST /v1/chat/completions HTTP/1.1" 500'

_missing = [m for m in ("llama_cpp", "fastapi", "uvicorn", "sse_starlette", "pydantic_settings", "openai")
            if importlib.util.find_spec(m) is None]
pytestmark = [
    pytest.mark.slow, pytest.mark.llm, pytest.mark.usefixtures("no_user_llm_settings"),
    pytest.mark.skipif(bool(_missing), reason=f"needs the llm extra (missing: {', '.join(_missing)})"),
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _env(**extra) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["OMP_WAIT_POLICY"] = "PASSIVE"  # llama.cpp's idle threads sleep instead of spinning
    env.update(extra)
    return env


class Server:
    """`python -m osdag.llm.serve` on a free loopback port, its output in `log`."""

    def __init__(self, gguf: Path, log: Path):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/v1"
        self.log = log
        with log.open("wb") as f:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "osdag.llm.serve", "--model", str(gguf), "--model_alias", "gemma",
                 "--port", str(self.port), "--n_ctx", "2048"],
                stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=_env(),
                start_new_session=True)

    def text(self, since: int = 0) -> str:
        return self.log.read_text(encoding="utf-8", errors="replace")[since:]

    def mark(self) -> int:
        return len(self.text())

    def refusals(self, since: int) -> int:
        return self.text(since).count(REFUSED)

    def answers(self, within: float) -> bool:
        try:
            with urllib.request.urlopen(self.url + "/models", timeout=within) as r:
                return r.status == 200
        except (urllib.error.URLError, OSError):
            return False

    def wait_ready(self, within: float = 120.0) -> None:
        deadline = time.monotonic() + within
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                pytest.fail(f"the server exited with {self.proc.returncode}:\n{self.text()[-3000:]}")
            if self.answers(2.0):
                return
            time.sleep(0.3)
        pytest.fail(f"the server did not come up within {within:g} s:\n{self.text()[-3000:]}")

    def wait_idle(self, within: float = 120.0) -> None:
        """Until it answers its model list at once (it serves one request at a time, so
        the list waits while an abandoned request is still being written)."""
        deadline = time.monotonic() + within
        while time.monotonic() < deadline:
            if self.answers(1.0):
                return
        pytest.fail(f"the server stayed busy for {within:g} s")

    def cpu_seconds(self) -> float:
        fields = Path(f"/proc/{self.proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)


@pytest.fixture(scope="module")
def gguf() -> Path:
    from osdag.llm.backends import packaged_gguf

    return packaged_gguf()


@pytest.fixture(scope="module")
def server(gguf, tmp_path_factory, request):
    srv = Server(gguf, tmp_path_factory.mktemp("server") / "server.log")
    request.addfinalizer(srv.stop)
    srv.wait_ready()
    return srv


def osdag(url: str, *args, cwd: Path, timeout: float = 300.0) -> subprocess.CompletedProcess:
    """`python -m osdag ARGS` against the server at `url`, as a separate process."""
    env = _env(OSDAG_LLM_CONFIG="", OPENAI_BASE_URL=url, OPENAI_API_KEY="x")
    r = subprocess.run([sys.executable, "-m", "osdag", *map(str, args)], cwd=cwd, env=env,
                       capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    assert "Traceback" not in r.stderr and "internal error" not in r.stderr, r.stderr
    return r


def test_plans_in_both_modes_through_the_real_server(server, workspace):
    # the plans are written in a workspace that holds their scenes (a plan may name no
    # file outside its workspace, so `osdag validate` of them checks what was planned)
    tmp_path = workspace
    scene1 = workspace / "examples" / "scenes" / "task1.yaml"
    one_cube = workspace / "examples" / "scenes" / "one-cube.yaml"
    one_cube.write_text(ONE_CUBE.read_text().replace("../../../robots/", "../../robots/"))
    # goals mode: the server refuses json_schema (strict, then plain), takes json_object
    mark = server.mark()
    out = tmp_path / "goals.yaml"
    r = osdag(server.url, "plan", INSTR, "--scene", scene1, "--backend", "openai", "--model", "gemma",
              "--mode", "goals", "--attempts", "2", "--max-tokens", "200", "-o", out, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert server.refusals(mark) == 2
    assert "Input should be 'text' or 'json_object'" in server.text(mark)
    data = yaml.safe_load(out.read_text())
    prov = data["provenance"]
    assert (prov["backend"], prov["model"], prov["mode"]) == ("openai", "gemma", "goals")
    assert prov["structured_output"] == "json_object_schema"
    assert prov["completion_tokens"] > 0 and prov["attempts"] in (1, 2)
    placed = {t["object"]: t["destination"] for t in data["tasks"] if t["action"] == "place"}
    assert placed == {c: c.replace("cube", "bowl") for c in CUBES}
    v = osdag(server.url, "validate", out, cwd=tmp_path)
    assert v.returncode == 0, v.stderr
    memo = json.loads((Path.home() / ".cache" / "osdag" / "structured-output.json").read_text())
    assert memo["endpoints"][f"{server.url} gemma"]["mode"] == "json_object_schema"

    # tasks mode, a second process: it asks the remembered way at once (no refusal)
    mark = server.mark()
    out2, rec = tmp_path / "tasks.yaml", tmp_path / "tasks.jsonl"
    r = osdag(server.url, "plan", "Put the red cube into the red bowl.", "--scene", one_cube,
              "--backend", "openai", "--model", "gemma", "--mode", "tasks", "--attempts", "1",
              "--max-tokens", "120", "--record", rec, "-o", out2, cwd=tmp_path)
    assert server.refusals(mark) == 0
    rows = [json.loads(line) for line in rec.read_text().splitlines()]
    assert len(rows) == 1 and rows[0]["backend"] == "openai"
    if r.returncode == 0:
        prov = yaml.safe_load(out2.read_text())["provenance"]
        assert (prov["mode"], prov["structured_output"]) == ("tasks", "json_object_schema")
        assert osdag(server.url, "validate", out2, cwd=tmp_path).returncode == 0
    else:  # the 270M model rarely manages tasks mode: a clean rejection, nothing written
        assert r.returncode == 1, r.stderr
        assert "attempt 1: rejected" in r.stderr
        assert "no valid plan after 1 attempt(s)" in r.stderr and "nothing written" in r.stderr
        assert not out2.exists()
    if "cut off at the token limit" not in r.stderr:
        # what the server wrote keeps the schema core it was sent: its grammar held
        import jsonschema

        from osdag.llm.schema import tasks_schema
        from osdag.llm.structured import portable_schema
        from osdag.files.load import load_scene

        jsonschema.validate(json.loads(rows[0]["answer"]), portable_schema(tasks_schema(load_scene(ONE_CUBE))))


def test_eval_through_the_real_server_and_again_from_its_record(server, tmp_path):
    # the paper's cases of the held-out split, the model writing each answer (json arm)
    rec = tmp_path / "eval.jsonl"
    common = ["--planners", "json", "--category", "paper", "--split", "test", "--attempts", "1",
              "--temperature", "0", "--no-paper", "--json"]
    r = osdag(server.url, "eval", "--backend", "openai", "--model", "gemma", "--max-tokens", "200",
              "--record", rec, *common, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert (got["backend"], got["model"], got["split"]) == ("openai", "gemma", "test")
    trials = got["trials"]
    assert trials and {t["arm"] for t in trials} == {"json"} and {t["category"] for t in trials} == {"paper"}
    for t in trials:
        assert t["attempts"] == 1 and t["rt"] > 0
        assert (t["makespan"] is not None) == t["success"]
    assert len(rec.read_text().splitlines()) == len(trials)  # one exchange per case
    # judged again from the recorded answers, no model: the same verdicts
    r = osdag(server.url, "eval", "--backend", "replay", "--replay", rec, *common, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    again = {t["case"]: t for t in json.loads(r.stdout)["trials"]}
    for t in trials:
        for k in ("success", "sse", "attempts", "makespan"):
            assert again[t["case"]][k] == t[k], (t["case"], k)


def test_a_timeout_names_the_endpoint_and_writes_nothing(server, tmp_path):
    out = tmp_path / "p.yaml"
    r = osdag(server.url, "plan", INSTR, "--scene", SCENE1, "-b", "openai", "-m", "gemma",
              "--timeout", "0.3", "--max-tokens", "16", "-o", out, cwd=tmp_path)
    assert r.returncode == 1
    assert f"osdag: {server.url} did not answer within 0.3 s" in r.stderr
    assert not out.exists()
    server.wait_idle()  # the abandoned request still runs to its 16 tokens


def test_a_wrong_model_name_is_refused_by_the_client(server, tmp_path):
    # what is real: this server answers any model name, with the one model it has
    body = {"model": "nosuch", "messages": [{"role": "user", "content": "Hi"}], "max_tokens": 1}
    req = urllib.request.Request(server.url + "/chat/completions", data=json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=120) as resp:
        assert resp.status == 200 and json.loads(resp.read())["model"] == "nosuch"
    # so the client checks the server's model list first
    out = tmp_path / "p.yaml"
    r = osdag(server.url, "plan", INSTR, "--scene", SCENE1, "-b", "openai", "-m", "nosuch", "-o", out,
              cwd=tmp_path)
    assert r.returncode == 1
    assert f"osdag: {server.url} has no model 'nosuch' (it serves: gemma)" in r.stderr
    assert not out.exists()


def test_a_server_that_dies_mid_request(gguf, tmp_path):
    srv = Server(gguf, tmp_path / "dying.log")
    try:
        srv.wait_ready()
        out = tmp_path / "p.yaml"
        env = _env(OSDAG_LLM_CONFIG="", OPENAI_BASE_URL=srv.url, OPENAI_API_KEY="x")
        cpu0 = srv.cpu_seconds()
        cli = subprocess.Popen(
            [sys.executable, "-m", "osdag", "plan", INSTR, "--scene", str(SCENE1), "-b", "openai",
             "-m", "gemma", "--max-tokens", "200", "-o", str(out)],
            cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            stdin=subprocess.DEVNULL)
        try:
            # once the server is busy writing the answer (its CPU time climbs), kill it
            deadline = time.monotonic() + 120
            while srv.cpu_seconds() - cpu0 < 1.0:
                assert cli.poll() is None, "the plan finished before the server could be killed"
                assert time.monotonic() < deadline, "the server never got busy"
                time.sleep(0.05)
            srv.proc.kill()
            _stdout, stderr = cli.communicate(timeout=60)
        finally:
            if cli.poll() is None:
                cli.kill()
                cli.wait(10)
        assert srv.proc.wait(10) == -signal.SIGKILL
        assert cli.returncode == 1, stderr
        assert (f"osdag: {srv.url} closed the connection before it answered "
                f"(did the server stop or crash?)") in stderr
        assert "Traceback" not in stderr and not out.exists()
    finally:
        srv.stop()


def test_the_launcher_turns_extra_buffer_types_off_and_teaches_its_options(tmp_path):
    import llama_cpp.llama_cpp as lc

    from osdag.llm.serve import extra_bufts

    before = lc.llama_model_default_params
    try:
        assert before().use_extra_bufts is True  # llama.cpp's default
        extra_bufts(False)
        extra_bufts(False)  # wraps the original once, not the wrapper
        assert lc.llama_model_default_params().use_extra_bufts is False
        assert lc.llama_model_default_params._osdag_base is before
        extra_bufts(True)
        assert lc.llama_model_default_params().use_extra_bufts is True
    finally:
        lc.llama_model_default_params = before
    r = subprocess.run([sys.executable, "-m", "osdag.llm.serve", "--help"], capture_output=True, text=True,
                       env=_env(HOME=str(tmp_path)), timeout=120, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr
    assert "--use_extra_bufts" in r.stdout and "--model_alias" in r.stdout and "--n_ctx" in r.stdout
    assert not (tmp_path / ".cache").exists()  # --help assembles no model
