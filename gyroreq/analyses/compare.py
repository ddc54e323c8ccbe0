"""Compare vendor datasheets against a spec's requirement.

Each candidate (one IMU datasheet, or the gyros of one datasheet with the
accelerometers of another) is evaluated with the spec's model at the spec's
operating point and at every scenario (``allocation.scenarios``, parsed by
:mod:`gyroreq.inputs.allocation_spec`): per-term ΔA, totals, verdict, margin, dominant term,
the shortest alignment time at which it meets the requirement, and which of its
values exceed the spec's balanced tolerances (:mod:`gyroreq.solve.allocate`) and by what
factor. Terms a datasheet does not state are not assessed:
they are listed with the budget they would have to fit into.

Pure use case: plain arrays from :mod:`gyroreq.model` and :mod:`gyroreq.analyses.budget`,
datasheets from :mod:`gyroreq.inputs.datasheet`; no templates, no CLI.
"""

from __future__ import annotations

import glob
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from gyroreq.analyses.budget import (
    ProbabilityMethod,
    probability_of_meeting,
    reading_options,
    validity_reason,
    verdict_word,
)
from gyroreq.analyses.executor import Executor, LocalExecutor
from gyroreq.errors import InfeasibleError, InputError
from gyroreq.inputs.allocation_spec import AllocationSpec, Scenario, parse_allocation
from gyroreq.inputs.catalogue import catalogue_paths, is_catalogue
from gyroreq.inputs.datasheet import Datasheet, DatasheetValue, load_datasheet
from gyroreq.inputs.spec import Spec
from gyroreq.model import ModelOptions, OperatingPoint, sensitivities, sensitivities_over_time, validity
from gyroreq.model.combination import combine_rss, combine_sum, contributions
from gyroreq.model.validity import Validity
from gyroreq.number_format import ARCMIN
from gyroreq.solve.inverse import (
    compute_allocation,
    floor_terms,
    scenario_sensitivities,
    shortest_time,
)
from gyroreq.terms import TERM_IDS, TERMS

READINESS_RANGE_S = (1.0, 1.0e7)
"""Alignment times searched for the readiness time: 1 s to about 116 days."""



# --------------------------------------------------------------------------- candidates

SENSOR_GROUPS: tuple[str, ...] = ("gyro", "accel")
"""The term groups a unit's datasheets state; the others (the turntable) are the spec's."""


@dataclass(frozen=True)
class Candidate:
    """What is compared: the datasheet supplying the gyro terms and the one supplying the
    accelerometer terms (the same sheet for an IMU; ``None`` for a group not covered)."""

    name: str
    gyro: Datasheet | None
    accel: Datasheet | None
    line: int | None = None
    """The line of the spec's ``candidates`` entry this candidate comes from, if any."""

    def sheet_for(self, group: str) -> Datasheet | None:
        return self.gyro if group == "gyro" else self.accel

    def value(self, term_id: str) -> DatasheetValue | None:
        """The published value of ``term_id``, if its group's datasheet states it."""
        sheet = self.sheet_for(term_id.split(".", 1)[0])
        return None if sheet is None else sheet.values.get(term_id)

    def values_si(self, sigma: float) -> np.ndarray:
        """The terms in SI at level ``sigma`` (TERMS order); 0 where not stated."""
        return np.array([v.at_level(sigma) if (v := self.value(t.id)) else 0.0 for t in TERMS])

    def given_mask(self) -> np.ndarray:
        return np.array([self.value(t.id) is not None for t in TERMS], dtype=bool)


def single(sheet: Datasheet, name: str | None = None, line: int | None = None) -> Candidate:
    """A candidate made of one datasheet (an IMU covers both groups; a gyro or an
    accelerometer sheet leaves the other group unassessed)."""
    return Candidate(name=name or sheet.name,
                     gyro=sheet if "gyro" in sheet.groups else None,
                     accel=sheet if "accel" in sheet.groups else None, line=line)


def pair(gyro: Datasheet, accel: Datasheet, name: str | None = None, *,
         field_gyro: str = "--gyro", field_accel: str = "--accel",
         line: int | None = None) -> Candidate:
    """The gyros of ``gyro`` with the accelerometers of ``accel``."""
    supplies(gyro, "gyro", field_gyro)
    supplies(accel, "accel", field_accel)
    if gyro is accel:
        return single(gyro, name, line)
    return Candidate(name=name or f"{gyro.name} gyros + {accel.name} accelerometers",
                     gyro=gyro, accel=accel, line=line)


def supplies(sheet: Datasheet, group: str, field: str) -> None:
    """A datasheet given for a sensor group (``--gyro``, ``--accel``) that has no sensors of
    that group is an input error naming the option."""
    if group not in sheet.groups:
        what = "gyros" if group == "gyro" else "accelerometers"
        article = "an" if sheet.kind[0] in "aeiou" else "a"
        raise InputError(f"{sheet.name} is {article} {sheet.kind} datasheet: it has no {what}",
                         file=sheet.file, field=field)


def sensor_candidate(sensors: str | None = None, gyro: str | None = None,
                     accel: str | None = None) -> Candidate | None:
    """The unit of ``report --sensors SHEET`` (one datasheet supplying every group it covers)
    or ``--gyro G`` / ``--accel A`` (either or both: the gyros of one sheet, the
    accelerometers of another); None when none is given. Each is one file or ``catalogue:NAME``
    (:func:`named_datasheet`); ``--sensors`` with ``--gyro``/``--accel`` is an input error."""
    if sensors is not None and (gyro is not None or accel is not None):
        raise InputError("give either --sensors (one datasheet for every sensor) or --gyro "
                         "and/or --accel (one per sensor group), not both", field="--sensors")
    if sensors is not None:
        return single(named_datasheet(sensors, "--sensors"))
    g = None if gyro is None else named_datasheet(gyro, "--gyro")
    a = None if accel is None else named_datasheet(accel, "--accel")
    if g is not None and a is not None:
        return pair(g, a)
    if g is not None:
        supplies(g, "gyro", "--gyro")
    if a is not None:
        supplies(a, "accel", "--accel")
    if g is None and a is None:
        return None
    return Candidate(name=" + ".join(s.name for s in (g, a) if s is not None), gyro=g, accel=a)


def named_datasheet(name: str, field: str) -> Datasheet:
    """The one datasheet a command-line option ``field`` names (a path or ``catalogue:NAME``),
    its messages naming it as given. No match, several, a directory or a missing file is an
    input error naming the file and the option."""
    where: dict[str, Any] = {"file": name, "line": None, "field": field}
    if is_catalogue(name) and not expand_paths(name):
        raise InputError("no bundled datasheet of that name; expected one that `gyroreq "
                         "example` lists", **where)
    path = name if name == "-" else _one(name, Path(), where)  # "-": standard input
    try:
        return load_datasheet(path, file=name if is_catalogue(name) else None)
    except InputError as err:
        if err.line is None and err.field is None:  # the file itself: name the option too
            raise InputError(err.message, file=err.file, field=field) from None
        raise


def expand_paths(pattern: str, *, base: Path | None = None) -> list[Path]:
    """The files a path or glob names (sorted); the pattern itself if it has no wildcard.

    ``catalogue:NAME`` and ``catalogue:*`` name the bundled datasheets
    (:mod:`gyroreq.inputs.catalogue`).
    """
    if is_catalogue(pattern):
        return catalogue_paths(pattern)
    text = os.fspath(base / pattern) if base is not None and not os.path.isabs(pattern) \
        else pattern
    if glob.has_magic(text):
        return [Path(p) for p in sorted(glob.glob(text, recursive=True))]
    return [Path(text)]


def candidates_from_paths(patterns: Sequence[str],
                          pairs: Sequence[tuple[str, str]] = ()) -> list[Candidate]:
    """Candidates from command-line datasheet paths/globs and ``(gyro, accel)`` pairs."""
    cache: dict[Path, Datasheet] = {}
    out: list[Candidate] = []
    for pattern in patterns:
        paths = expand_paths(pattern)
        if not paths:
            raise InputError(f"no datasheet matches {pattern!r}", file=pattern)
        out += [single(_load(p, cache)) for p in paths]
    for gyro, accel in pairs:
        out.append(pair(_load(Path(gyro), cache), _load(Path(accel), cache)))
    return _unique(out)


def candidates_from_spec(spec: Spec) -> list[Candidate]:
    """The spec's ``candidates:`` list; paths and globs relative to the spec's folder."""
    base = Path(spec.file).parent if spec.file else Path()
    cache: dict[Path, Datasheet] = {}
    out: list[Candidate] = []
    for i, item in enumerate(spec.raw.get("candidates", [])):
        dotted = f"candidates[{i}]"
        where: dict[str, Any] = {"file": spec.file, "line": spec.lines.get(dotted), "field": dotted}
        if isinstance(item, str):
            paths = expand_paths(item, base=base)
            if not paths:
                raise InputError(f"no datasheet matches {item!r}", **where)
            out += [single(_load(p, cache, where), line=where["line"]) for p in paths]
        elif "datasheet" in item:
            sheet = _load(_one(item["datasheet"], base, where), cache, where)
            out.append(single(sheet, item.get("name"), where["line"]))
        else:
            gyro = _load(_one(item["gyro"], base, where), cache, where)
            accel = _load(_one(item["accel"], base, where), cache, where)
            try:
                out.append(pair(gyro, accel, item.get("name"), line=where["line"]))
            except InputError as err:
                raise InputError(err.message, **where) from None
    return _unique(out)


def _one(pattern: str, base: Path, where: dict[str, Any]) -> Path:
    paths = expand_paths(pattern, base=base)
    if len(paths) != 1:
        raise InputError(f"expected one datasheet file, {pattern!r} matches {len(paths)}",
                         **where)
    return paths[0]


def _load(path: Path, cache: dict[Path, Datasheet], where: dict[str, Any] | None = None,
          ) -> Datasheet:
    key = path.resolve()
    if key not in cache:
        if where is not None and path.is_dir():
            raise InputError(f"expected a datasheet file, {os.fspath(path)!r} is a directory",
                             **where)
        if where is not None and not path.is_file():
            raise InputError(f"datasheet file not found: {os.fspath(path)!r}", **where)
        cache[key] = load_datasheet(path)
    return cache[key]


def _unique(candidates: list[Candidate]) -> list[Candidate]:
    seen: set[tuple[int, int]] = set()
    out = []
    for c in candidates:
        key = (id(c.gyro), id(c.accel))
        if key not in seen:
            seen.add(key)
            out.append(c)
    return out


# --------------------------------------------------------------------------- tolerances

@dataclass(frozen=True)
class Tolerances:
    """The spec's balanced tolerances (SI, TERMS order) and how they were obtained.

    ``values_si`` is None when the spec's allocation is infeasible (``note`` says why).
    """

    values_si: np.ndarray | None
    method: str
    note: str | None = None


def balanced_tolerances(spec: Spec, section: AllocationSpec, *,
                        required: bool = True) -> Tolerances:
    """The tolerances of the spec's inverse problem (docs/model.md, "The inverse problem"), by
    :func:`gyroreq.solve.inverse.compute_allocation`, the same solve as ``gyroreq report``.

    The spec's ``allocation`` section applies (free/fixed terms, weights, bounds,
    objective, every scenario); by default every term is free with equal weights, so
    each contributes target/√11 (RSS) or target/11 (sum) in its binding scenario.
    An infeasible allocation raises :class:`~gyroreq.errors.InfeasibleError` (exit 3)
    with the report's message; with ``required=False`` the tolerances are None instead
    and ``note`` holds that message (without its file prefix).
    """
    try:
        inverse = compute_allocation(spec, section)
    except InfeasibleError as err:
        if required:
            raise
        prefix = f"{spec.file or '<input>'}: "
        note = str(err).removeprefix(prefix)
        return Tolerances(None, "not computed", note)
    n = len(section.scenarios)
    method = (f"the spec's {section.objective} allocation ({inverse.allocation.method} path, "
              f"{n} scenario{'s' if n > 1 else ''})")
    return Tolerances(inverse.tolerances_si(), method)


# --------------------------------------------------------------------------- readiness

@dataclass(frozen=True)
class TimeLaw:
    """s_i(T) = s_i(T0)·(T/T0)^p_i with p_i ∈ {0, −½, −1, +½}, when the model obeys it."""

    t0: float
    s0: np.ndarray
    p: np.ndarray

    def at(self, t: float | np.ndarray) -> np.ndarray:
        """s_i at T = ``t`` (s; an array of shape (n, 1): one row per time)."""
        return self.s0 * (t / self.t0) ** self.p


def time_law(op: OperatingPoint, options: ModelOptions, s0: np.ndarray) -> TimeLaw | None:
    """The alignment-time law of the sensitivities ``s0`` at ``op``, checked at T0/4 and 4·T0.

    ``None`` if some term does not scale as T⁰, T^−½ or T^−1 (readiness then bisects
    with the model itself).
    """
    t0 = op.alignment_time
    s_hi = sensitivities(op.with_(alignment_time=4 * t0), options)
    s_lo = sensitivities(op.with_(alignment_time=t0 / 4), options)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(s0 != 0, np.log(np.abs(s_hi / np.where(s0 != 0, s0, 1.0))) / math.log(4.0),
                     0.0)
    p = np.round(p * 2) / 2
    if not np.all(np.isin(p, (0.0, -0.5, -1.0, 0.5))):
        return None
    law = TimeLaw(t0, np.asarray(s0, dtype=float), p)
    for t, s in ((4 * t0, s_hi), (t0 / 4, s_lo)):
        if not np.allclose(law.at(t), s, rtol=1e-9, atol=0.0):
            return None
    return law


def readiness_time(ops: Sequence[OperatingPoint], options: ModelOptions, values_si: np.ndarray,
                   target: float, combine: str,
                   laws: Sequence[TimeLaw | None]) -> tuple[float | None, Floor | None]:
    """The shortest alignment time T at which the total meets ``target`` at every ``op``, and
    when none does its floor (:class:`Floor`).

    ``None`` if no T up to 10⁷ s does (the time-independent terms alone exceed the
    target). The search of :func:`~gyroreq.solve.inverse.shortest_time` on the largest total
    over the ops, each batch of times in one evaluation per op. Returns the lower end of the
    range (1 s) if even that meets the target. ``laws`` (one per op, or None) make each
    evaluation a product of powers instead of a model call
    (:func:`~gyroreq.model.sensitivities_over_time`).
    """
    totals = combine_sum if combine == "sum" else combine_rss

    def total(times: np.ndarray) -> np.ndarray:
        worst = np.zeros(len(times))
        for op, law in zip(ops, laws, strict=True):
            sens = law.at(times[:, None]) if law is not None else \
                sensitivities_over_time(op, options, times)
            worst = np.maximum(worst, np.asarray(totals(contributions(sens, values_si), axis=1)))
        return worst

    exact = all(law is not None for law in laws)
    turning = max(op.procedure.turns * op.procedure.index_time for op in ops)
    low = max(READINESS_RANGE_S[0], turning + 1e-3)  # the turns leave no dwell before
    found, least, at = shortest_time(total, target, low, READINESS_RANGE_S[1],
                                     rtol=1e-12 if exact else 1e-6)
    if found is not None:
        return found, None
    times = np.array([at])
    parts = [np.asarray(contributions((law.at(times[:, None]) if law is not None else
                                       sensitivities_over_time(op, options, times))[0], values_si),
                        dtype=float) for op, law in zip(ops, laws, strict=True)]
    binding = max(parts, key=lambda p: float(totals(p)))
    return None, Floor(least, floor_terms(binding, combine))


@dataclass(frozen=True)
class Floor:
    """Why no alignment time meets the requirement: the least total (rad) and the terms that
    make it, largest first (:func:`gyroreq.solve.inverse.floor_terms`)."""

    limit: float
    terms: tuple[tuple[str, float], ...]


# --------------------------------------------------------------------------- results

@dataclass(frozen=True)
class TermAssessment:
    """One term of one candidate, at the requirement's statistical level."""

    id: str
    given: bool
    source: DatasheetValue | None
    sheet: Datasheet | None
    value_si: float
    sensitivities: tuple[float, ...]  # rad per SI unit, per scenario
    azimuth_errors: tuple[float, ...]  # rad, per scenario
    tolerance_si: float | None  # None: the spec's allocation is infeasible
    share: float  # of the variance, binding scenario

    @property
    def azimuth_error(self) -> float:
        """The largest ΔA over the scenarios (rad)."""
        return max(self.azimuth_errors)

    @property
    def ratio(self) -> float | None:
        """value / balanced tolerance (> 1: exceeds it); ``None`` if not given."""
        if not self.given or self.tolerance_si is None:
            return None
        if self.tolerance_si == 0:
            return math.inf if self.value_si > 0 else 0.0
        return self.value_si / self.tolerance_si if math.isfinite(self.tolerance_si) else 0.0


@dataclass(frozen=True)
class CandidateResult:
    """The comparison of one candidate with the requirement."""

    candidate: Candidate
    terms: list[TermAssessment]
    totals: tuple[float, ...]  # rad, per scenario, by the requirement's combine
    rss: tuple[float, ...]
    sum: tuple[float, ...]
    binding: int  # index of the scenario with the largest total
    target: float
    combine: str
    readiness_time: float | None
    validity: Validity | None = None
    readiness_floor: Floor | None = None
    """When no alignment time meets the requirement: what makes the floor."""
    validity_reason: str | None = None
    probability_of_meeting: float | None = None
    """P(|ΔA| ≤ requirement) for one unit from the assessed terms' declared distributions
    (:func:`gyroreq.analyses.budget.probability_of_meeting`)."""
    probability_method: ProbabilityMethod | None = None
    """How :attr:`probability_of_meeting` was formed: ``gaussian`` or ``convolution``."""
    fill_in: dict[str, float] | None = None
    """Per unstated term, the ΔA (rad, binding scenario) of the median value stated by the other
    candidates of the same grade; None when the assessment is complete."""

    @property
    def plausible(self) -> bool | None:
        """Whether the assessed total with the grade's medians for the unstated terms still meets
        the target (None for a complete assessment or when no median is known)."""
        if self.fill_in is None or not self.fill_in:
            return None
        extra = list(self.fill_in.values())
        if self.combine == "sum":
            return bool(self.total + sum(extra) <= self.target)
        return bool(math.sqrt(self.total**2 + sum(e**2 for e in extra)) <= self.target)

    @property
    def name(self) -> str:
        return self.candidate.name

    @property
    def impossible(self) -> bool:
        """Gyrocompassing impossible with this unit (its horizontal-rate error reaches W, or
        does for more than 1 % of the units: docs/model.md, "Validity")."""
        return self.validity is not None and self.validity.impossible

    @property
    def total(self) -> float:
        return self.totals[self.binding]

    @property
    def met(self) -> bool:
        """Met on the assessed terms (see :attr:`missing_terms`) in every scenario."""
        return self.met_in(self.binding)

    @property
    def fully_met(self) -> bool:
        """Met on every term: met, and no term left without a value (a partial meet is not)."""
        return self.met and not self.missing_terms

    def met_in(self, k: int) -> bool:
        """Met on the assessed terms in scenario ``k`` (never when gyrocompassing is impossible)."""
        return not self.impossible and bool(self.totals[k] <= self.target * (1 + 1e-12))

    @property
    def verdict(self) -> str:
        """``met``/``not_met``, ``(partial)`` when some term is not stated, or ``impossible``
        (:func:`~gyroreq.analyses.budget.verdict_word`, the wording of ``report``)."""
        return verdict_word(self.met, impossible=self.impossible, partial=bool(self.missing_terms))

    @property
    def margin(self) -> float:
        """target − total (rad), in the binding scenario; negative when not met."""
        return self.target - self.total

    @property
    def dominant_term(self) -> str | None:
        given = [t for t in self.terms if t.given]
        if not given or max(t.azimuth_errors[self.binding] for t in given) == 0:
            return None
        return max(given, key=lambda t: t.azimuth_errors[self.binding]).id

    @property
    def missing_terms(self) -> list[str]:
        return [t.id for t in self.terms if not t.given]

    @property
    def exceeding(self) -> list[tuple[str, float]]:
        """(id, value/tolerance) of the given terms above their balanced tolerance, worst first."""
        out = [(t.id, ratio) for t in self.terms if (ratio := t.ratio) is not None and ratio > 1]
        return sorted(out, key=lambda item: -item[1])

    @property
    def budget_left(self) -> float:
        """What the requirement leaves for the unassessed terms together (rad, ≥ 0), in
        the binding scenario."""
        return self._left(self.total)

    def _left(self, total: float) -> float:
        if total >= self.target:
            return 0.0
        if self.combine == "sum":
            return self.target - total
        return math.sqrt(self.target ** 2 - total ** 2)

    def alone_tolerance(self, term_id: str) -> float:
        """The largest value (SI) ``term_id`` could have if it alone took what the assessed
        terms leave, in every scenario (∞ if it affects nothing; 0 if nothing is left)."""
        term = next(t for t in self.terms if t.id == term_id)
        room = [self._left(total) / s if s > 0 else math.inf
                for total, s in zip(self.totals, term.sensitivities, strict=True)]
        return min(room)


@dataclass(frozen=True)
class CompareResult:
    """Every candidate against one spec, ranked by margin (largest first)."""

    spec: Spec
    scenarios: list[Scenario]
    sensitivities: list[np.ndarray]  # per scenario
    tolerances: Tolerances
    candidates: list[CandidateResult]
    op: OperatingPoint
    """The spec's operating point (the base scenario), for the report's operating-point block."""
    options: ModelOptions
    gravity_source: str
    """Where the gravity came from (stated in the spec or the normal-gravity formula)."""

    @property
    def target(self) -> float:
        assert self.spec.requirement is not None
        return self.spec.requirement.azimuth

    @property
    def any_met(self) -> bool:
        """Some candidate meets the requirement on every term (:attr:`CandidateResult.fully_met`):
        a meet on the assessed terms alone (``met (partial)``) is not enough."""
        return any(c.fully_met for c in self.candidates)


# --------------------------------------------------------------------------- use case

def compare(spec: Spec, candidates: Sequence[Candidate], *,
            require_tolerances: bool = True, executor: Executor | None = None) -> CompareResult:
    """Evaluate every candidate against ``spec``'s requirement, at each scenario.

    The balanced tolerances are those of ``gyroreq report``: an infeasible allocation
    raises its :class:`~gyroreq.errors.InfeasibleError` (exit 3), unless
    ``require_tolerances`` is False (the verdicts need no tolerances; then no
    candidate has ``exceeding`` terms and ``tolerances.note`` says why). ``executor``
    assesses the candidates, independent units of work (:func:`assess_candidate`; default:
    in order, here).
    """
    requirement = spec.requirement
    if requirement is None:
        raise InputError("compare needs a requirement (e.g. requirement: {azimuth: 3 arcmin})",
                         file=spec.file, field="requirement")
    if not candidates:
        raise InputError("no candidates: give datasheet files, --gyro/--accel pairs, or a "
                         "candidates: list in the spec", file=spec.file, field="candidates")
    section = parse_allocation(spec)
    scenario_list = list(section.scenarios)
    sens = list(scenario_sensitivities(spec, section))
    laws = [time_law(scn.op, spec.options, s) for scn, s in zip(scenario_list, sens, strict=True)]
    tolerances = balanced_tolerances(spec, section, required=require_tolerances)
    tasks = [CandidateTask(c, sens, tolerances, scenario_list, laws, spec) for c in candidates]
    results = list((executor or LocalExecutor()).map(assess_candidate, tasks))
    results = [_with_fill_in(r, candidates, sens, spec) for r in results]
    results.sort(key=lambda r: (r.impossible, -r.margin, r.name))  # impossible ones last
    return CompareResult(spec=spec, scenarios=scenario_list, sensitivities=sens,
                         tolerances=tolerances, candidates=results, op=spec.op,
                         options=spec.options, gravity_source=spec.gravity_source)


@dataclass(frozen=True)
class CandidateTask:
    """One unit of a comparison's work: a candidate with what every candidate is assessed by."""

    candidate: Candidate
    sensitivities: list[np.ndarray]
    tolerances: Tolerances
    scenarios: list[Scenario]
    laws: list[TimeLaw | None]
    spec: Spec


def assess_candidate(task: CandidateTask) -> CandidateResult:
    """The assessment of one candidate (before the grade's fill-in, which needs them all)."""
    return _assess(task.candidate, task.sensitivities, task.tolerances, task.scenarios,
                   task.laws, task.spec)


def _with_fill_in(result: CandidateResult, candidates: Sequence[Candidate], sens: list[np.ndarray],
                  spec: Spec) -> CandidateResult:
    """The result with :attr:`CandidateResult.fill_in`: the grade's median for each unstated term."""
    missing = result.missing_terms
    if not missing:
        return result
    sigma = spec.sigma
    fill: dict[str, float] = {}
    for tid in missing:
        group = tid.split(".", 1)[0]
        sheet = result.candidate.sheet_for(group) or next(
            (s for s in (result.candidate.gyro, result.candidate.accel) if s is not None), None)
        grade = None if sheet is None else sheet.grade
        peers = [v.at_level(sigma) for c in candidates
                 if (peer := c.sheet_for(group)) is not None and peer.grade == grade
                 and (v := c.value(tid)) is not None]
        if peers:
            i = TERM_IDS.index(tid)
            fill[tid] = float(np.median(peers)) * float(sens[result.binding][i])
    return replace(result, fill_in=fill)


def _assess(candidate: Candidate, sens: list[np.ndarray], tolerances: Tolerances,
            scenario_list: list[Scenario], laws: list[TimeLaw | None],
            spec: Spec) -> CandidateResult:
    requirement = spec.requirement
    assert requirement is not None
    values = candidate.values_si(requirement.sigma)
    given = candidate.given_mask()
    # The turntable is the set-up's, not the unit's: the spec's indexing terms count for
    # every candidate (a unit's datasheet states gyro and accelerometer terms only).
    setup = np.array([t.group not in SENSOR_GROUPS for t in TERMS]) & spec.given_mask() & ~given
    values = np.where(setup, spec.values_si(), values)
    given = given | setup
    errors = np.array([contributions(s, values) for s in sens])  # scenarios × terms
    rss = tuple(float(combine_rss(e)) for e in errors)
    total_sum = tuple(float(combine_sum(e)) for e in errors)
    totals = total_sum if requirement.combine == "sum" else rss
    binding = int(np.argmax(totals))
    sq = errors[binding] ** 2
    shares = sq / sq.sum() if sq.sum() > 0 else np.zeros_like(sq)
    tol = tolerances.values_si
    terms = [TermAssessment(
        id=t.id, given=bool(given[i]), source=candidate.value(t.id),
        sheet=candidate.sheet_for(t.group), value_si=float(values[i]),
        sensitivities=tuple(float(abs(s[i])) for s in sens),
        azimuth_errors=tuple(float(abs(e[i])) for e in errors),
        tolerance_si=None if tol is None or math.isnan(tol[i]) else float(tol[i]), share=float(shares[i]))
        for i, t in enumerate(TERMS) if t.core or given[i]]
    published = {tid: v for t in TERMS if (v := candidate.value(tid := t.id)) is not None}
    binding_op = scenario_list[binding].op
    checked = validity.check(binding_op, spec.options, values, level=requirement.sigma,
                             uniform=[(v := published.get(t.id)) is not None and v.level == "bound"
                                      for t in TERMS],
                             combine=requirement.combine)
    sigma_errors = contributions(sensitivities(binding_op, reading_options(spec.options, "sigma")), values)
    meeting = None if checked.impossible else probability_of_meeting(
        binding_op, spec.options,
        {t.id: float(sigma_errors[i]) / requirement.sigma for i, t in enumerate(TERMS) if given[i]},
        {tid: v.level for tid, v in published.items()}, requirement.azimuth)
    ready, floor = (None, None) if checked.impossible else readiness_time(
        [s.op for s in scenario_list], spec.options, values, requirement.azimuth,
        requirement.combine, laws)
    return CandidateResult(candidate=candidate, terms=terms, totals=totals, rss=rss,
                           sum=total_sum, binding=binding, target=requirement.azimuth,
                           combine=requirement.combine, readiness_time=ready, validity=checked,
                           readiness_floor=floor,
                           probability_of_meeting=None if meeting is None else meeting.probability,
                           probability_method=None if meeting is None else meeting.method,
                           validity_reason=validity_reason(checked, binding_op, published))


@dataclass(frozen=True)
class CandidateSummary:
    """One line of a comparison, for ``gyroreq check`` (angles in arcmin)."""

    name: str
    line: int | None
    met: bool
    total_arcmin: float
    margin_arcmin: float
    dominant_term: str | None
    missing_terms: tuple[str, ...]


def compare_spec_candidates(spec: Spec) -> list[CandidateSummary]:
    """The spec's ``candidates`` compared with its requirement, in ranking order (an
    infeasible allocation does not stop the verdicts: ``gyroreq check`` reports it under
    ``balance``)."""
    result = compare(spec, candidates_from_spec(spec), require_tolerances=False)
    return [CandidateSummary(name=c.name, line=c.candidate.line, met=c.met,
                             total_arcmin=c.total / ARCMIN, margin_arcmin=c.margin / ARCMIN,
                             dominant_term=c.dominant_term,
                             missing_terms=tuple(c.missing_terms))
            for c in result.candidates]
