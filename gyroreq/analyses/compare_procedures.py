"""``compare --procedures``: every candidate under several alignment procedures, ranked by its best.

Each procedure is the spec with only ``alignment.positions`` changed (the spec's time per
turn kept; :func:`gyroreq.solve.procedures.spec_with_procedure`), compared as
:func:`gyroreq.analyses.compare.compare` does. A candidate's best procedure is the one with
the largest margin (ties: the shorter readiness time, then fewer positions); candidates are
ranked by the margin under their best procedure.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from gyroreq.analyses.compare import Candidate, CandidateResult, CompareResult, compare
from gyroreq.analyses.executor import Executor
from gyroreq.errors import InputError
from gyroreq.inputs.spec import Spec
from gyroreq.model.procedure import NAMED_PROCEDURES, Procedure, named_procedure
from gyroreq.solve.procedures import spec_with_procedure, unavailable_reason


@dataclass(frozen=True)
class ProcedureComparison:
    """The comparison under each procedure, and per candidate its results by procedure."""

    procedures: list[Procedure]
    results: list[CompareResult | None]
    """One per procedure (None: the procedure does not apply to the spec)."""
    reasons: list[str | None]
    ranking: list[tuple[str, int]]
    """(candidate name, index of its best procedure), best candidate first."""

    def result_of(self, candidate: str, k: int) -> CandidateResult | None:
        result = self.results[k]
        if result is None:
            return None
        return next((c for c in result.candidates if c.name == candidate), None)

    @property
    def any_met(self) -> bool:
        return any(r is not None and r.any_met for r in self.results)


def parse_procedures(text: str) -> list[str]:
    """``1,2,4`` → the procedure names; an unknown name is an input error naming the option."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in NAMED_PROCEDURES]
    if not names or unknown:
        raise InputError(f"expected procedure names separated by commas among "
                         f"{', '.join(NAMED_PROCEDURES)}, got {text!r}", field="--procedures")
    return list(dict.fromkeys(names))


def _key(result: CandidateResult) -> tuple[float, float]:
    ready = result.readiness_time if result.readiness_time is not None else math.inf
    return (-result.margin if not result.impossible else math.inf, ready)


def compare_procedures(spec: Spec, candidates: Sequence[Candidate], names: Sequence[str], *,
                       executor: Executor | None = None) -> ProcedureComparison:
    """Compare ``candidates`` under each named procedure (see the module docstring); each
    procedure's candidates go to ``executor`` (:mod:`gyroreq.analyses.executor`; default:
    this machine)."""
    variants = [spec_with_procedure(spec, named_procedure(n)) for n in names]
    procedures = [v.op.procedure for v in variants]
    results: list[CompareResult | None] = []
    reasons: list[str | None] = []
    for variant, procedure in zip(variants, procedures, strict=True):
        why = unavailable_reason(spec, procedure)
        reasons.append(why)
        results.append(None if why else compare(variant, candidates, executor=executor))
    assessed = [k for k, r in enumerate(results) if r is not None]
    if not assessed:
        raise InputError("none of the procedures applies to this spec: "
                         + "; ".join(f"{p.name}: {w}" for p, w in zip(procedures, reasons,
                                                                      strict=True)),
                         file=spec.file, field="--procedures")
    names_seen = [c.name for c in results[assessed[0]].candidates]  # type: ignore[union-attr]
    best: list[tuple[str, int, tuple[float, float, int]]] = []
    for name in names_seen:
        options = []
        for k in assessed:
            result = next(c for c in results[k].candidates if c.name == name)  # type: ignore[union-attr]
            options.append((*_key(result), procedures[k].positions, k))
        margin, ready, positions, k = min(options)
        best.append((name, k, (margin, ready, positions)))
    best.sort(key=lambda item: (item[2], item[0]))
    return ProcedureComparison(procedures, results, reasons, [(n, k) for n, k, _ in best])
