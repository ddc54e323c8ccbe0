"""One gyro on a levelled table (``configuration: single-axis``, ``alignment.table: levelled``).

docs/model.md, "Multi-position alignment". The classic north finder: one gyro and one
accelerometer along body y, the unit standing tilted on a table turned about the local
vertical, C_nb,p = R_z(β_p)·C_nb,0. Derived here apart from the package:

* an estimator written from the physics: the dwell truths from the turned attitude itself
  (:func:`gyroreq.model.alignment.body_to_nav`), the readings fitted by least squares as
  m_p = a cos β_p − s sin β_p + c (np.linalg.lstsq), then A_y = atan2(s, a) with three or
  more directions, or cos A_y = a/(W cos ê), sin ê = −f̄_y/g, with opposed ones (0°, 180°);
  the model's per-dwell gradients against its central differences;
* closed forms at the tilt sign cases (e and A_y of each case from the geometry here):
  the gyro bias cancels; opposed, the accelerometer bias gives cot A_y·tan e·b/(g cos e)
  (0 when level), the angle random walk N/(W cos e |sin A_y| √(2T_d)) and the angle error
  ε/2; with four directions the random walk N/(W cos e √(P·T_d/2)), the angle error
  (1/2)·√(2cos⁴A_y + sin⁴A_y)·ε, and the gyro scale factor and every accelerometer term 0;
* the batches over latitude and time give the point-by-point figures;
* the exact check (:mod:`gyroreq.model.validity`) on the dwells agrees with first order, and
  finds the impossible (an arccos argument beyond 1, a dwell's noise beyond W);
* the simulator, deterministic runs tilted 5°: the exact estimate of the turned attitudes;
* the simulator against the analytic σ, term by term (sampling error stated below);
* the bundled north finder (specs/north-finder.yaml) on its levelled table: numbers and
  readiness against the case-axis table;
* the simulation report says the unit turns about the vertical (en, ru, uk);
* bad input: directions that separate nothing are refused, one line, exit 2.

Also: on a levelled table the stop's angle error is a turn about the vertical, so a triad's
heading errs by exactly ε/2 for 2 positions at any tilt.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import EVERY_TERM_1SIGMA, ROOT, rms_relative_error, tilt_cases
from test_table_vertical import ARCMIN, DEG, DEG_H, LAT, G, V, W

from gyroreq import api
from gyroreq.analyses.simulate import ErrorLevels, RunErrors, monte_carlo, simulate_runs
from gyroreq.cli import main
from gyroreq.inputs.spec import load_spec
from gyroreq.model import alignment as alg
from gyroreq.model import strict, validity
from gyroreq.model.operating_point import ModelOptions, OperatingPoint
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS

RSS = ModelOptions(axes="rss", quantization="sigma")


def op_at(procedure: str | list[float] = "2", *, tilt: float = 3 * DEG,
          heading: float | None = 30 * DEG, time: float = 600.0, index_time: float = 10.0,
          ) -> OperatingPoint:
    """The operating point of a spec with one gyro on a levelled table (through the spec
    reader, as a user gives it); ``procedure``: a named procedure or a list of angles (rad)."""
    positions = procedure if isinstance(procedure, str) else [f"{a / DEG!r} deg" for a in procedure]
    spec = load_spec({
        "gyroreq": 1, "name": "one gyro, levelled table",
        "site": {"latitude": "45 deg", "gravity": f"{G!r} m/s^2"},
        "alignment": {"time": f"{time!r} s", "max_tilt": f"{tilt / DEG!r} deg",
                      "heading": "worst" if heading is None else f"{heading / DEG!r} deg",
                      "configuration": "single-axis", "positions": positions,
                      "index_time": f"{index_time!r} s", "table": "levelled"}})
    op = spec.op
    assert op.table == "levelled" and op.configuration == "single-axis"
    assert op.max_tilt == pytest.approx(tilt, abs=1e-15) and op.latitude == pytest.approx(LAT)
    return op


def full(op: OperatingPoint) -> bool:
    return any(abs(math.sin(b)) > 1e-9 for b in op.procedure.angles)


# --------------------------------------------------------------------------- the physics

def geometry(case: strict.Case) -> tuple[float, float]:
    """(e, A_y): depression and azimuth of the body y axis at dwell 0."""
    y = alg.body_to_nav(case.heading, case.pitch, case.roll)[:, 1]
    return math.asin(y[2]), math.atan2(y[1], y[0])


def dwell_readings(op: OperatingPoint, case: strict.Case) -> tuple[np.ndarray, np.ndarray]:
    """The y gyro's and y accelerometer's true readings at each dwell, C_nb,p = R_z(β_p)·C_nb,0."""
    c0 = alg.body_to_nav(case.heading, case.pitch, case.roll)
    omega_n, f_n = np.array([W, 0.0, -V]), np.array([0.0, 0.0, -G])
    turned = [alg.rot_z(beta) @ c0 for beta in op.procedure.angles]
    return np.array([(c.T @ omega_n)[1] for c in turned]), np.array([(c.T @ f_n)[1] for c in turned])


def physics_azimuth(op: OperatingPoint, m: np.ndarray, f: np.ndarray, east_half: bool) -> float:
    """A_y from the readings: least squares of m_p = a cos β_p − s sin β_p + c."""
    beta = np.asarray(op.procedure.angles)
    if full(op):
        design = np.stack([np.cos(beta), -np.sin(beta), np.ones_like(beta)], -1)
        a, s, _ = np.linalg.lstsq(design, m, rcond=None)[0]
        return math.atan2(s, a)
    design = np.stack([np.cos(beta), np.ones_like(beta)], -1)
    a, _ = np.linalg.lstsq(design, m, rcond=None)[0]
    sin_e = -float(np.mean(f)) / G
    angle = math.acos(a / (W * math.sqrt(1 - sin_e**2)))
    return angle if east_half else -angle


PROCEDURES = ["2", "2-symmetric", "4", "4-symmetric", [0.0, 2 * math.pi / 3, 4 * math.pi / 3]]


@pytest.mark.parametrize("procedure", PROCEDURES, ids=lambda p: p if isinstance(p, str) else "3")
def test_linearisation_matches_the_physical_estimator(procedure):
    """∂A_y/∂(dwell p's y gyro and y accelerometer means) of the model against central
    differences of :func:`physics_azimuth` (steps 1e-6·W and 1e-6·g: truncation ~1e-12,
    rounding ~1e-10 relative, of gradients of order 1/W and 1/g; tolerance 1e-6 of that
    order); the dwell truths of the model against the turned attitude's."""
    op = op_at(procedure, tilt=4 * DEG, heading=None)
    cases = list(strict.cases(op, "arcsin-arccos", headings=[0.3, 2.0]))
    lin = strict.linearize(op, cases, "arcsin-arccos")
    for c, case in enumerate(cases):
        m, f = dwell_readings(op, case)
        _, a_y = geometry(case)
        east = a_y >= 0
        assert physics_azimuth(op, m, f, east) == pytest.approx(a_y, abs=1e-9)
        for p in range(op.procedure.positions):
            at = lin.at_position(p)
            assert at.rate[c, 1] == pytest.approx(m[p], abs=1e-15)
            assert at.force[c, 1] == pytest.approx(f[p], abs=1e-12)
            gradient = lin.dwell_gradient(p)[c]
            assert np.all(gradient[[0, 2, 3, 5]] == 0.0)
            for k, (truth, step) in enumerate(((m, 1e-6 * W), (f, 1e-6 * G))):
                up, down = truth.copy(), truth.copy()
                up[p] += step
                down[p] -= step
                args_up = (up, f) if k == 0 else (m, up)
                args_down = (down, f) if k == 0 else (m, down)
                numeric = (physics_azimuth(op, *args_up, east)
                           - physics_azimuth(op, *args_down, east)) / (2 * step)
                scale = 1 / W if k == 0 else 1 / G
                assert gradient[1 + 3 * k] == pytest.approx(numeric, abs=1e-6 * scale), (p, k)


# --------------------------------------------------------------------------- closed forms

def sensitivity(op: OperatingPoint, term: str) -> float:
    return float(strict.sensitivities(op, RSS)[TERM_IDS.index(term)])


def worst(op: OperatingPoint, form) -> float:
    """The largest of ``form(e, A_y)`` over the tilt sign cases."""
    return max(form(*geometry(case)) for case in tilt_cases(op))


@pytest.mark.parametrize("tilt", [0.0, 5 * DEG])
def test_opposed_closed_forms(tilt):
    op = op_at("2", tilt=tilt, time=600.0, index_time=10.0)
    t_d = (600.0 - 10.0) / 2
    assert sensitivity(op, "gyro.bias_repeatability") == 0.0
    assert sensitivity(op, "gyro.g_sensitivity") == 0.0
    accel = sensitivity(op, "accel.bias_repeatability")
    if tilt == 0.0:
        assert accel == 0.0
    else:   # the bias tilts ê: cos Â = cos A·cos e/cos ê
        assert accel == pytest.approx(worst(op, lambda e, a: abs(math.tan(e) / math.tan(a))
                                            / (G * math.cos(e))), rel=1e-9)
        assert accel > 0
    assert sensitivity(op, "gyro.random_walk") == pytest.approx(
        worst(op, lambda e, a: 1 / (W * math.cos(e) * abs(math.sin(a)) * math.sqrt(2 * t_d))),
        rel=1e-9)
    assert sensitivity(op, "indexing.angle_error") == pytest.approx(0.5, rel=1e-9)


@pytest.mark.parametrize("name", ["4", "4-symmetric"])
@pytest.mark.parametrize("tilt", [0.0, 5 * DEG])
def test_full_closed_forms(name, tilt):
    """Σ e^{iβ} = Σ e^{2iβ} = 0: a and s uncorrelated of variance N²/(T_d·P/2)."""
    op = op_at(name, tilt=tilt, time=600.0, index_time=10.0)
    positions, t_d = op.procedure.positions, op.procedure.dwell(600.0)
    for term in ("gyro.bias_repeatability", "gyro.g_sensitivity", "gyro.scale_factor",
                 "accel.bias_repeatability", "accel.scale_factor", "accel.misalignment"):
        assert sensitivity(op, term) == 0.0, term
    assert sensitivity(op, "gyro.random_walk") == pytest.approx(
        worst(op, lambda e, a: 1 / (W * math.cos(e) * math.sqrt(positions * t_d / 2))), rel=1e-9)
    if name == "4":   # stops at 90°, 180°, 270°: (2/P)·√Σ sin⁴(A_y + β)
        assert sensitivity(op, "indexing.angle_error") == pytest.approx(
            worst(op, lambda e, a: 0.5 * math.sqrt(2 * math.cos(a) ** 4 + math.sin(a) ** 4)),
            rel=1e-9)


def test_full_worst_heading_angle_error_and_random_walk():
    """At the worst heading: ε/√2 (A_y = 0) and N/(W cos e √(P·T_d/2)), e at most the tilt."""
    op = op_at("4", tilt=0.0, heading=None, time=600.0, index_time=10.0)
    assert sensitivity(op, "indexing.angle_error") == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    assert sensitivity(op, "gyro.random_walk") == pytest.approx(
        1 / (W * math.sqrt(4 * op.procedure.dwell(600.0) / 2)), rel=1e-9)


def test_triad_angle_error_on_a_levelled_table_is_a_turn_about_the_vertical():
    """A dwell turned by ε about the vertical reads its level-frame rate turned by ε: the
    heading errs by ε/2 for 2 positions at any tilt and either vertical rate."""
    for vertical in ("measured", "known"):
        op = OperatingPoint(latitude=LAT, alignment_time=600.0, max_tilt=5 * DEG, heading=None,
                            configuration="three-axis", gravity=G,
                            procedure=named_procedure("2", 10.0), table="levelled",
                            vertical=vertical)  # type: ignore[arg-type]
        assert sensitivity(op, "indexing.angle_error") == pytest.approx(0.5, rel=1e-9), vertical


@pytest.mark.parametrize("name", ["2", "4"])
def test_batches_over_latitude_and_time_are_the_point_by_point_figures(name):
    """The latitude basis (A/W + B + C·V/W) and the time batch hold for this estimator too:
    every figure to 1e-12 relative of :func:`strict.sensitivities` at each point."""
    op = op_at(name, tilt=3 * DEG, heading=None)
    latitudes = np.radians([0.0, 20.0, 40.0, 60.0, 75.0])
    batch = strict.sensitivities_over_latitude(op, RSS, latitudes)
    one = np.array([strict.sensitivities(op.with_(latitude=float(phi)), RSS) for phi in latitudes])
    np.testing.assert_allclose(batch, one, rtol=1e-12, atol=0.0)
    times = np.array([300.0, 600.0, 1200.0])
    batch = strict.sensitivities_over_time(op, RSS, times)
    one = np.array([strict.sensitivities(op.with_(alignment_time=float(t)), RSS) for t in times])
    np.testing.assert_allclose(batch, one, rtol=1e-12, atol=0.0)


# --------------------------------------------------------------------------- the exact check

@pytest.mark.parametrize("name", ["2", "4"])
def test_exact_estimator_on_the_dwells_agrees_with_first_order(name):
    """Small errors (second order below 1e-3 relative): exact/first order within 1e-2; what
    cancels is exactly 0 on the dwells too."""
    op = op_at(name, tilt=3 * DEG, heading=None)
    values = dict.fromkeys(TERM_IDS, 0.0)
    values.update({"gyro.bias_repeatability": 1 * DEG_H, "gyro.random_walk": 0.01 * DEG / 60,
                   "gyro.scale_factor": 1e-4, "gyro.misalignment": 20 / 3600 * DEG,
                   "accel.bias_repeatability": 1e-3, "accel.misalignment": 60 / 3600 * DEG,
                   "indexing.angle_error": 10 / 3600 * DEG})
    check = validity.check(op, RSS, np.array([values[t] for t in TERM_IDS]))
    assert check.status == "valid"
    for term in check.terms.values():
        if term.first_order == 0.0:
            assert term.exact is not None and abs(term.exact) <= validity.EXACT_ZERO, term.id
        else:
            assert term.exact == pytest.approx(term.first_order, rel=1e-2), term.id
    assert check.terms["gyro.bias_repeatability"].first_order == 0.0
    assert (check.terms["accel.bias_repeatability"].first_order == 0.0) == (name == "4")


@pytest.mark.parametrize(("name", "term", "value"), [
    ("2", "gyro.scale_factor", 0.5),        # (1 + s)·cos A_y = 1.06 at A_y = 45°: beyond the arccos
    ("4", "gyro.random_walk", 10 * W * math.sqrt(600.0)),   # a dwell's noise of 10 W or more
])
def test_exact_check_on_the_dwells_finds_the_impossible(name, term, value):
    op = op_at(name, tilt=3 * DEG, heading=None)
    values = np.array([value if t == term else 0.0 for t in TERM_IDS])
    check = validity.check(op, RSS, values)
    assert check.status == "impossible"
    assert check.terms[term].exact is None and check.impossible_terms == [term]


# --------------------------------------------------------------------------- simulated against analytic

SIM_TERMS = ["gyro.random_walk", "gyro.rate_random_walk", "gyro.in_run_bias", "gyro.scale_factor",
             "gyro.misalignment", "gyro.quantization", "accel.bias_repeatability",
             "accel.in_run_bias", "accel.scale_factor", "accel.misalignment",
             "accel.velocity_random_walk", "indexing.angle_error", "indexing.repeatability"]
VALUES = {**EVERY_TERM_1SIGMA, "gyro.bias_repeatability": 1 * DEG_H, "accel.bias_repeatability": 1e-3}
LEVELS = ErrorLevels(np.array([VALUES[t] for t in TERM_IDS]))
RUNS = 2000
SIM_T, SIM_TAU, SIM_RATE = 80.0, 8.0, 2.0


def quantization_sigma(op: OperatingPoint, lin: strict.Linearization, term: str, pulse: float) -> float:
    """RMS over the tilt cases of √(Σ_p (∂A/∂m_p)² r_p(1 − r_p))·μ/T_d: dwell p's count is
    wrong by −r_p or 1 − r_p pulses from its own random phase, r_p = frac(m_p·T_d/μ) of the
    dwell's true reading (from the turned attitude)."""
    t_d = op.procedure.dwell(op.alignment_time)
    column = 1 if term.startswith("gyro") else 4
    variances = []
    for c, case in enumerate(tilt_cases(op)):
        readings = dwell_readings(op, case)[0 if column == 1 else 1]
        r = np.mod(readings * t_d / pulse, 1.0)
        grads = np.array([lin.dwell_gradient(p)[c, column] for p in range(op.procedure.positions)])
        variances.append(np.sum(grads**2 * r * (1 - r)) / t_d**2)
    return pulse * math.sqrt(np.mean(variances))


@pytest.mark.slow  # 2000 simulated runs per case
@pytest.mark.parametrize("name", ["2", "4"])
@pytest.mark.parametrize("term", SIM_TERMS)
def test_simulated_sigma_matches_the_analytic_sigma(name, term):
    """Each term alone, 2000 runs at 2 Hz, T = 80 s, τ = 8 s, tilt 3°, heading 30°: the RMS of
    the simulated errors against the strict σ (RMS over the four tilt sign cases the runs meet,
    Var = x²·Σ_k c_k² for per-component draws of 1σ x; the pulse values by the dwells' exact
    r(1 − r)). Tolerance: 4 standard errors of an RMS of n runs, √((m₄/m₂² − 1)/(4n)) relative
    (1.6 % for normal errors at n = 2000). Where the model cancels the term, the runs' errors
    are below 1e-12 rad."""
    op = op_at(name, tilt=3 * DEG, heading=30 * DEG, time=SIM_T, index_time=SIM_TAU)
    seed = 9100 + 100 * ["2", "4"].index(name) + SIM_TERMS.index(term)
    errors = monte_carlo(op, LEVELS.only(term), RUNS, seed=seed, rate_hz=SIM_RATE)
    lin = strict.linearize(op, tilt_cases(op), "arcsin-arccos")
    if term.endswith(".quantization"):
        expected = quantization_sigma(op, lin, term, VALUES[term])
    else:
        c = strict.coefficients(lin, op, RSS, term)
        expected = VALUES[term] * math.sqrt(np.mean(np.sum(c**2, axis=1)))
    if expected == 0:   # four directions: the scale factor and the accelerometer cancel
        assert name == "4" and (term == "gyro.scale_factor" or term.startswith("accel"))
        assert np.max(np.abs(errors)) < 1e-12
        return
    rms = math.sqrt(np.mean(errors**2))
    assert rms / expected == pytest.approx(1.0, abs=4 * rms_relative_error(errors))


@pytest.mark.parametrize("name", ["2", "4"])
def test_simulator_turns_the_unit_about_the_vertical(name):
    """Deterministic runs tilted 5° (no noise, no quantiser): stop s at β_s + ε_s turned about
    the vertical, a gyro bias and an accelerometer bias. The simulated error equals, to
    rounding, :func:`physics_azimuth` on the readings of the turned attitudes
    R_z(β_p + ε_p)·C_nb,0 minus A_y of the first dwell (not linearised)."""
    op = op_at(name, tilt=5 * DEG, heading=30 * DEG, time=SIM_T, index_time=SIM_TAU)
    turns = op.procedure.turns
    eps = np.array([[2e-3, -1e-3, 5e-4][:turns], [-3e-3, 4e-3, 1e-3][:turns]])
    pitch, roll = np.array([5 * DEG, -5 * DEG]), np.array([5 * DEG, 5 * DEG])
    gyro_b, accel_b = np.array([[3e-6], [-2e-6]]), np.array([[2e-3], [-1e-3]])
    errors = (RunErrors.zeros(2).with_term("indexing.angle_error", eps, "single-axis")
              .with_term("gyro.bias_repeatability", gyro_b, "single-axis")
              .with_term("accel.bias_repeatability", accel_b, "single-axis"))
    got = simulate_runs(op, pitch, roll, errors, SIM_RATE)
    omega_n, f_n = np.array([W, 0.0, -V]), np.array([0.0, 0.0, -G])
    for run in range(2):
        case = strict.Case(op.heading, float(pitch[run]), float(roll[run]))
        c0 = alg.body_to_nav(case.heading, case.pitch, case.roll)
        stops = [0.0, *eps[run]]
        m, f = [], []
        for beta, stop in zip(op.procedure.angles, op.procedure.stops(), strict=True):
            c = alg.rot_z(beta + stops[stop]) @ c0
            m.append((c.T @ omega_n)[1] + gyro_b[run, 0])
            f.append((c.T @ f_n)[1] + accel_b[run, 0])
        _, a_y = geometry(case)
        want = physics_azimuth(op, np.array(m), np.array(f), a_y >= 0) - a_y
        assert got[run] == pytest.approx(want, abs=1e-12), run
        assert abs(want) > 1e-5   # the errors do not vanish


@pytest.mark.parametrize("name", ["2", "4"])
def test_simulated_gyro_bias_cancels(name):
    """1 °/h (≈ 0.1 W), tilted 3°: the bias and −V sin e are the same constant at every dwell."""
    op = op_at(name, tilt=3 * DEG, heading=30 * DEG, time=SIM_T, index_time=SIM_TAU)
    errors = monte_carlo(op, LEVELS.only("gyro.bias_repeatability"), 200, seed=5, rate_hz=SIM_RATE)
    assert np.max(np.abs(errors)) < 1e-12


# --------------------------------------------------------------------------- the north finder

def north_finder(*sets: str) -> api.Result:
    return api.report(str(ROOT / "specs" / "north-finder.yaml"), set=list(sets))


def test_north_finder_on_its_levelled_table():
    """1 °/h bias, 0.01 °/√h ARW, 100 µg accelerometer bias, one gyro at 45° N, tilt 0.5°,
    3′, 10 s per turn, T = 150 min, worst heading. Levelled, 2 positions: the random walk
    N·k/(W√(T − τ)) with k = max 1/(cos e |sin A_y|) over the cases (A = ±45°, ±135° and the
    tilt signs), the same as on the case axis; the accelerometer bias leaves
    max |cot A_y| tan e·b/(g cos e) ≈ 0.003′ (0 on the case axis, where it reverses); ready
    when N·k/(W√(T − τ)) meets √(3′² − floor²). 4 positions: N/(W cos e √(2T_d)) with
    T = 4T_d + 3τ, and every other given term cancels."""
    doc = north_finder("alignment.table=levelled").document
    point, budget = doc["operating_point"], {t["id"]: t for t in doc["terms"]}
    g, tau = point["gravity_mps2"], 10.0
    arw, bias_a = budget["gyro.random_walk"]["value_si"], budget["accel.bias_repeatability"]["value_si"]
    assert arw == pytest.approx(0.01 * DEG / 60, rel=1e-12) and bias_a == pytest.approx(
        100e-6 * 9.80665, rel=1e-12)
    op = op_at("2", tilt=0.5 * DEG, heading=None)
    geometries = [geometry(c) for c in strict.cases(op, "arcsin-arccos")]
    k = max(1 / (math.cos(e) * abs(math.sin(a))) for e, a in geometries)
    floor = max(abs(math.tan(e) / math.tan(a)) * bias_a / (g * math.cos(e)) for e, a in geometries)
    e_max = max(abs(e) for e, _ in geometries)
    assert 0.0029 < floor / ARCMIN < 0.0031
    assert point["procedure"]["table"] == "levelled"
    rows = {r["procedure"]["name"]: r for r in doc["procedures"]["rows"]}
    case = {r["procedure"]["name"]: r for r in north_finder().document["procedures"]["rows"]}
    target = 3 * ARCMIN
    assert rows["2"]["readiness_s"] == pytest.approx(
        (arw * k / W) ** 2 / (target**2 - floor**2) + tau, rel=1e-4)
    assert rows["2"]["limit_arcmin"] == pytest.approx(floor / ARCMIN, rel=1e-3)
    assert case["2"]["readiness_s"] == pytest.approx((arw * k / W) ** 2 / target**2 + tau, rel=1e-4)
    assert case["2"]["limit_arcmin"] < 1e-4
    assert rows["4"]["readiness_s"] == pytest.approx(
        4 * (arw / (W * math.cos(e_max) * target)) ** 2 / 2 + 3 * tau, rel=1e-4)
    assert rows["4"]["limit_arcmin"] < 1e-4
    assert rows["1"]["readiness_s"] is None
    assert budget["gyro.bias_repeatability"]["azimuth_error_arcmin"] == 0.0
    assert budget["accel.bias_repeatability"]["azimuth_error_arcmin"] == pytest.approx(
        floor / ARCMIN, rel=1e-6)
    assert budget["gyro.random_walk"]["azimuth_error_arcmin"] == pytest.approx(
        arw * k / (W * math.sqrt(9000.0 - tau)) / ARCMIN, rel=1e-9)
    assert doc["validity"]["status"] == "valid"


def test_north_finder_levelled_report_says_so(tmp_path):
    out = tmp_path / "report.md"
    assert main(["report", str(ROOT / "specs" / "north-finder.yaml"), "--set",
                 "alignment.table=levelled", "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert "turned about the local vertical (levelled table)" in text


@pytest.mark.parametrize(("fmt", "lang", "phrase"), [
    ("md", "en", "turns the unit about the local vertical (levelled table) between dwells"),
    ("md", "ru", "блок поворачивается вокруг местной вертикали (горизонтированный стол) между"),
    ("md", "uk", "блок повертається навколо місцевої вертикалі (горизонтований стіл) між"),
    ("tex", "en", "turns the unit about the local vertical (levelled table) between dwells"),
])
def test_simulation_report_names_the_levelled_table(tmp_path, fmt, lang, phrase):
    out = tmp_path / f"sim.{fmt}"
    code = main(["simulate", str(ROOT / "specs" / "north-finder.yaml"), "--set",
                 "alignment.table=levelled", "--runs", "20", "--rate", "0.2", "--format", fmt,
                 "--lang", lang, "-o", str(out), *(["--standalone"] if fmt == "tex" else [])])
    assert code in (0, 1)
    text = out.read_text(encoding="utf-8")
    assert phrase in text and "case z axis" not in text and "оси z корпуса" not in text


# --------------------------------------------------------------------------- bad input

SPEC = """gyroreq: 1
name: north finder
site: {latitude: 45 deg}
alignment: {time: 10 min, configuration: single-axis, table: levelled, POSITIONS}
requirement: {azimuth: 3 arcmin}
sensors:
  gyro: {bias_repeatability: 1 deg/h, random_walk: 0.01 deg/sqrt(h)}
"""


@pytest.mark.parametrize(("good", "bad", "field"), [
    ("positions: [0 deg, 180 deg]", "positions: [0 deg, 90 deg]", "alignment.positions"),
    ("positions: 4", "positions: [0 deg, 90 deg, 90 deg, 0 deg]", "alignment.positions"),
    ("positions: 2, heading: 30 deg", "positions: 2, heading: 90 deg", "alignment.heading"),
])
def test_levelled_one_gyro_is_accepted_and_what_separates_nothing_refused(tmp_path, capsys, good,
                                                                          bad, field):
    """Opposed or three or more directions are accepted on a levelled table; 0° and 90° leave
    the bias and the Earth rate inseparable on any table, and a sensing axis North-South has
    no azimuth with opposed directions: one line naming the file and the field, exit 2,
    nothing written."""
    for positions, refused in ((good, False), (bad, True)):
        path = tmp_path / "spec.yaml"
        path.write_text(SPEC.replace("POSITIONS", positions), encoding="utf-8")
        out = tmp_path / f"out-{refused}.md"
        code = main(["report", str(path), "-o", str(out)])
        err = capsys.readouterr().err.strip()
        assert (code == 2) == refused and code in (0, 1, 2), (positions, code, err)
        if not refused:   # 1: the requirement is not met in 10 min
            assert "levelled table" in out.read_text(encoding="utf-8")
            continue
        assert len(err.splitlines()) == 1 and str(path) in err and field in err, err
        assert not out.exists()
