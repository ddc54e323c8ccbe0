"""The strict model against central differences of the package's own alignment algorithms.

The perturbations below re-implement the instrument-frame error model (bias, scale
factor, the six skews i→j per triad, the in-run laws, g-dependent bias, the random
walks) on the true measurements and push them through the noise-free estimators of
:mod:`gyroreq.model.alignment`, both ``arcsin-arccos`` and ``atan2``; the hand-derived
gradients of :mod:`gyroreq.model.strict` must agree with the finite differences, and
for ``atan2`` at the worst heading the model's maximum must match a fine heading grid.
"""

import math

import numpy as np
import pytest

from gyroreq.model import (
    ModelDomainError,
    ModelOptions,
    OperatingPoint,
    sensitivities,
    sensitivities_over_latitude,
    sensitivities_over_time,
    strict,
)
from gyroreq.model import alignment as alg
from gyroreq.model.operating_point import IN_RUN_WEIGHTS
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS

X, Y, Z = 0, 1, 2
OP = OperatingPoint(latitude=math.radians(57), alignment_time=360.0,
                    max_tilt=math.radians(5), heading=None, gravity=9.81)


def estimated_azimuth(op, cases, rate, force, algorithm):
    """The estimator on arrays of measurements (cases, 3)."""
    if op.configuration == "three-axis":
        branch = np.array([c.branch == "asin" for c in cases]) if algorithm == "arcsin-arccos" else None
        if branch is None:
            return alg.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate,
                                          algorithm="atan2")
        a_sin = alg.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate, "asin")
        a_cos = alg.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate, "acos")
        natural = alg.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate)
        chosen = np.array([c.branch for c in cases])
        return np.where(chosen == "asin", a_sin, np.where(chosen == "acos", a_cos, natural))
    true_az = true_azimuth(op, cases)
    return alg.azimuth_single_axis(rate[:, Y], force[:, Y], op.gravity, op.horizontal_earth_rate,
                                   op.vertical_earth_rate, east_half=true_az >= 0)


def true_azimuth(op, cases):
    h = np.array([c.heading for c in cases])
    if op.configuration == "three-axis":
        return h
    return alg.sensing_axis_azimuth(h, np.array([c.pitch for c in cases]),
                                    np.array([c.roll for c in cases]))


def components(op, options):
    """{term: [(sensor, ε, rate, force → (δω̃, δf̃) per unit error)]}: an independent error model."""
    three = op.configuration == "three-axis"
    axes = (X, Y, Z) if three else (Y,)
    skews = [(i, j) for i in (X, Y, Z) for j in (X, Y, Z) if i != j] if three else [(Y, X), (Y, Z)]
    T = op.alignment_time
    w = IN_RUN_WEIGHTS[options.in_run] if options.in_run_weight is None else options.in_run_weight
    e = np.eye(3)
    out = {}
    for sensor in ("gyro", "accel"):
        truth = (lambda r, f: r) if sensor == "gyro" else (lambda r, f: f)
        out[f"{sensor}.bias_repeatability"] = [lambda r, f, k=k: e[k] for k in axes]
        out[f"{sensor}.in_run_bias"] = [lambda r, f, k=k: w * e[k] for k in axes]
        out[f"{sensor}.scale_factor"] = [lambda r, f, k=k, t=truth: t(r, f)[:, k:k + 1] * e[k] for k in axes]
        out[f"{sensor}.misalignment"] = [lambda r, f, i=i, j=j, t=truth: t(r, f)[:, j:j + 1] * e[i]
                                         for i, j in skews]
        out[f"{sensor}.quantization"] = [lambda r, f, k=k: e[k] / T for k in axes]
    out["gyro.random_walk"] = [lambda r, f, k=k: e[k] / math.sqrt(T) for k in axes]
    out["gyro.rate_random_walk"] = [lambda r, f, k=k: e[k] * math.sqrt(T / 3) for k in axes]
    out["gyro.g_sensitivity"] = [lambda r, f, i=i, j=j: f[:, j:j + 1] * e[i] for i in axes for j in (X, Y, Z)]
    out["accel.velocity_random_walk"] = [lambda r, f, k=k: e[k] / math.sqrt(T) for k in axes]
    return out


RANDOM = {"gyro.random_walk", "gyro.rate_random_walk", "accel.velocity_random_walk"}


def combine(term, c, options):
    if term in RANDOM:
        return np.sqrt(np.sum(c**2, -1))
    if term.endswith("quantization"):
        return {"worst": np.sum(np.abs(c), -1), "paper": math.sqrt(2) * np.sqrt(np.sum(c**2, -1)),
                "sigma": np.sqrt(np.sum(c**2, -1)) / math.sqrt(6)}[options.quantization]
    return np.sum(np.abs(c), -1) if options.axes == "worst" else np.sqrt(np.sum(c**2, -1))


def finite_difference_sensitivities(op, options, cases, algorithm):
    """Worst case over ``cases`` of each term, by central differences of the estimator."""
    h_ = np.array([c.heading for c in cases])
    p = np.array([c.pitch for c in cases])
    r = np.array([c.roll for c in cases])
    rate, force = alg.true_measurements(op.latitude, h_, p, r, op.gravity, op.earth_rate)
    a_true = true_azimuth(op, cases)
    worst = {}
    for term, comps in components(op, options).items():
        gyro = term.startswith("gyro")
        coefs = []
        for delta in comps:
            d = np.broadcast_to(delta(rate, force), rate.shape)
            scale = np.max(np.abs(d)) or 1.0
            h = (1e-4 * op.horizontal_earth_rate if gyro else 1e-4 * op.gravity) / scale
            vals = []
            for eps in (h, -h):
                rr, ff = (rate + eps * d, force) if gyro else (rate, force + eps * d)
                vals.append(alg.wrap_angle(estimated_azimuth(op, cases, rr, ff, algorithm) - a_true))
            coefs.append((vals[0] - vals[1]) / (2 * h))
        worst[term] = float(np.max(combine(term, np.stack(coefs, -1), options)))
    # one position: no turn, so the indexing terms have no effect
    return np.array([0.0 if t.startswith("indexing.") else worst[t] for t in TERM_IDS])


HEADINGS_THREE_AXIS = [None, 0.0, 20.0, 44.0, 46.0, 80.0, 100.0, 150.0, -30.0, -120.0]
HEADINGS_SINGLE_AXIS = [None, 0.0, 30.0, 60.0, 170.0, -20.0, -150.0]


@pytest.mark.parametrize("axes", ["worst", "rss"])
@pytest.mark.parametrize(("configuration", "heading"),
                         [("three-axis", h) for h in HEADINGS_THREE_AXIS]
                         + [("single-axis", h) for h in HEADINGS_SINGLE_AXIS])
def test_arcsin_arccos_matches_central_differences(configuration, heading, axes):
    op = OP.with_(configuration=configuration,
                  heading=None if heading is None else math.radians(heading))
    options = ModelOptions(form="strict", axes=axes, quantization="worst", algorithm="arcsin-arccos")
    analytic = sensitivities(op, options)
    numeric = finite_difference_sensitivities(op, options, list(strict.cases(op, "arcsin-arccos")),
                                              "arcsin-arccos")
    np.testing.assert_allclose(analytic, numeric, rtol=2e-5, atol=0)


@pytest.mark.parametrize("axes", ["worst", "rss"])
@pytest.mark.parametrize("heading", [0.0, 20.0, 45.0, 80.0, 100.0, 150.0, -30.0, -120.0])
@pytest.mark.parametrize("latitude", [45.0, 57.0, -30.0])
def test_atan2_matches_central_differences(heading, axes, latitude):
    op = OP.with_(heading=math.radians(heading), latitude=math.radians(latitude))
    options = ModelOptions(form="strict", axes=axes, quantization="worst", algorithm="atan2")
    numeric = finite_difference_sensitivities(op, options, list(strict.cases(op, "atan2")), "atan2")
    np.testing.assert_allclose(sensitivities(op, options), numeric, rtol=2e-5, atol=0)


@pytest.mark.parametrize("axes", ["worst", "rss"])
def test_atan2_worst_heading_is_the_maximum_over_a_fine_grid(axes):
    """Heading "worst" with atan2 is the true maximum over heading: an independent 0.05° grid
    (error of its maximum ≈ (0.025°)²·|s''|/2 ≈ 1e-7 relative) agrees within 1e-5."""
    options = ModelOptions(form="strict", axes=axes, quantization="worst", algorithm="atan2")
    grid = [strict.Case(float(a), p, r) for a in np.radians(np.arange(0.0, 360.0, 0.05))
            for p in (OP.max_tilt, -OP.max_tilt) for r in (OP.max_tilt, -OP.max_tilt)]
    numeric = finite_difference_sensitivities(OP, options, grid, "atan2")
    analytic = sensitivities(OP, options)
    np.testing.assert_allclose(analytic, numeric, rtol=1e-5, atol=0)


@pytest.mark.parametrize("law", ["ramp", "random_walk", "step"])
def test_in_run_laws_weight_the_bias(law):
    """The in-run term is w × the run-to-run bias term, w = ½, 1/√3, 1 (docs/model.md)."""
    s = dict(zip(TERM_IDS, sensitivities(OP, ModelOptions(in_run=law)), strict=True))
    w = {"ramp": 0.5, "random_walk": 1 / math.sqrt(3), "step": 1.0}[law]
    for sensor in ("gyro", "accel"):
        assert s[f"{sensor}.in_run_bias"] == pytest.approx(w * s[f"{sensor}.bias_repeatability"], rel=1e-12)
    override = dict(zip(TERM_IDS, sensitivities(OP, ModelOptions(in_run=law, in_run_weight=0.2)),
                        strict=True))
    assert override["gyro.in_run_bias"] == pytest.approx(0.2 * s["gyro.bias_repeatability"], rel=1e-12)


def test_atan2_gyro_bias_at_level_has_no_methodic_factor():
    """Level, with atan2 a bias b on x and y turns the heading by (|sin A| + |cos A|)·b/W
    (worst signs) or b/W (RSS) at every heading; arcsin-arccos gives b/(W cos ψ')."""
    op = OP.with_(max_tilt=0.0)
    w_h = op.horizontal_earth_rate
    i = TERM_IDS.index("gyro.bias_repeatability")
    for deg in (0.0, 10.0, 30.0, 45.0):
        a = math.radians(deg)
        at = op.with_(heading=a)
        rss = sensitivities(at, ModelOptions(axes="rss", algorithm="atan2"))[i]
        worst = sensitivities(at, ModelOptions(axes="worst", algorithm="atan2"))[i]
        paper = sensitivities(at, ModelOptions(axes="worst", algorithm="arcsin-arccos"))[i]
        assert rss == pytest.approx(1 / w_h, rel=1e-12)
        assert worst == pytest.approx((abs(math.sin(a)) + abs(math.cos(a))) / w_h, rel=1e-12)
        assert paper == pytest.approx(1 / (w_h * math.cos(a)), rel=1e-12)


def test_in_plane_gyro_skews_turn_the_heading_one_to_one():
    """Level at A = 0, a skew x→y reads α·ω_y = −α·W sin A = 0 and y→x reads α·W: the
    level y rate error α·W gives ΔA = α (atan2: −cos A·δω_y/W with δω_y = α·W)."""
    op = OP.with_(heading=0.0, max_tilt=0.0)
    lin = strict.linearize(op, [strict.Case(0.0, 0.0, 0.0)], "atan2")
    c = strict.coefficients(lin, op, ModelOptions(algorithm="atan2"), "gyro.misalignment")[0]
    by_skew = dict(zip(strict.ALL_SKEWS, c, strict=True))
    assert by_skew[(Y, X)] == pytest.approx(-1.0, rel=1e-12)
    assert by_skew[(X, Y)] == pytest.approx(0.0, abs=1e-12)


def test_out_of_plane_accel_skews_tilt_by_alpha():
    """Level at A = 0 (x North), an accelerometer skew y→z reads α·f_z = −α·g on y: a roll
    error α that leaks the vertical rate V into the East (level y) rate, ΔA = α·tan φ,
    while x→z tilts about East and leaks V into North only, ΔA = 0. At A = 90° the roles
    swap. (The in-plane skews read α·g·sin θ: 11× less at θ = 5°.)"""
    for heading, leaking, silent in ((0.0, (Y, Z), (X, Z)), (math.pi / 2, (X, Z), (Y, Z))):
        op = OP.with_(heading=heading, max_tilt=0.0)
        lin = strict.linearize(op, [strict.Case(heading, 0.0, 0.0)], "atan2")
        c = strict.coefficients(lin, op, ModelOptions(algorithm="atan2"), "accel.misalignment")[0]
        by_skew = dict(zip(strict.ALL_SKEWS, c, strict=True))
        assert abs(by_skew[leaking]) == pytest.approx(math.tan(op.latitude), rel=1e-9)
        assert by_skew[silent] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("quantization", ["worst", "paper", "sigma"])
def test_strict_quantization_rules(quantization):
    options = ModelOptions(form="strict", quantization=quantization, algorithm="arcsin-arccos")
    np.testing.assert_allclose(
        sensitivities(OP, options),
        finite_difference_sensitivities(OP, options, list(strict.cases(OP)), "arcsin-arccos"), rtol=2e-5)


def test_both_branches_agree_with_eq1_at_45_degrees():
    # At A = 45° both the arcsin and the arccos branch see ψ' = 45°: c = √2.
    op = OP.with_(heading=math.radians(45), max_tilt=0.0)
    for branch in ("asin", "acos"):
        lin = strict.linearize(op, [strict.Case(math.radians(45), 0.0, 0.0, branch)], "arcsin-arccos")
        g = np.abs(lin.gyro_gradient[0]).max()
        assert g == pytest.approx(math.sqrt(2) / op.horizontal_earth_rate, rel=1e-12)


def test_strict_is_zero_to_fourteen_percent_above_paper():
    paper = sensitivities(OP.with_(heading=0.0), ModelOptions(form="paper", quantization="paper"))
    strict_s = sensitivities(OP.with_(heading=0.0), ModelOptions(form="strict", quantization="paper",
                                                                 algorithm="arcsin-arccos"))
    core = [TERM_IDS.index(t) for t in TERM_IDS if t not in (
        "gyro.g_sensitivity", "gyro.rate_random_walk", "accel.velocity_random_walk",
        "gyro.misalignment", "accel.misalignment")  # the complete skew sets exceed the paper's forms
        and not t.startswith("indexing.")]  # one position: no turn
    ratio = strict_s[core] / paper[core]
    assert np.all(ratio >= 0.999) and np.all(ratio <= 1.14)
    i = [TERM_IDS[k] for k in core].index("gyro.bias_repeatability")
    # bias on y and z gyros both leak into the level y rate: cos θ + sin θ
    assert ratio[i] == pytest.approx(math.cos(OP.max_tilt) + math.sin(OP.max_tilt), rel=1e-9)


def test_roll_error_turns_heading_by_sin_theta():
    # A roll error δγ about the pitched x axis turns the heading by sin θ·δγ, on top of V-leakage.
    op = OP.with_(heading=0.0, latitude=0.0)  # V = 0 isolates the direct rotation
    case = strict.Case(0.0, op.max_tilt, 0.0, "asin")
    lin = strict.linearize(op, [case], "arcsin-arccos")
    d_roll_d_fy = -1 / (op.gravity * math.cos(op.max_tilt))
    assert lin.accel_gradient[0, Y] / d_roll_d_fy == pytest.approx(math.sin(op.max_tilt), rel=1e-9)


def test_single_axis_north_south_is_a_domain_error():
    op = OP.with_(configuration="single-axis", heading=math.radians(90))
    for form in ("strict", "paper"):
        with pytest.raises(ModelDomainError):
            sensitivities(op, ModelOptions(form=form))


# --- many alignment times (and latitudes) in one batch ----------------------------------

BATCH_CASES = {
    "atan2, worst heading (heading grid)": (OP, ModelOptions()),
    "atan2, given heading": (OP.with_(heading=math.radians(30)), ModelOptions()),
    "arcsin-arccos, worst heading": (OP, ModelOptions(algorithm="arcsin-arccos")),
    "rss axes, sigma pulses, random-walk in-run law": (
        OP, ModelOptions(axes="rss", quantization="sigma", in_run="random_walk")),
    "4 positions, 20 s per turn": (OP.with_(procedure=named_procedure("4", index_time=20.0)),
                                   ModelOptions()),
    "2-symmetric, 10 s per turn, in-run step": (
        OP.with_(procedure=named_procedure("2-symmetric", index_time=10.0)),
        ModelOptions(in_run="step", axes="rss")),
    "single-axis, given heading": (
        OP.with_(configuration="single-axis", heading=math.radians(30)), ModelOptions()),
    "single-axis, 2 positions": (
        OP.with_(configuration="single-axis", heading=math.radians(60),
                 procedure=named_procedure("2", index_time=15.0)), ModelOptions()),
    "single-axis, 4 positions, worst heading (heading grid, central differences)": (
        OP.with_(configuration="single-axis", procedure=named_procedure("4", index_time=5.0)),
        ModelOptions(in_run="random_walk")),
}


@pytest.mark.parametrize("name", list(BATCH_CASES))
def test_sensitivities_over_time_equal_one_time_at_a_time(name):
    op, options = BATCH_CASES[name]
    turning = op.procedure.turns * op.procedure.index_time
    times = np.geomspace(1.05 * turning + 30.0, 3000.0, 13)
    batch = sensitivities_over_time(op, options, times)
    assert batch.shape == (len(times), len(TERM_IDS))
    for t, row in zip(times, batch, strict=True):
        np.testing.assert_allclose(row, sensitivities(op.with_(alignment_time=float(t)), options),
                                   rtol=1e-12, atol=0)


def test_sensitivities_over_time_refine_each_group_of_times_apart():
    # With turns of 60 s the dwells' weights change with T, and with them the headings of the
    # maxima: the times fall into several groups, each refined around its own headings.
    # (all three gyros levelled: the z gyro's uncancelled bias makes the maxima move)
    op = OP.with_(procedure=named_procedure("4", index_time=60.0), vertical="measured")
    options = ModelOptions(in_run="random_walk")
    times = np.geomspace(400.0, 20000.0, 15)
    keys = strict._worst_over_time(op, options, times)[1]
    assert len({first for first, _ in keys}) > 1 and len(set(keys)) > 2
    np.testing.assert_allclose(
        strict.sensitivities_over_time(op, options, times),
        [sensitivities(op.with_(alignment_time=float(t)), options) for t in times], rtol=1e-12)


def test_one_time_in_a_batch_is_the_same_number():
    op, options = BATCH_CASES["4 positions, 20 s per turn"]
    assert np.array_equal(strict.sensitivities_over_time(op, options, [400.0])[0],
                          strict.sensitivities(op.with_(alignment_time=400.0), options))


def test_paper_form_over_time_falls_back_to_one_by_one():
    options = ModelOptions(form="paper", quantization="paper", in_run_weight=0.5)
    times = [60.0, 360.0, 3600.0]
    np.testing.assert_array_equal(
        sensitivities_over_time(OP.with_(heading=0.0), options, times),
        [sensitivities(OP.with_(heading=0.0, alignment_time=t), options) for t in times])
    assert sensitivities_over_time(OP, options, []).shape == (0, len(TERM_IDS))


@pytest.mark.parametrize("name", list(BATCH_CASES))
def test_sensitivities_over_latitude_equal_one_latitude_at_a_time(name):
    op, options = BATCH_CASES[name]
    latitudes = np.radians([0.0, 10.0, 23.5, 45.0, 57.0, 71.0, 80.0, -35.0])
    batch = sensitivities_over_latitude(op, options, latitudes)
    assert batch.shape == (len(latitudes), len(TERM_IDS))
    for phi, row in zip(latitudes, batch, strict=True):
        np.testing.assert_allclose(row, sensitivities(op.with_(latitude=float(phi)), options),
                                   rtol=1e-12, atol=0)


def test_latitude_basis_reproduces_the_dwell_coefficients():
    # A/W + B + C·V/W is each coefficient at any latitude (the linearisation is of that form).
    options = ModelOptions()
    basis = strict.latitude_basis(OP, options, "atan2")
    op = strict._timeless(OP.with_(latitude=math.radians(66.0)))
    lin = strict._linearized(op, "atan2", None).lin
    w, v = op.horizontal_earth_rate, op.vertical_earth_rate
    for tid in TERM_IDS:
        a, b, c = basis[tid]
        direct = strict.dwell_coefficients(lin, op, options, tid)
        np.testing.assert_allclose(a / w + b + c * (v / w), direct, rtol=1e-12,
                                   atol=1e-13 * np.abs(direct).max())
