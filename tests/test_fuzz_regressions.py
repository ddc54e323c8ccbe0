"""Crashes the mutation fuzzer (tests/fuzz/mutate.py) found outside the input layer, each as
the mutant it found, inlined: before, a traceback or stray lines; now a result or one line."""

from __future__ import annotations

import json
import math

import numpy as np
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.model.alignment import azimuth_single_axis

SPECS = ROOT / "specs"


def mutant(tmp_path, source, old: str, new: str, *, nth: int = 1, name: str = "m.yaml"):
    text = source.read_text(encoding="utf-8")
    at = -1
    for _ in range(nth):
        at = text.index(old, at + 1)
    path = tmp_path / name
    path.write_text(text[:at] + new + text[at + len(old):], encoding="utf-8")
    return path


def no_traceback(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err and "Warning" not in err, err
    return err


def test_a_published_zero_converted_between_levels(tmp_path, capsys):
    """compare: a datasheet value of 0 read at another level divided 0 by 0 in a remark."""
    sheet = mutant(tmp_path, SPECS / "datasheets" / "invensense-mpu-6050.yaml",
                   "      value: 20\n      unit: mrad", "      value: 0\n      unit: mrad")
    assert main(["compare", str(SPECS / "compare-45N.yaml"), str(sheet), "--format", "json"]) in (0, 1)
    no_traceback(capsys)


def test_an_axis_read_as_vertical_in_the_single_axis_check(tmp_path, capsys):
    """report: an accelerometer misalignment of 89 deg made the validity check divide by cos e = 0."""
    spec = mutant(tmp_path, SPECS / "single-axis.yaml", "misalignment: 15 arcsec",
                  "misalignment: 89 deg", nth=2)
    assert main(["report", str(spec), "--format", "json"]) in (0, 1, 2)
    no_traceback(capsys)


def test_the_latitude_plot_with_a_term_whose_figure_is_null(tmp_path, capsys):
    """report HTML: a scale factor of 500e15 ppm (its own figure null) broke the plot's sort.
    Such accelerometers now leave the azimuth undetermined for more than 1 % of the units
    (gyrocompassing_impossible: the report draws no plot), so the plot is drawn here from the
    report's document with its null figures."""
    from gyroreq.analyses.reporting import build_report
    from gyroreq.inputs.spec import load_spec
    from gyroreq.report import plots
    from gyroreq.report.i18n import Translator

    spec = mutant(tmp_path, SPECS / "balanced.yaml", "scale_factor: 500 ppm",
                  "scale_factor: 500e15 ppm")
    out = tmp_path / "r.html"
    assert main(["report", str(spec), "-o", str(out)]) in (0, 1)
    no_traceback(capsys)
    assert "gyrocompassing impossible" in out.read_text(encoding="utf-8")
    doc = build_report(load_spec(spec), with_curves=True, with_allocation=False).document
    assert doc["validity"]["status"] == "gyrocompassing_impossible"
    assert any(t["azimuth_error_arcmin"] is None for t in doc["terms"])
    labels = {t["id"]: t["id"] for t in doc["terms"]}
    assert "<svg" in plots.latitude_plot(doc, labels, Translator("en"))


def test_a_vertical_axis_in_the_single_axis_estimator_warns_nothing(tmp_path, capsys):
    """simulate: an accelerometer bias of 1e32 ug made the one-gyro estimator divide by zero
    and print two stray RuntimeWarning lines."""
    spec = mutant(tmp_path, SPECS / "north-finder.yaml", "bias_repeatability: 100 ug",
                  "bias_repeatability: 100e31 ug")
    code = main(["simulate", str(spec), "--runs", "4", "--rate", "2", "--workers", "1",
                 "--no-progress", "--seed", "93", "--format", "json"])
    assert code in (0, 1)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and "Warning" not in captured.err, captured.err
    doc = json.loads(captured.out)
    assert math.isfinite(doc["simulated"]["sigma_arcmin"])


def test_the_single_axis_estimator_on_a_vertical_axis():
    """cos e = 0: ±∞ clipped to ±1 (A = 0 or 180°), 0/0 taken as 0 (A = 90°), no warning."""
    with np.errstate(all="raise"):
        a = azimuth_single_axis(np.array([1e-5, -1e-5, 0.0]), np.array([-9.81, -9.81, -9.81]),
                                9.81, 4e-5, 0.0)
    np.testing.assert_allclose(a, [0.0, math.pi, math.pi / 2], atol=0)
