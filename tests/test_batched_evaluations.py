"""The batched evaluations give the point-by-point answers, with far fewer model calls.

Three uses evaluate the model over many alignment times or latitudes in batches
(:func:`gyroreq.model.sensitivities_over_time`, :func:`gyroreq.model.sensitivities_over_latitude`):
the readiness search, the allocation over a latitude range and ``sweep`` over
``alignment.time`` or ``site.latitude``. Each is checked against the point-by-point path it
replaced, one operating point per model call: for the readiness search the golden-section and
bisection search it used to be (kept as the reference of benchmarks/readiness.py), for the
range and the sweep the same code with each latitude or point evaluated alone. Tolerances:
readiness time 1e-9 relative (both searches stop within 1e-10 of the crossing), least total
1e-12 (both find it to rounding), the range's tolerances 1e-9, sweep values 1e-12. The call
counts show the batches are used (the point-by-point paths make one model call per point).
"""

from __future__ import annotations

import importlib.util
import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace

import numpy as np
import pytest
import yaml
from conftest import ROOT

import gyroreq.analyses.sweep as sweep_module
import gyroreq.model.strict as strict
import gyroreq.solve.latitude_range as latitude_range
from gyroreq.errors import InputError
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint, sensitivities, sensitivities_over_latitude
from gyroreq.model.earth import normal_gravity
from gyroreq.model.procedure import named_procedure
from gyroreq.solve.inverse import shortest_time, solve_readiness
from gyroreq.terms import TERM_IDS

_BENCH = importlib.util.spec_from_file_location("bench_readiness", ROOT / "benchmarks" / "readiness.py")
assert _BENCH is not None and _BENCH.loader is not None
bench = importlib.util.module_from_spec(_BENCH)
_BENCH.loader.exec_module(bench)

NORTH_FINDER = ROOT / "specs" / "north-finder.yaml"
CYCLONE4 = ROOT / "specs" / "cyclone4.yaml"
SINGLE_AXIS = ROOT / "specs" / "single-axis.yaml"
TRIAD = "alignment.configuration=three-axis"
STRICT = "model.form=strict"

READINESS_CASES = {
    # one gyro, two positions (the spec as it is): feasible
    "one gyro, 2 positions": (NORTH_FINDER, ()),
    # a triad, two positions, a heading grid: the z gyro's bias makes a floor (no T)
    "triad, 2 positions, vertical rate measured": (
        NORTH_FINDER, (TRIAD, "alignment.vertical_rate=measured")),
    "triad, 2 positions, vertical rate known": (NORTH_FINDER, (TRIAD, "alignment.vertical_rate=known")),
    "triad, 2 positions, levelled table, RRW (a least inside the range)": (
        NORTH_FINDER, (TRIAD, "alignment.table=levelled",
                       "sensors.gyro.rate_random_walk=0.0003 deg/h/sqrt(h)")),
    "one gyro, 2 positions, RRW": (NORTH_FINDER, ("sensors.gyro.rate_random_walk=0.003 deg/h/sqrt(h)",)),
    "one gyro, 2 positions, a larger RRW: a least inside the range, no T": (
        NORTH_FINDER, ("sensors.gyro.rate_random_walk=0.1 deg/h/sqrt(h)",)),
    # one position
    "paper form, one position: no T": (CYCLONE4, ()),
    "paper form, one position, 60'": (CYCLONE4, ("requirement.azimuth=60 arcmin",)),
    "paper form, RRW": (CYCLONE4, ("requirement.azimuth=60 arcmin",
                                   "sensors.gyro.rate_random_walk=0.01 deg/h/sqrt(h)")),
    "strict, one position, 60', worst-sign sum": (
        CYCLONE4, (STRICT, "requirement.azimuth=60 arcmin", "requirement.combine=sum")),
    "strict, one position, atan2 over a heading grid, RRW": (
        CYCLONE4, (STRICT, "alignment.algorithm=atan2", "alignment.heading=worst",
                   "requirement.azimuth=45 arcmin",
                   "sensors.gyro.rate_random_walk=0.01 deg/h/sqrt(h)")),
    "single-axis, one position, 30'": (SINGLE_AXIS, ("requirement.azimuth=30 arcmin",)),
}


@contextmanager
def counted(module: object, name: str) -> Iterator[list[int]]:
    """Count the calls of ``module.name`` and the length of its third argument (the times)."""
    original = getattr(module, name)
    calls: list[int] = []

    def wrapper(*args, **kwargs):
        calls.append(len(args[2]) if len(args) > 2 else 1)
        return original(*args, **kwargs)

    setattr(module, name, wrapper)
    try:
        yield calls
    finally:
        setattr(module, name, original)


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


# --------------------------------------------------------------------------- readiness

@pytest.mark.parametrize("name", list(READINESS_CASES))
def test_readiness_equals_the_point_by_point_search(name):
    path, overrides = READINESS_CASES[name]
    spec = load_spec(path, overrides=list(overrides))
    batched = solve_readiness(spec)
    reference = bench.pointwise_readiness(spec)
    assert batched.feasible == reference.feasible
    if reference.feasible:
        assert rel(batched.alignment_time, reference.alignment_time) <= 1e-9
    assert rel(batched.limit, reference.limit) <= 1e-12
    assert [t for t, _ in batched.curve] == pytest.approx([t for t, _ in reference.curve], rel=1e-9)
    assert [v for _, v in batched.curve] == pytest.approx([v for _, v in reference.curve], rel=1e-9)
    # The floor is read at the T of the least. At a least inside the range ΔA is flat to ε
    # (rounding) over |Δ log T| ~ √ε ≈ 1.5e-8, where each search may stop, and each term
    # scales as T^p, |p| ≤ 1: the terms there agree to a few 1e-8 (1.6e-9 measured, a rate
    # random walk against the angle random walk); where the total is flat, exactly.
    assert [tid for tid, _ in batched.floor] == [tid for tid, _ in reference.floor]
    for (_, a), (_, b) in zip(batched.floor, reference.floor, strict=True):
        assert rel(a, b) <= 1e-7


def test_readiness_search_is_a_few_batches():
    # The point-by-point search evaluates the model at ~90 alignment times, one call each.
    spec = load_spec(NORTH_FINDER, overrides=[TRIAD, "alignment.vertical_rate=known"])
    bench.clear_memos()  # the other tests evaluated these times
    with counted(strict, "_worst_over_time") as calls:
        ready = solve_readiness(spec)
    assert ready.feasible
    assert len(calls) <= 12, calls
    assert sum(calls) <= 200


def test_shortest_time_on_closed_forms():
    # ΔA(T) = √(a² + (b/√T)² + (c·√T)²): least √(a² + 2bc) at T = b/c, crossing where
    # b²/T + c²T = y² − a², the smaller root T = (y² − a² − √((y² − a²)² − 4b²c²))/(2c²).
    a, b, c = 1.0, 30.0, 0.01
    y = 1.5

    def totals(t: np.ndarray) -> np.ndarray:
        return np.sqrt(a**2 + b**2 / t + c**2 * t)

    found, least, t_least = shortest_time(totals, y, 1e-3, 1e16)
    d = y**2 - a**2
    crossing = (d - math.sqrt(d**2 - 4 * b**2 * c**2)) / (2 * c**2)
    assert found == pytest.approx(crossing, rel=1e-10)
    assert totals(np.array([found]))[0] <= y
    assert least == pytest.approx(math.sqrt(a**2 + 2 * b * c), rel=1e-15)
    assert t_least == pytest.approx(b / c, rel=1e-4)  # a flat least: only to ~√ε
    none, least_none, _ = shortest_time(totals, 1.01 * math.sqrt(a**2 + 2 * b * c) - 0.02, 1e-3, 1e16)
    assert none is None and least_none == pytest.approx(math.sqrt(a**2 + 2 * b * c), rel=1e-15)
    # a target met at the range's start: the start itself
    assert shortest_time(totals, 1e4, 1.0, 1e16)[0] == 1.0


def test_shortest_time_when_the_total_is_flat():
    # Biases only: the same total at every T; the least is that total at the shortest T.
    calls = []

    def totals(t: np.ndarray) -> np.ndarray:
        calls.append(len(t))
        return np.full(len(t), 2.0)

    assert shortest_time(totals, 1.0, 1e-3, 1e16) == (None, 2.0, 1e-3)
    assert shortest_time(totals, 3.0, 1e-3, 1e16)[0] == 1e-3
    assert len(calls) <= 4  # the convexity bound ends the least at once


# --------------------------------------------------------------------------- latitude

GRAVITY_CASES = {
    "atan2, worst heading (heading grid)": (OperatingPoint(latitude=0.9, alignment_time=360.0,
                                                           max_tilt=math.radians(5), heading=None),
                                            ModelOptions()),
    "arcsin-arccos, given heading": (OperatingPoint(latitude=0.9, alignment_time=360.0,
                                                    max_tilt=math.radians(5),
                                                    heading=math.radians(30)),
                                     ModelOptions(algorithm="arcsin-arccos")),
    "4 positions, vertical rate measured, worst heading": (
        OperatingPoint(latitude=0.9, alignment_time=600.0, max_tilt=math.radians(2), heading=None,
                       procedure=named_procedure("4", index_time=20.0), vertical="measured"),
        ModelOptions(in_run="random_walk")),
    "levelled table, 2 positions": (
        OperatingPoint(latitude=0.9, alignment_time=600.0, max_tilt=math.radians(2), heading=None,
                       procedure=named_procedure("2", index_time=10.0), table="levelled"),
        ModelOptions()),
    "single-axis, 2 positions": (
        OperatingPoint(latitude=0.9, alignment_time=600.0, max_tilt=math.radians(1),
                       heading=math.radians(80), configuration="single-axis",
                       procedure=named_procedure("2", index_time=10.0)),
        ModelOptions()),
    "paper form": (OperatingPoint(latitude=0.9, alignment_time=360.0, max_tilt=math.radians(5),
                                  heading=0.0),
                   ModelOptions(form="paper", quantization="paper", in_run_weight=0.5)),
}


@pytest.mark.parametrize("name", list(GRAVITY_CASES))
def test_sensitivities_over_latitude_with_their_gravities(name):
    op, options = GRAVITY_CASES[name]
    latitudes = np.radians([0.0, 12.0, 40.0, 45.5, 60.0, 75.0, -30.0])
    gravities = [normal_gravity(float(p)) for p in latitudes]
    batch = sensitivities_over_latitude(op, options, latitudes, gravities)
    for phi, g, row in zip(latitudes, gravities, batch, strict=True):
        np.testing.assert_allclose(
            row, sensitivities(op.with_(latitude=float(phi), gravity=g), options), rtol=1e-12,
            atol=1e-15 * float(np.abs(row).max()))


def test_each_term_scales_with_gravity_by_its_degree():
    # The accelerometer gradient is ∝ 1/g and the forces ∝ g: the accelerometer biases,
    # pulses and noise lose a factor g, the g-dependent gyro bias gains one.
    op, options = GRAVITY_CASES["atan2, worst heading (heading grid)"]
    degrees = strict.gravity_degrees(op, options, "atan2")
    assert degrees is not None
    expected = {tid: 0 for tid in TERM_IDS}
    expected |= {"gyro.g_sensitivity": 1, "accel.bias_repeatability": -1, "accel.in_run_bias": -1,
                 "accel.quantization": -1, "accel.velocity_random_walk": -1}
    assert degrees == expected


def range_spec(tmp_path, latitude, **changes) -> object:
    sensors = yaml.safe_load(CYCLONE4.read_text(encoding="utf-8"))["sensors"]
    data = {"gyroreq": 1, "name": "over a range", "site": {"latitude": latitude},
            "alignment": {"time": "6 min", "max_tilt": "5 deg", "heading": "worst"},
            "model": {"form": "strict"},
            "requirement": {"azimuth": "0.75 deg * sec(latitude)"}, "sensors": sensors}
    for key, value in changes.items():
        section, field = key.split("__")
        data[section] = {**data.get(section, {}), field: value}
    path = tmp_path / "range.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return load_spec(path)


RANGE_CASES = {
    "atan2, worst heading (heading grid)": {},
    "arcsin-arccos, given heading": {"alignment__heading": "30 deg", "alignment__algorithm": "arcsin-arccos"},
    "two positions, 10 s per turn": {"alignment__positions": 2, "alignment__index_time": "10 s",
                                     "alignment__time": "20 min"},
    "single-axis": {"alignment__configuration": "single-axis", "alignment__heading": "80 deg"},
    "paper form": {"model__form": "paper", "alignment__heading": "0 deg"},
    "gravity given": {"site__gravity": "9.81 m/s^2"},
}


@pytest.mark.parametrize("name", list(RANGE_CASES))
def test_latitude_range_equals_one_latitude_at_a_time(tmp_path, name):
    spec = range_spec(tmp_path, ["40 deg", "60 deg"], **RANGE_CASES[name])
    batched = latitude_range.allocate_over_range(spec)
    with bench.patched((latitude_range, "sensitivities_over_latitude", bench.pointwise_over_latitude)):
        reference = latitude_range.allocate_over_range(spec)
    x, y = batched.inverse.tolerances_si(), reference.inverse.tolerances_si()
    assert np.array_equal(np.isnan(x), np.isnan(y))
    np.testing.assert_allclose(x[~np.isnan(x)], y[~np.isnan(y)], rtol=1e-9)
    assert batched.binding_latitude == pytest.approx(reference.binding_latitude, abs=1e-12)
    assert batched.worst_ratio == pytest.approx(reference.worst_ratio, rel=1e-9)


def test_latitude_range_evaluates_in_batches(tmp_path):
    # One latitude at a time, 40–60° takes ~90 model calls (the grid, the finer check, the
    # allocation's scenarios); batched, the spec's own operating point alone is evaluated alone.
    spec = range_spec(tmp_path, ["40 deg", "60 deg"])
    bench.clear_memos()
    with counted(strict, "_worst_over_time") as single, \
            counted(strict, "sensitivities_over_latitude") as batches:
        latitude_range.allocate_over_range(spec)
    assert len(single) <= 3, single
    assert 1 <= len(batches) <= 6 and sum(batches) >= 21


# --------------------------------------------------------------------------- sweep

SWEEP_CASES = {
    "triad, 2 positions, over the time": (NORTH_FINDER, (TRIAD,), "alignment.time", 600.0, 18000.0),
    "triad, 2 positions, over the latitude": (NORTH_FINDER, (TRIAD,), "site.latitude", 0.0, 1.3),
    "one gyro, 2 positions, over the time": (NORTH_FINDER, (), "alignment.time", 600.0, 18000.0),
    "strict, one position, over the latitude": (CYCLONE4, (STRICT,), "site.latitude", -1.2, 1.2),
    "paper form over the time": (CYCLONE4, (), "alignment.time", 30.0, 3600.0),
    "paper form over the latitude": (CYCLONE4, (), "site.latitude", 0.0, 1.3),
}


@pytest.mark.parametrize("name", list(SWEEP_CASES))
def test_sweep_equals_one_point_at_a_time(name):
    path, overrides, field, start, stop = SWEEP_CASES[name]
    spec = load_spec(path, overrides=list(overrides))
    steps = 70  # more than one batch of 64
    batched = sweep_module.run_sweep(spec, field, start, stop, steps)
    with bench.patched((sweep_module, "BATCHES", {})):
        reference = sweep_module.run_sweep(spec, field, start, stop, steps)
    np.testing.assert_array_equal(batched.grid, reference.grid)
    np.testing.assert_allclose(batched.errors, reference.errors, rtol=1e-12, atol=0)


def test_sweep_over_the_time_is_one_batch_per_64_points():
    spec = load_spec(NORTH_FINDER, overrides=[TRIAD])
    bench.clear_memos()
    with counted(strict, "_worst_over_time") as calls:
        sweep_module.run_sweep(spec, "alignment.time", 600.0, 18000.0, 70)
    assert calls == [64, 6]


def test_a_sweep_that_cannot_be_evaluated_names_its_first_point():
    # One gyro at 90°: the azimuth of its axis is unobservable at every T; the batched path
    # names the first point, as the point-by-point one does.
    spec = load_spec(SINGLE_AXIS)
    spec = replace(spec, op=spec.op.with_(heading=math.pi / 2))  # the spec itself refuses it
    messages = []
    for batches in (sweep_module.BATCHES, {}):
        with bench.patched((sweep_module, "BATCHES", batches)), pytest.raises(InputError) as err:
            sweep_module.run_sweep(spec, "alignment.time", 60.0, 600.0, 5)
        messages.append(str(err.value))
    assert messages[0] == messages[1] and "at 60 s" in messages[0]


def test_a_time_sweep_below_the_turns_is_one_line_and_exit_2(tmp_path, capsys):
    # One turn of 10 s: 5 s leaves no dwell (it used to end in a traceback from the time laws).
    from gyroreq.cli import main

    out = tmp_path / "sweep.json"
    code = main(["sweep", str(NORTH_FINDER), "--over", "alignment.time", "--from", "5 s",
                 "--to", "100 s", "--steps", "3", "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and not out.exists()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "--from/--to" in err and "1 turn(s) of 10 s" in err and "got 5 s" in err
