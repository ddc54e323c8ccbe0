"""``--format reqif``: the requirements table of ``--format reqs`` as a ReqIF document.

The rows of :func:`gyroreq.report.requirements.requirement_rows`, built with the model
classes of the ``reqif`` package (strictdoc-project, the ``reqif`` extra) and written by its
unparser, never by hand. The document has

* a header: the spec's name as the title, the tool and its version as REQ-IF-TOOL-ID and
  SOURCE-TOOL-ID, and a creation time taken from the caller (``created``), so that two
  exports of the same spec are byte-identical;
* one string datatype and one spec-object type, "gyroreq sensor requirement", with one
  string attribute definition per column of the table (its LONG-NAME is the column name);
* one spec object per row, its IDENTIFIER the row id made XML-ID-safe, so a re-export
  updates the same objects in a requirements tool instead of adding new ones;
* one specification, "gyroreq requirements: NAME", whose hierarchy lists every spec object
  in the table's order (and the specification type the schema requires it to have).

Every element carries ``created`` as its LAST-CHANGE. REQ-IF-VERSION is "1.0": ReqIF 1.2
keeps the 1.0 value, which its schema fixes. Formatting only: the values are the rows'.
"""

from __future__ import annotations

import os
import re
from datetime import datetime
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any
from xml.sax.saxutils import escape

from gyroreq.errors import InputError
from gyroreq.report.output import write_atomic
from gyroreq.report.requirements import COLUMNS, requirement_rows

if TYPE_CHECKING:
    from reqif.reqif_bundle import ReqIFBundle

EXTRA_HINT = "pip install 'gyroreq[reqif]'"

DEFAULT_CREATED = "1970-01-01T00:00:00Z"
"""The creation time (and LAST-CHANGE) when none is given: fixed, so outputs are reproducible."""

REQIF_VERSION = "1.0"
"""REQ-IF-VERSION: the value the ReqIF 1.0, 1.1 and 1.2 schemas fix."""

SPEC_OBJECT_TYPE_NAME = "gyroreq sensor requirement"
"""LONG-NAME of the spec-object type of the rows."""

SPECIFICATION_TYPE_NAME = "gyroreq requirements specification"
"""LONG-NAME of the specification type (plain text: the unparser writes it unescaped)."""

MAX_LENGTH = 32000
"""MAX-LENGTH of the string datatype (the schema requires one)."""

# Identifiers of the fixed elements. Lower case, so they cannot clash with a spec object's
# (the row ids are upper case).
HEADER_ID = "gyroreq-header"
DATATYPE_ID = "gyroreq-datatype-string"
SPEC_OBJECT_TYPE_ID = "gyroreq-spec-object-type-sensor-requirement"
SPECIFICATION_TYPE_ID = "gyroreq-specification-type-requirements"
SPECIFICATION_ID = "gyroreq-specification-requirements"
ATTRIBUTE_ID_PREFIX = "gyroreq-attribute-"
HIERARCHY_ID_PREFIX = "gyroreq-hierarchy-"

_NOT_ID_CHAR = re.compile(r"[^A-Za-z0-9._-]")
_ID_START = re.compile(r"[A-Za-z_]")


def _reqif() -> SimpleNamespace:
    """The ``reqif`` classes used here, imported on first use (the package is an extra)."""
    try:
        from reqif.models.reqif_core_content import ReqIFCoreContent
        from reqif.models.reqif_data_type import ReqIFDataTypeDefinitionString
        from reqif.models.reqif_namespace_info import ReqIFNamespaceInfo
        from reqif.models.reqif_req_if_content import ReqIFReqIFContent
        from reqif.models.reqif_reqif_header import ReqIFReqIFHeader
        from reqif.models.reqif_spec_hierarchy import ReqIFSpecHierarchy
        from reqif.models.reqif_spec_object import ReqIFSpecObject, SpecObjectAttribute
        from reqif.models.reqif_spec_object_type import ReqIFSpecObjectType, SpecAttributeDefinition
        from reqif.models.reqif_specification import ReqIFSpecification
        from reqif.models.reqif_specification_type import ReqIFSpecificationType
        from reqif.models.reqif_types import SpecObjectAttributeType
        from reqif.object_lookup import ReqIFObjectLookup
        from reqif.reqif_bundle import ReqIFBundle
        from reqif.unparser import ReqIFUnparser
    except ImportError:
        raise InputError(f"--format reqif needs the reqif package: {EXTRA_HINT}",
                         field="--format") from None
    return SimpleNamespace(
        ReqIFBundle=ReqIFBundle, ReqIFCoreContent=ReqIFCoreContent,
        ReqIFDataTypeDefinitionString=ReqIFDataTypeDefinitionString,
        ReqIFNamespaceInfo=ReqIFNamespaceInfo, ReqIFObjectLookup=ReqIFObjectLookup,
        ReqIFReqIFContent=ReqIFReqIFContent, ReqIFReqIFHeader=ReqIFReqIFHeader,
        ReqIFSpecHierarchy=ReqIFSpecHierarchy, ReqIFSpecObject=ReqIFSpecObject,
        ReqIFSpecObjectType=ReqIFSpecObjectType, ReqIFSpecification=ReqIFSpecification,
        ReqIFSpecificationType=ReqIFSpecificationType, ReqIFUnparser=ReqIFUnparser,
        SpecAttributeDefinition=SpecAttributeDefinition, SpecObjectAttribute=SpecObjectAttribute,
        SpecObjectAttributeType=SpecObjectAttributeType)


def xml_id(text: str) -> str:
    """``text`` as an XML ID (an NCName): other characters become ``_``, and a leading
    character that cannot start a name gets a ``_`` before it.

    Parameters
    ----------
    text : str
        A row id, such as ``GYROREQ-GYRO-IN_RUN_BIAS`` (returned unchanged).

    Returns
    -------
    str
        The identifier: deterministic, so a re-export gives the same one.
    """
    safe = _NOT_ID_CHAR.sub("_", text)
    return safe if _ID_START.match(safe) else f"_{safe}"


def value_text(value: Any) -> str:
    """A table cell as the text of a ReqIF string value.

    Parameters
    ----------
    value : Any
        A cell of a requirement row: text, a number, or ``None``.

    Returns
    -------
    str
        Numbers in full precision (``str``, as the CSV table writes them), ``None`` as
        the empty string.
    """
    return "" if value is None else str(value)


def reqif_bundle(document: dict[str, Any], *, created: str = DEFAULT_CREATED) -> ReqIFBundle:
    """The requirements table of a report document as a ReqIF bundle (not unparsed).

    Parameters
    ----------
    document : dict
        A ``report`` document with an allocation (see
        :func:`gyroreq.report.requirements.requirement_rows`).
    created : str
        The header's CREATION-TIME and every element's LAST-CHANGE, an ISO 8601
        date-time (``xsd:dateTime``). Fixed by default so that outputs are reproducible.

    Returns
    -------
    reqif.reqif_bundle.ReqIFBundle
        The header, one string datatype, the spec-object type with one string attribute
        definition per column, one spec object per row, and one specification listing
        them in order, with its lookup filled in.

    Raises
    ------
    InputError
        The ``reqif`` package is not installed.
    ValueError
        The document has no allocation, ``created`` is not a date-time, or two rows give
        the same identifier.
    """
    r = _reqif()
    _check_created(created)
    rows = requirement_rows(document)
    name = str(document.get("name") or document.get("file") or "gyroreq report")
    tool = _tool(document)

    string_type = r.ReqIFDataTypeDefinitionString(
        identifier=DATATYPE_ID, last_change=created, long_name="gyroreq string",
        max_length=str(MAX_LENGTH))
    definitions = [
        r.SpecAttributeDefinition(
            attribute_type=r.SpecObjectAttributeType.STRING, identifier=_attribute_id(column),
            datatype_definition=DATATYPE_ID, last_change=created, long_name=column)
        for column in COLUMNS]
    object_type = r.ReqIFSpecObjectType(
        identifier=SPEC_OBJECT_TYPE_ID, last_change=created, long_name=SPEC_OBJECT_TYPE_NAME,
        attribute_definitions=definitions)
    specification_type = r.ReqIFSpecificationType(
        identifier=SPECIFICATION_TYPE_ID, last_change=created,
        long_name=SPECIFICATION_TYPE_NAME, is_self_closed=True)

    spec_objects = []
    for row in rows:
        identifier = xml_id(str(row["id"]))
        attributes = [
            r.SpecObjectAttribute(attribute_type=r.SpecObjectAttributeType.STRING,
                                  definition_ref=_attribute_id(column),
                                  value=value_text(row.get(column)))
            for column in COLUMNS]
        spec_objects.append(r.ReqIFSpecObject(
            identifier=identifier, attributes=attributes, spec_object_type=SPEC_OBJECT_TYPE_ID,
            last_change=created))
    _check_unique([o.identifier for o in spec_objects])

    hierarchy = [
        r.ReqIFSpecHierarchy(identifier=f"{HIERARCHY_ID_PREFIX}{o.identifier}",
                             spec_object=o.identifier, level=1, last_change=created)
        for o in spec_objects]
    specification = r.ReqIFSpecification(
        identifier=SPECIFICATION_ID, last_change=created,
        long_name=f"gyroreq requirements: {name}", specification_type=SPECIFICATION_TYPE_ID,
        children=hierarchy)

    # reqif 0.1.1's unparser escapes only "&" in the title and nothing in the other header
    # texts: those are escaped here, and a "<" in the title (which cannot be written through
    # it) becomes a full-width "＜". The specification's LONG-NAME keeps the exact name.
    header = r.ReqIFReqIFHeader(
        identifier=HEADER_ID,
        comment=escape(_comment(document)),
        creation_time=created,
        req_if_tool_id=escape(tool),
        req_if_version=REQIF_VERSION,
        source_tool_id=escape(tool),
        title=name.replace("<", "\uff1c"),
    )
    content = r.ReqIFReqIFContent(
        data_types=[string_type], spec_types=[object_type, specification_type],
        spec_objects=spec_objects, specifications=[specification])
    lookup = r.ReqIFObjectLookup(
        data_types_lookup={DATATYPE_ID: string_type},
        spec_types_lookup={SPEC_OBJECT_TYPE_ID: object_type,
                           SPECIFICATION_TYPE_ID: specification_type},
        spec_objects_lookup={o.identifier: o for o in spec_objects},
        spec_relations_parent_lookup={})
    return r.ReqIFBundle(
        namespace_info=r.ReqIFNamespaceInfo.create_default(), req_if_header=header,
        core_content=r.ReqIFCoreContent(req_if_content=content),
        tool_extensions_tag_exists=False, lookup=lookup, exceptions=[])


def reqif_text(document: dict[str, Any], *, created: str = DEFAULT_CREATED) -> str:
    """The ReqIF XML of the requirements table (the ``reqif`` unparser's output).

    Parameters
    ----------
    document : dict
        A ``report`` document with an allocation.
    created : str
        The creation time: see :func:`reqif_bundle`.

    Returns
    -------
    str
        The document, starting with the XML declaration (UTF-8).
    """
    bundle = reqif_bundle(document, created=created)
    return _reqif().ReqIFUnparser.unparse(bundle)


def write_reqif(document: dict[str, Any], path: str | os.PathLike[str], *,
                created: str = DEFAULT_CREATED) -> None:
    """Write the ReqIF of the requirements table to ``path`` atomically (UTF-8).

    Parameters
    ----------
    document : dict
        A ``report`` document with an allocation.
    path : str or os.PathLike
        The ``.reqif`` file; an unwritable path is an :class:`~gyroreq.errors.InputError`
        naming ``--output``.
    created : str
        The creation time: see :func:`reqif_bundle`.
    """
    write_atomic(path, reqif_text(document, created=created))


def _attribute_id(column: str) -> str:
    return xml_id(f"{ATTRIBUTE_ID_PREFIX}{column}")


def _tool(document: dict[str, Any]) -> str:
    """The tool and its version, as the provenance gives it (else the document's version)."""
    tool = document.get("provenance", {}).get("tool")
    if tool:
        return str(tool)
    version = document.get("gyroreq_version")
    if not version:
        from gyroreq import __version__ as version
    return f"gyroreq {version}"


def _comment(document: dict[str, Any]) -> str:
    provenance = document.get("provenance", {})
    parts = ["requirements table of gyroreq report --format reqs"]
    if document.get("file"):
        parts.append(f"spec {document['file']}")
    if provenance.get("spec_sha256"):
        parts.append(f"SHA-256 {provenance['spec_sha256']}")
    return "; ".join(parts)


def _check_created(created: str) -> None:
    try:
        datetime.fromisoformat(created)
    except (TypeError, ValueError):
        raise ValueError(f"created: expected an ISO 8601 date-time such as "
                         f"{DEFAULT_CREATED!r}, got {created!r}") from None
    if "T" not in created:
        raise ValueError(f"created: expected a date and a time (xsd:dateTime), got {created!r}")


def _check_unique(identifiers: list[str]) -> None:
    seen: set[str] = set()
    for identifier in identifiers:
        if identifier in seen:
            raise ValueError(f"two requirement rows give the ReqIF identifier {identifier!r}")
        seen.add(identifier)
