"""``gyroreq compare`` through the report layer: CSV rows by document kind, the inline
plot, the three languages, a self-contained HTML page, LaTeX that compiles."""

from __future__ import annotations

import csv
import io
import json
import math
import re
import shutil
import subprocess

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.report.i18n import _COMPARE_MESSAGES, LANGUAGES, Translator
from gyroreq.report.render import COMPARE_CSV_COLUMNS, csv_rows, render

EXAMPLE = ROOT / "specs" / "compare-45N.yaml"
SHEETS = ROOT / "specs" / "datasheets"
CONTRACT = ("name", "total_rss_arcmin", "met", "margin_arcmin", "dominant_term",
            "readiness_time_s", "missing_terms", "exceeding")

N_CANDIDATES = len(list((ROOT / "specs" / "datasheets").glob("*.yaml"))) + 1
"""compare-45N's candidates: every bundled datasheet and the DSP-1760 + HG9900 pair."""


@pytest.fixture(scope="module")
def document() -> dict:
    """The JSON document of the example comparison (every catalogue sheet and one pair)."""
    from gyroreq.analyses.compare import candidates_from_spec, compare
    from gyroreq.inputs.spec import load_spec
    from gyroreq.report.compare_document import compare_document

    spec = load_spec(EXAMPLE)
    return compare_document(compare(spec, candidates_from_spec(spec)))


def compare_cli(tmp_path, capsys, *args: str, suffix: str = "md") -> str:
    out = tmp_path / f"compare.{suffix}"
    assert main(["compare", str(EXAMPLE), *args, "-o", str(out)]) == 1  # HG9900: met (partial)
    capsys.readouterr()
    return out.read_text(encoding="utf-8")


def test_operating_point_is_carried_by_the_compare_result_not_recomputed(monkeypatch):
    # the report layer formats the result; building the document computes no budget
    import gyroreq.analyses.budget
    from gyroreq.analyses.compare import candidates_from_spec, compare
    from gyroreq.inputs.spec import load_spec
    from gyroreq.report.compare_document import compare_document

    spec = load_spec(EXAMPLE)
    result = compare(spec, candidates_from_spec(spec))
    assert result.op == spec.op and result.options == spec.options

    def no_budget(*_args, **_kwargs):
        raise AssertionError("the report layer computed a budget")

    import gyroreq.report.compare_document as module

    monkeypatch.setattr(gyroreq.analyses.budget, "compute_budget", no_budget)
    monkeypatch.setattr(module, "compute_budget", no_budget, raising=False)
    op = compare_document(result)["operating_point"]
    assert op["latitude_deg"] == pytest.approx(45.0)
    assert op["alignment_time_s"] == pytest.approx(600.0)
    assert op["model"] == "strict" and op["heading"] == "worst"
    assert op["configuration"] == "three-axis" and op["gravity_source"] == spec.gravity_source
    assert op["earth_rate_radps"] == pytest.approx(7.292115e-5, rel=1e-6)


def test_technology_is_shown_once_when_accelerometers_share_it(tmp_path, document):
    # the ADIS16488A states technology: MEMS and accel_technology: MEMS
    sources = {s["model"]: s for c in document["candidates"] for s in c["sources"]}
    assert sources["ADIS16488A"]["technology"] == "MEMS"
    assert sources["ADIS16488A"]["accel_technology"] is None
    for fmt in ("md", "html"):
        text = render(document, fmt)
        assert "MEMS/MEMS" not in text
    md = render(document, "md")
    assert "| Analog Devices ADIS16488A | tactical, MEMS |" in md
    assert "(gyros, accelerometers; imu, MEMS, tactical)" in md
    # different technologies are both shown
    from gyroreq.analyses.compare import compare, single
    from gyroreq.inputs.datasheet import load_datasheet
    from gyroreq.inputs.spec import load_spec
    from gyroreq.report.compare_document import compare_document

    data = yaml.safe_load((SHEETS / "honeywell-hg9900.yaml").read_text(encoding="utf-8"))
    data["accel_technology"] = "MEMS"
    mixed = tmp_path / "mixed.yaml"
    mixed.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    doc = compare_document(compare(load_spec(EXAMPLE), [single(load_datasheet(mixed))]))
    assert doc["candidates"][0]["sources"][0]["accel_technology"] == "MEMS"
    assert "| Honeywell HG9900 | navigation, RLG/MEMS |" in render(doc, "md")


# --------------------------------------------------------------------------- CSV

def test_csv_rows_by_kind(document):
    rows = csv_rows(document)
    assert len(rows) == len(document["candidates"]) == N_CANDIDATES
    assert list(rows[0])[:len(COMPARE_CSV_COLUMNS)] == list(COMPARE_CSV_COLUMNS)
    assert set(CONTRACT) <= set(rows[0])
    # a budget report keeps one row per term
    assert csv_rows({"kind": "report", "terms": [{"id": "x"}]}) == [{"id": "x"}]


def test_csv_one_row_per_candidate_with_the_json_columns(tmp_path, capsys):
    text = compare_cli(tmp_path, capsys, suffix="csv")
    doc = json.loads(compare_cli(tmp_path, capsys, suffix="json"))
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == len(doc["candidates"]) == N_CANDIDATES
    header = text.splitlines()[0].split(",")
    assert header[:len(COMPARE_CSV_COLUMNS)] == list(COMPARE_CSV_COLUMNS)
    union: list[str] = []  # the columns of every candidate's terms, in order of appearance
    for c in doc["candidates"]:
        union += [f"dA_arcmin.{t['id']}" for t in c["terms"] if f"dA_arcmin.{t['id']}" not in union]
    assert [h for h in header if h.startswith("dA_arcmin.")] == union
    for row, c in zip(rows, doc["candidates"], strict=True):
        assert row["name"] == c["name"]
        assert int(row["rank"]) == c["rank"]
        assert row["met"] == str(c["met"])
        for key in ("total_rss_arcmin", "margin_arcmin"):  # empty where gyrocompassing is impossible
            assert (row[key] == "") if c[key] is None else \
                float(row[key]) == pytest.approx(c[key], rel=1e-12)
        assert row["dominant_term"] == (c["dominant_term"] or "")
        if c["readiness_time_s"] is None:
            assert row["readiness_time_s"] == ""
        else:
            assert float(row["readiness_time_s"]) == pytest.approx(c["readiness_time_s"])
        assert row["missing_terms"].split("; ") == c["missing_terms"] or \
            (row["missing_terms"] == "" and c["missing_terms"] == [])
        pairs = [p.split("=") for p in row["exceeding"].split("; ")] if row["exceeding"] else []
        assert [p[0] for p in pairs] == [e["id"] for e in c["exceeding"]]
        assert [float(p[1]) for p in pairs] == \
            pytest.approx([e["factor"] for e in c["exceeding"]], rel=1e-3)
        for t in c["terms"]:
            cell = row[f"dA_arcmin.{t['id']}"]
            assert (cell == "") if not t["given"] or t["azimuth_error_arcmin"] is None else \
                float(cell) == pytest.approx(t["azimuth_error_arcmin"])
    top = rows[0]
    assert top["name"] == "Honeywell HG9900" and top["met"] == "True"
    # exceeding the balanced share 3′/√11 of the budget: factor = ΔA_i/(3′/√11), largest first
    hg = next(c for c in doc["candidates"] if c["name"] == "Honeywell HG9900")
    share = 3 / math.sqrt(11)
    factors = sorted(((t["azimuth_error_arcmin"] / share, t["id"]) for t in hg["terms"]
                      if t["given"] and t["azimuth_error_arcmin"] > share), reverse=True)
    assert top["exceeding"] == "; ".join(f"{tid}={f:.4g}" for f, tid in factors)


# --------------------------------------------------------------------------- plot

def test_html_plot_via_the_kind_dispatch(document):
    from gyroreq.report.render import html_plots

    plots = html_plots(document, Translator("en"))
    assert list(plots) == ["totals"]
    svg = plots["totals"]
    assert svg.startswith("<svg") and "<image" not in svg and "xlink:href=\"http" not in svg
    for c in document["candidates"]:  # an impossible candidate has no total to draw
        assert (f"{c['rank']}. " in svg) == (c["verdict"] != "impossible")
    assert "requirement 3.00′" in svg  # the requirement line's legend entry
    hg = next(c for c in document["candidates"] if c["name"] == "Honeywell HG9900")
    assert f"≥ {hg['total_rss_arcmin']:.3g}′" in svg  # partial assessment: a lower bound


def test_plot_marks_each_scenario(document):
    from gyroreq.report.compare_plots import compare_plots

    doc = json.loads(json.dumps(document))
    doc["scenarios"] = [{**doc["scenarios"][0], "name": n} for n in ("site A", "site B")]
    doc["candidates"] = [c for c in doc["candidates"] if c["total_arcmin"] is not None]
    for c in doc["candidates"]:
        c["scenarios"] = [{"name": "site A", "total_arcmin": c["total_arcmin"], "met": c["met"]},
                          {"name": "site B", "total_arcmin": c["total_arcmin"] / 2, "met": True}]
    doc["candidates"][0]["name"] = "Sensor $x$ & <b>"  # drawn as written, not as mathtext
    svg = compare_plots(doc, Translator("en"))["totals"]
    assert "site A" in svg and "site B" in svg
    assert "Sensor $x$ &amp; &lt;b&gt;" in svg
    assert compare_plots({**doc, "candidates": []}, Translator("en")) == {}


# --------------------------------------------------------------------------- HTML

def test_html_is_self_contained_and_escaped(tmp_path, capsys):
    html = compare_cli(tmp_path, capsys, suffix="html")
    assert html.count("<svg") == 1
    # no loaded resource of any kind: no scripts, stylesheets, images, frames, fonts, imports
    for pattern in (r"<script", r"<link\b", r"<img\b", r"<iframe", r"<object", r"<embed",
                    r"@import", r"url\((?!#)", r"\bsrc=", r"<image\b"):
        assert not re.search(pattern, html, re.I), pattern
    # plain links are allowed, and every provenance URL is also shown as text
    urls = set(re.findall(r'<a href="(https?://[^"]+)"', html))
    assert len(urls) >= 9
    for url in urls:
        assert f'<span class="url">{url}</span>' in html
    assert html.count('<tr class="candidate ') == N_CANDIDATES
    assert html.count("<section class=\"candidate\"") == N_CANDIDATES
    assert html.count('class="term exceeds"') >= 10


def test_html_escapes_hostile_names(tmp_path, capsys):
    import yaml

    data = yaml.safe_load(EXAMPLE.read_text())
    data["name"] = data["notes"] = "<script>alert(1)</script> & 50 % _{x}"
    data["candidates"] = [str(SHEETS / "honeywell-hg9900.yaml")]
    spec = tmp_path / "hostile.yaml"
    spec.write_text(yaml.safe_dump(data), encoding="utf-8")
    out = tmp_path / "c.html"
    assert main(["compare", str(spec), "-o", str(out)]) == 1  # HG9900: met (partial)
    html = out.read_text(encoding="utf-8")
    assert "<script>" not in html and "&lt;script&gt;alert(1)&lt;/script&gt;" in html


# --------------------------------------------------------------------------- languages

def test_compare_wording_exists_in_every_language():
    keys = set(_COMPARE_MESSAGES["en"])
    for lang in LANGUAGES:
        assert set(_COMPARE_MESSAGES[lang]) == keys, lang
        for key in keys:
            text = _COMPARE_MESSAGES[lang][key]
            assert text.strip(), (lang, key)
            fields = sorted(re.findall(r"\{(\w+)\}", text))
            assert fields == sorted(re.findall(r"\{(\w+)\}", _COMPARE_MESSAGES["en"][key])), \
                (lang, key)
    assert Translator("ru")("ranking") != Translator("en")("ranking")


@pytest.mark.parametrize(("lang", "probes"), [
    ("en", ["Datasheet comparison", "Ranking by margin", "Margin, ′", "Dominant term",
            "As published", "× tolerance", "Sources", "not stated"]),
    ("ru", ["Сравнение датчиков", "Ранжирование по запасу", "Запас, ′", "Основная погрешность",
            "В описании", "× допуск", "Источники", "не указано", "невоспроизводимость нуля"]),
    ("uk", ["Порівняння датчиків", "Ранжування за запасом", "Запас, ′", "Основна похибка",
            "В описі", "× допуск", "Джерела", "не вказано", "невідтворюваність нуля"]),
])
@pytest.mark.parametrize("fmt", ["md", "html", "tex"])
def test_languages_render(tmp_path, capsys, lang, probes, fmt):
    text = compare_cli(tmp_path, capsys, "--lang", lang, "--standalone", suffix=fmt)
    if fmt == "tex":
        probes = [p for p in probes if "′" not in p and "×" not in p]
    for probe in probes:
        assert probe in text, (lang, fmt, probe)
    if lang != "en":
        for english in ("Ranking by margin", "Dominant term", "As published", "Not assessed"):
            assert english not in text, (lang, fmt, english)


def test_render_directly_in_every_language(document):
    for lang in LANGUAGES:
        for fmt in ("md", "html", "tex"):
            assert "Honeywell HG9900" in render(document, fmt, lang=lang, standalone=True)


# --------------------------------------------------------------------------- LaTeX

def test_tex_fragment_is_one_booktabs_table(tmp_path, capsys):
    tex = compare_cli(tmp_path, capsys, suffix="tex")
    assert r"\documentclass" not in tex
    assert tex.count(r"\begin{tabular}") == 1 and r"\toprule" in tex and r"\bottomrule" in tex
    body = tex[tex.index(r"\midrule"):tex.index(r"\bottomrule")]
    assert body.count(r"\\") == N_CANDIDATES


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
def test_standalone_tex_compiles(tmp_path, capsys, lang):
    target = tmp_path / "compare.tex"
    # exit 1: the HG9900 meets 3′ only on the terms its datasheet states (met (partial))
    assert main(["compare", str(EXAMPLE), "-o", str(target), "--standalone", "--lang", lang]) == 1
    capsys.readouterr()
    tex = target.read_text(encoding="utf-8")
    # one section and one per-term table per candidate; the ranking is a longtable (it may
    # run over a page)
    assert tex.count(r"\subsection*") == N_CANDIDATES and tex.count(r"\begin{tabular}") == N_CANDIDATES
    assert tex.count(r"\begin{longtable}") >= 1
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", target.name],
                          cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / "compare.pdf").stat().st_size > 10000
