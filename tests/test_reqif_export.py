"""``reqif_export``: the requirements table as ReqIF, read back with the ``reqif`` parser.

The expected values come from :func:`gyroreq.report.requirements.requirement_rows`, the
rows ``--format reqs`` writes; the ReqIF is parsed back and looked up through the bundle's
lookup (spec-object type, attribute definitions by their refs), never through the export's
own identifiers.
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import pytest
from conftest import ROOT

from gyroreq.analyses.reporting import build_report
from gyroreq.errors import InputError
from gyroreq.inputs.spec import load_spec
from gyroreq.report.reqif_export import reqif_bundle, reqif_text, write_reqif
from gyroreq.report.requirements import requirement_rows

reqif = pytest.importorskip("reqif")
ReqIFParser = pytest.importorskip("reqif.parser").ReqIFParser

SPECS = ("balanced.yaml", "north-finder.yaml")
CREATED = "2024-05-01T12:00:00Z"
CHECKED = ("id", "shall", "value", "unit", "statistic", "verification", "spec_sha256")


@pytest.fixture(scope="module")
def documents() -> dict[str, dict]:
    return {name: build_report(load_spec(ROOT / "specs" / name)).document for name in SPECS}


def _parsed(document: dict, path: Path, created: str = CREATED):
    write_reqif(document, path, created=created)
    return ReqIFParser.parse(str(path))


def _objects_in_order(bundle) -> list:
    """The spec objects the (single) specification's hierarchy lists, in its order."""
    specifications = bundle.core_content.req_if_content.specifications
    assert len(specifications) == 1
    refs = [h.spec_object for h in bundle.iterate_specification_hierarchy(specifications[0])]
    return [bundle.lookup.get_spec_object_by_ref(ref) for ref in refs]


def _values(bundle, spec_object) -> dict[str, str]:
    """The object's attribute values keyed by their definitions' LONG-NAMEs (the columns)."""
    spec_type = bundle.lookup.get_spec_type_by_ref(spec_object.spec_object_type)
    names = {d.identifier: d.long_name for d in spec_type.attribute_definitions}
    return {names[a.definition_ref]: a.value for a in spec_object.attributes}


def _text(value) -> str:
    return "" if value is None else str(value)


@pytest.mark.parametrize("spec", SPECS)
def test_reqif_reads_back_with_every_row(documents, spec, tmp_path):
    document = documents[spec]
    rows = requirement_rows(document)
    assert rows, "the spec should give requirement rows"
    bundle = _parsed(document, tmp_path / "r.reqif")
    content = bundle.core_content.req_if_content

    header = bundle.req_if_header
    assert header.title == document["name"]
    assert header.creation_time == CREATED
    assert header.req_if_tool_id == document["provenance"]["tool"]
    assert document["gyroreq_version"] in header.req_if_tool_id

    assert len(content.data_types) == 1
    object_types = [t for t in content.spec_types
                    if t.__class__.__name__ == "ReqIFSpecObjectType"]
    assert [t.long_name for t in object_types] == ["gyroreq sensor requirement"]
    assert [d.long_name for d in object_types[0].attribute_definitions] == list(rows[0])
    assert {d.datatype_definition for d in object_types[0].attribute_definitions} == {
        content.data_types[0].identifier}

    assert len(content.spec_objects) == len(rows)
    assert content.specifications[0].long_name == f"gyroreq requirements: {document['name']}"
    ordered = _objects_in_order(bundle)
    assert len(ordered) == len(rows)
    for row, spec_object in zip(rows, ordered, strict=True):
        assert spec_object.identifier == row["id"]  # the row ids are XML-ID-safe already
        values = _values(bundle, spec_object)
        for column in CHECKED:
            assert values[column] == _text(row[column]), (row["id"], column)
        if row["value"] != "":
            assert float(values["value"]) == row["value"]  # full precision


def test_unbounded_rows_have_an_empty_value(documents, tmp_path):
    document = documents["north-finder.yaml"]
    unbounded = [r["id"] for r in requirement_rows(document) if r["value"] == ""]
    assert unbounded, "north-finder's procedure cancels some terms"
    bundle = _parsed(document, tmp_path / "n.reqif")
    for spec_object in _objects_in_order(bundle):
        values = _values(bundle, spec_object)
        assert (values["value"] == "") == (values["id"] in unbounded)


@pytest.mark.parametrize("spec", SPECS)
def test_reqif_is_schema_valid(documents, spec, tmp_path):
    xmlschema = pytest.importorskip("xmlschema")
    path = tmp_path / "r.reqif"
    write_reqif(documents[spec], path)
    schema = Path(reqif.__file__).parent / "reqif_schema" / "reqif.xsd"
    xmlschema.XMLSchema(str(schema)).validate(str(path))


def test_exports_are_reproducible(documents, tmp_path):
    document = documents["balanced.yaml"]
    first, second, later = tmp_path / "a.reqif", tmp_path / "b.reqif", tmp_path / "c.reqif"
    write_reqif(document, first, created=CREATED)
    write_reqif(document, second, created=CREATED)
    assert first.read_bytes() == second.read_bytes()
    assert first.read_bytes() == reqif_text(document, created=CREATED).encode("utf-8")
    write_reqif(document, later, created="2025-01-01T00:00:00Z")
    assert later.read_bytes() != first.read_bytes()
    ids = [o.identifier for o in ReqIFParser.parse(str(later)).core_content.req_if_content.spec_objects]
    assert ids == [o.identifier for o in reqif_bundle(document).core_content.req_if_content.spec_objects]


def test_markup_characters_survive(documents, tmp_path):
    document = copy.deepcopy(documents["balanced.yaml"])
    name = 'A & B <C> "D" \'E\''
    document["name"] = name
    document["terms"][0]["name"] = "bias <of> \"it\" & 'that'"
    rows = requirement_rows(document)
    bundle = _parsed(document, tmp_path / "m.reqif")
    assert bundle.core_content.req_if_content.specifications[0].long_name.endswith(name)
    assert bundle.req_if_header.title == name.replace("<", "\uff1c")
    first = _values(bundle, _objects_in_order(bundle)[0])
    assert first["shall"] == rows[0]["shall"] and "<of>" in first["shall"]


def test_bad_created_and_missing_allocation(documents):
    with pytest.raises(ValueError, match="created"):
        reqif_text(documents["balanced.yaml"], created="yesterday")
    document = {k: v for k, v in documents["balanced.yaml"].items() if k != "allocation"}
    with pytest.raises(ValueError, match="allocation"):
        reqif_text(document)


def test_missing_package_is_an_input_error(documents, monkeypatch):
    monkeypatch.setitem(sys.modules, "reqif.models.reqif_core_content", None)
    with pytest.raises(InputError) as err:
        reqif_text(documents["balanced.yaml"])
    assert err.value.field == "--format"
    assert str(err.value) == ("--format: --format reqif needs the reqif package: "
                              "pip install 'gyroreq[reqif]'")



def test_cli_writes_reqif_that_reads_back(tmp_path, documents):
    from gyroreq.cli import main

    out = tmp_path / "balanced.reqif"
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "-o", str(out)]) == 0
    objects = ReqIFParser.parse(str(out)).core_content.req_if_content.spec_objects
    rows = requirement_rows(documents["balanced.yaml"])
    assert [o.identifier for o in objects] == [r["id"] for r in rows]
