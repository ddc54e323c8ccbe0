"""``gyroreq check``: spec-consistency checks for CI, run per spec file.

Checks (ids are stable, used in output and in ``check.skip``):

``valid``
    the spec parses and validates (schema, units, ranges);
``requirement``
    the spec's own sensor values meet its requirement;
``balance``
    no given term is tighter than its balanced tolerance by more than a factor K
    (``check.max_overspec``, default 10): the paper's finding was requirements
    tightened tens to hundreds of times beyond need;
``candidates``
    every candidate datasheet of the spec meets the requirement (only when
    ``check.candidates_must_meet`` is true);
``report``
    a stored report (``--report FILE`` or ``check.report``) equals a fresh render.

Any check but ``valid`` can be switched off in the spec with a reason:
``check: {skip: {balance: "accepted for heritage reasons, see ADR-12"}}``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from gyroreq.errors import InputError
from gyroreq.inputfiles import record as record_input
from gyroreq.number_format import format_number
from gyroreq.terms import TERM_IDS

CHECK_IDS = ("valid", "requirement", "balance", "candidates", "report")
DEFAULT_MAX_OVERSPEC = 10.0

Status = Literal["pass", "fail", "skip", "error"]


@dataclass(frozen=True)
class Finding:
    """One problem, located at a line of a file."""

    file: str
    line: int | None
    check: str
    message: str
    term: str | None = None


@dataclass
class CheckOutcome:
    """The result of one check on one spec."""

    file: str
    check: str
    status: Status
    findings: list[Finding] = field(default_factory=list)
    reason: str | None = None  # why skipped
    seconds: float = 0.0


@dataclass(frozen=True)
class CheckSettings:
    """The spec's ``check`` section."""

    max_overspec: float = DEFAULT_MAX_OVERSPEC
    candidates_must_meet: bool = False
    skip: dict[str, str] = field(default_factory=dict)
    report: str | None = None
    report_lang: str = "en"


def settings_of(raw: dict[str, Any]) -> CheckSettings:
    """Read the (already schema-validated) ``check`` section of a spec."""
    section = raw.get("check") or {}
    report = section.get("report")
    if isinstance(report, dict):
        report_path, lang = report.get("path"), report.get("lang", "en")
    else:
        report_path, lang = report, "en"
    return CheckSettings(max_overspec=float(section.get("max_overspec", DEFAULT_MAX_OVERSPEC)),
                         candidates_must_meet=bool(section.get("candidates_must_meet", False)),
                         skip=dict(section.get("skip") or {}), report=report_path, report_lang=lang)


def overspecified_terms(tolerances_si: Iterable[float], values_si: Iterable[float],
                        max_factor: float) -> list[tuple[int, float]]:
    """(index, factor) of terms whose value is tighter than the tolerance by more than ``max_factor``.

    factor = tolerance / value; terms with a zero value or no finite tolerance are not
    judged (a zero error cannot be over-specified by a finite factor).
    """
    out = []
    for i, (tol, value) in enumerate(zip(tolerances_si, values_si, strict=True)):
        if value > 0 and math.isfinite(tol) and tol / value > max_factor:
            out.append((i, tol / value))
    return out


# ------------------------------------------------------------------------------- the checks

CheckFunction = Callable[[Any, CheckSettings, str | None], list[Finding] | str]
"""(spec, settings, report file) → findings (empty: pass) or a reason to skip."""


def _check_requirement(spec: Any, settings: CheckSettings, report_file: str | None) -> list[Finding] | str:
    from gyroreq.analyses.budget import compute_budget
    from gyroreq.number_format import ARCMIN

    if spec.requirement is None:
        return "the spec has no requirement"
    result = compute_budget(spec)
    if result.met:
        return []
    req = spec.requirement
    where = spec.lines.get("requirement.azimuth")
    if result.verdict == "not_assessed":
        return [Finding(spec.file, where, "requirement",
                        "no sensor values to verify the requirement against")]
    if result.verdict == "impossible":
        return [Finding(spec.file, where, "requirement", result.validity_reason or "impossible")]
    dominant = max(result.terms, key=lambda t: t.azimuth_error)
    return [Finding(spec.file, spec.lines.get("requirement.azimuth"), "requirement",
                    f"the spec's sensors give {format_number(result.total / ARCMIN)}′ "
                    f"({req.combine.upper()}, {req.sigma:g}σ) > {format_number(req.azimuth / ARCMIN)}′ "
                    f"required; dominant term {dominant.id} "
                    f"({format_number(dominant.azimuth_error / ARCMIN)}′)")]


def _check_balance(spec: Any, settings: CheckSettings, report_file: str | None) -> list[Finding] | str:
    from gyroreq.errors import InfeasibleError
    from gyroreq.solve.inverse import compute_allocation

    if spec.requirement is None:
        return "the spec has no requirement to balance against"
    try:
        allocation = compute_allocation(spec)
    except InfeasibleError as err:
        return [Finding(spec.file, spec.lines.get("requirement.azimuth"), "balance", str(err))]
    tolerances = [t.tolerance_si for t in allocation.terms]
    values = dict(zip(TERM_IDS, spec.values_si(), strict=True))
    findings = []
    for i, factor in overspecified_terms(tolerances, [values[t.id] for t in allocation.terms],
                                         settings.max_overspec):
        term_id = allocation.terms[i].id
        given = spec.sensors[term_id]
        findings.append(Finding(
            spec.file, given.line, "balance",
            f"{term_id} = {given.value:g} {given.unit} is {format_number(factor)}× tighter than its "
            f"balanced tolerance {format_number(allocation.terms[i].tolerance)} {allocation.terms[i].unit} "
            f"(limit {settings.max_overspec:g}×)", term=term_id))
    return findings


def _check_candidates(spec: Any, settings: CheckSettings, report_file: str | None) -> list[Finding] | str:
    if not settings.candidates_must_meet:
        return "check.candidates_must_meet is not set"
    if not spec.raw.get("candidates"):
        return "the spec lists no candidates"
    from gyroreq.analyses.compare import compare_spec_candidates

    findings = []
    for cand in compare_spec_candidates(spec):
        if cand.met and cand.missing_terms:
            findings.append(Finding(spec.file, cand.line, "candidates",
                                    f"candidate {cand.name} meets the requirement only on the terms "
                                    f"its datasheets state (met (partial)): "
                                    f"{', '.join(cand.missing_terms)} not given"))
        elif not cand.met:
            findings.append(Finding(spec.file, cand.line, "candidates",
                                    f"candidate {cand.name} gives {format_number(cand.total_arcmin)}′: "
                                    f"misses the requirement by {format_number(-cand.margin_arcmin)}′ "
                                    f"(dominant {cand.dominant_term})"))
    return findings


def _check_report(spec: Any, settings: CheckSettings, report_file: str | None) -> list[Finding] | str:
    path = report_file or settings.report
    if path is None:
        return "no stored report given (--report FILE or check.report)"
    stored = Path(path)
    if report_file is None and spec.file is not None:
        stored = Path(spec.file).parent / path
    if stored.is_dir():
        return [Finding(str(stored), None, "report", "stored report is a directory, expected a file")]
    if not stored.is_file():
        return [Finding(str(stored), None, "report", "stored report not found")]
    fresh = fresh_report(spec, stored, settings.report_lang)
    try:
        text = stored.read_text(encoding="utf-8")
        record_input(stored, "stored report")
    except UnicodeDecodeError as exc:  # cannot equal a fresh (UTF-8) render: stale
        return [Finding(str(stored), None, "report",
                        f"stale: not UTF-8 text (byte {exc.start}); regenerate it with -o {stored}")]
    except OSError as exc:
        raise InputError(f"cannot read the stored report ({exc.strerror})", file=str(stored),
                         field="--report") from None
    if text == fresh:
        return []
    return [Finding(str(stored), _first_difference(text, fresh), "report",
                    f"stale: differs from a fresh `gyroreq report {spec.file}` (regenerate it with "
                    f"-o {stored})")]


def fresh_report(spec: Any, stored: Path, lang: str = "en") -> str:
    """A fresh render of ``spec`` in the stored report's format (by its suffix)."""
    from gyroreq.analyses.reporting import build_report, needs_curves
    from gyroreq.report.formats import SUFFIX_FORMATS
    from gyroreq.report.render import render

    fmt = SUFFIX_FORMATS.get(stored.suffix.lower())
    if fmt is None:
        raise InputError(f"cannot tell the report format from the suffix {stored.suffix!r}",
                         file=str(stored), field="--report")
    report = build_report(spec, with_curves=needs_curves(fmt))
    return render(report.document, fmt, lang=lang)


def _first_difference(a: str, b: str) -> int:
    for n, (x, y) in enumerate(zip(a.splitlines(), b.splitlines(), strict=False), start=1):
        if x != y:
            return n
    return min(len(a.splitlines()), len(b.splitlines())) + 1


CHECKS: dict[str, CheckFunction] = {
    "requirement": _check_requirement,
    "balance": _check_balance,
    "candidates": _check_candidates,
    "report": _check_report,
}


NOT_A_SPEC = "a datasheet, not a spec"
"""Why the checks after ``valid`` are skipped for a datasheet file."""


def _error_finding(path: str, check_id: str, err: InputError) -> Finding:
    """An input error met by a check, as its finding (at the error's file, else the spec's)."""
    return Finding(err.file or path, err.line, check_id,
                   f"{err.field}: {err.message}" if err.field else err.message)


def _invalid(path: str, err: InputError, reason: str) -> list[CheckOutcome]:
    outcome = CheckOutcome(path, "valid", "error", [_error_finding(path, "valid", err)])
    return [outcome, *(CheckOutcome(path, cid, "skip", reason=reason) for cid in CHECKS)]


def _check_datasheet(path: str, name: str, start: float) -> list[CheckOutcome]:
    """A datasheet file (top-level ``gyroreq_datasheet``): ``valid`` only, by its own loader
    (``name``: how the outcomes name the file)."""
    from gyroreq.inputs.datasheet import load_datasheet

    try:
        load_datasheet(path)
    except InputError as err:
        return _invalid(name, err, "the datasheet is not valid")
    return [CheckOutcome(name, "valid", "pass", seconds=time.perf_counter() - start),
            *(CheckOutcome(name, cid, "skip", reason=NOT_A_SPEC) for cid in CHECKS)]


def check_spec(path: str, *, report_file: str | None = None,
               overrides: Sequence[str] = ()) -> list[CheckOutcome]:
    """Run every check on the spec at ``path`` (with ``--set`` what-ifs ``overrides``); an
    invalid spec fails ``valid`` and skips the rest.

    A datasheet file (a top-level ``gyroreq_datasheet`` key and no ``gyroreq`` key) is
    validated as a datasheet under ``valid``, its other checks skipped; a YAML file with
    neither key is not valid.
    """
    from gyroreq.inputs.spec import spec_from_source
    from gyroreq.inputs.yamlio import display_name, load_source

    name = display_name(path)
    start = time.perf_counter()
    try:
        raw, lines, file = load_source(path, file=None, what="spec")
        if "gyroreq" not in raw:
            if "gyroreq_datasheet" in raw:
                return _check_datasheet(path, name, start)
            raise InputError("missing required key 'gyroreq' (e.g. gyroreq: 1): neither a spec "
                             "nor a datasheet (top-level 'gyroreq_datasheet: 1')",
                             file=file, field="gyroreq", line=lines.get(""))
        spec = spec_from_source(raw, lines, file, overrides)
    except InputError as err:
        return _invalid(name, err, "the spec is not valid")
    outcomes = [CheckOutcome(name, "valid", "pass", seconds=time.perf_counter() - start)]
    settings = settings_of(spec.raw)
    for check_id, function in CHECKS.items():
        start = time.perf_counter()
        if check_id in settings.skip:
            outcomes.append(CheckOutcome(name, check_id, "skip",
                                         reason=f"switched off in the spec: {settings.skip[check_id]}"))
            continue
        try:
            result = function(spec, settings, report_file)
        except InputError as err:
            outcomes.append(CheckOutcome(name, check_id, "error",
                                         [_error_finding(name, check_id, err)],
                                         seconds=time.perf_counter() - start))
            continue
        elapsed = time.perf_counter() - start
        if isinstance(result, str):
            outcomes.append(CheckOutcome(name, check_id, "skip", reason=result, seconds=elapsed))
        else:
            outcomes.append(CheckOutcome(name, check_id, "fail" if result else "pass", result,
                                         seconds=elapsed))
    return outcomes


def exit_code(outcomes: Iterable[CheckOutcome]) -> int:
    """2 if any input was invalid, else 1 if any check failed, else 0."""
    statuses = {o.status for o in outcomes}
    if "error" in statuses:
        return 2
    return 1 if "fail" in statuses else 0
