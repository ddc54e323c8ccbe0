"""The report's curves (gyroreq.analyses.curves) and how the HTML report draws them.

The curves are evaluated in batches (all alignment times, all latitudes together); they must
equal the point-by-point evaluation (:func:`~gyroreq.analyses.curves.errors_along`). The
plots are plain SVG written by :mod:`gyroreq.report.plots`: they must keep what the plots
show (a colour per term, legends outside the data, the requirement line, the spec-value
marker, the annotations, log axes, gaps for zeros, the statistical level, translated labels)
and be the same bytes for the same document.
"""

import math
import re
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT

from gyroreq.analyses.curves import (
    GridPointError,
    errors_along,
    latitude_curve,
    procedure_curves,
    time_curve,
)
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint
from gyroreq.number_format import ARCMIN
from gyroreq.report import plots, svg_charts
from gyroreq.report.i18n import Translator
from gyroreq.terms import TERM_IDS

SPECS = ["balanced", "cyclone4", "north-finder", "single-axis", "compare-45N"]
"""atan2 on a heading grid, the paper's forms, one gyro in two positions with turns, one gyro
at a given heading, atan2 at 45° N."""


def spec_point(name):
    spec = load_spec(ROOT / "specs" / f"{name}.yaml")
    return spec.op, spec.options, spec.values_si()


def point_by_point(op, options, values, attribute, grid_si):
    return errors_along(op, options, values, attribute, np.asarray(grid_si, dtype=float)) / ARCMIN


def assert_curve_equal(curve, expected):
    for i, tid in enumerate(TERM_IDS):
        np.testing.assert_allclose(curve.terms[tid], expected[:, i], rtol=1e-12, atol=0, err_msg=tid)
    np.testing.assert_allclose(curve.total_rss, np.sqrt(np.sum(expected**2, axis=1)), rtol=1e-12)


@pytest.mark.parametrize("name", SPECS)
def test_time_curve_equals_point_by_point(name):
    op, options, values = spec_point(name)
    curve = time_curve(op, options, values)
    assert len(curve.x) == 60
    assert_curve_equal(curve, point_by_point(op, options, values, "alignment_time", curve.x))


@pytest.mark.parametrize("name", SPECS)
def test_latitude_curve_equals_point_by_point(name):
    op, options, values = spec_point(name)
    curve = latitude_curve(op, options, values)
    assert len(curve.x) == 41
    assert_curve_equal(curve, point_by_point(op, options, values, "latitude", np.radians(curve.x)))


@pytest.mark.parametrize("name", ["balanced", "north-finder", "single-axis"])
def test_procedure_curves_equal_point_by_point(name):
    from gyroreq.model.procedure import named_procedure

    op, options, values = spec_point(name)
    doc = procedure_curves(op, options, values)
    assert doc["totals_rss_arcmin"]
    for proc, totals in doc["totals_rss_arcmin"].items():
        variant = op.with_(procedure=named_procedure(proc, index_time=op.procedure.index_time))
        expected = point_by_point(variant, options, values, "alignment_time",
                                  doc["alignment_time_s"][proc])
        np.testing.assert_allclose(totals, np.sqrt(np.sum(expected**2, axis=1)), rtol=1e-12)


def test_a_domain_error_names_the_first_grid_value():
    op = OperatingPoint(latitude=math.radians(57), alignment_time=360.0,
                        configuration="single-axis", heading=math.radians(90))
    values = np.ones(len(TERM_IDS))
    for curve, first in ((time_curve, 30.0), (latitude_curve, 0.0)):
        with pytest.raises(GridPointError) as err:
            curve(op, ModelOptions(), values)
        assert err.value.value == first
        assert err.value.cause.field == "alignment.heading"


# --- the curves as drawn -------------------------------------------------------------------

@pytest.fixture(scope="module")
def balanced_document():
    from gyroreq.analyses.reporting import build_report

    return build_report(load_spec(ROOT / "specs" / "balanced.yaml"), with_curves=True).document


def budget_svgs(document, lang="en"):
    from gyroreq.report.render import budget_plots

    return budget_plots(document, Translator(lang))


def frame(svg):
    """(left, top, right, bottom) of the data area: the closed black path drawn last."""
    d = re.findall(r'<path d="M([^"]+) Z" fill="none" stroke="#000000" stroke-width="0.8"/>', svg)[-1]
    xs, ys = zip(*(map(float, p.split()) for p in d.split(" L")), strict=True)
    return min(xs), min(ys), max(xs), max(ys)


def legend_box(svg):
    x, y, w, h = map(float, re.search(
        r'<rect x="([^"]+)" y="([^"]+)" width="([^"]+)" height="([^"]+)" rx="2"', svg).groups())
    return x, y, x + w, y + h


def test_the_budget_plots_are_the_same_bytes_every_time(balanced_document):
    first, second = budget_svgs(balanced_document), budget_svgs(balanced_document)
    assert list(first) == ["contributions", "waterfall", "ratios", "time", "latitude", "procedures"]
    assert first == second
    for svg in first.values():
        assert svg.startswith("<svg ") and svg.rstrip().endswith("</svg>")
        assert len(re.findall("<path ", svg)) > 10


def test_an_html_report_does_not_import_matplotlib(tmp_path):
    code = ("import sys; from gyroreq.cli import main\n"
            f"main(['report', {str(ROOT / 'specs' / 'balanced.yaml')!r}, '-o', "
            f"{str(tmp_path / 'r.html')!r}])\n"
            "print('matplotlib' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.stdout.strip() == "False", proc.stderr
    assert (tmp_path / "r.html").read_text().count("<svg") == 6


def test_the_curve_plots_keep_every_element(balanced_document):
    svgs, doc = budget_svgs(balanced_document), balanced_document
    time_svg = svgs["time"]
    noise = [t for t in doc["curves"]["alignment_time"]["noise_terms"]
             if max(doc["curves"]["alignment_time"]["terms"][t]) > 0]
    for tid in noise:  # each noise term in its colour, named in the legend
        assert f'stroke="{plots.term_color(tid)}"' in time_svg
    assert "total (RSS)" in time_svg and "target 3′" in time_svg and "the spec: 360" in time_svg
    # the statistical level in the axis label (its unit in Unicode: ′ for arcmin, ° for deg)
    assert "ΔA, ′ (1σ)" in time_svg
    assert "10⁰" in time_svg and "10³" in time_svg  # decades of the log axes
    assert 'stroke="#d62728" stroke-width="1" stroke-dasharray="3.7,1.6"' in time_svg  # requirement
    assert 'stroke="#7f7f7f" stroke-width="1" stroke-dasharray="1,1.65"' in time_svg  # the spec's T
    assert "the spec: 57" in svgs["latitude"] and "latitude φ, °" in svgs["latitude"]
    assert all(f"procedure {p}" in svgs["procedures"] for p in ("1", "2", "4"))
    for key in ("time", "latitude", "procedures"):  # the legend right of the data area
        assert legend_box(svgs[key])[0] > frame(svgs[key])[2]


def test_the_bar_plots_keep_their_annotations(balanced_document):
    svgs, doc = budget_svgs(balanced_document), balanced_document
    for t in doc["terms"]:
        assert f">{100 * t['share']:.1f} %<" in svgs["contributions"]
        assert f">{t['ratio']:.3g}×<" in svgs["ratios"]
        assert f'fill="{plots.term_color(t["id"])}"' in svgs["contributions"]
    assert "1× (balanced)" in svgs["ratios"] and "10× (over-specified)" in svgs["ratios"]
    assert "cumulative RSS of ΔA, ′ (1σ)" in svgs["waterfall"]
    assert f">{doc['total']['rss_arcmin']:.3g}′<" in svgs["waterfall"]
    for key in ("contributions", "waterfall", "ratios"):  # the legend under the data area
        assert legend_box(svgs[key])[1] > frame(svgs[key])[3]
    # largest on top
    tr = Translator("en")
    by_label = {f"{t['group']}: {tr.term_name(t['id'])}": t["azimuth_error_arcmin"]
                for t in doc["terms"]}
    labels = re.findall(r'text-anchor="end">([^<]+)</text>', svgs["contributions"])
    shown = [by_label[label] for label in labels if label in by_label]
    assert len(shown) == len(doc["terms"]) and shown == sorted(shown, reverse=True)


def test_every_label_is_translated(balanced_document):
    svgs = budget_svgs(balanced_document, "ru")
    tr = Translator("ru")
    assert tr("plot_total") in svgs["time"] and tr("axis_time") in svgs["time"]
    assert tr("plot_delta_a", level="1σ") in svgs["latitude"]
    assert tr("plot_ratio_axis") in svgs["ratios"]
    assert tr.term_name("gyro.quantization") in svgs["contributions"]
    assert "alignment time" not in "".join(svgs.values())


def test_zeros_are_gaps_not_clamped():
    tr = Translator("en")
    curve = {"x": [1.0, 2.0, 3.0, 4.0, 5.0], "total_rss_arcmin": [1.0, 1.0, 1.0, 1.0, 1.0],
             "terms": {"gyro.random_walk": [0.5, 0.4, 0.0, 0.3, 0.2]}}
    svg = plots._curve_plot(curve, {"gyro.random_walk": "gyro: ARW"}, ["gyro.random_walk"], "x",
                            "1σ", None, logx=False, tr=tr)
    color = plots.term_color("gyro.random_walk")
    runs = re.findall(rf'<path d="M([^"]+)" fill="none" stroke="{color}"', svg)
    legend = 1  # the legend's sample line
    assert len(runs) == 2 + legend
    assert [len(r.split(" L")) for r in runs[:2]] == [2, 2]  # 0.5, 0.4 | gap | 0.3, 0.2
    bottom = frame(svg)[3]
    assert all(float(p.split()[1]) < bottom - 1 for r in runs[:2] for p in r.split(" L"))


def test_log_ticks_label_decades_or_within_a_decade_the_minor_ticks():
    assert [t for _, t in svg_charts.log_ticks(0.03, 40.0).major] == ["10⁻¹", "10⁰", "10¹"]
    narrow = svg_charts.log_ticks(1.5, 9.0)
    assert [t for _, t in narrow.major] == ["2", "3", "5"]
    assert svg_charts.linear_ticks(-4.0, 84.0, 9).major[0] == (0.0, "0")
