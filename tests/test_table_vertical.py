"""A turned triad: the turn axis (``alignment.table``) and the vertical rate (``alignment.vertical_rate``).

docs/model.md, "Multi-position alignment". Four combinations, all derived here apart from
the package:

* the linearisation against central differences of an estimator written here from the
  physics: a levelled table turns the unit about the local vertical,
  C_nb,p = R_z(β_p)·C_nb,0 (so the body reads C_nb,0ᵀ·R_z(β_p)ᵀ·ω_n and the same f at every
  dwell), a case-axis table about the body z axis, C_nb,p = C_nb,0·R_z(β_p); the estimator
  levels from the mean specific force, rotates each dwell back by the commanded angle, and
  either levels all three gyros or solves the horizontal rate from the x and y gyros with the
  vertical rate Ω sin φ known (np.linalg.solve);
* closed forms: the z-gyro floor b·√(cos²θ sin²θ + sin²θ)/W of the case-axis table with
  the vertical rate measured (L e_z = (cos γ sin θ, −sin γ, cos γ cos θ) at pitch θ, roll γ;
  at the worst heading its horizontal part turns the heading by |·|/W), nothing of the gyro
  bias in the three other combinations, the angle random walk N/(W√(T − τ)) (the dwells'
  gradients are rotations of d_A, |d_A| = 1/W, two dwells of (T − τ)/2), and the levelled
  table's accelerometer bias tan θ·b/g (RSS over axes, atan2): a roll error δγ = −b_y cos γ/(g cos θ)
  (likewise b_z sin γ) turns the level frame about the pitched x axis, whose vertical part
  sin θ turns the heading; the horizontal tilt errors reverse with the table and cancel;
* the north finder of specs/north-finder.yaml made a triad: its least ΔA and readiness time;
* the simulator against the analytic σ, term by term (sampling error stated below);
* bad input: one line naming the field, exit 2.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import EVERY_TERM_1SIGMA, ROOT, rms_relative_error, tilt_cases
from test_positions import SPEC

from gyroreq import api
from gyroreq.analyses.simulate import ErrorLevels, monte_carlo
from gyroreq.cli import main
from gyroreq.model import alignment as alg
from gyroreq.model import strict
from gyroreq.model.operating_point import EARTH_RATE, ModelOptions, OperatingPoint
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS

DEG = math.pi / 180
DEG_H = DEG / 3600
ARCMIN = DEG / 60
LAT = 45 * DEG
W = EARTH_RATE * math.cos(LAT)
V = EARTH_RATE * math.sin(LAT)
G = 9.81
COMBINATIONS = [("case", "measured"), ("case", "known"), ("levelled", "measured"),
                ("levelled", "known")]


def op_at(table: str, vertical: str, name: str = "2", *, tilt: float = 3 * DEG,
          heading: float | None = None, time: float = 600.0, index_time: float = 10.0,
          ) -> OperatingPoint:
    return OperatingPoint(latitude=LAT, alignment_time=time, max_tilt=tilt, heading=heading,
                          configuration="three-axis", gravity=G,
                          procedure=named_procedure(name, index_time), table=table,
                          vertical=vertical)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- an estimator from the physics

def dwell_truths(op: OperatingPoint, case: strict.Case) -> list[tuple[np.ndarray, np.ndarray]]:
    """(ω_b, f_b) of each dwell from the turned attitude itself."""
    c0 = alg.body_to_nav(case.heading, case.pitch, case.roll)
    omega_n = np.array([W, 0.0, -V])
    f_n = np.array([0.0, 0.0, -G])
    out = []
    for beta in op.procedure.angles:
        c = alg.rot_z(beta) @ c0 if op.table == "levelled" else c0 @ alg.rot_z(beta)
        out.append((c.T @ omega_n, c.T @ f_n))
    return out


def physics_azimuth(op: OperatingPoint, rates: np.ndarray, forces: np.ndarray, algorithm: str,
                    branch: str | None) -> float:
    """The procedure's estimator on dwell means (P, 3), written out here."""
    angles = op.procedure.angles
    turns = [alg.rot_z(b) for b in angles]
    if op.table == "case":   # back to the case frame, then level once
        rates = np.array([t @ r for t, r in zip(turns, rates, strict=True)])
        forces = np.array([t @ f for t, f in zip(turns, forces, strict=True)])
    f = forces.mean(axis=0)
    if algorithm == "atan2":
        pitch = math.atan2(f[0], math.hypot(f[1], f[2]))
        roll = math.atan2(-f[1], -f[2])
    else:
        pitch = math.asin(f[0] / G)
        roll = math.asin(-f[1] / (G * math.cos(pitch)))
    level = alg.rot_y(pitch) @ alg.rot_x(roll)
    per_dwell = []
    for r in (rates if op.table == "levelled" else [rates.mean(axis=0)]):
        if op.vertical == "known":   # body = Lᵀ·(h_x, h_y, −V): solve the x, y rows for h
            m = level.T
            h = np.linalg.solve(m[:2, :2], r[:2] + m[:2, 2] * V)
            per_dwell.append(np.array([h[0], h[1], -V]))
        else:
            per_dwell.append(level @ r)
    if op.table == "levelled":
        w = np.mean([t @ x for t, x in zip(turns, per_dwell, strict=True)], axis=0)
    else:
        w = per_dwell[0]
    if algorithm == "atan2":
        return math.atan2(-w[1], w[0])
    return float(alg.azimuth_from_level_rate(w, W, branch))  # type: ignore[arg-type]


@pytest.mark.parametrize(("table", "vertical"), COMBINATIONS)
@pytest.mark.parametrize("name", ["2", "4", "2-symmetric"])
@pytest.mark.parametrize("algorithm", ["atan2", "arcsin-arccos"])
def test_linearisation_matches_the_physical_estimator(table, vertical, name, algorithm):
    """∂A/∂(dwell means) of the model against central differences of :func:`physics_azimuth`
    (steps 1e-6·W and 1e-6·g: truncation ~1e-12, rounding ~1e-10 relative, of gradients of
    order 1/W and 1/g; tolerance 1e-6 of that order)."""
    op = op_at(table, vertical, name, tilt=4 * DEG)
    cases = list(strict.cases(op, algorithm, headings=[0.3, 2.0]))
    lin = strict.linearize(op, cases, algorithm)
    for c, case in enumerate(cases):
        truths = dwell_truths(op, case)
        rates = np.array([t[0] for t in truths])
        forces = np.array([t[1] for t in truths])
        branch = case.branch if algorithm == "arcsin-arccos" else None
        assert physics_azimuth(op, rates, forces, algorithm, branch) == pytest.approx(
            alg.wrap_angle(np.array(case.heading)), abs=1e-9)
        for p in range(op.procedure.positions):
            body = lin.at_position(p)
            np.testing.assert_allclose(body.rate[c], rates[p], atol=1e-15)
            np.testing.assert_allclose(body.force[c], forces[p], atol=1e-12)
            gradient = lin.dwell_gradient(p)[c]
            for m in range(6):
                step = 1e-6 * (W if m < 3 else G)
                up, down = [np.array(x) for x in (rates, forces)], [np.array(x) for x in (rates, forces)]
                up[m // 3][p, m % 3] += step
                down[m // 3][p, m % 3] -= step
                numeric = alg.wrap_angle(np.array(
                    physics_azimuth(op, up[0], up[1], algorithm, branch)
                    - physics_azimuth(op, down[0], down[1], algorithm, branch))) / (2 * step)
                scale = 1 / W if m < 3 else 1 / G
                assert gradient[m] == pytest.approx(float(numeric), abs=1e-6 * scale), (p, m)


# --------------------------------------------------------------------------- closed forms

def sensitivity(op: OperatingPoint, term: str, options: ModelOptions | None = None) -> float:
    options = options or ModelOptions(axes="rss", quantization="sigma")
    return float(strict.sensitivities(op, options)[TERM_IDS.index(term)])


@pytest.mark.parametrize("tilt", [0.5 * DEG, 5 * DEG])
def test_the_z_gyro_floor_belongs_to_the_case_axis_table_with_the_vertical_rate_measured(tilt):
    floor = math.sqrt(math.cos(tilt) ** 2 * math.sin(tilt) ** 2 + math.sin(tilt) ** 2) / W
    for table, vertical in COMBINATIONS:
        got = sensitivity(op_at(table, vertical, tilt=tilt), "gyro.bias_repeatability")
        if (table, vertical) == ("case", "measured"):
            assert got == pytest.approx(floor, rel=1e-7)
        else:
            assert got == 0.0, (table, vertical)


@pytest.mark.parametrize(("table", "vertical"), COMBINATIONS)
def test_angle_random_walk_over_the_dwells(table, vertical):
    """N/(W√(T − τ)) at any heading and tilt with all three gyros levelled; with the vertical
    rate known the same when level (at a tilt the x-y block Lᵀ_xy is no rotation)."""
    tau, time = 10.0, 600.0
    tilt = 0.0 if vertical == "known" else 4 * DEG
    got = sensitivity(op_at(table, vertical, tilt=tilt, time=time, index_time=tau),
                      "gyro.random_walk")
    assert got == pytest.approx(1 / (W * math.sqrt(time - tau)), rel=1e-9)


@pytest.mark.parametrize("tilt", [0.5 * DEG, 5 * DEG])
def test_levelled_table_leaves_only_the_vertical_part_of_the_tilt_error(tilt):
    levelled = sensitivity(op_at("levelled", "measured", tilt=tilt), "accel.bias_repeatability")
    assert levelled == pytest.approx(math.tan(tilt) / G, rel=1e-6)
    level = sensitivity(op_at("levelled", "measured", tilt=0.0), "accel.bias_repeatability")
    assert level == 0.0


# --------------------------------------------------------------------------- the north finder

def north_finder(*sets: str) -> api.Result:
    return api.report(str(ROOT / "specs" / "north-finder.yaml"),
                      set=["alignment.configuration=three-axis", *sets])


@pytest.mark.parametrize("tilt", [0.5, 5.0])
def test_north_finder_triad_least_error_and_readiness(tilt):
    """1 °/h run-to-run bias, 0.01 °/√h ARW, 100 µg accelerometer bias at 45° N, 2 positions,
    10 s per turn. Case axis + measured: the floor b·√(cos²θ sin²θ + sin²θ)/W (3.99′ at 0.5°,
    39.8′ at 5°), never ready. The other three: ready when the ARW N/(W√(T − τ)) and the
    tilt-free remainder meet 3′: the remainder at the least is below 0.05′, so
    T − τ = (N/(W·3′))²/(1 − (r/3′)²) lies within 0.03 % of (N/(W·3′))² (4180 s)."""
    bias, arw = 1 * DEG_H, 0.01 * DEG / 60
    theta = tilt * DEG
    floor = bias * math.sqrt(math.cos(theta) ** 2 * math.sin(theta) ** 2 + math.sin(theta) ** 2) / W
    arw_only = (arw / (W * 3 * ARCMIN)) ** 2 + 10.0
    for table, vertical in COMBINATIONS:
        doc = north_finder(f"alignment.max_tilt={tilt} deg", f"alignment.table={table}",
                           f"alignment.vertical_rate={vertical}").document
        row = next(r for r in doc["procedures"]["rows"] if r["procedure"]["name"] == "2")
        assert row["procedure"]["table"] == table and row["procedure"]["vertical_rate"] == vertical
        if (table, vertical) == ("case", "measured"):
            assert row["readiness_s"] is None and row["feasible"] is False
            assert row["limit_arcmin"] == pytest.approx(floor / ARCMIN, rel=1e-3)
            assert row["mechanism"] == "z_gyro_tilt"
            assert [f["id"] for f in row["floor"]] == ["gyro.bias_repeatability"]
            assert {(x["field"], x["value"]) for x in row["lifts"]} == {
                ("alignment.vertical_rate", "known"), ("alignment.table", "levelled")}
        else:
            assert row["mechanism"] is None and row["floor"] == [] and row["lifts"] == []
            assert row["limit_arcmin"] < 0.05
            # with the vertical rate known, (Lᵀ_xy)⁻¹ stretches the x-y noise by at most
            # 1/(cos θ cos γ) = 1/cos²θ (its least singular value), so T − τ by 1/cos⁴θ
            stretch = 1 / math.cos(theta) ** 4 if vertical == "known" else 1.0
            assert arw_only * (1 - 3e-4) <= row["readiness_s"] <= arw_only * stretch * 1.0003


def test_the_default_with_turns_is_the_known_vertical_rate_and_one_position_measures_it():
    turned = north_finder().document
    assert turned["operating_point"]["procedure"]["vertical_rate"] == "known"
    assert turned["operating_point"]["procedure"]["table"] == "case"
    one = north_finder("alignment.positions=1").document
    assert one["operating_point"]["procedure"]["vertical_rate"] == "measured"
    single = api.report(str(ROOT / "specs" / "north-finder.yaml")).document
    assert single["operating_point"]["procedure"]["vertical_rate"] is None


@pytest.mark.parametrize(("fmt", "lang", "phrases"), [
    ("md", "en", ["never (floor 3.99′: the z-gyro bias through the 0.5° tilt (case-axis table, "
                  "measured vertical rate)", "`alignment.vertical_rate: known` lifts it",
                  "turned about the case z axis, vertical rate measured (all three gyros)"]),
    ("html", "en", ["the z-gyro bias through the 0.5° tilt",
                    "<code>alignment.table: levelled</code> lifts it"]),
    ("md", "ru", ["предел 3,99′: смещение нуля гироскопа z через наклон 0,5°",
                  "поворот вокруг оси z корпуса"]),
    ("tex", "uk", [r"межа 3,99$'$: зміщення нуля гіроскопа z через нахил 0,5\textdegree{}"]),
])
def test_never_comes_with_its_reason_and_the_change_that_lifts_it(tmp_path, fmt, lang, phrases):
    out = tmp_path / f"report.{fmt}"
    code = main(["report", str(ROOT / "specs" / "north-finder.yaml"), "--set",
                 "alignment.configuration=three-axis", "--set", "alignment.vertical_rate=measured",
                 "--format", fmt, "--lang", lang, "-o", str(out),
                 *(["--standalone"] if fmt == "tex" else [])])
    assert code in (0, 1)
    text = out.read_text(encoding="utf-8")
    for phrase in phrases:
        assert phrase in text, phrase


def test_readiness_section_gives_the_floor_and_its_lifts():
    doc = api.report(str(ROOT / "specs" / "north-finder.yaml"), solve_for="alignment.time",
                     set=["alignment.configuration=three-axis",
                          "alignment.vertical_rate=measured"]).document
    ready = doc["readiness"]
    assert ready["feasible"] is False and ready["mechanism"] == "z_gyro_tilt"
    lifts = {x["field"]: x["readiness_s"] for x in ready["lifts"]}
    assert set(lifts) == {"alignment.vertical_rate", "alignment.table"}
    # the angle random walk alone: T − τ = (N/(W·3′))², 10 s per turn; the tilt-free remainder
    # (< 0.01′ at 0.5°) moves it by < 0.03 %, the known vertical rate's stretch by 1/cos⁴θ
    arw_only = (0.01 * DEG / 60 / (W * 3 * ARCMIN)) ** 2 + 10.0
    stretch = 1 / math.cos(0.5 * DEG) ** 4
    assert arw_only * (1 - 3e-4) <= lifts["alignment.table"] <= arw_only * 1.0003
    assert arw_only * (1 - 3e-4) <= lifts["alignment.vertical_rate"] <= arw_only * stretch * 1.0003


# --------------------------------------------------------------------------- simulated against analytic

SIM_TERMS = ["gyro.random_walk", "gyro.scale_factor", "gyro.misalignment", "gyro.g_sensitivity",
             "gyro.in_run_bias", "gyro.rate_random_walk", "accel.bias_repeatability",
             "accel.misalignment", "accel.scale_factor", "indexing.angle_error",
             "indexing.repeatability"]
VALUES = {**EVERY_TERM_1SIGMA, "gyro.bias_repeatability": 1 * DEG_H, "accel.bias_repeatability": 1e-3}
LEVELS = ErrorLevels(np.array([VALUES[t] for t in TERM_IDS]))
RUNS = 2000


@pytest.mark.slow  # 2000 simulated runs per case
@pytest.mark.parametrize(("table", "vertical"), COMBINATIONS)
@pytest.mark.parametrize("term", SIM_TERMS)
def test_simulated_sigma_matches_the_analytic_sigma(table, vertical, term):
    """Each term alone, 2000 runs at 2 Hz, T = 80 s, τ = 8 s, tilt 3°, heading 30°: the RMS of
    the simulated errors against the strict σ (RMS over the four tilt sign cases the runs meet,
    Var = x²·Σ_k c_k² for per-component draws of 1σ x). Tolerance: 4 standard errors of an RMS
    of n runs, √((m₄/m₂² − 1)/(4n)) relative (1.6 % for normal errors at n = 2000)."""
    op = op_at(table, vertical, "2", tilt=3 * DEG, heading=30 * DEG, time=80.0, index_time=8.0)
    seed = 7000 + 100 * COMBINATIONS.index((table, vertical)) + SIM_TERMS.index(term)
    errors = monte_carlo(op, LEVELS.only(term), RUNS, seed=seed, rate_hz=2.0)
    lin = strict.linearize(op, tilt_cases(op), "atan2")
    c = strict.coefficients(lin, op, ModelOptions(axes="rss", quantization="sigma"), term)
    expected = VALUES[term] * math.sqrt(np.mean(np.sum(c**2, axis=1)))
    if expected == 0:   # a g-dependent bias on a levelled table: f is the same at every dwell
        assert (term, table) == ("gyro.g_sensitivity", "levelled")
        assert np.max(np.abs(errors)) < 1e-9
        return
    rms = math.sqrt(np.mean(errors**2))
    assert rms / expected == pytest.approx(1.0, abs=4 * rms_relative_error(errors))


@pytest.mark.parametrize(("table", "vertical"), [("case", "known"), ("levelled", "measured"),
                                                 ("levelled", "known")])
def test_simulated_gyro_bias_cancels_where_the_model_says(table, vertical):
    """1 °/h on every gyro (≈ 0.1 W), tilted 3°: the z gyro's bias never reaches the heading."""
    op = op_at(table, vertical, "2", tilt=3 * DEG, heading=30 * DEG, time=80.0, index_time=8.0)
    errors = monte_carlo(op, LEVELS.only("gyro.bias_repeatability"), 200, seed=5, rate_hz=2.0)
    assert np.max(np.abs(errors)) < 1e-9


# --------------------------------------------------------------------------- bad input

# the bad-input spec of tests/test_positions.py; POSITIONS takes the procedure and the field


@pytest.mark.parametrize(("config", "extra", "model", "field"), [
    ("three-axis", "table: tilted", "", "alignment.table"),
    ("three-axis", "vertical_rate: assumed", "", "alignment.vertical_rate"),
    ("three-axis", "vertical_rate: 1", "", "alignment.vertical_rate"),
    ("single-axis", "vertical_rate: measured", "", "alignment.vertical_rate"),
    ("single-axis", "table: vertical", "", "alignment.table"),
])
def test_bad_table_or_vertical_rate_exit_2_with_one_line(tmp_path, capsys, config, extra, model,
                                                         field):
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.replace("CONFIG", config).replace("POSITIONS", f"positions: 2, {extra}")
                    .replace("MODEL", model), encoding="utf-8")
    out = tmp_path / "out.md"
    assert main(["report", str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and field in err, err
    assert not out.exists()


def test_known_vertical_rate_is_refused_by_the_paper_form(tmp_path, capsys):
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.replace("CONFIG", "three-axis").replace("POSITIONS", "vertical_rate: known")
                    .replace("MODEL", "model: {form: paper}"), encoding="utf-8")
    assert main(["report", str(path), "-o", str(tmp_path / "out.md")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "alignment.vertical_rate" in err and "form: paper" in err
