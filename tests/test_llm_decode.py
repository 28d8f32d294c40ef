"""The choice decoder against a stand-in model (character tokens, seeded random
logits): whatever the model prefers, what comes out is JSON the schema accepts and the
decoder's own constraints hold (each object once, `after` only earlier moves, refined
must/forbid respected, sequential ids, dependencies on earlier ids)."""

from __future__ import annotations

import ctypes
import json
import random
from pathlib import Path

import jsonschema
import pytest

np = pytest.importorskip("numpy")  # comes with llama-cpp-python (the llm extra)

from osdag.llm.decode import ChoiceDecoder, public_schema
from osdag.llm.schema import goals_schema, tasks_schema
from osdag.files.load import load_scene

ROOT = Path(__file__).resolve().parents[1]


pytestmark = pytest.mark.usefixtures("no_user_llm_settings")


class FakeLlama:
    """Just the llama_cpp.Llama surface the decoder uses."""

    def __init__(self, seed: int):
        self.seed = seed
        self.input_ids = np.zeros(8192, dtype=np.intc)
        self.n_tokens = 0
        self.evals = 0
        self.starts: list[int] = []
        self._buf = (ctypes.c_float * 256)()
        outer = self

        class Ctx:
            def get_logits(self):
                return ctypes.cast(outer._buf, ctypes.POINTER(ctypes.c_float))

        self._ctx = Ctx()

    def n_vocab(self):
        return 256

    def n_ctx(self):
        return 8192

    def tokenize(self, text: bytes, add_bos=True, special=False):
        return list(text)

    def reset(self):
        self.n_tokens = 0

    def eval(self, tokens):
        self.evals += 1
        self.starts.append(self.n_tokens)
        self.input_ids[self.n_tokens:self.n_tokens + len(tokens)] = tokens
        self.n_tokens += len(tokens)
        rng = random.Random(hash((self.seed, tuple(self.input_ids[: self.n_tokens].tolist()))))
        for i in range(256):
            self._buf[i] = rng.gauss(0.0, 2.0)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("i", [1, 3, 4, 5])
def test_goals_answers_keep_every_constraint(i, seed):
    sc = load_scene(ROOT / "examples" / "scenes" / f"task{i}.yaml")
    must = [sc.goal[0].object]
    forbid = [(sc.goal[0].object, d) for d in goals_schema(sc)["properties"]["moves"]["items"]
              ["properties"]["destination"]["enum"][:1] if d != sc.goal[0].inside]
    movable = goals_schema(sc)["properties"]["moves"]["items"]["properties"]["object"]["enum"]
    order = [(movable[-1], movable[0])] if len(movable) > 1 else []
    schema = goals_schema(sc, must=must, forbid=forbid, order=order)
    dec = ChoiceDecoder(FakeLlama(seed), temperature=1.0, seed=seed)
    data = json.loads(dec.run(list(b"prompt"), schema))
    jsonschema.validate(data, public_schema(schema))
    objs = [m["object"] for m in data["moves"]]
    assert len(objs) == len(set(objs))
    assert must[0] in objs
    for n, m in enumerate(data["moves"]):
        assert set(m["after"]) <= set(objs[:n])
        assert (m["object"], m["destination"]) not in set(forbid)
    for a, b in order:  # (the fake model may leave an object: null is allowed then)
        if a in objs and b in objs:
            assert objs.index(a) < objs.index(b)
            assert a in data["moves"][objs.index(b)]["after"]


@pytest.mark.parametrize("seed", range(8))
def test_tasks_answers_keep_every_constraint(seed):
    sc = load_scene(ROOT / "examples" / "scenes" / "task5.yaml")
    schema = tasks_schema(sc, must=["green_cube"])
    dec = ChoiceDecoder(FakeLlama(seed), temperature=1.0, seed=seed, max_tokens=4000)
    data = json.loads(dec.run(list(b"prompt"), schema))
    jsonschema.validate(data, public_schema(schema))
    ids = [t["id"] for t in data["tasks"]]
    assert ids == list(range(1, len(ids) + 1))
    assert all(d < t["id"] for t in data["tasks"] for d in t["dependencies"])
    assert "green_cube" in {t["object"] for t in data["tasks"]}


def test_prompt_state_is_reused():
    llm = FakeLlama(0)
    sc = load_scene(ROOT / "examples" / "scenes" / "task1.yaml")
    schema = goals_schema(sc)
    prompt = list(b"a prompt that is long enough to notice" * 4)
    ChoiceDecoder(llm, seed=1).run(prompt, schema)
    assert min(llm.starts) == 0
    llm.starts.clear()
    ChoiceDecoder(llm, seed=1).run(prompt, schema)
    # the second run re-reads none of the prompt: every evaluation starts past it
    assert min(llm.starts) >= len(prompt)


def test_greedy_is_deterministic():
    sc = load_scene(ROOT / "examples" / "scenes" / "task2.yaml")
    a = ChoiceDecoder(FakeLlama(3), temperature=0.0).run(list(b"p"), goals_schema(sc))
    b = ChoiceDecoder(FakeLlama(3), temperature=0.0).run(list(b"p"), goals_schema(sc))
    assert a == b


class NullLover(FakeLlama):
    """A model that always prefers to leave an object where it is (null)."""

    def eval(self, tokens):
        super().eval(tokens)
        self._buf[ord("n")] = 50.0


@pytest.mark.parametrize("i", [1, 3, 4, 5])
@pytest.mark.parametrize("temperature", [0.0, 1.0])
def test_goals_answer_is_never_empty(i, temperature):
    sc = load_scene(ROOT / "examples" / "scenes" / f"task{i}.yaml")
    schema = goals_schema(sc)
    data = json.loads(ChoiceDecoder(NullLover(i), temperature=temperature, seed=i).run(list(b"p"), schema))
    jsonschema.validate(data, public_schema(schema))  # minItems 1
    assert len(data["moves"]) == 1


def test_the_internals_the_decoder_reads_are_checked(monkeypatch):
    import sys
    import types

    from osdag.llm.decode import UnsupportedLlama, check_llama

    check_llama(FakeLlama(0))  # has them all

    class Older(FakeLlama):
        def __init__(self, seed):
            super().__init__(seed)
            del self.input_ids  # a release without the attribute

    with pytest.raises(UnsupportedLlama, match=r"has no Llama\.input_ids.*OSDAG_LLM_DECODER=grammar"):
        check_llama(Older(0))

    mod = types.ModuleType("llama_cpp")
    mod.__version__ = "0.4.1"
    monkeypatch.setitem(sys.modules, "llama_cpp", mod)
    Later = type("Llama", (FakeLlama,), {"__module__": "llama_cpp.llama"})
    with pytest.raises(UnsupportedLlama, match=r"supports llama-cpp-python 0\.3\.0 up to .*0\.4\.0, not 0\.4\.1"):
        check_llama(Later(0))
    mod.__version__ = "0.3.38"
    check_llama(Later(0))
