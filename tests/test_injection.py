"""Hostile and unlucky input: one regression test per root cause.

* a datasheet's URL became a live link whatever its scheme (``javascript:``…);
* a ``--template`` ran without a time or size limit (a loop, ``'x' * 10**9``);
* a name reached matplotlib, which read ``$…$`` in it as mathtext.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path

import pytest
from conftest import ROOT, datasheet_with, one_line
from test_spec import FULL, write

from gyroreq.cli import main
from gyroreq.report import render, sandbox

SPEC = ROOT / "specs" / "cyclone4.yaml"
BALANCED = ROOT / "specs" / "balanced.yaml"


# ------------------------------------------------------------ 1. links only as http(s)

HOSTILE_URLS = [
    "javascript:alert(1)",
    " \x01JaVa\tScRiPt:alert(document.domain)",
    "java\nscript:alert(1)",
    "data:text/html;base64,PHNjcmlwdD5hbGVydCgxKTwvc2NyaXB0Pg==",
    "vbscript:msgbox(1)",
    "//evil.example/x.pdf",
    "file:///etc/passwd",
    "datasheets/local.pdf",
]
GOOD_URL = "https://example.com/sheet.pdf?a=1&b=2"


class _Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.hrefs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.hrefs += [value or "" for name, value in attrs if name == "href"]


@pytest.mark.parametrize("url", HOSTILE_URLS)
def test_safe_url_reads_the_scheme_as_a_browser_does(url):
    """Before: any URL was written into href. After: only an absolute http(s) URL is a link
    target, the scheme read after stripping controls and removing tabs and line breaks."""
    assert render.safe_url(url) is None
    assert render.safe_url(" HTTPS://example.com/a b\n") == "HTTPS://example.com/a%20b"
    assert render.safe_url(GOOD_URL) == GOOD_URL


def test_datasheet_url_is_a_link_only_when_http_or_https(tmp_path, capsys):
    """Before: compare.html.j2 wrote ``<a href="{{ s.url }}">``, so a datasheet with
    ``url: javascript:alert(1)`` gave a live script link. After: the ``link`` filter writes
    the title as plain text unless the URL is http(s); the good link stays."""
    sheets = [datasheet_with(tmp_path, name=f"evil{i}.yaml", vendor=f"Evil{i}", source={
        "title": f"Evil <b>{i}</b>", "url": url, "revision": "1", "date": "2024",
        "via": {"title": f"via {i}", "url": HOSTILE_URLS[-1 - i] if i else GOOD_URL}})
        for i, url in enumerate(HOSTILE_URLS[:4])]
    out = tmp_path / "c.html"
    assert main(["compare", str(BALANCED), *map(str, sheets), "-o", str(out)]) in (0, 1)
    capsys.readouterr()
    html = out.read_text(encoding="utf-8")
    parser = _Links()
    parser.feed(html)
    schemes = {href.partition(":")[0].lower() for href in parser.hrefs if not href.startswith("#")}
    assert schemes == {"https"}, parser.hrefs
    assert f'<a href="{GOOD_URL.replace("&", "&amp;")}">via 0</a>' in html
    assert "Evil &lt;b&gt;0&lt;/b&gt;," in html and "<b>0</b>" not in html  # the title, as text

    md = tmp_path / "c.md"
    assert main(["compare", str(BALANCED), *map(str, sheets), "-o", str(md)]) in (0, 1)
    capsys.readouterr()
    text = md.read_text(encoding="utf-8")
    assert "](javascript" not in text.lower() and "](data:" not in text and "](//" not in text
    assert f"[via 0]({GOOD_URL})" in text


# ------------------------------------------------------------ 2. sandbox limits

def _run_template(tmp_path: Path, capsys: pytest.CaptureFixture[str], body: str) -> tuple[int, str, float]:
    template = tmp_path / "mine.md.j2"
    template.write_text(f"# {{{{ doc.name }}}}\n{body}\n", encoding="utf-8")
    out = tmp_path / "out.md"
    start = time.monotonic()
    code = main(["report", str(SPEC), "--template", str(template), "-o", str(out)])
    elapsed = time.monotonic() - start
    assert not out.exists()
    return code, one_line(capsys), elapsed


@pytest.mark.parametrize("body", [
    "{% for i in range(100000) %}{% for j in range(100000) %}{% endfor %}{% endfor %}",
    "{% for i in range(100000) %}{% for j in range(100000) %}{{ i % 2 }}{% endfor %}{% endfor %}",
    "{% set s = 'x' * 1000 %}{% for a in s %}{% for b in s %}{% for c in s %}{% endfor %}"
    "{% endfor %}{% endfor %}",
], ids=["empty-loops", "loops-writing-little", "loops-over-a-string"])
def test_template_time_limit_stops_a_loop(tmp_path, capsys, monkeypatch, body):
    """Before: a template looping 10¹⁰ times ran for hours. After: it stops at the time
    limit (here 1 s) with one line naming the template and its line, exit 2, no file."""
    monkeypatch.setattr(sandbox, "TEMPLATE_TIME_LIMIT_S", 1.0)
    code, line, elapsed = _run_template(tmp_path, capsys, body)
    assert code == 2 and elapsed < 6
    assert line.startswith(f"gyroreq: {tmp_path / 'mine.md.j2'}:2: template error: took over 1 s")


def test_template_time_limit_without_the_watchdog(tmp_path, capsys, monkeypatch):
    """Where ctypes.pythonapi is missing (not CPython), the deadline is still checked at each
    call, filter, operator and write: the loops calling ``range`` stop."""
    import ctypes

    monkeypatch.setattr(sandbox, "TEMPLATE_TIME_LIMIT_S", 1.0)
    monkeypatch.delattr(ctypes, "pythonapi")
    code, line, elapsed = _run_template(
        tmp_path, capsys, "{% for i in range(100000) %}{% for j in range(100000) %}{% endfor %}"
                          "{% endfor %}")
    assert code == 2 and elapsed < 6
    assert line.startswith(f"gyroreq: {tmp_path / 'mine.md.j2'}:2: template error: took over 1 s")


@pytest.mark.parametrize("body", [
    "{{ 'x' * 10**9 }}",
    "{{ 10 ** (10 ** 10) }}",
    "{% set s = 'x' * 40000000 %}{% set t = s ~ s %}",
    "{% set s = 'x' * 40000000 %}{{ s.replace('x', 'yy') }}",
    "{{ 'x'|center(10**9) }}",
    "{{ 'x'.ljust(10**9) }}",
    "{{ '%1000000000d' % 1 }}",
    "{{ '{:>1000000000}'.format(1) }}",
    "{% set s = 'x' * 40000000 %}{{ [s] * 1000 }}",
    "{% set s = 'x' * 40000000 %}{{ ([s] * 1000)|join }}",
    "{% set l = [1] %}{% for i in range(60) %}{% set _ = l.extend(l) %}{% endfor %}",
    "{% macro f(s, n) %}{{ f(s ~ s, n - 1) if n else s|length }}{% endmacro %}{{ f('x', 60) }}",
    "{{ lipsum(10**7) }}",
    "{{ [1]|batch(10**9, 0)|list }}",
])
def test_template_size_limit_refuses_a_huge_value_before_building_it(tmp_path, capsys, body):
    """Before: ``{{ 'x' * 10**9 }}`` built a gigabyte (at compile time: jinja folded the
    constant), and a doubling loop ran out of memory. After: the operators, calls and filters
    that multiply sizes are checked before they run: one line, exit 2, within seconds."""
    code, line, elapsed = _run_template(tmp_path, capsys, body)
    assert code == 2 and elapsed < 10
    assert line.startswith(f"gyroreq: {tmp_path / 'mine.md.j2'}:2: template error: a ")
    assert "(the limit of a template)" in line


@pytest.mark.parametrize("body", [
    "{% for i in range(100000) %}{% for j in range(1000) %}xxxxxxxxxx{% endfor %}{% endfor %}",
    "{% macro m() %}{% for i in range(100000) %}{% for j in range(1000) %}xxxxxxxxxx"
    "{% endfor %}{% endfor %}{% endmacro %}{{ m()|length }}",
    "{% set x %}{% for i in range(100000) %}{% for j in range(1000) %}xxxxxxxxxx{% endfor %}"
    "{% endfor %}{% endset %}{{ x|length }}",
], ids=["output", "macro", "set-block"])
def test_template_output_limit_stops_nested_loops(tmp_path, capsys, monkeypatch, body):
    """Before: nested loops wrote without end, into the output or a macro's buffer. After:
    the writes are counted (here up to 10⁶ characters): one line, exit 2, no file."""
    monkeypatch.setattr(sandbox, "TEMPLATE_OUTPUT_LIMIT", 1_000_000)
    code, line, elapsed = _run_template(tmp_path, capsys, body)
    assert code == 2 and elapsed < 10
    assert line.startswith(f"gyroreq: {tmp_path / 'mine.md.j2'}:2: template error: ")
    assert "over 1000000 characters (the limit of a template)" in line


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in KiB: Linux")
def test_template_size_limit_keeps_memory_small(tmp_path):
    """Before: ``{{ 'x' * 10**9 }}`` took 3 GB of memory. After: the CLI stays small."""
    template = tmp_path / "big.md.j2"
    template.write_text("{% set s = 'x' * 40000000 %}{{ s ~ s }}\n", encoding="utf-8")
    with open(tmp_path / "stdout", "wb") as sink, subprocess.Popen(
            [sys.executable, "-m", "gyroreq", "report", str(SPEC), "--template", str(template),
             "-o", str(tmp_path / "out.md")], stdout=sink, stderr=subprocess.PIPE) as proc:
        _, status, usage = os.wait4(proc.pid, 0)  # this child's own peak memory
        proc.returncode = os.waitstatus_to_exitcode(status)
        err = proc.stderr.read().decode() if proc.stderr else ""
    assert proc.returncode == 2, err
    # KiB: Python with its imports, the 40 MB string and what jinja makes of it; measured
    # 0.3-0.7 GB across runs, against the 3 GB of the unguarded render
    assert usage.ru_maxrss < 1_000_000, usage.ru_maxrss
    assert "template error: a string of over 50000000 characters" in err


def test_template_limits_leave_ordinary_templates_alone(tmp_path):
    """The checks refuse only what is over a limit: ordinary operations render as before."""
    template = tmp_path / "ok.md.j2"
    template.write_text(
        "{{ 'ab' * 3 }}|{{ '%5d' % 3 }}|{{ '{:>4}'.format(1) }}|{{ [1, 2]|join(',') }}|"
        "{{ 2 ** 10 }}|{% set l = [] %}{% for i in range(4) %}{% set _ = l.append(i) %}"
        "{% endfor %}{{ l|sum }}|{% macro m(x) %}<{{ x }}>{% endmacro %}{{ m('a' ~ 'b') }}|"
        "{% set b %}{{ doc.terms|length }}{% endset %}{{ b }}|{{ 'a-b'.replace('-', '+') }}|"
        "{{ 'x'|center(5) }}|{{ [[1], [2]]|sum(start=[]) }}|{{ doc.name[:3] ~ '!' }}\n",
        encoding="utf-8")
    out = tmp_path / "ok.md"
    assert main(["report", str(SPEC), "--template", str(template), "-o", str(out)]) in (0, 1)
    assert out.read_text(encoding="utf-8") == (
        "ababab|    3|   1|1,2|1024|6|<ab>|11|a+b|  x  |[1, 2]|Cyc!\n")


# ------------------------------------------------------------ 4. no mathtext from names

MATH_NAMES = ["$\\frac{1}{0}$ ^_ $", "$x^$", "$\\frac{1}{0}$"]


@pytest.mark.parametrize("name", MATH_NAMES)
def test_mathtext_in_a_spec_name_is_drawn_as_text(tmp_path, capsys, name):
    """Before: ``simulate --plot`` put the spec's name in the title as is: ``$x^$`` made
    matplotlib's mathtext parser raise (a traceback, no plot) and ``$\\frac{1}{0}$`` was
    typeset as a fraction. After: :func:`gyroreq.report.plot_text.plain` escapes ``$``."""
    spec = write(tmp_path, {**FULL, "name": name})
    for suffix in ("svg", "png"):
        plot = tmp_path / f"x.{suffix}"
        code = main(["simulate", str(spec), "--runs", "20", "--no-progress", "--plot", str(plot),
                     "-o", str(tmp_path / "s.md")])
        assert code in (0, 1)
        assert "Traceback" not in capsys.readouterr().err
        assert plot.stat().st_size > 1000
    assert f"{name}: azimuth error" in (tmp_path / "x.svg").read_text(encoding="utf-8")

    html = tmp_path / "sweep.html"
    assert main(["sweep", str(spec), "--over", "alignment.max_tilt", "--from", "0 deg", "--to",
                 "10 deg", "--steps", "3", "-o", str(html)]) in (0, 1)
    assert "Traceback" not in capsys.readouterr().err
    assert "<svg" in html.read_text(encoding="utf-8")


def test_mathtext_in_a_datasheet_model_is_drawn_as_text(tmp_path, capsys):
    """A candidate's name (vendor and model) in the compare plot's tick labels: as written."""
    sheet = datasheet_with(tmp_path, vendor="$\\frac{1}{0}$", model="$x^$ ^_ $")
    out = tmp_path / "c.html"
    assert main(["compare", str(BALANCED), str(sheet), "-o", str(out)]) in (0, 1)
    assert "Traceback" not in capsys.readouterr().err
    html = out.read_text(encoding="utf-8")
    svg = html[html.index("<svg"):html.index("</svg>")]
    assert "$\\frac{1}{0}$ $x^$ ^_ $" in svg
