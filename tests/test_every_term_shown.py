"""Every term a report counts is a row of its tables, and the rows add up to the printed total.

The spec below gives a value to every term of the registry (:data:`gyroreq.terms.TERMS`,
grouped by ``Term.group``) under a multi-position procedure, so that the turntable's terms
(``indexing.*``) count as well as the gyros' and the accelerometers'. For every format
(``report`` in md/html/tex/csv/json, its what-if table, the reqs/xlsx/reqif exports, the
MATLAB snippet, ``simulate --per-term``, ``diff`` and ``compare``) each term the JSON document
counts (given, ΔA ≠ 0) must be a row, under its group's heading where the table has them;
for Markdown, LaTeX, CSV and ``diff`` the rows' ΔA must combine to the totals printed (RSS
√ΣΔA², sum Σ|ΔA|; both are printed whichever reading is judged). The test is generic over
the registry: a group added to ``terms.py`` gets a value here from its own table row, must
count in the JSON (checked), must have a heading in every language (checked) and must then
be a row of every format; and a term of a group no template knows is still drawn.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from gyroreq.cli import main
from gyroreq.report.i18n import Translator
from gyroreq.terms import TERMS

GROUPS = tuple(dict.fromkeys(t.group for t in TERMS))
"""The registry's groups, in table order (derived here on purpose, not imported)."""

VALUES = {  # term id → the spec's value; small enough that first order holds for each
    "gyro.bias_repeatability": "0.01 deg/h",
    "gyro.in_run_bias": "0.003 deg/h",
    "gyro.scale_factor": "50 ppm",
    "gyro.misalignment": "10 arcsec",
    "gyro.quantization": "0.5 arcsec",
    "gyro.random_walk": "0.003 deg/sqrt(h)",
    "gyro.g_sensitivity": "0.01 deg/h/g",
    "gyro.rate_random_walk": "0.001 deg/h/sqrt(h)",
    "accel.bias_repeatability": "100 ug",
    "accel.in_run_bias": "50 ug",
    "accel.scale_factor": "100 ppm",
    "accel.misalignment": "10 arcsec",
    "accel.quantization": "1e-4 m/s",
    "accel.velocity_random_walk": "0.01 m/s/sqrt(h)",
    "indexing.angle_error": "20 arcsec",
    "indexing.repeatability": "0.01 deg/h",
}
"""A term missing here is given 10⁻³ of its display unit (the test then checks it counts)."""

PROCEDURE = "positions: 2-symmetric, index_time: 10 s, max_tilt: 1 deg, heading: worst"


def spec_text(requirement: str, scale: float = 1.0) -> str:
    """A spec giving every term of the registry, each in its own group (its value × ``scale``)."""
    groups: dict[str, list[str]] = {}
    for t in TERMS:
        number, unit = VALUES.get(t.id, f"1e-3 {t.display_unit}").split(" ", 1)
        value = f"{float(number) * scale:g} {unit}"
        groups.setdefault(t.group, []).append(f"    {t.id.split('.', 1)[1]}: {value}")
    sensors = "\n".join(f"  {g}:\n" + "\n".join(lines) for g, lines in groups.items())
    return (f"gyroreq: 1\nname: every term\nsite: {{latitude: 45 deg}}\n"
            f"alignment: {{time: 20 min, configuration: three-axis, {PROCEDURE}}}\n"
            f"requirement: {{{requirement}}}\nsensors:\n{sensors}\n")


REQUIREMENTS = {
    "sigma-rss": "azimuth: 3 arcmin",
    "bound-sum": "azimuth: 6 arcmin, statistic: bound, combine: sum",
}


@pytest.fixture(scope="module", params=sorted(REQUIREMENTS))
def spec(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("every-term") / "every-term.yaml"
    path.write_text(spec_text(REQUIREMENTS[request.param]), encoding="utf-8")
    return path


def _write(spec: Path, fmt: str, *extra: str, command: str = "report") -> Path:
    suffix = {"reqs": "csv"}.get(fmt, fmt)
    out = spec.parent / f"{command}-{fmt}-{'-'.join(extra) or 'en'}.{suffix}"
    if not out.exists():
        code = main([command, str(spec), "--format", fmt, *extra, "-o", str(out)])
        assert code in (0, 1), (command, fmt, extra, code)
    return out


@pytest.fixture(scope="module")
def doc(spec: Path) -> dict[str, Any]:
    return json.loads(_write(spec, "json").read_text(encoding="utf-8"))


def counted(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """The terms the document counts: given, with a non-zero ΔA."""
    return [t for t in doc["terms"] if t["given"] and t["azimuth_error_arcmin"]]


def test_every_group_of_the_registry_counts(doc):
    """The spec exercises every group: otherwise the tests below would not cover it."""
    groups = {t["group"] for t in counted(doc)}
    assert groups == set(GROUPS), f"no counted term of {set(GROUPS) - groups}: give VALUES"
    assert doc["validity"]["status"] == "valid"
    assert doc["total"]["rss_arcmin"] > 0


@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
def test_every_group_has_a_heading_in_every_language(lang):
    """``tr.group_label`` gives each registry group a message of the tables (not its key)."""
    tr = Translator(lang)
    labels = [tr.group_label(g, None) for g in GROUPS]
    assert all(label and not label.startswith("group_") for label in labels), labels
    assert len(set(labels)) == len(labels), labels
    english = [Translator("en").group_label(g, None) for g in GROUPS]
    if lang != "en":
        assert not set(labels) & set(english), labels


# --------------------------------------------------------------------------- the rows

def _md_rows(text: str) -> dict[str, list[str]]:
    """The term rows of Markdown tables (a term id in code in the first or second cell): term
    id → its cells."""
    rows: dict[str, list[str]] = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        ids = [m.group(1) for c in cells[:2] if (m := re.fullmatch(r"`([a-z_]+\.[a-z_]+)`", c))]
        if len(cells) > 3 and ids:
            rows.setdefault(ids[0], cells)
    return rows


def _md_budget(text: str, tr: Translator) -> list[str]:
    """The budget table of a Markdown report: the block of table lines holding its totals."""
    lines = text.splitlines()
    end = next(i for i, line in enumerate(lines) if line.startswith(f"| **{tr('total_sum')}**"))
    start = end
    while start > 0 and lines[start - 1].startswith("|"):
        start -= 1
    return lines[start:end + 1]


_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


def _number(cell: str) -> float:
    """A printed number (``2.99``, ``**2,99**``, ``0.5 ⚠``, ``2.47e-05``, ``−2,47·10⁻⁵``)."""
    text = re.sub(r"[*⚠\s\u2009\u202f]", "", cell).replace(",", ".").replace("\u2212", "-")
    mantissa, _, power = text.partition("·10")
    return float(mantissa + (f"e{power.translate(_SUPERSCRIPTS)}" if power else ""))


@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
def test_markdown_rows_add_up_to_the_totals(spec, doc, lang):
    """Each counted term is a row of the budget table and its rows' ΔA give the printed totals.

    Each row and each total is printed to 3 significant digits: a relative rounding error of
    at most 0.5/100 each, so the combined rows and the printed total agree within 1 %
    (RSS and sum alike)."""
    tr = Translator(lang)
    table = _md_budget(_write(spec, "md", "--lang", lang).read_text(encoding="utf-8"), tr)
    rows = _md_rows("\n".join(table))
    missing = [t["id"] for t in counted(doc) if t["id"] not in rows]
    assert not missing, f"counted but not shown: {missing}"
    for group in GROUPS:
        heading = f"| ***{tr.group_label(group, doc['technology'])}*** |"
        assert any(line.startswith(heading) for line in table), heading
    values = [_number(cells[3]) for cells in rows.values()]
    totals = {line.split("|")[1].strip(): _number(line.split("|")[4]) for line in table[-2:]}
    rss, total = totals[f"**{tr('total_rss')}**"], totals[f"**{tr('total_sum')}**"]
    assert math.sqrt(sum(v * v for v in values)) == pytest.approx(rss, rel=0.01)
    assert sum(abs(v) for v in values) == pytest.approx(total, rel=0.01)


def test_csv_rows_add_up_to_the_totals(spec, doc):
    """The CSV's rows (full precision) give the document's totals to rounding."""
    rows = list(csv.DictReader(io.StringIO(_write(spec, "csv").read_text(encoding="utf-8"))))
    ids = [r["id"] for r in rows]
    assert [t["id"] for t in counted(doc) if t["id"] not in ids] == []
    values = [float(r["azimuth_error_arcmin"]) for r in rows]
    assert math.sqrt(sum(v * v for v in values)) == pytest.approx(doc["total"]["rss_arcmin"],
                                                                  rel=1e-9)
    assert sum(abs(v) for v in values) == pytest.approx(doc["total"]["sum_arcmin"], rel=1e-9)


def _html_term_rows(page: str, table_id: str | None = None) -> list[str]:
    """The ``data-id`` of the term rows of an HTML page's budget table (or of ``table_id``)."""
    if table_id is not None:
        start = page.index(f'id="{table_id}"')
        page = page[start:page.index("</table>", start)]
    else:
        start = page.index('<table class="terms"')
        page = page[start:page.index("</table>", start)]
    return re.findall(r'<tr class="(?:term|whatif-term)[^"]*" data-id="([^"]+)"', page)


@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
def test_html_rows_and_what_if_rows(spec, doc, lang):
    page = _write(spec, "html", "--lang", lang).read_text(encoding="utf-8")
    for table in (None, "whatif-table"):
        shown = _html_term_rows(page, table)
        assert [t["id"] for t in counted(doc) if t["id"] not in shown] == [], table
    tr = Translator(lang)
    for group in GROUPS:
        assert f'<tbody class="group-{group}">' in page
        assert tr.group_label(group, doc["technology"]) in page


def _tex_budget(text: str, tr: Translator, doc: dict[str, Any]) -> list[str]:
    """The budget table's lines of a LaTeX report: its first group heading to its totals,
    with the id's escapes undone (``\\_``, ``\\allowbreak{}``)."""
    text = text.replace("\\_", "_").replace("\\allowbreak{}", "")
    start = text.index(f"\\emph{{{tr.group_label(GROUPS[0], doc['technology'])}}}")
    end = text.index("\n", text.index(f"\\textbf{{{tr('total_sum')}}}", start))
    return text[start:end].splitlines()


@pytest.mark.parametrize("standalone", [False, True], ids=["fragment", "standalone"])
def test_latex_rows_add_up_to_the_totals(spec, doc, standalone):
    """The LaTeX budget table has every group's heading and a row per counted term (its id in
    ``\\texttt``); in the fragment (id a column of its own) the rows' ΔA give the printed
    totals within the 1 % of rounding 3-digit numbers (see the Markdown test)."""
    tr = Translator("en")
    out = spec.parent / f"report-{'standalone' if standalone else 'fragment'}.tex"
    if not out.exists():
        assert main(["report", str(spec), "-o", str(out),
                     *(["--standalone"] if standalone else [])]) in (0, 1)
    table = _tex_budget(out.read_text(encoding="utf-8"), tr, doc)
    for group in GROUPS:
        assert any(f"\\emph{{{tr.group_label(group, doc['technology'])}}}" in line
                   for line in table), group
    rows = {m.group(1): line for line in table
            if (m := re.search(r"\\texttt\{\s*([a-z_]+\.[a-z_]+)\s*\}", line))}
    assert [t["id"] for t in counted(doc) if t["id"] not in rows] == []
    if standalone:
        return
    cells = [[c.strip() for c in line.split("&")] for line in [*rows.values(), *table[-2:]]]
    values = [_number(c[3].replace("(!)", "")) for c in cells[:-2]]
    totals = {c[0]: _number(c[3].replace("\\textbf{", "").replace("}", "")) for c in cells[-2:]}
    rss, total = (totals[f"\\textbf{{{tr(key)}}}"] for key in ("total_rss", "total_sum"))
    assert math.sqrt(sum(v * v for v in values)) == pytest.approx(rss, rel=0.01)
    assert sum(abs(v) for v in values) == pytest.approx(total, rel=0.01)


def test_json_has_every_term(doc):
    assert {t["id"] for t in doc["terms"]} == {t.id for t in TERMS}


def test_requirements_csv_lists_every_counted_term(spec, doc):
    """``--format reqs``: one requirement per counted term."""
    reqs = list(csv.DictReader(io.StringIO(_write(spec, "reqs").read_text(encoding="utf-8"))))
    assert [t["id"] for t in counted(doc) if t["id"] not in {r["term"] for r in reqs}] == []


def test_xlsx_sheets_list_every_counted_term(spec, doc):
    """``--format xlsx``: the Budget sheet and the Requirements sheet have a row per term."""
    openpyxl = pytest.importorskip("openpyxl")
    book = openpyxl.load_workbook(_write(spec, "xlsx"))
    for name in ("Budget", "Requirements"):
        cells = {str(c.value) for row in book[name].iter_rows() for c in row if c.value}
        assert [t["id"] for t in counted(doc) if t["id"] not in cells] == [], name


def test_reqif_lists_every_counted_term(spec, doc):
    """``--format reqif``: a spec object per counted term."""
    pytest.importorskip("reqif")
    text = _write(spec, "reqif").read_text(encoding="utf-8")
    assert [t["id"] for t in counted(doc) if f">{t['id']}<" not in text
            and f'"{t["id"]}"' not in text] == []


# --------------------------------------------------------------------------- simulate, diff

@pytest.fixture(scope="module")
def sigma_spec(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("every-term-sigma") / "every-term.yaml"
    path.write_text(spec_text(REQUIREMENTS["sigma-rss"]), encoding="utf-8")
    return path


@pytest.mark.parametrize("fmt", ["md", "html"])
def test_simulate_per_term_rows(sigma_spec, fmt):
    """``simulate --per-term``: a row per term the budget counts (a few runs: the rows, not
    the numbers, are under test here)."""
    report = json.loads(_write(sigma_spec, "json").read_text(encoding="utf-8"))
    out = sigma_spec.parent / f"simulate.{fmt}"
    assert main(["simulate", str(sigma_spec), "--runs", "8", "--rate", "5", "--per-term",
                 "--workers", "1", "--no-progress", "-o", str(out)]) in (0, 1)
    page = out.read_text(encoding="utf-8")
    shown = (_md_rows(page) if fmt == "md"
             else re.findall(r'<tr[^>]* data-id="([^"]+)"', page[page.index('id="per-term"'):]))
    assert [t["id"] for t in counted(report) if t["id"] not in shown] == []


def test_diff_rows_add_up_to_the_totals(sigma_spec):
    """``diff`` of the spec against the same with every value × 2: every counted term changed,
    so each is a row, and the new ΔA column gives the new totals printed (1 % rounding, as
    above); first order is linear, so each new ΔA is twice the old (same rounding)."""
    report = json.loads(_write(sigma_spec, "json").read_text(encoding="utf-8"))
    doubled = sigma_spec.parent / "doubled.yaml"
    doubled.write_text(spec_text(REQUIREMENTS["sigma-rss"], scale=2.0), encoding="utf-8")
    out = sigma_spec.parent / "diff.md"
    assert main(["diff", str(sigma_spec), str(doubled), "-o", str(out)]) in (0, 1)
    text = out.read_text(encoding="utf-8")
    rows = _md_rows(text)
    assert [t["id"] for t in counted(report) if t["id"] not in rows] == []
    old = [_number(c[3]) for c in rows.values()]
    new = [_number(c[4]) for c in rows.values()]
    assert new == pytest.approx([2 * v for v in old], rel=0.01)
    totals = re.search(r"RSS ([0-9.]+)′ → ([0-9.]+)′; sum ([0-9.]+)′ → ([0-9.]+)′", text)
    assert totals
    assert math.sqrt(sum(v * v for v in new)) == pytest.approx(float(totals.group(2)), rel=0.01)
    assert sum(abs(v) for v in new) == pytest.approx(float(totals.group(4)), rel=0.01)


COMPARE = ("catalogue:honeywell-hg9900", "catalogue:honeywell-hg1700")


@pytest.mark.parametrize("fmt", ["md", "html"])
def test_compare_rows_of_every_candidate(sigma_spec, fmt):
    """``compare`` under the multi-position procedure: each candidate's table has a row per
    term its JSON counts, and those terms' ΔA give its totals (RSS and sum, to 1e-9)."""
    spec = sigma_spec.parent / "compare.yaml"
    spec.write_text(sigma_spec.read_text(encoding="utf-8")
                    + f"candidates: [{', '.join(f'{c!r}' for c in COMPARE)}]\n", encoding="utf-8")
    data = _write(spec, "json", command="compare")
    page = _write(spec, fmt, command="compare").read_text(encoding="utf-8")
    for c in json.loads(data.read_text(encoding="utf-8"))["candidates"]:
        mine = [t for t in c["terms"] if t["given"] and t["azimuth_error_arcmin"]]
        values = [t["azimuth_error_arcmin"] for t in mine]
        assert math.hypot(*values) == pytest.approx(c["total_rss_arcmin"], rel=1e-9)
        assert sum(values) == pytest.approx(c["total_sum_arcmin"], rel=1e-9)
        if fmt == "html":
            shown = _html_term_rows(page, f"c{c['rank']}-terms")
        else:
            start = page.index(f"## {c['rank']}. ")
            section = page[start:page.find("\n## ", start + 1)]
            shown = re.findall(r"^\| [^|]* `([a-z_]+\.[a-z_]+)` \|", section, flags=re.M)
        assert [t["id"] for t in mine if t["id"] not in shown] == [], c["name"]


# --------------------------------------------------------------------------- any group

def test_groups_in_follows_the_registry():
    """Table order, each group once, a group the registry does not know kept (last)."""
    from gyroreq.terms import groups_in

    assert groups_in(t.group for t in reversed(TERMS)) == GROUPS
    assert groups_in(["new", GROUPS[-1], "new", GROUPS[0]]) == (GROUPS[0], GROUPS[-1], "new")


def test_no_template_names_the_groups():
    """A template takes its groups from the document (``term_groups``), never from a list of
    its own: no group name in quotes in any bundled template."""
    from gyroreq.report.render import template_dir

    quoted = re.compile("|".join(rf"[\"']{re.escape(g)}[\"']" for g in GROUPS))
    found = {p.name: quoted.findall(p.read_text(encoding="utf-8"))
             for p in sorted(Path(template_dir()).glob("*.j2"))}
    assert {name: hits for name, hits in found.items() if hits} == {}


@pytest.mark.parametrize("fmt", ["md", "html", "tex"])
def test_a_group_new_to_the_templates_is_drawn(doc, fmt):
    """A term of a group no template has heard of (a copy of the last term, renamed) is a row
    under its own heading: the tables are drawn from the document's groups."""
    from gyroreq.report.render import render

    new = {**doc["terms"][-1], "id": "newgroup.some_error", "group": "newgroup"}
    page = render({**doc, "terms": [*doc["terms"], new]}, fmt)
    page = page.replace("\\_", "_").replace("\\allowbreak{}", "")
    assert "newgroup.some_error" in page
    assert "group_newgroup" in page  # the heading: the message key, until the tables have one


def test_every_group_has_a_noun():
    """The English of the exports names each group's owner (``the turntable's …``)."""
    from gyroreq.terms import GROUP_NOUNS

    assert set(GROUPS) <= set(GROUP_NOUNS)


@pytest.mark.parametrize("tolerances", [False, True], ids=["values", "tolerances"])
def test_matlab_snippet_names_every_counted_term(spec, doc, tolerances, capsys):
    """``export matlab``: each counted term is a property line (``<- id``) or, for a term of
    no IMU sensor (the turntable's), a comment with its value; the snippet still parses."""
    from gyroreq.report.matlab import parse_matlab_snippet

    assert main(["export", "matlab", str(spec), *(["--tolerances"] if tolerances else [])]) == 0
    text = capsys.readouterr().out
    assert [t["id"] for t in counted(doc) if t["id"] not in text] == []
    parse_matlab_snippet(text)


def test_a_user_template_gets_the_groups(tmp_path, capsys):
    """``--template``: the sandboxed template receives ``term_groups`` too."""
    template = tmp_path / "groups.md.j2"
    template.write_text("{% for g in term_groups(doc.terms) %}{{ g }};{% endfor %}\n",
                        encoding="utf-8")
    spec = tmp_path / "every-term.yaml"
    spec.write_text(spec_text(REQUIREMENTS["sigma-rss"]), encoding="utf-8")
    assert main(["report", str(spec), "--template", str(template)]) in (0, 1)
    assert capsys.readouterr().out.strip() == ";".join(GROUPS) + ";"
