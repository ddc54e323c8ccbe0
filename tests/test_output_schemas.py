"""The output contract: every ``--format json`` document validates against ``gyroreq schema KIND``.

Real outputs of the CLI on the bundled specs (and a few written here for the paths they do
not reach: no requirement, a latitude range, a confidence level with a guard band, an
impossible budget, no sensor values) are validated with the schema the CLI prints, and
altered documents show that the schemas reject what breaks the contract.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, get_args

import jsonschema
import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.report.output_schemas import OUTPUT_KINDS, output_schema

SPECS = ROOT / "specs"
BAD_SPEC = ROOT / "tests" / "bad_specs" / "angle-as-ratio.yaml"
CYCLONE4 = yaml.safe_load((SPECS / "cyclone4.yaml").read_text(encoding="utf-8"))

EXTRA_SPECS: dict[str, dict[str, Any]] = {
    "no-requirement": {k: v for k, v in CYCLONE4.items() if k != "requirement"},
    "latitude-range": {
        "gyroreq": 1, "name": "Cyclone-4 sensors over 0-70 deg",
        "site": {"latitude": ["0 deg", "70 deg"]},
        "alignment": {"time": "6 min", "max_tilt": "5 deg", "heading": "30 deg"},
        "requirement": {"azimuth": "0.75 deg * sec(latitude)"}, "sensors": CYCLONE4["sensors"]},
    "confidence": {**{k: v for k, v in CYCLONE4.items() if k != "model"},
                   "requirement": {"azimuth": "5 arcmin", "confidence": "95 %",
                                   "guard_band": "10 %"}},
    "impossible": {
        "gyroreq": 1, "name": "consumer MEMS", "site": {"latitude": "45 deg"},
        "alignment": {"time": "10 min"}, "requirement": {"azimuth": "3 arcmin"},
        "sensors": {"gyro": {"bias_repeatability": "0.5 deg/s"},
                    "accel": {"bias_repeatability": "20 mg"}}},
    "no-sensors": {k: v for k, v in CYCLONE4.items() if k not in ("sensors", "reference")},
}
"""Specs for the document paths the bundled ones do not reach."""

SWEEP = ["--over", "site.latitude", "--from", "0 deg", "--to", "80 deg", "--steps", "5"]
CASES: dict[str, tuple[str, list[str]]] = {
    # name: (kind, arguments; {spec}: specs/, {extra}: the specs above, {json}: a stored report)
    "report-cyclone4": ("report", ["report", "{spec}/cyclone4.yaml"]),
    "report-no-requirement": ("report", ["report", "{extra}/no-requirement.yaml"]),
    "report-balanced": ("report", ["report", "{spec}/balanced.yaml"]),
    "report-allocation": ("report", ["report", "{spec}/allocation.yaml"]),
    "report-single-axis": ("report", ["report", "{spec}/single-axis.yaml"]),
    "report-north-finder": ("report", ["report", "{spec}/north-finder.yaml"]),
    "report-solve-time": ("report", ["report", "{spec}/balanced.yaml",
                                     "--solve-for", "alignment.time"]),
    "report-solve-positions": ("report", ["report", "{spec}/north-finder.yaml",
                                          "--solve-for", "alignment.positions"]),
    "report-sensors": ("report", ["report", "{spec}/compare-45N.yaml",
                                  "--sensors", "catalogue:honeywell-hg9900"]),
    "report-gyro-partial": ("report", ["report", "{spec}/compare-45N.yaml",
                                       "--gyro", "catalogue:emcore-dsp-1760"]),
    "report-gyro-accel": ("report", ["report", "{spec}/cyclone4.yaml",
                                     "--gyro", "catalogue:emcore-dsp-1760",
                                     "--accel", "catalogue:honeywell-hg9900"]),
    "report-latitude-range": ("report", ["report", "{extra}/latitude-range.yaml"]),
    "report-confidence": ("report", ["report", "{extra}/confidence.yaml"]),
    "report-impossible": ("report", ["report", "{extra}/impossible.yaml"]),
    "report-no-sensors": ("report", ["report", "{extra}/no-sensors.yaml"]),
    "compare-45N": ("compare", ["compare", "{spec}/compare-45N.yaml"]),
    "compare-procedures": ("compare", ["compare", "{spec}/north-finder.yaml",
                                       "catalogue:honeywell-hg9900", "--procedures", "1,2,4"]),
    "simulate-cyclone4": ("simulate", ["simulate", "{spec}/cyclone4.yaml", "--runs", "20"]),
    "simulate-per-term": ("simulate", ["simulate", "{spec}/cyclone4.yaml", "--runs", "20",
                                       "--per-term"]),
    "simulate-north-finder": ("simulate", ["simulate", "{spec}/north-finder.yaml",
                                           "--runs", "20"]),
    "simulate-no-requirement": ("simulate", ["simulate", "{extra}/no-requirement.yaml",
                                             "--runs", "20"]),
    "simulate-impossible": ("simulate", ["simulate", "{extra}/impossible.yaml", "--runs", "20"]),
    "sweep-cyclone4": ("sweep", ["sweep", "{spec}/cyclone4.yaml", *SWEEP]),
    "sweep-no-requirement": ("sweep", ["sweep", "{extra}/no-requirement.yaml", *SWEEP]),
    "check-pass": ("check", ["check", "{spec}/balanced.yaml"]),
    "check-fail": ("check", ["check", "{spec}/cyclone4.yaml"]),
    "check-error-and-skip": ("check", ["check", str(BAD_SPEC), "{spec}/compare-45N.yaml",
                                       "{spec}/datasheets/honeywell-hg9900.yaml"]),
    "diff-specs": ("diff", ["diff", "{spec}/cyclone4.yaml", "{spec}/balanced.yaml"]),
    "diff-reports": ("diff", ["diff", "{json}", "{extra}/no-requirement.yaml"]),
}
"""Every JSON document validated: each command in the modes that change its keys."""



@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("outputs")
    for name, data in EXTRA_SPECS.items():
        (path / f"{name}.yaml").write_text(yaml.safe_dump(data, allow_unicode=True),
                                           encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def produce(workdir: Path) -> Callable[[str], str]:
    """The JSON text of a case, each case run once (``--format json -o FILE``)."""

    @cache
    def run(name: str) -> str:
        _, args = CASES[name]
        stored = produce_file("report-cyclone4") if "{json}" in args else ""
        out = workdir / f"{name}.json"
        argv = [a.format(spec=SPECS, extra=workdir, json=stored) for a in args]
        code = main([*argv, "--format", "json", "-o", str(out)])
        assert code in (0, 1, 2), (name, code)  # 2: the invalid spec of check-error-and-skip
        return out.read_text(encoding="utf-8")

    def produce_file(name: str) -> str:
        run(name)
        return str(workdir / f"{name}.json")

    return run


@pytest.fixture(scope="module")
def schemas(workdir: Path) -> dict[str, dict[str, Any]]:
    """``gyroreq schema KIND -o FILE`` for every kind, read back."""
    out = {}
    for kind in OUTPUT_KINDS:
        path = workdir / f"{kind}.schema.json"
        assert main(["schema", kind, "-o", str(path)]) == 0
        out[kind] = json.loads(path.read_text(encoding="utf-8"))
    return out


def validator(schemas: dict[str, dict[str, Any]], kind: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(schemas[kind])


def errors(schemas: dict[str, dict[str, Any]], kind: str, document: Any) -> list[str]:
    return [f"{e.json_path}: {e.message[:200]}"
            for e in validator(schemas, kind).iter_errors(document)]


# --------------------------------------------------------------------------- the schemas

@pytest.mark.parametrize("kind", OUTPUT_KINDS)
def test_schema_is_a_valid_draft_2020_12_schema(schemas, kind):
    schema = schemas[kind]
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["$id"] == f"urn:gyroreq:output:{kind}"
    assert schema["title"] and schema["description"]
    assert schema["properties"]["kind"] == {"const": kind, "description": "the document kind"}
    assert schema["additionalProperties"] is False
    assert schema == output_schema(kind)


def test_schema_prints_to_stdout_as_it_writes_to_a_file(schemas, capsys):
    assert main(["schema", "simulate"]) == 0
    assert json.loads(capsys.readouterr().out) == schemas["simulate"]


def test_schema_keeps_the_input_schemas(capsys):
    from gyroreq.inputs.schema import datasheet_schema, spec_schema

    for argv, expected in ((["schema"], spec_schema()), (["schema", "spec"], spec_schema()),
                           (["schema", "--datasheet"], datasheet_schema()),
                           (["schema", "datasheet"], datasheet_schema())):
        assert main(argv) == 0
        assert json.loads(capsys.readouterr().out) == expected, argv


def test_schema_of_an_unknown_kind_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["schema", "reports"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "invalid choice: 'reports'" in err[0]
    assert main(["schema", "report", "--datasheet"]) == 2
    assert "--datasheet" in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown document kind"):
        output_schema("reports")


def test_shared_pieces_are_defined_once_and_referenced(schemas):
    for kind in ("report", "compare", "simulate", "sweep"):
        defs = schemas[kind]["$defs"]
        assert {"operating_point", "procedure", "provenance", "term_id"} <= set(defs), kind
        assert schemas[kind]["properties"]["provenance"] == {"$ref": "#/$defs/provenance"}
        text = json.dumps(schemas[kind])
        assert text.count('"earth_rate_radps": {') == 1, kind  # the operating point, once
    for kind, schema in schemas.items():  # every definition is used, every reference defined
        text = json.dumps(schema)
        for name in schema.get("$defs", {}):
            assert f'"#/$defs/{name}"' in text, (kind, name)
        for ref in set(text.split('"$ref": "')[1:]):
            assert ref.split('"')[0].removeprefix("#/$defs/") in schema["$defs"], (kind, ref)


def test_nullable_numbers_say_so(schemas):
    term = schemas["report"]["properties"]["terms"]["items"]["properties"]
    assert term["azimuth_error_arcmin"]["type"] == ["number", "null"]
    assert term["value_si"]["type"] == "number"
    assert term["unit"]["type"] == ["string", "null"] and "unit" in term["unit"]["description"]
    assert "unit" in term["tolerance_unit"]["description"]


def test_enums_are_the_codes(schemas):
    """The vocabularies the schemas list are the ones the code emits (the report layer does not
    import the model or the use cases, so the lists are written out; this keeps them equal)."""
    from gyroreq.analyses import check, diff
    from gyroreq.cli import schema as cli_schema
    from gyroreq.inputs.datasheet import GROUPS_OF_KIND
    from gyroreq.inputs.schema import SWEEPABLE_FIELDS
    from gyroreq.model import operating_point, validity
    from gyroreq.report import output_schemas
    from gyroreq.solve import allocate
    from gyroreq.terms import TERM_IDS, TERMS

    assert cli_schema.OUTPUT_KINDS == output_schemas.OUTPUT_KINDS
    assert output_schemas.CHECK_IDS == check.CHECK_IDS
    assert tuple(SWEEPABLE_FIELDS) == output_schemas.SWEEP_FIELDS
    assert (*diff.OPERATING_POINT_FIELDS, "procedure") == output_schemas.DIFF_FIELDS
    assert set(output_schemas.VERDICTS) == {k for k in diff.VERDICT_ORDER if k}
    defs = schemas["report"]["$defs"]
    op = defs["operating_point"]["properties"]
    for key, literal in (("model", operating_point.Form), ("algorithm", operating_point.Algorithm),
                         ("axes", operating_point.Axes), ("in_run", operating_point.InRunLaw),
                         ("repeatability_law", operating_point.RepeatabilityLaw),
                         ("quantization", operating_point.Quantization)):
        assert op[key]["enum"] == list(get_args(literal)), key
    assert defs["configuration"]["enum"] == list(get_args(operating_point.Configuration))
    assert defs["validity_status"]["enum"] == list(get_args(validity.Status))
    assert defs["term_id"]["enum"] == list(TERM_IDS)
    assert set(defs["term_identity"]["properties"]["group"]["enum"]) == {t.group for t in TERMS}
    report = schemas["report"]["properties"]
    assert report["allocation"]["properties"]["objective"]["enum"] == list(allocate.OBJECTIVES)
    binding = report["terms"]["items"]["properties"]["binding"]["enum"]
    assert binding == [*get_args(get_args(allocate.Binding)[0]), None]
    source = (schemas["compare"]["properties"]["candidates"]["items"]["properties"]["sources"]
              ["items"]["properties"])
    assert source["kind"]["enum"] == list(GROUPS_OF_KIND)


# --------------------------------------------------------------------------- real outputs

@pytest.mark.parametrize("name", CASES)
def test_real_output_validates(name, produce, schemas):
    kind, _ = CASES[name]
    document = json.loads(produce(name))
    assert document["kind"] == kind
    assert errors(schemas, kind, document) == []


@pytest.mark.parametrize("name", list(CASES))
def test_real_output_is_strict_json(name, produce):
    def refuse(constant: str) -> float:
        raise ValueError(f"{constant} is not JSON")

    json.loads(produce(name), parse_constant=refuse)


def test_the_cases_reach_the_optional_sections(produce):
    """The validation above covers each optional key and each nullable branch at least once."""
    doc = {name: json.loads(produce(name)) for name in CASES}
    report_keys = set().union(*(d for n, d in doc.items() if CASES[n][0] == "report"))
    assert {"allocation", "reference", "latitude_range", "readiness", "procedures"} <= report_keys
    assert doc["report-no-requirement"]["requirement"] is None
    assert doc["report-confidence"]["requirement"]["decision"] is not None
    assert doc["report-impossible"]["requirement"]["verdict"] == "impossible"
    assert doc["report-no-sensors"]["requirement"]["verdict"] == "not_assessed"
    assert doc["report-solve-positions"]["procedures"]["best"] is not None
    assert "procedures" in doc["compare-procedures"]
    assert doc["simulate-per-term"]["per_term"] is True
    assert doc["simulate-no-requirement"]["requirement"] is None
    assert doc["simulate-north-finder"]["dwell_s"] is not None
    # the report writes null where the first-order budget breaks down; so does simulate
    impossible = doc["simulate-impossible"]
    assert impossible["analytic"]["impossible"] is True
    assert impossible["analytic"]["rss_arcmin"] is None
    assert all(t["analytic_arcmin"] is None for t in impossible["terms"])
    assert doc["report-impossible"]["total"]["rss_arcmin"] is None
    statuses = {c["status"] for s in doc["check-error-and-skip"]["specs"] for c in s["checks"]}
    assert statuses == {"pass", "skip", "error"}
    assert {c["status"] for s in doc["check-fail"]["specs"] for c in s["checks"]} >= {"fail"}
    assert doc["diff-reports"]["verdict"]["new"] is None


# --------------------------------------------------------------------------- the schemas bite

def _set(path: tuple[Any, ...], value: Any) -> Callable[[dict[str, Any]], None]:
    def change(doc: dict[str, Any]) -> None:
        node = doc
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return change


def _drop(*path: Any) -> Callable[[dict[str, Any]], None]:
    def change(doc: dict[str, Any]) -> None:
        node = doc
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return change


BROKEN: dict[str, tuple[str, Callable[[dict[str, Any]], None]]] = {
    "azimuth error as a string": ("report-cyclone4",
                                  _set(("terms", 0, "azimuth_error_arcmin"), "4.2")),
    "missing required key": ("report-cyclone4", _drop("total")),
    "extra top-level key": ("report-cyclone4", _set(("elapsed_s",), 0.1)),
    "wrong kind": ("report-cyclone4", _set(("kind",), "compare")),
    "extra key in a term": ("report-cyclone4", _set(("terms", 0, "note"), "x")),
    "extra key in the operating point": ("report-cyclone4",
                                         _set(("operating_point", "simulated_heading_deg"), 0.0)),
    "unknown term id": ("report-cyclone4", _set(("terms", 0, "id"), "gyro.bias")),
    "unknown verdict": ("report-cyclone4", _set(("requirement", "verdict"), "ok")),
    "tolerance missing beside a requirement": ("report-cyclone4", _drop("terms", 0, "tolerance")),
    "allocation without a requirement": ("report-no-requirement", _set(("allocation",), {})),
    "a per-term figure without --per-term": ("simulate-cyclone4",
                                            _set(("terms", 0, "simulated_arcmin"), 1.0)),
    "a wall time that is not a number": ("simulate-cyclone4", _set(("run", "elapsed_s"), "1 s")),
    "unknown check status": ("check-fail", _set(("specs", 0, "checks", 1, "status"), "failed")),
    "a failed check without findings": ("check-fail",
                                        _set(("specs", 0, "checks", 1, "findings"), [])),
    "a verdict per point without a requirement": ("sweep-no-requirement",
                                                  _set(("points", 0, "met"), True)),
    "a compare candidate without its rank": ("compare-45N", _drop("candidates", 0, "rank")),
    "a diff verdict outside the vocabulary": ("diff-specs", _set(("verdict", "new"), "better")),
}


@pytest.mark.parametrize("what", BROKEN)
def test_schema_rejects_a_broken_document(what, produce, schemas):
    name, change = BROKEN[what]
    kind = CASES[name][0]
    document = json.loads(produce(name))
    assert errors(schemas, kind, document) == []
    broken = copy.deepcopy(document)
    change(broken)
    assert errors(schemas, kind, broken), what


def test_azimuth_error_as_a_string_is_named(produce, schemas):
    document = json.loads(produce("report-cyclone4"))
    document["terms"][3]["azimuth_error_arcmin"] = "0.4"
    assert errors(schemas, "report", document) == [
        "$.terms[3].azimuth_error_arcmin: '0.4' is not of type 'number', 'null'"]


# --------------------------------------------------------------------------- run and --reproducible

@pytest.mark.parametrize("argv", [
    ["simulate", str(SPECS / "cyclone4.yaml"), "--runs", "20"],
    ["check", str(SPECS / "balanced.yaml"), str(SPECS / "cyclone4.yaml")],
], ids=["simulate", "check"])
def test_reproducible_json_is_byte_identical(argv, capsys, schemas):
    outputs = []
    for _ in range(2):
        main([*argv, "--format", "json", "--reproducible"])
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1]
    document = json.loads(outputs[0])
    assert "run" not in document
    assert errors(schemas, document["kind"], document) == []


@pytest.mark.parametrize("name", ["simulate-cyclone4", "check-pass"])
def test_without_reproducible_the_wall_time_is_under_run(name, produce):
    run = json.loads(produce(name))["run"]
    assert isinstance(run["elapsed_s"], float) and math.isfinite(run["elapsed_s"])
    assert run["elapsed_s"] >= 0
