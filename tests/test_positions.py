"""Multi-position alignment: closed forms, and the linearisation against the exact estimator.

Closed forms (derived here, level case unless said otherwise; W = Ω cos φ, T the total time,
τ the time per turn, T_d the dwell):

* three-axis atan2, δA = −(sin A·δω_x + cos A·δω_y)/W on the case-frame mean;
  2 positions (0°, 180°) average R_z(0)m₀ and R_z(180°)m₁: a body-frame horizontal bias
  cancels; white noise of density N gives per component (N²/T_d + N²/T_d)/4 = N²/(T − τ),
  so σ_A = N/(W·√(T − τ)) (the random walk over the total dwell time);
* a ramp δω·t/T: dwell means u_p = t̄_p/T, the demodulated error (u₀ − u₁)/2·δω =
  −(T_d + τ)/(2T)·δω; the order 0, 180, 180, 0 gives (u₀ − u₁ − u₂ + u₃)/4 = 0;
* an indexing angle error ε per stop: the stop's dwell reads R_z(−ε)·m, so the case-frame
  mean turns by −ε/P per stopped dwell: σ_A = ε/2 (2 positions), ε·√3/4 (4 positions);
* a bias change Δ at the turns (1σ, every gyro axis), three-axis level: the case-frame
  horizontal mean is Σ_p R_z(β_p)·b_p/P, so for unit factors L_pr of the time law
  Var(δω_x) = Var(δω_y) = Σ_r |Σ_p L_pr·e^{iβ_p}|²/P² (the x gyro gives Re, the y gyro Im,
  and δω_x, δω_y are uncorrelated), σ_A = √(Σ_r |Σ_p L_pr e^{iβ_p}|²)/(P·W) at any heading.
  ``cumulative`` (a step at each turn, kept): the factor of turn j is the tail sum over the
  dwells from that turn on; ``independent`` (each stop its own offset from the first
  stop's): the sum over the stop's dwells. With e^{iβ} = 1, i, −1, −i:
  2 positions (1, −1): both |−1|² = 1, Δ/(2W);
  4 positions (1, i, −1, −i): tails −1, −1 − i, −i → 1 + 2 + 1 = 4, Δ/(2W); stops i, −1, −i
  → 3, Δ√3/(4W);
  0, 180, 180, 0 (1, −1, −1, 1; stops 0, 1, 1, 2): tails −1, 1 → 2, Δ√2/(4W); stops −2, 1
  → 5, Δ√5/(4W): the independent law gives √(5/2) ≈ 1.58× the cumulative one;
  0, 90, 180, 270, 270, 180, 90, 0 (stops 0, 1, 2, 3, 3, 4, 5, 6): tails −1, −1 − i, −i, i,
  1 + i, 1 → 8, Δ√2/(4W); stops i, −1, −2i, −1, i, 1 → 9, 3Δ/(8W);
* one gyro, 0, 180, 180, 0: u_y = Σ_p cos β_p·m_p/4 (the columns cos β_p and 1 are
  orthogonal), the same sums as the x component above: the ratio of the laws is √(5/2) too;
* one gyro, 2 positions: the half-difference (m₀ − m₁)/2 has no bias and white-noise
  variance N²/(2T_d); 4 positions: both components, each N²/(2T_d), and the atan2-type
  solution has σ_A = N/(W·√(2T_d)) at every heading.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from gyroreq.model import alignment as alg
from gyroreq.model import strict
from gyroreq.model.dwells import random_walk_covariance, time_factors
from gyroreq.model.operating_point import ModelOptions, OperatingPoint
from gyroreq.model.procedure import Procedure, named_procedure
from gyroreq.terms import TERM_IDS

DEG = math.pi / 180
DEG_H = DEG / 3600
LAT = 45 * DEG
T = 600.0
TAU = 12.0
OPTIONS = ModelOptions(axes="rss", quantization="sigma")


def op_with(name: str, *, heading: float | None = 30 * DEG, tilt: float = 0.0,
            configuration: str = "three-axis", index_time: float = TAU,
            vertical: str | None = "measured") -> OperatingPoint:
    """The case-axis table; the three-axis estimator levels all three gyros unless told
    (``vertical``: the closed forms below are those of the measured vertical rate)."""
    return OperatingPoint(latitude=LAT, alignment_time=T, max_tilt=tilt, heading=heading,
                          configuration=configuration, gravity=9.80,
                          procedure=named_procedure(name, index_time), vertical=vertical)


def s(op: OperatingPoint, term: str, options: ModelOptions = OPTIONS) -> float:
    return float(strict.sensitivities(op, options)[TERM_IDS.index(term)])


# --------------------------------------------------------------------------- time factors

def test_one_dwell_gives_the_familiar_factors():
    one = Procedure()
    assert time_factors(one, T, "white")[0, 0] == pytest.approx(1 / math.sqrt(T))
    assert time_factors(one, T, "pulse")[0, 0] == pytest.approx(1 / T)
    assert time_factors(one, T, "walk")[0, 0] ** 2 == pytest.approx(T / 3)
    assert time_factors(one, T, "in_run", "ramp")[0, 0] == pytest.approx(0.5)
    assert time_factors(one, T, "in_run", "random_walk")[0, 0] ** 2 == pytest.approx(1 / 3)
    assert time_factors(one, T, "stop").shape == (1, 0)


def test_random_walk_covariance_by_quadrature():
    """∫∫ min(s, t) over two dwells by a 400 × 400 midpoint rule (error ~1e-6 relative)."""
    intervals = np.array([[0.0, 100.0], [130.0, 230.0]])
    n = 400
    grids = [a + (np.arange(n) + 0.5) * (b - a) / n for a, b in intervals]
    numeric = np.array([[np.mean(np.minimum.outer(gp, gq)) for gq in grids] for gp in grids])
    np.testing.assert_allclose(random_walk_covariance(intervals), numeric, rtol=1e-5)


def test_dwells_and_turns():
    p = named_procedure("2-symmetric", 10.0)
    assert (p.positions, p.turns) == (4, 2)
    assert p.dwell(600.0) == pytest.approx(145.0)
    np.testing.assert_allclose([a for a, _ in p.intervals(600.0)], [0, 155, 300, 455])
    np.testing.assert_array_equal(p.stops(), [0, 1, 1, 2])


# --------------------------------------------------------------------------- closed forms

def test_two_positions_cancel_the_horizontal_bias_and_average_the_noise():
    op1 = op_with("1")
    op2 = op_with("2")
    w = op2.horizontal_earth_rate
    assert s(op1, "gyro.bias_repeatability") > 1e3
    assert s(op2, "gyro.bias_repeatability") < 1e-9 * s(op1, "gyro.bias_repeatability")
    assert s(op2, "gyro.random_walk") == pytest.approx(1 / (w * math.sqrt(T - TAU)), rel=1e-9)
    assert s(op1, "gyro.random_walk") == pytest.approx(1 / (w * math.sqrt(T)), rel=1e-9)


@pytest.mark.parametrize("heading", [0.0, 30 * DEG, 45 * DEG, 100 * DEG])
def test_ramp_drift_depends_on_the_order(heading):
    op2 = op_with("2", heading=heading)
    w = op2.horizontal_earth_rate
    dwell = (T - TAU) / 2
    expected = (dwell + TAU) / (2 * T) / w * math.hypot(math.sin(heading), math.cos(heading))
    assert s(op2, "gyro.in_run_bias") == pytest.approx(expected, rel=1e-9)
    assert s(op_with("2-symmetric", heading=heading), "gyro.in_run_bias") < 1e-9 * expected


def test_indexing_terms_closed_forms():
    # ΔA = Σ_p ε_stop(p)/P: stops [0, 1] → ε/2; [0, 1, 2, 3] → ε√3/4; [0, 1, 1, 2] → ε√5/4
    for name, angle_factor in (("2", 0.5), ("4", math.sqrt(3) / 4),
                               ("2-symmetric", math.sqrt(5) / 4)):
        assert s(op_with(name), "indexing.angle_error") == pytest.approx(angle_factor, rel=1e-9)
    assert s(op_with("1"), "indexing.angle_error") == 0.0


REPEATABILITY_SUMS = {  # name: (P, Σ_r |Σ_p L_pr e^{iβ_p}|² cumulative, independent); module doc
    "2": (2, 1, 1), "4": (4, 4, 3), "2-symmetric": (4, 2, 5), "4-symmetric": (8, 8, 9)}


@pytest.mark.parametrize("name", list(REPEATABILITY_SUMS))
@pytest.mark.parametrize("heading", [30 * DEG, 100 * DEG])
def test_repeatability_laws_closed_forms(name, heading):
    positions, cumulative, independent = REPEATABILITY_SUMS[name]
    op = op_with(name, heading=heading)
    w = op.horizontal_earth_rate
    for law, total in (("cumulative", cumulative), ("independent", independent)):
        options = ModelOptions(axes="rss", quantization="sigma", repeatability_law=law)
        assert s(op, "indexing.repeatability", options) == pytest.approx(
            math.sqrt(total) / (positions * w), rel=1e-9), law
    # the default is the independent law
    assert s(op, "indexing.repeatability") == pytest.approx(
        math.sqrt(independent) / (positions * w), rel=1e-9)


def test_the_independent_law_is_1_58_times_the_cumulative_for_the_symmetric_order():
    """0, 180, 180, 0: √5/4 against √2/4 (module doc), three-axis and one gyro alike; for
    4 positions the independent law is the smaller, √3/2 of the cumulative one."""
    def ratio(name, configuration="three-axis"):
        op = op_with(name, configuration=configuration)
        return (s(op, "indexing.repeatability", replace(OPTIONS, repeatability_law="independent"))
                / s(op, "indexing.repeatability", replace(OPTIONS, repeatability_law="cumulative")))

    assert ratio("2-symmetric") == pytest.approx(math.sqrt(5 / 2), rel=1e-9)
    assert round(math.sqrt(5 / 2), 2) == 1.58
    assert ratio("2-symmetric", "single-axis") == pytest.approx(math.sqrt(5 / 2), rel=1e-9)
    assert ratio("2") == pytest.approx(1.0, rel=1e-9)
    assert ratio("4") == pytest.approx(math.sqrt(3) / 2, rel=1e-9)


def test_time_factors_of_the_repeatability_laws():
    """0, 180, 180, 0 (stops 0, 1, 1, 2): independent, one column per stop after the first
    (the stop's own offset); cumulative, one per turn, ones from that turn on."""
    p = named_procedure("2-symmetric", TAU)
    np.testing.assert_array_equal(time_factors(p, T, "turn", repeatability="independent"),
                                  [[0, 0], [1, 0], [1, 0], [0, 1]])
    np.testing.assert_array_equal(time_factors(p, T, "turn", repeatability="cumulative"),
                                  [[0, 0], [1, 0], [1, 0], [1, 1]])
    np.testing.assert_array_equal(time_factors(p, T, "turn"), time_factors(p, T, "stop"))
    with pytest.raises(ValueError, match="repeatability law 'walk'"):
        time_factors(p, T, "turn", repeatability="walk")


def test_single_gyro_two_and_four_positions():
    heading = 30 * DEG
    for name in ("2", "4"):
        op = op_with(name, heading=heading, configuration="single-axis", tilt=3 * DEG)
        assert s(op, "gyro.bias_repeatability") < 1e-12 * 1e4
        assert s(op, "accel.bias_repeatability") < 1e-12 * 1e4
    # level, 2 positions: ΔA_y = −δω_y/(W sin A_y), with the sensing axis at A + 90°
    op = op_with("2", heading=heading, configuration="single-axis")
    dwell = (T - TAU) / 2
    sin_ay = abs(math.sin(heading + math.pi / 2))
    w = op.horizontal_earth_rate
    assert s(op, "gyro.random_walk") == pytest.approx(1 / (w * sin_ay * math.sqrt(2 * dwell)),
                                                      rel=1e-9)
    op4 = op_with("4", heading=None, configuration="single-axis")
    dwell4 = (T - 3 * TAU) / 4
    assert s(op4, "gyro.random_walk") == pytest.approx(1 / (w * math.sqrt(2 * dwell4)), rel=1e-6)


# --------------------------------------------------------------------------- exact estimator

def _demodulated_azimuth(op: OperatingPoint, case: strict.Case, rate_err, force_err) -> float:
    """Run the procedure dwell by dwell: body outputs R_z(β)ᵀ·truth + error(β), demodulate,
    estimate. ``*_err(body_rate, body_force, p)`` give each dwell's output error."""
    rate_c, force_c = alg.true_measurements(op.latitude, case.heading, case.pitch, case.roll,
                                            op.gravity, op.earth_rate)
    angles = op.procedure.angles
    rates, forces = [], []
    for p, beta in enumerate(angles):
        rz = alg.rot_z(beta)
        rb, fb = rz.T @ rate_c, rz.T @ force_c
        rates.append(rb + rate_err(rb, fb, p))
        forces.append(fb + force_err(rb, fb, p))
    if op.configuration == "three-axis":
        w = np.mean([alg.rot_z(b) @ r for b, r in zip(angles, rates, strict=True)], axis=0)
        f = np.mean([alg.rot_z(b) @ x for b, x in zip(angles, forces, strict=True)], axis=0)
        return float(alg.azimuth_three_axis(w, f, op.gravity, op.horizontal_earth_rate,
                                            algorithm="atan2"))
    # one gyro: least squares of m_p = −sin β·u_x + cos β·u_y + b
    h = np.array([[-math.sin(b), math.cos(b), 1.0] for b in angles])
    u = np.linalg.lstsq(h, np.array([r[1] for r in rates]), rcond=None)[0]
    v = np.linalg.lstsq(h, np.array([x[1] for x in forces]), rcond=None)[0]
    return float(alg.azimuth_single_axis_indexed(u[:2], v[:2], op.gravity, op.vertical_earth_rate))


PROCEDURES = [("three-axis", "2"), ("three-axis", "4"), ("three-axis", "2-symmetric"),
              ("single-axis", "4")]


@pytest.mark.parametrize(("configuration", "name"), PROCEDURES)
def test_linearisation_matches_the_exact_procedure(configuration, name):
    """Scale factor, skew and in-run ramp at a tilted attitude: c_k against central
    differences of the dwell-by-dwell estimator (h = 1e-6 of the signal; rtol 1e-5)."""
    op = op_with(name, configuration=configuration, tilt=4 * DEG)
    case = strict.Case(35 * DEG, 4 * DEG, -3 * DEG)
    lin = strict.linearize(op, [case], "atan2")
    k = 1  # the y axis exists in both configurations
    intervals = np.asarray(op.procedure.intervals(T))
    ramp = intervals.mean(axis=1) / T
    e = np.eye(3)
    def none(h):
        return lambda r, f, p: 0 * r

    checks = {
        "gyro.scale_factor": (lambda h: (lambda r, f, p: h * r[k] * e[k]), none),
        "accel.scale_factor": (none, lambda h: (lambda r, f, p: h * f[k] * e[k])),
        "gyro.in_run_bias": (lambda h: (lambda r, f, p: h * ramp[p] * e[k]), none),
        "gyro.misalignment": (lambda h: (lambda r, f, p: h * r[2] * e[k]), none),
    }
    component = {"gyro.scale_factor": 0, "accel.scale_factor": 0, "gyro.in_run_bias": 0,
                 "gyro.misalignment": 1 if configuration == "single-axis" else 3}  # the y→z skew
    options = ModelOptions(axes="worst", in_run="ramp")
    for term, (rate_err, force_err) in checks.items():
        c = strict.coefficients(lin, op, options, term)[0]
        index = component[term] if configuration == "single-axis" or term.endswith("misalignment") \
            else k
        # a rate error of 1e-4·W (relative second-order error ~1e-8); a ratio of 1e-6
        h = 1e-4 * op.horizontal_earth_rate if term == "gyro.in_run_bias" else 1e-6
        up = _demodulated_azimuth(op, case, rate_err(h), force_err(h))
        down = _demodulated_azimuth(op, case, rate_err(-h), force_err(-h))
        numeric = alg.wrap_angle(np.array(up - down)) / (2 * h)
        assert c[index] == pytest.approx(float(numeric), rel=1e-5, abs=1e-9), term


# --------------------------------------------------------------------------- validity

@pytest.mark.parametrize(("configuration", "name"), [("three-axis", "2"), ("three-axis", "4"),
                                                     ("single-axis", "2"), ("single-axis", "4")])
def test_exact_estimator_agrees_with_first_order(configuration, name):
    from gyroreq.model import validity

    op = op_with(name, heading=None, configuration=configuration, tilt=5 * DEG)
    values = np.zeros(len(TERM_IDS))
    for term, value in (("gyro.bias_repeatability", 1 * DEG_H), ("gyro.scale_factor", 100e-6),
                        ("gyro.random_walk", 0.01 * DEG / 60), ("accel.bias_repeatability", 1e-3),
                        ("indexing.angle_error", 20 * DEG / 3600)):
        values[TERM_IDS.index(term)] = value
    check = validity.check(op, OPTIONS, values)
    assert check.status == "valid", check
    for t in check.terms.values():
        if t.first_order > 1e-6:
            assert t.ratio == pytest.approx(1.0, abs=0.01), t


# --------------------------------------------------------------------------- bad input

SPEC = """gyroreq: 1
name: north finder
site: {latitude: 45 deg}
alignment: {time: 10 min, configuration: CONFIG, POSITIONS}
requirement: {azimuth: 3 arcmin}
sensors:
  gyro: {bias_repeatability: 1 deg/h, random_walk: 0.01 deg/sqrt(h)}
MODEL
"""


@pytest.mark.parametrize(("positions", "config", "model", "fragment"), [
    ("positions: 0", "three-axis", "", "alignment.positions: expected at least 1 position"),
    ("positions: -2", "three-axis", "", "alignment.positions: expected at least 1 position"),
    ("positions: 3", "three-axis", "", "alignment.positions: unknown procedure '3'"),
    ("positions: eight", "three-axis", "", "alignment.positions: unknown procedure 'eight'"),
    ("positions: [0 deg, 0 deg, 360 deg]", "three-axis", "", "all angles are equal"),
    ("positions: [0 deg, 90 deg]", "single-axis", "", "do not separate the bias"),
    ("positions: [0 deg, 180 m]", "three-axis", "", "alignment.positions[1]"),
    ("positions: 2, index_time: -1 s", "three-axis", "", "alignment.index_time: expected a time"),
    ("positions: 2, index_time: 10 min", "three-axis", "", "alignment.index_time: the 1 turn"),
    ("positions: 4, index_time: 4 min", "three-axis", "", "alignment.index_time: the 3 turn"),
    ("positions: 2, index_axis: x", "three-axis", "", "index_axis"),
    ("positions: 2", "three-axis", "model: {form: paper}", "model.form"),
    ("positions: 2", "three-axis", "model: {in_run_weight: 0.5}", "model.in_run_weight"),
])
def test_bad_procedures_exit_2_with_one_line(tmp_path, capsys, positions, config, model, fragment):
    from conftest import one_line

    from gyroreq.cli import main

    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.replace("CONFIG", config).replace("POSITIONS", positions)
                    .replace("MODEL", model), encoding="utf-8")
    out = tmp_path / "out.md"
    assert main(["report", str(path), "-o", str(out)]) == 2
    line = one_line(capsys)
    assert str(path) in line and fragment in line, line
    assert not out.exists()


# --------------------------------------------------------------------------- design

NOISE_ONLY = """gyroreq: 1
name: one-gyro north finder, noise only
site: {latitude: 45 deg}
alignment: {time: 90 min, configuration: single-axis, positions: 2, index_time: 15 s,
            max_tilt: 0 deg}
requirement: {azimuth: 3 arcmin}
sensors:
  gyro: {random_walk: 0.01 deg/sqrt(h)}
"""


def test_solve_for_positions_closed_form(tmp_path):
    """ARW only, one gyro, level, worst heading (ψ' = 45°), target t, τ per turn:
    2 positions σ = √2·N/(W·√(T − τ)) ⇒ T* = τ + 2(N/(W t))²; 0,180,180,0: T* = 2τ + 2(N/(W t))²;
    4 positions σ = N/(W·√((T − 3τ)/2)) at every heading ⇒ T* = 3τ + 2(N/(W t))²;
    one position (no bias here): T* = 2(N/(W t))². Without a bias the turns only cost time,
    so the best is 1."""
    from gyroreq.analyses.reporting import build_report
    from gyroreq.inputs.spec import load_spec

    path = tmp_path / "noise.yaml"
    path.write_text(NOISE_ONLY, encoding="utf-8")
    spec = load_spec(path)
    doc = build_report(spec, solve_for="alignment.positions").document["procedures"]
    rows = {r["procedure"]["name"]: r for r in doc["rows"]}
    n = 0.01 * DEG / 60
    w = spec.op.horizontal_earth_rate
    core = 2 * (n / (w * 3 * DEG / 60)) ** 2
    tau = 15.0
    expected = {"1": core, "2": tau + core, "2-symmetric": 2 * tau + core, "4": 3 * tau + core}
    for name, t_star in expected.items():
        assert rows[name]["readiness_s"] == pytest.approx(t_star, rel=1e-6), name
    assert doc["best"] == "1" and doc["spec"] == "2"


def test_bias_makes_indexing_win_and_the_report_shows_it(tmp_path):
    """With a 1 deg/h run-to-run bias one position never reaches 3′ (ΔA ≥ b/(W sin A_y));
    two positions cancel it, so the best procedure is an indexed one, and every format says so."""
    from gyroreq.cli import main

    path = tmp_path / "fog.yaml"
    path.write_text(NOISE_ONLY.replace("{random_walk: 0.01 deg/sqrt(h)}",
                                       "{random_walk: 0.01 deg/sqrt(h), bias_repeatability: 1 deg/h}"),
                    encoding="utf-8")
    out = tmp_path / "r.json"
    main(["report", str(path), "--solve-for", "alignment.positions", "-o", str(out)])
    import json

    doc = json.loads(out.read_text(encoding="utf-8"))
    rows = {r["procedure"]["name"]: r for r in doc["procedures"]["rows"]}
    assert rows["1"]["feasible"] is False
    w = doc["operating_point"]["earth_rate_radps"] * math.cos(LAT)
    bias = 1 * DEG_H
    limit = bias / (w * math.sin(math.pi / 4)) / (DEG / 60)  # b/(W sin A_y) at ψ' = 45°
    assert rows["1"]["limit_arcmin"] == pytest.approx(limit, rel=1e-6)
    assert doc["procedures"]["best"] == "2"
    tol = {t["id"]: t for t in doc["procedures"]["tolerances"]}
    assert tol["gyro.bias_repeatability"]["unbounded"] == [False, True, True, True, True]
    md = tmp_path / "r.md"
    main(["report", str(path), "--solve-for", "alignment.positions", "-o", str(md)])
    text = md.read_text(encoding="utf-8")
    assert "Procedure: 2 positions (0°, 180°), 1 turn(s) of 15 s" in text
    assert "Shortest readiness time: procedure 2." in text and "∞ (cancels)" in text
    html = tmp_path / "r.html"
    main(["report", str(path), "--solve-for", "alignment.positions", "-o", str(html)])
    page = html.read_text(encoding="utf-8")
    # contributions, waterfall, ΔA(T), ΔA(φ), ΔA against dwell per procedure, ratios
    assert page.count("<svg") == 6 and 'id="plot-procedures"' in page and 'id="procedures"' in page


def test_noise_study_refuses_a_multi_position_spec(tmp_path, capsys):
    from conftest import one_line

    from gyroreq.cli import main

    path = tmp_path / "fog.yaml"
    path.write_text(NOISE_ONLY, encoding="utf-8")
    assert main(["simulate", str(path), "--runs", "10", "--noise-study"]) == 2
    line = one_line(capsys)
    assert "alignment.positions" in line and "one-position" in line


# --------------------------------------------------------------------------- compare

COMPARE_SPEC = """gyroreq: 1
name: north finding at 45 N
site: {latitude: 45 deg}
alignment: {time: 10 min, index_time: 10 s, configuration: CONFIG, heading: 30 deg}
requirement: {azimuth: 3 arcmin}
candidates: ["catalogue:honeywell-hg1700", "catalogue:honeywell-hg9900", "catalogue:emcore-dsp-1760"]
"""


@pytest.mark.parametrize("configuration", ["three-axis", "single-axis"])
def test_compare_under_procedures_matches_the_report_of_each(tmp_path, configuration):
    """Each candidate's total under each procedure equals `report --sensors` of that procedure
    (two independent paths: the comparison and the budget), and the ranking is by best margin."""
    import json

    from gyroreq.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text(COMPARE_SPEC.replace("CONFIG", configuration), encoding="utf-8")
    out = tmp_path / "c.json"
    main(["compare", str(spec), "--procedures", "1,2,4", "-o", str(out)])
    doc = json.loads(out.read_text(encoding="utf-8"))["procedures"]
    assert doc["names"] == ["1", "2", "4"]
    names = {"Honeywell HG9900": "honeywell-hg9900", "EMCORE (formerly KVH Industries) DSP-1760":
             "emcore-dsp-1760", "Honeywell HG1700 (higher-end variants)": "honeywell-hg1700"}
    margins = []
    for cand in doc["ranking"]:
        sheet = names[cand["name"]]
        for k, name in enumerate(doc["names"]):
            variant = tmp_path / f"{sheet}-{name}.yaml"
            variant.write_text(COMPARE_SPEC.replace("CONFIG", configuration).replace(
                "index_time: 10 s", f"index_time: 10 s, positions: {name}"), encoding="utf-8")
            rep = tmp_path / f"{sheet}-{name}.json"
            main(["report", str(variant), "--sensors", f"catalogue:{sheet}", "-o", str(rep)])
            budget = json.loads(rep.read_text(encoding="utf-8"))
            assert cand["rows"][k]["total_arcmin"] == pytest.approx(
                budget["total"]["rss_arcmin"], rel=1e-9), (cand["name"], name)
        best = min(range(3), key=lambda k: (-cand["rows"][k]["margin_arcmin"],
                                            cand["rows"][k]["readiness_s"] or math.inf))
        assert cand["best"] == doc["names"][best]
        margins.append(cand["rows"][best]["margin_arcmin"])
    assert margins == sorted(margins, reverse=True)


def test_compare_procedures_bad_names(tmp_path, capsys):
    from conftest import one_line

    from gyroreq.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text(COMPARE_SPEC.replace("CONFIG", "three-axis"), encoding="utf-8")
    for bad in ("1,3", "", "two"):
        assert main(["compare", str(spec), "--procedures", bad]) == 2
        line = one_line(capsys)
        assert "--procedures" in line and "expected procedure names" in line


def test_readiness_curve_stays_where_the_turns_leave_a_dwell(tmp_path):
    """T*/4 can fall below the turning time n_t·τ: such points are left out of the curve."""
    from gyroreq.inputs.spec import load_spec
    from gyroreq.solve.inverse import solve_readiness

    path = tmp_path / "long-turns.yaml"
    path.write_text(NOISE_ONLY.replace("positions: 2, index_time: 15 s",
                                       "positions: 4, index_time: 20 min"), encoding="utf-8")
    spec = load_spec(path)
    ready = solve_readiness(spec)
    turning = 3 * 1200.0
    n = 0.01 * DEG / 60
    core = 2 * (n / (spec.op.horizontal_earth_rate * 3 * DEG / 60)) ** 2
    assert ready.alignment_time == pytest.approx(turning + core, rel=1e-6)  # T* = 3τ + 2(N/Wt)²
    assert ready.alignment_time / 4 < turning
    assert all(t > turning for t, _ in ready.curve) and len(ready.curve) >= 3


# --------------------------------------------------------------------------- the report says which law

LAW_SPECS = {  # name: (alignment.positions and tilt, the line of the indexing sensors)
    "default": ("positions: 2-symmetric, max_tilt: 0 deg", "{repeatability: 0.01 deg/h}"),
    "cumulative": ("positions: 2-symmetric, max_tilt: 0 deg",
                   "{repeatability: 0.01 deg/h, repeatability_law: cumulative}"),
    "one": ("positions: 1", "{repeatability: 0.01 deg/h}"),
}


def _law_spec(tmp_path, name):
    positions, indexing = LAW_SPECS[name]
    path = tmp_path / f"{name}.yaml"
    path.write_text(SPEC.replace("CONFIG", "three-axis").replace("POSITIONS", positions)
                    .replace("MODEL", f"  indexing: {indexing}"), encoding="utf-8")
    return path


def test_the_report_carries_the_repeatability_law(tmp_path, capsys):
    """operating_point.repeatability_law is the law used, and the term's ΔA follows it:
    √5/4 against √2/4 (level, 0, 180, 180, 0; module doc), a ratio √(5/2)."""
    import json

    from gyroreq.cli import main

    docs = {}
    for name in LAW_SPECS:
        assert main(["report", str(_law_spec(tmp_path, name)), "--format", "json"]) in (0, 1)
        docs[name] = json.loads(capsys.readouterr().out)
    assert [docs[n]["operating_point"]["repeatability_law"] for n in LAW_SPECS] == \
        ["independent", "cumulative", "independent"]
    arcmin = {n: {t["id"]: t for t in docs[n]["terms"]}["indexing.repeatability"]
              ["azimuth_error_arcmin"] for n in ("default", "cumulative")}
    assert arcmin["default"] / arcmin["cumulative"] == pytest.approx(math.sqrt(5 / 2), rel=1e-6)


@pytest.mark.parametrize(("lang", "fmt"), [("en", "md"), ("en", "html"), ("en", "tex"),
                                           ("ru", "md"), ("uk", "html")])
def test_the_conventions_name_the_repeatability_law(tmp_path, lang, fmt):
    """With turns, the conventions name the law and say what it means (the default: that it
    is taken as the conservative one and where it is not the larger); with one position they
    do not mention it."""
    import html

    from gyroreq.cli import main
    from gyroreq.report.i18n import Translator

    tr = Translator(lang)
    pages = {}
    for name in LAW_SPECS:
        out = tmp_path / f"{name}.{fmt}"
        extra = ["--standalone"] if fmt == "tex" else []
        assert main(["report", str(_law_spec(tmp_path, name)), "--format", fmt, "--lang", lang,
                     *extra, "-o", str(out)]) in (0, 1)
        page = out.read_text(encoding="utf-8")
        pages[name] = html.unescape(page) if fmt == "html" else page

    def shown(text):  # as the page writes it (the tex escape turns ° and × into commands)
        return text if fmt != "tex" else text.split("°")[0]

    assert shown(tr("repeatability_law")) in pages["default"]
    assert shown(tr("repeatability_law_independent")) in pages["default"]
    assert shown(tr("repeatability_law_cumulative")) in pages["cumulative"]
    assert shown(tr("repeatability_law_independent")) not in pages["cumulative"]
    assert shown(tr("repeatability_law")) not in pages["one"]
