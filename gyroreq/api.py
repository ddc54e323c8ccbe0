"""The Python API: every command as a function returning a labelled result with a DataFrame.

Each function takes a spec as a :class:`~gyroreq.inputs.spec.Spec`, a YAML path or a
mapping (``set=`` takes ``FIELD=VALUE`` what-ifs as on the command line) and returns a
:class:`Result`: ``kind``, the JSON ``document`` the CLI renders (the contract), and
``table``, a pandas DataFrame of its main table whose ``attrs`` carry the statistical level,
the operating point and the totals; unit columns sit next to the values they qualify.
pandas is imported only here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from gyroreq.inputs.spec import Spec, load_spec

if TYPE_CHECKING:
    import pandas as pd

    from gyroreq.inputs.datasheet import Datasheet

SpecLike = Spec | str | Mapping[str, Any]


@dataclass(frozen=True)
class Result:
    """A command's answer: its JSON document and its main table (ids, values, units)."""

    kind: str
    document: dict[str, Any]
    table: pd.DataFrame
    extra: dict[str, Any] = field(default_factory=dict)
    """Further tables or objects (e.g. ``procedures`` of a report, ``datasheet``)."""

    @property
    def met(self) -> bool | None:
        """Whether the requirement is met (None: no requirement, or not applicable)."""
        req = self.document.get("requirement")
        return req.get("met") if isinstance(req, dict) else None


def _spec(spec: SpecLike, overrides: Sequence[str] = ()) -> Spec:
    if isinstance(spec, Spec) and not overrides:
        return spec
    return load_spec(spec, overrides=overrides)


def _frame(rows: Sequence[dict[str, Any]], index: str | None, attrs: dict[str, Any]) -> pd.DataFrame:
    import pandas as pd

    df = pd.DataFrame(list(rows))
    if index is not None and index in df.columns:
        df = df.set_index(index, drop=False)
    df.attrs.update(attrs)
    return df


def _attrs(document: dict[str, Any], *skip: str) -> dict[str, Any]:
    return {k: v for k, v in document.items() if k not in skip}


def budget(spec: SpecLike) -> pd.DataFrame:
    """The direct budget as a DataFrame (one row per term, the JSON's columns; the
    operating point, the totals and the requirement in ``df.attrs``)."""
    from gyroreq.analyses.budget import compute_budget
    from gyroreq.report.budget_document import budget_document

    doc = budget_document(compute_budget(_spec(spec)))
    return _frame(doc["terms"], "id", _attrs(doc, "terms"))


def report(spec: SpecLike, *, set: Sequence[str] = (), solve_for: str | None = None) -> Result:
    """``gyroreq report``: budget, balanced tolerances, readiness or procedures."""
    from gyroreq.analyses.reporting import build_report

    doc = build_report(_spec(spec, set), solve_for=solve_for).document
    extra: dict[str, Any] = {}
    if "procedures" in doc:
        extra["procedures"] = _frame([{**r["procedure"], "readiness_s": r["readiness_s"],
                                       "feasible": r["feasible"], "limit_arcmin": r["limit_arcmin"],
                                       "unavailable": r["unavailable"]}
                                      for r in doc["procedures"]["rows"]], "name", {})
    return Result("report", doc, _frame(doc["terms"], "id", _attrs(doc, "terms")), extra)


def allocate(spec: SpecLike, *, set: Sequence[str] = ()) -> Result:
    """The balanced tolerances of a spec with a requirement: one row per allocated term
    (``tolerance`` in ``tolerance_unit`` at the requirement's level, ``tolerance_si``,
    ``contribution_arcmin``, ``ratio``, ``binding``)."""
    from gyroreq.errors import InputError

    result = report(spec, set=set)
    if "allocation" not in result.document:
        raise InputError("allocate needs a requirement (e.g. requirement: {azimuth: 3 arcmin})",
                         field="requirement")
    rows = [t for t in result.document["terms"] if "tolerance_si" in t]
    columns = ("id", "tolerance", "tolerance_unit", "tolerance_si", "si_unit",
               "contribution_arcmin", "ratio", "single_term_tolerance", "binding")
    table = _frame([{k: t.get(k) for k in columns} for t in rows], "id",
                   _attrs(result.document, "terms"))
    return Result("allocation", result.document, table)


def compare(spec: SpecLike, datasheets: Sequence[str] = (), *, set: Sequence[str] = (),
            procedures: Sequence[str] | None = None) -> Result:
    """``gyroreq compare``: candidates (the spec's ``candidates`` when no paths are given)
    ranked by margin, or under each of ``procedures`` ranked by their best."""
    from gyroreq.analyses.compare import candidates_from_paths, candidates_from_spec
    from gyroreq.analyses.compare import compare as run_compare
    from gyroreq.report.compare_document import compare_document, procedure_comparison_document
    from gyroreq.report.render import compare_csv_row

    s = _spec(spec, set)
    candidates = candidates_from_paths(list(datasheets), []) if datasheets else \
        candidates_from_spec(s)
    extra: dict[str, Any] = {}
    if procedures:
        from gyroreq.analyses.compare_procedures import compare_procedures

        comparison = compare_procedures(s, candidates, list(procedures))
        base = next(r for r in comparison.results if r is not None)
        doc = compare_document(base)
        doc["procedures"] = procedure_comparison_document(comparison)
        extra["procedures"] = _frame(
            [{"name": c["name"], "best": c["best"],
              **{f"{n}_total_arcmin": (r or {}).get("total_arcmin")
                 for n, r in zip(doc["procedures"]["names"], c["rows"], strict=True)}}
             for c in doc["procedures"]["ranking"]], "name", {})
    else:
        doc = compare_document(run_compare(s, candidates))
    table = _frame([compare_csv_row(c) for c in doc["candidates"]], "name",
                   _attrs(doc, "candidates"))
    return Result("compare", doc, table, extra)


def sweep(spec: SpecLike, over: str, start: str, stop: str, steps: int = 17, *,
          log: bool = False, set: Sequence[str] = ()) -> Result:
    """``gyroreq sweep``: the budget at each value of one operating-point field
    (``start``/``stop`` with units, e.g. ``'1 min'``)."""
    from gyroreq.analyses.sweep import SWEEPABLE, run_sweep
    from gyroreq.inputs.units import to_si
    from gyroreq.report.render import sweep_csv_row
    from gyroreq.report.sweep_document import sweep_document

    _, dimension, unit = SWEEPABLE[over]
    lo, _ = to_si(start, dimension, field="start", example=f"1 {unit}")
    hi, _ = to_si(stop, dimension, field="stop", example=f"1 {unit}")
    doc = sweep_document(run_sweep(_spec(spec, set), over, lo, hi, steps, log))
    table = _frame([sweep_csv_row(p, doc["field"], doc["unit"]) for p in doc["points"]], None,
                   _attrs(doc, "points"))
    return Result("sweep", doc, table)


def simulate(spec: SpecLike, runs: int = 1000, seed: int = 0, *, rate_hz: float | None = None,
             per_term: bool = False, set: Sequence[str] = ()) -> Result:
    """``gyroreq simulate``: the time-domain Monte Carlo beside the analytic budget; one row
    per term (simulated and analytic σ, their ratio, with intervals)."""
    from gyroreq.analyses.simulate import simulate_spec
    from gyroreq.report.simulation_document import simulation_document

    doc = simulation_document(simulate_spec(_spec(spec, set), runs, seed, rate_hz,
                                            per_term=per_term))
    doc.pop("run", None)  # the wall time: the same inputs give the same result
    return Result("simulate", doc, _frame(doc["terms"], "id", _attrs(doc, "terms", "histogram")))


def diff(old: str, new: str) -> Result:
    """``gyroreq diff``: what changed between two specs or two JSON reports; one row per
    changed term (old and new value, ΔA and tolerance)."""
    from gyroreq.analyses.diff import diff_documents, load_side

    doc = diff_documents(load_side(old), load_side(new), old_name=old, new_name=new)
    return Result("diff", doc, _frame(doc["terms"], "id", _attrs(doc, "terms")))


def load_datasheet(path: str | Mapping[str, Any]) -> Result:
    """A vendor datasheet, validated and converted: one row per stated term (value and unit as
    published, statistic, level, kind, conversion factor, SI values); the
    :class:`~gyroreq.inputs.datasheet.Datasheet` in ``extra['datasheet']``."""
    from gyroreq.inputs.datasheet import load_datasheet as _load

    sheet: Datasheet = _load(path)
    rows = [{"id": v.term_id, "value": v.value, "unit": v.unit, "as_published": v.as_published,
             "statistic": v.statistic, "level": v.level, "kind": v.kind, "factor": v.factor,
             "value_si": v.value_si, "term_si": v.term_si, "evidence": v.evidence,
             "condition": v.condition} for v in sheet.values.values()]
    doc = {"kind": "datasheet", "vendor": sheet.vendor, "model": sheet.model,
           "technology": sheet.technology, "grade": sheet.grade, "file": sheet.file,
           "warnings": list(sheet.warnings)}
    return Result("datasheet", doc, _frame(rows, "id", dict(doc)), {"datasheet": sheet})
