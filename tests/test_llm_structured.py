"""Structured output with OpenAI-compatible servers that take different parts of it.

A loopback stand-in (127.0.0.1) takes only the ways of asking it is told to, and refuses
the others the way real servers do (llama-cpp-python's server: a 500 naming the
`response_format` type; others: a 400). The client must go down the ladder, remember what
worked per endpoint (in memory and in ~/.cache/osdag), say it in provenance, send only
the portable core of the schema, and still reject answers the full schema does not allow.
The real server is in `test_llm_server.py`.
"""

from __future__ import annotations

import json
import socket
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from loopback import JSONHandler, Loopback
from osdag.cli.app import app
from osdag.llm import structured
from osdag.llm.schema import goals_schema, tasks_schema
from osdag.llm.structured import (PORTABLE, portable_schema, response_format, schema_problems,
                                  strict_ready)
from osdag.files.load import load_scene

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "examples" / "scenes"
SCENE1 = SCENES / "task1.yaml"
INSTR = "Put each cube into the bowl of the same colour."
CUBES = ("red_cube", "blue_cube", "green_cube", "yellow_cube")
GOOD = {"moves": [{"object": c, "destination": c.replace("cube", "bowl"), "after": []} for c in CUBES]}

pytestmark = pytest.mark.usefixtures("no_user_llm_settings")

#: what llama-cpp-python 0.3.38's server answers to `json_schema` (seen on loopback)
LLAMA_CPP_PYTHON_REFUSAL = (
    "1 validation error:\n  {'type': 'literal_error', 'loc': ('body', 'response_format', 'type'), "
    "'msg': \"Input should be 'text' or 'json_object'\", 'input': 'json_schema', "
    "'ctx': {'expected': \"'text' or 'json_object'\"}}")


def rung_of(body: dict) -> str:
    rf = body.get("response_format")
    if rf is None:
        return "prompt"
    if rf["type"] == "json_schema":
        return "json_schema_strict" if rf["json_schema"].get("strict") else "json_schema"
    return "json_object_schema" if "schema" in rf else "json_object"


class Picky(Loopback):
    """A chat server that takes only the rungs in `takes`; answers from `replies`.
    `models`: the ids `GET /v1/models` lists (None: no such endpoint). `status`/`message`:
    a fixed error for every chat request. `hang_up`: read the request, close the socket."""

    def __init__(self, takes, replies=(), *, models=None, style="llama-cpp-python",
                 status=None, message="", hang_up=False, finish="stop"):
        self.takes, self.replies, self.models, self.style = set(takes), list(replies), models, style
        self.status, self.message, self.hang_up, self.finish = status, message, hang_up, finish
        self.requests: list[dict] = []
        outer = self

        class H(JSONHandler):
            def do_GET(self):
                if self.path == "/v1/models" and outer.models is not None:
                    self._send(200, {"object": "list", "data": [{"id": m, "object": "model"} for m in outer.models]})
                else:
                    self._send(404, {"error": {"message": "Not Found"}})

            def do_POST(self):
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.requests.append(body)
                if outer.hang_up:
                    self.connection.shutdown(socket.SHUT_RDWR)
                    return
                if outer.status:
                    self._send(outer.status, {"error": {"message": outer.message}})
                    return
                rung = rung_of(body)
                if rung not in outer.takes:
                    if outer.style == "llama-cpp-python":
                        self._send(500, {"error": {"message": LLAMA_CPP_PYTHON_REFUSAL, "type": "internal_server_error"}})
                    else:
                        self._send(400, {"error": {"message": f"Invalid parameter: 'response_format' of type "
                                                              f"'{body['response_format']['type']}' is not supported "
                                                              f"with this model.", "type": "invalid_request_error"}})
                    return
                text = outer.replies.pop(0) if outer.replies else "no more"
                text = text if isinstance(text, str) else json.dumps(text)
                self._send(200, {"id": "c1", "object": "chat.completion", "created": 0, "model": body["model"],
                                 "choices": [{"index": 0, "finish_reason": outer.finish,
                                              "message": {"role": "assistant", "content": text}}],
                                 "usage": {"prompt_tokens": 100, "completion_tokens": 20, "total_tokens": 120}})

        self._serve(H)
        self.url = f"http://127.0.0.1:{self.port}/v1"

    @property
    def rungs(self) -> list[str]:
        return [rung_of(b) for b in self.requests]


def plan(srv: Picky, out: Path, *extra: str, model: str = "m1"):
    r = CliRunner().invoke(app, ["plan", INSTR, "--scene", str(SCENE1), "-b", "openai", "-m", model,
                                 "-o", str(out), *extra],
                           env={"OSDAG_LLM_CONFIG": "", "OPENAI_BASE_URL": srv.url, "OPENAI_API_KEY": "x"})
    assert r.exception is None or isinstance(r.exception, SystemExit), r.exception
    assert "Traceback" not in r.output and "internal error" not in r.output
    return r


def new_process():
    """What a second `osdag` process would know: nothing in memory, the file on disk."""
    structured._MEMORY = None


def keywords(schema) -> set[str]:
    out = set()
    if isinstance(schema, dict):
        out |= set(schema)
        for k, v in schema.items():
            if k == "properties":
                for sub in v.values():
                    out |= keywords(sub)
            elif isinstance(v, (dict, list)):
                out |= keywords(v)
    elif isinstance(schema, list):
        for v in schema:
            out |= keywords(v)
    return out


# -- the ladder against stand-ins ------------------------------------------------------


def test_a_server_taking_json_schema_is_asked_strictly_with_the_portable_core(tmp_path):
    with Picky({"json_schema_strict", "json_schema", "json_object_schema", "prompt"}, [GOOD], models=["m1"]) as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 0, r.output
    assert srv.rungs == ["json_schema_strict"]
    sent = srv.requests[0]["response_format"]["json_schema"]
    assert sent["strict"] is True and sent["name"] == "answer"
    assert keywords(sent["schema"]) <= set(PORTABLE)  # no x-, allOf, contains, not, uniqueItems
    # the instruction names the cubes as what moves: the answer is about them alone
    assert sent["schema"]["properties"]["moves"]["items"]["properties"]["object"]["enum"] == list(CUBES)
    prov = yaml.safe_load((tmp_path / "p.yaml").read_text())["provenance"]
    assert prov["structured_output"] == "json_schema_strict"


def test_llama_cpp_python_style_server_gets_json_object_with_schema_and_it_is_remembered(tmp_path):
    with Picky({"json_object_schema", "prompt"}, [GOOD, GOOD], models=["m1"]) as srv:
        r = plan(srv, tmp_path / "a.yaml")
        assert r.exit_code == 0, r.output
        assert srv.rungs == ["json_schema_strict", "json_schema", "json_object_schema"]
        assert srv.requests[2]["response_format"]["schema"]["required"] == ["moves"]
        prov = yaml.safe_load((tmp_path / "a.yaml").read_text())["provenance"]
        assert prov["structured_output"] == "json_object_schema" and prov["attempts"] == 1
        # remembered on disk, per endpoint (base URL and model)
        memo = json.loads((Path.home() / ".cache" / "osdag" / "structured-output.json").read_text())
        assert memo["endpoints"][f"{srv.url} m1"]["mode"] == "json_object_schema"
        # a second process asks the way that worked straight away
        new_process()
        r = plan(srv, tmp_path / "b.yaml")
        assert r.exit_code == 0, r.output
        assert srv.rungs[3:] == ["json_object_schema"]


def test_a_server_taking_no_response_format_is_asked_by_the_prompt_alone(tmp_path):
    with Picky({"prompt"}, [GOOD], style="openai", models=None) as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 0, r.output
    assert srv.rungs == ["json_schema_strict", "json_schema", "json_object_schema", "prompt"]
    assert "response_format" not in srv.requests[-1]
    # the same messages on every rung: the prompt already asks for one JSON object
    assert len({json.dumps(b["messages"]) for b in srv.requests}) == 1
    assert yaml.safe_load((tmp_path / "p.yaml").read_text())["provenance"]["structured_output"] == "prompt"


def test_a_remembered_way_the_server_no_longer_takes_is_negotiated_again(tmp_path):
    mem = structured.Memory(tmp_path / "memo.json")
    schema = goals_schema(load_scene(SCENE1))
    sent = []

    def send(rf):
        sent.append(rf and rf["type"])
        if rf is not None and rf["type"] == "json_schema":
            raise RuntimeError("400: response_format json_schema is not supported")
        return "answer"

    def refused(e):
        return structured.is_refusal(400, str(e))

    mem.put("http://h/v1 m", "json_schema")  # what an earlier run found
    assert structured.Memory(mem.path).get("http://h/v1 m") == "json_schema"  # (on disk)
    # the server changed: down from the remembered rung, and the new one remembered
    assert structured.negotiate("http://h/v1 m", schema, send, refused, mem) == ("answer", "json_object_schema")
    assert sent == ["json_schema", "json_object"]
    assert structured.Memory(mem.path).get("http://h/v1 m") == "json_object_schema"
    # another model at the same address is its own endpoint: the ladder from the top
    sent.clear()
    structured.negotiate("http://h/v1 other", schema, send, refused, mem)
    assert sent == ["json_schema", "json_schema", "json_object"]  # strict, plain, json_object


def test_other_errors_are_not_taken_for_refusals(tmp_path):
    with Picky(set(), status=500, message="CUDA error: out of memory") as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 1
    assert f"osdag: {srv.url} answered 500" in r.output and "out of memory" in r.output
    assert len(srv.requests) == 1 and not (tmp_path / "p.yaml").exists()
    with Picky(set(), status=400, message="This model's maximum context length is 2048 tokens") as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 1 and "answered 400" in r.output and len(srv.requests) == 1


def test_the_memory_file_is_a_convenience(tmp_path):
    memo = Path.home() / ".cache" / "osdag" / "structured-output.json"
    memo.parent.mkdir(parents=True)
    memo.write_text("{not json")
    with Picky({"json_object_schema"}, [GOOD, GOOD]) as srv:
        r = plan(srv, tmp_path / "a.yaml")
        assert r.exit_code == 0, r.output
        assert json.loads(memo.read_text())["endpoints"][f"{srv.url} m1"]["mode"] == "json_object_schema"
        # a cache folder that cannot be written: the plan is made all the same
        memo.unlink()
        memo.parent.rmdir()
        (Path.home() / ".cache" / "osdag").write_text("a file where the folder would go")
        new_process()
        r = plan(srv, tmp_path / "b.yaml")
        assert r.exit_code == 0, r.output
        assert (tmp_path / "b.yaml").exists()


def test_an_answer_breaking_what_the_server_did_not_enforce_is_rejected_and_named(tmp_path):
    # the server takes the schema but not `x-distinct` (each object moved once): red_cube
    # goes to the blue bowl and then to the red one. The plan would reach the goal; the
    # answer breaks the contract, so it is rejected with the problem named.
    twice = {"moves": [{"object": "red_cube", "destination": "blue_bowl", "after": []}] + GOOD["moves"]}
    with Picky({"json_object_schema"}, [twice, GOOD]) as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 0, r.output
    said = 'move 1 (red_cube) and move 2 (red_cube) have the same "object" red_cube (one each)'
    assert said in r.output
    second = srv.requests[-1]["messages"][-1]["content"]
    assert said in second and said not in srv.requests[0]["messages"][-1]["content"]
    assert yaml.safe_load((tmp_path / "p.yaml").read_text())["provenance"]["attempts"] == 2


def test_a_model_the_server_does_not_list_is_refused_before_asking(tmp_path):
    with Picky({"json_schema_strict"}, [GOOD], models=["gemma", "qwen"]) as srv:
        r = plan(srv, tmp_path / "p.yaml", model="nosuch")
    assert r.exit_code == 1
    assert f"osdag: {srv.url} has no model 'nosuch' (it serves: gemma, qwen)" in r.output
    assert srv.requests == [] and not (tmp_path / "p.yaml").exists()
    with Picky({"json_schema_strict"}, [GOOD], models=["qwen2.5:latest"]) as srv:  # ollama's names
        r = plan(srv, tmp_path / "p.yaml", model="qwen2.5")
    assert r.exit_code == 0, r.output


def test_a_server_hanging_up_mid_request_and_a_cut_off_answer(tmp_path):
    with Picky({"json_schema_strict"}, hang_up=True) as srv:
        r = plan(srv, tmp_path / "p.yaml")
    assert r.exit_code == 1
    assert f"osdag: {srv.url} closed the connection before it answered" in r.output
    assert not (tmp_path / "p.yaml").exists()
    cut = json.dumps(GOOD)[:60]
    with Picky({"json_schema_strict"}, [cut], finish="length") as srv:
        r = plan(srv, tmp_path / "p.yaml", "--attempts", "1", "--max-tokens", "20")
    assert r.exit_code == 1
    assert "the answer was cut off at the token limit (max_tokens 20)" in r.output
    assert srv.requests[0]["max_tokens"] == 20 and not (tmp_path / "p.yaml").exists()


# -- the schemas -----------------------------------------------------------------------


def test_portable_core_and_strict_mode():
    sc = load_scene(SCENES / "task5.yaml")
    full = tasks_schema(sc, must=["red_cube"])
    core = portable_schema(full)
    assert keywords(core) <= set(PORTABLE)
    assert "allOf" in full["properties"]["tasks"] and "allOf" not in core["properties"]["tasks"]
    branch = core["properties"]["tasks"]["items"]["anyOf"][0]
    assert branch["properties"]["robot"] == {"type": "string", "enum": ["arm_a"]}  # was a const
    assert strict_ready(core) and strict_ready(portable_schema(goals_schema(sc)))
    assert not strict_ready({"type": "object", "properties": {"a": {"type": "string"}}, "required": ["a"]})
    assert not strict_ready({"type": "object", "properties": {"a": {}, "b": {}}, "required": ["a"],
                             "additionalProperties": False})
    assert response_format("prompt", full) is None
    assert response_format("json_object_schema", full) == {"type": "json_object", "schema": core}


def test_the_full_schema_names_what_the_portable_core_lets_through():
    sc = load_scene(SCENE1)
    full = goals_schema(sc, must=["yellow_cube"], forbid=[("red_cube", "blue_bowl")],
                        order=[("red_cube", "blue_cube")])
    import jsonschema

    partial = {"moves": [{"object": "red_cube", "destination": "blue_bowl", "after": ["red_cube", "red_cube"]},
                         {"object": "blue_cube", "destination": "blue_bowl", "after": []}]}
    jsonschema.validate(partial, portable_schema(full))  # what a grammar from the core allows
    problems = schema_problems(partial, full)
    assert problems == [
        '"moves" must include one with "object" yellow_cube',
        'move 1 (red_cube): "object" red_cube with "destination" blue_bowl is ruled out '
        "(an earlier answer was rejected for it)",
        'move 1 (red_cube): "after" names red_cube more than once',
        'move 2 (blue_cube): "after" must name red_cube (the instruction puts red_cube before blue_cube)',
        'move 1 (red_cube): "after" names its own "object" red_cube',
    ]
    assert schema_problems({"moves": []}, full)[0] == '"moves" must have at least 1 item(s), not 0'
    assert schema_problems({"moves": [{"object": "no_such_thing", "destination": "red_bowl", "after": []}]},
                           goals_schema(sc))[0].startswith('move 1 (no_such_thing): "object" is no_such_thing, not one of red_cube')
    # tasks: the branch of the robot and skill says what is wrong inside it
    sc5 = load_scene(SCENES / "task5.yaml")
    t = {"tasks": [{"id": 1, "robot": "arm_b", "action": "place", "object": "red_cube",
                    "destination": "yellow_bowl", "dependencies": []}]}
    got = schema_problems(t, tasks_schema(sc5))
    assert len(got) == 1 and got[0].startswith('task 1 (red_cube): "destination" is yellow_bowl, not one of ')
    t["tasks"][0].update(robot="arm_b", action="fly")
    assert "is not one of the allowed combinations" in schema_problems(t, tasks_schema(sc5))[0]
    t["tasks"][0].update(action="pick", destination=None, extra=1)
    assert "unexpected key(s) extra" in schema_problems(t, tasks_schema(sc5))[0]


@pytest.mark.parametrize("scene", ["task1", "task2", "task3", "task4", "task5"])
def test_the_embedded_decoder_writes_only_what_the_check_accepts(scene):
    # a second method: the choice decoder keeps every constraint by construction, so the
    # check must accept each answer it writes (whatever the stand-in model prefers)
    pytest.importorskip("numpy")
    from test_llm_decode import FakeLlama

    from osdag.llm.decode import ChoiceDecoder

    sc = load_scene(SCENES / f"{scene}.yaml")
    for seed in range(3):
        movable = goals_schema(sc)["properties"]["moves"]["items"]["properties"]["object"]["enum"]
        for schema in (goals_schema(sc), tasks_schema(sc), tasks_schema(sc, must=[movable[0]]),
                       goals_schema(sc, must=[movable[0]], order=[(movable[-1], movable[0])])):
            text = ChoiceDecoder(FakeLlama(seed), temperature=1.0, seed=seed, max_tokens=4000).run([1, 2], schema)
            assert schema_problems(json.loads(text), schema) == [], text
