"""Safe YAML with line numbers, and the generated JSON Schema of the spec format."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from gyroreq.errors import InputError
from gyroreq.inputs.schema import QUANTITY_FIELDS, spec_schema
from gyroreq.inputs.yamlio import load_yaml
from gyroreq.model.earth import normal_gravity
from gyroreq.model.operating_point import REPEATABILITY_LAWS
from gyroreq.terms import TERMS

ROOT = Path(__file__).resolve().parents[1]


def test_lines_of_nested_keys_and_items() -> None:
    text = "a: 1\nb:\n  c: [x, {d: 2}]\n  e:\n    - 5\n    - 6\n"
    data, lines = load_yaml(text, file="t.yaml")
    assert data == {"a": 1, "b": {"c": ["x", {"d": 2}], "e": [5, 6]}}
    assert lines == {"": 1, "a": 1, "b": 2, "b.c": 3, "b.c[0]": 3, "b.c[1]": 3,
                     "b.c[1].d": 3, "b.e": 4, "b.e[0]": 5, "b.e[1]": 6}


def test_exponent_floats_without_dot_are_floats() -> None:
    data, _ = load_yaml("a: 1e-3\nb: -2E5\nc: 1.5\nd: 7\ne: 1e-3 m/s\nf: .5e1\n", file="t")
    assert data == {"a": 1e-3, "b": -2e5, "c": 1.5, "d": 7, "e": "1e-3 m/s", "f": 5.0}
    assert isinstance(data["d"], int)  # type: ignore[index]


def test_safe_loader_resolvers_not_modified() -> None:
    assert yaml.safe_load("a: 1e-3") == {"a": "1e-3"}


def test_path_versus_text(tmp_path: Path) -> None:
    path = tmp_path / "x.yaml"
    path.write_text("k: v\n", encoding="utf-8")
    assert load_yaml(path)[0] == {"k": "v"}
    with pytest.raises(InputError, match=r"x\.yaml: file not found"):
        load_yaml(tmp_path / "missing" / "x.yaml", file="x.yaml")


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin.yaml"
    path.write_bytes(b"name: \xe9\n")
    with pytest.raises(InputError, match="not UTF-8"):
        load_yaml(path)


def test_aliases_visited_once() -> None:
    data, lines = load_yaml("a: &x {b: 1}\nc: *x\n", file="t")
    assert data == {"a": {"b": 1}, "c": {"b": 1}}
    assert lines["a.b"] == 1 and "c.b" not in lines


def test_schema_is_valid_draft_2020_12_and_json() -> None:
    schema = spec_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert json.loads(json.dumps(schema)) == schema
    assert spec_schema() is not schema


def test_schema_lists_every_term() -> None:
    sensors = spec_schema()["properties"]["sensors"]["properties"]
    for term in TERMS:
        group, key = term.id.split(".")
        assert key in sensors[group]["properties"]
        assert f"sensors.{term.id}" in QUANTITY_FIELDS
    # and one setting beside its term: the law of indexing.repeatability
    law = sensors["indexing"]["properties"]["repeatability_law"]
    assert law["enum"] == list(REPEATABILITY_LAWS) and law["default"] == "independent"
    assert sum(len(g["properties"]) for g in sensors.values()) == len(TERMS) + 1


def test_cyclone4_validates_against_the_schema() -> None:
    data, _ = load_yaml(ROOT / "specs" / "cyclone4.yaml")
    jsonschema.validate(data, spec_schema(), cls=jsonschema.Draft202012Validator)


def test_schema_rejects_boolean_sigma() -> None:
    data, _ = load_yaml(ROOT / "specs" / "cyclone4.yaml")
    data["sensors"]["gyro"]["in_run_bias"] = {"value": 1, "unit": "deg/h",  # type: ignore[index]
                                              "sigma": True}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, spec_schema(), cls=jsonschema.Draft202012Validator)


@pytest.mark.parametrize(("deg", "expected"), [(0, 9.7803253), (45, 9.8061978),
                                               (57, 9.8167538), (90, 9.8321849)])
def test_normal_gravity(deg: float, expected: float) -> None:
    import math

    assert normal_gravity(math.radians(deg)) == pytest.approx(expected, abs=1e-7)
