"""``gyroreq check`` findings as text, JSON, JUnit XML or GitHub Actions annotations."""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import TYPE_CHECKING
from xml.etree import ElementTree as ET

from gyroreq import __version__

if TYPE_CHECKING:
    from gyroreq.analyses.check import CheckOutcome, Finding

CHECK_FORMATS = ("text", "json", "junit", "github")


def _where(f: Finding) -> str:
    return f"{f.file}:{f.line}" if f.line is not None else f.file


def render_text(outcomes: Sequence[CheckOutcome]) -> str:
    """One line per finding, ``file:line: id: message``, then a summary line."""
    lines = [f"{_where(f)}: {f.check}: {f.message}" for o in outcomes for f in o.findings]
    lines.append(summary(outcomes))
    return "\n".join(lines) + "\n"


def summary(outcomes: Sequence[CheckOutcome]) -> str:
    """'N specs: P passed, F failed, E invalid, S skipped' (checks counted)."""
    count = {s: sum(o.status == s for o in outcomes) for s in ("pass", "fail", "error", "skip")}
    specs = len({o.file for o in outcomes})
    checks = "check" if count["pass"] == 1 else "checks"
    return (f"gyroreq check: {specs} spec{'s' if specs != 1 else ''}, {count['pass']} {checks} passed, "
            f"{count['fail']} failed, {count['error']} invalid, {count['skip']} skipped")


def render_json(outcomes: Sequence[CheckOutcome], exit_code: int, *,
                reproducible: bool = False) -> str:
    """{"kind": "check", "specs": [{"file", "checks": [{"id", "status", "reason",
    "findings": [...]}]}], "exit_code", "run": {"elapsed_s", "seconds": [...]}}.

    ``run`` holds the wall times (per check, in the order of ``specs``); ``reproducible``
    leaves it out, so that the same inputs give byte-identical output.
    """
    by_file: dict[str, list[CheckOutcome]] = {}
    for o in outcomes:
        by_file.setdefault(o.file, []).append(o)
    doc: dict[str, object] = {"kind": "check", "gyroreq_version": __version__, "specs": [
        {"file": file, "checks": [
            {"id": o.check, "status": o.status, "reason": o.reason,
             "findings": [{"file": f.file, "line": f.line, "message": f.message, "term": f.term}
                          for f in o.findings]} for o in group]} for file, group in by_file.items()],
        "exit_code": exit_code}
    if not reproducible:
        doc["run"] = {"elapsed_s": sum(o.seconds for o in outcomes),
                      "seconds": [{"file": o.file, "id": o.check, "seconds": o.seconds}
                                  for o in outcomes]}
    return json.dumps(doc, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def render_junit(outcomes: Sequence[CheckOutcome], *, reproducible: bool = False) -> str:
    """JUnit XML: one <testcase> per spec and check (classname = spec file, name = check id).

    ``time`` attributes (seconds) are left out when ``reproducible`` (they are optional).
    """
    def timed(seconds: float) -> dict[str, str]:
        return {} if reproducible else {"time": f"{seconds:.3f}"}

    suite = ET.Element("testsuite", {
        "name": "gyroreq check", "tests": str(len(outcomes)),
        "failures": str(sum(o.status == "fail" for o in outcomes)),
        "errors": str(sum(o.status == "error" for o in outcomes)),
        "skipped": str(sum(o.status == "skip" for o in outcomes)),
        **timed(sum(o.seconds for o in outcomes))})
    for o in outcomes:
        case = ET.SubElement(suite, "testcase", {"classname": o.file, "name": o.check,
                                                 **timed(o.seconds)})
        text = "\n".join(f"{_where(f)}: {f.message}" for f in o.findings)
        if o.status == "fail":
            ET.SubElement(case, "failure", message=o.findings[0].message, type=o.check).text = text
        elif o.status == "error":
            ET.SubElement(case, "error", message=o.findings[0].message, type=o.check).text = text
        elif o.status == "skip":
            ET.SubElement(case, "skipped", message=o.reason or "")
    root = ET.Element("testsuites")
    root.append(suite)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(outcomes: Sequence[CheckOutcome]) -> str:
    """GitHub Actions workflow commands: ``::error file=…,line=…,title=…::message``."""
    lines = []
    for o in outcomes:
        for f in o.findings:
            props = [f"file={_escape_property(f.file)}"]
            if f.line is not None:
                props.append(f"line={f.line}")
            props.append(f"title={_escape_property('gyroreq ' + f.check)}")
            lines.append(f"::error {','.join(props)}::{_escape_data(f.message)}")
    lines.append(summary(outcomes))
    return "\n".join(lines) + "\n"


RENDERERS = {"text": render_text, "github": render_github}
"""The renderers without timings (JSON and JUnit carry them unless ``reproducible``)."""


def render_check(outcomes: Sequence[CheckOutcome], fmt: str, exit_code: int, *,
                 reproducible: bool = False) -> str:
    """The findings in ``fmt``; ``exit_code`` (the command's, by the check's rule) goes in the
    JSON; ``reproducible`` drops the wall times (JSON ``run``, JUnit ``time``)."""
    if fmt == "json":
        return render_json(outcomes, exit_code, reproducible=reproducible)
    if fmt == "junit":
        return render_junit(outcomes, reproducible=reproducible)
    return RENDERERS[fmt](outcomes)
