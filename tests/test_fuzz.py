"""Fuzzing the loaders: whatever the bytes, only OsdagError escapes; the fast schema
check agrees with jsonschema on every generated document."""

from __future__ import annotations

import copy
import os
import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from osdag.files.conform import conforms, unsupported_keywords
from osdag.errors import OsdagError
from osdag.files.load import load_plan, schema

from conftest import ROOT

SETTINGS = settings(max_examples=int(os.environ.get("OSDAG_FUZZ_EXAMPLES", 150)), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

scalars = st.one_of(st.none(), st.booleans(), st.integers(-5, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=12))
json_like = st.recursive(scalars, lambda c: st.one_of(st.lists(c, max_size=4),
                                                      st.dictionaries(st.text(max_size=8), c, max_size=4)),
                         max_leaves=20)

VALID = yaml.safe_load((ROOT / "plans" / "task5.yaml").read_text())
KEYS = ["osdag", "name", "scene", "tasks", "instruction", "provenance", "x-note", "bogus",
        "id", "robot", "action", "object", "destination", "dependencies", "duration"]


@st.composite
def mutated_plans(draw):
    """A valid plan with a few random edits: values replaced, keys dropped or added."""
    doc = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 4))):
        target = doc
        if draw(st.booleans()) and doc.get("tasks"):
            tasks = doc["tasks"] if isinstance(doc["tasks"], list) else None
            if tasks:
                target = tasks[draw(st.integers(0, len(tasks) - 1))]
        if not isinstance(target, dict):
            continue
        op = draw(st.sampled_from(["set", "drop", "add"]))
        key = draw(st.sampled_from(KEYS))
        if op == "drop":
            target.pop(key, None)
        else:
            target[key] = draw(json_like)
    return doc


def test_the_fast_check_covers_every_keyword_of_the_schemas():
    for kind in ("plan", "scene", "robot", "skill"):
        assert unsupported_keywords(schema(kind)) == set(), kind


@SETTINGS
@given(mutated_plans())
def test_fast_check_agrees_with_jsonschema_on_plans(doc):
    expected = jsonschema.Draft202012Validator(schema("plan")).is_valid(doc)
    assert conforms(schema("plan"), doc) == expected


@SETTINGS
@given(json_like, st.sampled_from(["plan", "scene", "robot", "skill"]))
def test_fast_check_agrees_with_jsonschema_on_anything(doc, kind):
    assert conforms(schema(kind), doc) == jsonschema.Draft202012Validator(schema(kind)).is_valid(doc)


def _only_osdag_errors(path: Path):
    try:  # the generated plans name the repository's scene from a temporary folder
        load_plan(path, allow_outside=True)
    except OsdagError as e:
        assert e.problems and all(str(p) for p in e.problems)


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes_give_only_osdag_errors(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("fz") / "plan.yaml"
    p.write_bytes(data)
    _only_osdag_errors(p)


@SETTINGS
@given(mutated_plans(), st.sampled_from([".yaml", ".json"]))
def test_mutated_plans_give_only_osdag_errors(tmp_path_factory, doc, ext):
    folder = tmp_path_factory.mktemp("fz")
    p = ROOT / "plans" / "x.yaml"  # the scene path is relative: write beside the shipped plans
    target = folder / f"plan{ext}"
    doc = dict(doc) if isinstance(doc, dict) else doc
    if isinstance(doc, dict) and isinstance(doc.get("scene"), str) and doc["scene"] == VALID["scene"]:
        doc["scene"] = str((p.parent / VALID["scene"]).resolve())
    text = json.dumps(doc, default=str) if ext == ".json" else yaml.safe_dump(doc)
    target.write_text(text)
    _only_osdag_errors(target)


@SETTINGS
@given(st.lists(st.sampled_from(list("ab:-[]{}&*!#|>'\"\n ,?%@`\\") + ["!!python/object ", "&x ", "*x ", "\n  "]),
                max_size=40).map("".join))
def test_yaml_soup_gives_only_osdag_errors(tmp_path_factory, text):
    p = tmp_path_factory.mktemp("fz") / "plan.yml"
    p.write_text(text)
    _only_osdag_errors(p)
