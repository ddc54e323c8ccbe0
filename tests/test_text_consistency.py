"""What a report's text names is in that same output: every column, every mark.

Every bundled spec (``specs/*.yaml``) is rendered in every mode that changes the text (as
written; an off-paper latitude, the bound reading, the other model form, an indexed
procedure, single-axis, ``--solve-for``; the user's tactical-FOG spec at 45° N alone and
with every bundled datasheet through ``--sensors``) as Markdown, HTML and LaTeX (standalone,
and the fragment) in English, Russian and Ukrainian. The prose is parsed by the
conventions the reports write it in (gyroreq/report/i18n.py):

* a column is named by the word for column followed by its header in guillemets: en
  "column «ΔA exact, ′»", "Columns «σ reading, ′» and «bound, ′»"; ru "столбце «…»",
  "Столбцы «…» и «…»"; uk "стовпці «…»", "Стовпці «…» і «…»";
* a mark is named after the word for marked (en "marked ⚠", ru "отмечены ⚠", uk "позначено
  ⚠"), and a mark glyph (⚠, (!), ★, †, ‡, ▲) anywhere in the prose is named too.

A named column must be a header of a table of that output (exactly, or followed by its unit
or basis: "Balanced tolerance (ΔA ≤ 3.00′ …)"); a named mark must be in a body cell of a table
of that output. Nothing here lists today's sentences: a new sentence that names a column or
a mark the output lacks fails.

The published values of a spec's ``reference`` section (Table 1 of the paper for
specs/cyclone4.yaml) hold for the inputs the spec states: a report whose operating point,
model or sensor values differ must not say how many rows it reproduces.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml
from conftest import ROOT

from gyroreq.analyses.reporting import build_report
from gyroreq.inputs.datasheet import load_datasheet, spec_with_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.report.i18n import LANGUAGES, Translator
from gyroreq.report.render import render

SPECS = sorted((ROOT / "specs").glob("*.yaml"))
DATASHEETS = sorted((ROOT / "specs" / "datasheets").glob("*.yaml"))

COLUMN_WORD = {"en": r"[Cc]olumns?", "ru": r"[Сс]толб\w*", "uk": r"[Сс]товп\w*"}
AND_WORD = {"en": "and", "ru": "и", "uk": "і"}
MARKED_WORD = {"en": r"\bmarked", "ru": r"отмечен\w*", "uk": r"позначен\w*"}
GLYPHS = ("⚠", "(!)", "★", "†", "‡", "▲")


# --------------------------------------------------------------------------- the outputs


@dataclass
class Parsed:
    """One rendered output: its prose (outside the tables; captions count as prose), the
    header cells and the body cells of its tables."""

    prose: str
    headers: list[str]
    cells: list[str]


def parse_md(text: str) -> Parsed:
    prose, headers, cells = [], [], []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("|"):
            prose.append(lines[i])
            i += 1
            continue
        block = []
        while i < len(lines) and lines[i].startswith("|"):
            block.append(lines[i])
            i += 1
        rows = [[c.strip() for c in row.strip().strip("|").split("|")] for row in block]
        if len(rows) > 1 and all(re.fullmatch(r":?-+:?", c) for c in rows[1]):
            headers += rows[0]
            rows = rows[2:]
        cells += [c for row in rows for c in row]
    return Parsed("\n".join(prose), headers, cells)


class _Html(HTMLParser):
    SKIP = ("style", "script", "svg")

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.prose: list[str] = []
        self.headers: list[str] = []
        self.cells: list[str] = []
        self.skip = 0
        self.tables = 0
        self.caption = False
        self.cell: list[str] | None = None
        self.kind = ""

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag in self.SKIP:
            self.skip += 1
        elif tag == "table":
            self.tables += 1
        elif tag == "caption":
            self.caption = True
        elif tag in ("th", "td") and self.tables:
            self.cell, self.kind = [], tag
        elif tag == "br" and self.cell is not None:
            self.cell.append(" ")

    def handle_endtag(self, tag: str) -> None:
        if tag in self.SKIP:
            self.skip -= 1
        elif tag == "table":
            self.tables -= 1
        elif tag == "caption":
            self.caption = False
        elif tag in ("th", "td") and self.cell is not None:
            text = " ".join("".join(self.cell).split())
            (self.headers if self.kind == "th" else self.cells).append(text)
            self.cell = None

    def handle_data(self, data: str) -> None:
        if self.skip:
            return
        if self.cell is not None:
            self.cell.append(data)
        elif not self.tables or self.caption:
            self.prose.append(data)


def parse_html(text: str) -> Parsed:
    parser = _Html()
    parser.feed(text)
    return Parsed(" ".join(" ".join(parser.prose).split()), parser.headers, parser.cells)


TEX_TABLE = re.compile(r"\\begin\{(tabular|longtable)\}(.*?)\\end\{\1\}", re.DOTALL)
TEX_CELL = re.compile(r"(?<!\\)&")


def _tex_caption(body: str) -> tuple[str, str]:
    """(caption text, body without it): the caption's braces matched."""
    start = body.find("\\caption{")
    if start < 0:
        return "", body
    depth, end = 0, start + len("\\caption")
    while end < len(body):
        depth += {"{": 1, "}": -1}.get(body[end], 0)
        if depth == 0:
            break
        end += 1
    return body[start + len("\\caption{"):end], body[:start] + body[end + 1:]


def parse_tex(text: str) -> Parsed:
    prose, headers, cells = [], [], []
    pos = 0
    for table in TEX_TABLE.finditer(text):
        prose.append(text[pos:table.start()])
        pos = table.end()
        caption, body = _tex_caption(table.group(2))
        prose.append(caption)
        in_head = False
        for line in body.splitlines():
            line = line.strip()
            if line.startswith("\\toprule"):
                in_head = True
            elif line.startswith("\\midrule"):
                in_head = False
            elif line.endswith("\\\\"):
                row = [c.strip() for c in TEX_CELL.split(line.removesuffix("\\\\"))]
                (headers if in_head else cells).extend(row)
    prose.append(text[pos:])
    return Parsed("\n".join(prose), headers, cells)


PARSERS = {"md": parse_md, "html": parse_html, "tex": parse_tex}


# --------------------------------------------------------------------------- what the prose names


def named_columns(prose: str, lang: str) -> list[str]:
    """Every «name» after the word for column (and those joined to it by "and" or a comma)."""
    quoted = r"«[^»]+»"
    joined = rf"{quoted}(?:(?:,|,? {AND_WORD[lang]}) {quoted})*"
    out = []
    for phrase in re.finditer(rf"{COLUMN_WORD[lang]} ({joined})", prose):
        out += re.findall(r"«([^»]+)»", phrase.group(1))
    return out


def named_marks(prose: str, lang: str) -> set[str]:
    """The mark after the word for marked, and every mark glyph in the prose."""
    marks = {m.group(1) for m in re.finditer(rf"{MARKED_WORD[lang]}\s+(\S+?)[.;,:]?(?=\s|$)", prose)}
    return marks | {g for g in GLYPHS if g in prose}


def is_header(name: str, header: str) -> bool:
    """The header itself, or the header followed by its unit or basis."""
    return header == name or (header.startswith(name) and header[len(name)] in " ,(")


def mismatches(parsed: Parsed, lang: str) -> list[str]:
    problems = [f"column «{name}» named, no such header (headers: {parsed.headers})"
                for name in named_columns(parsed.prose, lang)
                if not any(is_header(name, h) for h in parsed.headers)]
    problems += [f"mark {mark!r} named, no table cell carries it"
                 for mark in sorted(named_marks(parsed.prose, lang))
                 if not any(mark in cell for cell in parsed.cells)]
    return problems


# --------------------------------------------------------------------------- the modes


@dataclass(frozen=True)
class Mode:
    """One way to run ``gyroreq report``: a spec, --set what-ifs, --sensors, --solve-for."""

    spec: str
    overrides: tuple[str, ...] = ()
    sensors: str | None = None
    solve_for: str | None = None
    as_written: bool = True
    """Whether the budget's inputs are the spec's own (no --set or --sensors that changes
    the operating point, the model or a sensor value)."""

    @property
    def id(self) -> str:
        parts = [self.spec, *self.overrides]
        if self.sensors:
            parts.append(f"sensors={self.sensors}")
        if self.solve_for:
            parts.append(f"solve-for={self.solve_for}")
        return " ".join(parts)


def fog45(folder: Path) -> Path:
    """The user's spec of the issue: a tactical FOG at 45° N (specs/compare-45N.yaml's
    operating point and requirement, a FOG's sensor values)."""
    raw = yaml.safe_load((ROOT / "specs" / "compare-45N.yaml").read_text(encoding="utf-8"))
    for key in ("candidates", "check"):
        raw.pop(key)
    raw["name"] = "Tactical FOG at 45 deg N"
    raw["technology"] = {"gyro": "FOG"}
    raw["sensors"] = {"gyro": {"bias_repeatability": "0.5 deg/h", "in_run_bias": "0.1 deg/h",
                               "scale_factor": "100 ppm", "misalignment": "20 arcsec",
                               "random_walk": "0.05 deg/sqrt(h)"},
                      "accel": {"bias_repeatability": "1 mg", "misalignment": "20 arcsec"}}
    path = folder / "fog45.yaml"
    path.write_text(yaml.safe_dump(raw, allow_unicode=True), encoding="utf-8")
    return path


OFF_PAPER = "site.latitude=60 deg"


def modes() -> list[Mode]:
    out = []
    for path in SPECS:
        name = path.name
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
        out += [Mode(name), Mode(name, (OFF_PAPER,), as_written=False)]
        if raw.get("requirement"):
            out.append(Mode(name, ("requirement.statistic=bound",), as_written=False))
        three_axis = raw["alignment"].get("configuration", "three-axis") == "three-axis"
        paper = raw.get("model", {}).get("form") == "paper"
        if three_axis and raw["alignment"].get("positions", 1) == 1:
            out.append(Mode(name, ("model.form=strict" if paper else "model.form=paper",),
                            as_written=False))
            if not paper:
                out.append(Mode(name, ("alignment.positions=2", "alignment.index_time=10 s"),
                                as_written=False))
    out += [
        Mode("balanced.yaml", ("alignment.configuration=single-axis", "alignment.heading=0 deg"),
             as_written=False),
        Mode("balanced.yaml", solve_for="alignment.time"),
        Mode("north-finder.yaml", solve_for="alignment.positions"),
        Mode("cyclone4.yaml", ("requirement.azimuth=2 arcmin",)),
        Mode("cyclone4.yaml", ("alignment.time=10 min",), as_written=False),
        Mode("cyclone4.yaml", sensors="honeywell-hg1700.yaml", as_written=False),
        Mode("fog45.yaml"),
        *(Mode("fog45.yaml", sensors=sheet.name, as_written=False) for sheet in DATASHEETS),
        Mode("fog45.yaml", ("requirement.combine=sum",), sensors="honeywell-hg1700.yaml",
             as_written=False),
    ]
    return out


@pytest.fixture(scope="module")
def user_specs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return {"fog45.yaml": fog45(tmp_path_factory.mktemp("user"))}


def document_of(mode: Mode, user_specs: dict[str, Path]) -> dict:
    path = user_specs.get(mode.spec, ROOT / "specs" / mode.spec)
    spec = load_spec(path, overrides=mode.overrides)
    if mode.sensors:
        spec = spec_with_datasheet(spec, load_datasheet(ROOT / "specs" / "datasheets" / mode.sensors))
    return build_report(spec, solve_for=mode.solve_for).document


def outputs(document: dict) -> list[tuple[str, str, str]]:
    """(label, format, text) of every rendering of ``document``."""
    out = []
    for lang in LANGUAGES:
        for fmt in ("md", "html", "tex"):
            out.append((f"{fmt}/{lang}", fmt, render(document, fmt, lang=lang, standalone=fmt == "tex")))
        out.append((f"tex-fragment/{lang}", "tex", render(document, "tex", lang=lang)))
    return out


@pytest.mark.parametrize("mode", modes(), ids=lambda m: m.id)
def test_every_named_column_and_mark_is_in_the_output(mode, user_specs):
    document = document_of(mode, user_specs)
    problems = []
    for label, fmt, text in outputs(document):
        lang = label.rsplit("/", 1)[1]
        problems += [f"{label}: {p}" for p in mismatches(PARSERS[fmt](text), lang)]
    assert not problems, "\n".join(problems)


def summary_pattern(lang: str) -> re.Pattern[str]:
    """The sentence that says how many published rows the model reproduces, in ``lang``."""
    text = Translator(lang)("reference_summary", reproduced="\0", compared="\0")
    return re.compile(re.escape(text).replace("\0", r"\d+"))


REFERENCE_MODES = [m for m in modes() if m.spec == "cyclone4.yaml"]


@pytest.mark.parametrize("mode", REFERENCE_MODES, ids=lambda m: m.id)
def test_published_rows_are_compared_only_for_the_spec_as_written(mode, user_specs):
    """Table 1's column 3 belongs to φ = 57°, T = 6 min, θ = 5°, ψ = 0, the paper's model and
    the Cyclone-4 sensors: at another latitude (or time, model, sensors) the report says the
    comparison does not apply instead of "reproduces 2 of 10 rows"."""
    document = document_of(mode, user_specs)
    for label, _, text in outputs(document):
        lang = label.rsplit("/", 1)[1]
        found = summary_pattern(lang).search(text)
        if label.startswith("tex-fragment"):  # the budget table alone
            assert found is None
        else:
            assert (found is not None) == mode.as_written, (label, found)
    reference = document["reference"]
    published = [t["id"] for t in document["terms"] if t.get("published")]
    if mode.as_written:
        assert (reference["reproduced"], reference["compared"]) == (7, 10)
        assert reference["not_compared"] is None and len(published) == 10
    else:
        assert reference["compared"] == 0 and reference["reproduced"] == 0
        assert reference["not_compared"], reference
        assert published == []


@pytest.mark.parametrize(("lang", "prose", "columns", "marks"), [
    ("en", "Columns «σ reading, ′» and «bound, ′» give the other readings.",
     ["σ reading, ′", "bound, ′"], set()),
    ("en", "The exact figures are in the column «ΔA exact, ′». Rows marked ⚠: the terms",
     ["ΔA exact, ′"], {"⚠"}),
    ("ru", "Точные значения — в столбце «ΔA точно, ′». Строки, отмеченные (!), — погрешности",
     ["ΔA точно, ′"], {"(!)"}),
    ("uk", "Стовпці «за СКВ, ′» і «межа, ′» дають інші оцінки; рядки позначено ★.",
     ["за СКВ, ′", "межа, ′"], {"★"}),
    ("ru", "заменяют правила оценки «sigma»", [], set()),   # guillemets alone name no column
])
def test_the_conventions_are_read(lang, prose, columns, marks):
    assert named_columns(prose, lang) == columns
    assert named_marks(prose, lang) == marks


@pytest.mark.parametrize(("mode", "columns", "marks"), [
    (Mode("balanced.yaml"), ["delta_a_bound"], set()),
    (Mode("cyclone4.yaml"), ["delta_a_sigma", "delta_a_bound"], set()),
    # balanced.yaml combines by RSS: it overrides the bound's linear sum, so both readings
    # are other than the judged one
    (Mode("balanced.yaml", ("requirement.statistic=bound",)), ["delta_a_sigma", "delta_a_bound"],
     set()),
    (Mode("fog45.yaml", ("requirement.combine=sum",), sensors="honeywell-hg1700.yaml"),
     ["delta_a_sigma", "delta_a_bound", "delta_a_exact"], {"†"}),
    (Mode("fog45.yaml", sensors="xsens-mti-300.yaml"), ["delta_a_bound"], {"⚠", "†"}),
], ids=lambda x: x.id if isinstance(x, Mode) else None)
def test_the_modes_reach_every_sentence(mode, columns, marks, user_specs):
    """The check above is not empty: the Markdown of these modes names these columns (by their
    headers, in every language) and marks. With the HG1700 and a linear-sum requirement first
    order fails on the worst-sign total alone (7.10° > 5°), so no row is marked ⚠; the
    MTi-300's units are 38 % undetermined (gyrocompassing impossible: no azimuth column) and
    its in-run bias is itself 13 % off (marked ⚠). A datasheet's values are marked †."""
    document = document_of(mode, user_specs)
    for lang in LANGUAGES:
        tr = Translator(lang)
        parsed = parse_md(render(document, "md", lang=lang))
        assert named_columns(parsed.prose, lang) == [tr(key) for key in columns]
        assert named_marks(parsed.prose, lang) == marks
