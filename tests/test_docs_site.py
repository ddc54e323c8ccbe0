"""The documentation site builds with ``mkdocs build --strict`` and holds the real content.

The user guide comes from README.md, the spec and datasheet formats from the JSON Schemas,
the CLI reference from the argparse parser (docs/hooks.py generates them at build time) and
the API reference from the docstrings (mkdocstrings). The expected content is derived here
from the same sources, never copied from the pages. A second build, with a page that links
to a missing page and a missing anchor, must fail: ``--strict`` really catches broken
references.
"""

from __future__ import annotations

import argparse
import html
import inspect
import os
import re
import shutil
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import build_parser
from gyroreq.inputs.schema import datasheet_schema, spec_schema


def mkdocs_build(config: Path, site: Path) -> tuple[subprocess.CompletedProcess[str], float]:
    """``mkdocs build --strict`` as a child process; the result and its wall time in seconds."""
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}  # Material's banner, not a build warning
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--config-file",
                          str(config), "--site-dir", str(site)],
                         cwd=ROOT, capture_output=True, text=True, env=env, timeout=300)
    return out, time.perf_counter() - start


class _Text(HTMLParser):
    """The visible text of a page's article (no navigation, no scripts), or with ``whole``
    of all the fragment fed."""

    def __init__(self, whole: bool = False) -> None:
        super().__init__()
        self.whole = whole
        self.depth = 0
        self.parts: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "article" or self.depth:
            self.depth += 1

    def handle_endtag(self, tag: str) -> None:
        if self.depth:
            self.depth -= 1

    def handle_data(self, data: str) -> None:
        if self.depth or self.whole:
            self.parts.append(data)


def page_text(site: Path, page: str, between: tuple[str, str] | None = None) -> str:
    """The article text of ``page`` (``cli`` → ``cli/index.html``), whitespace collapsed;
    with ``between``, only from the element of one id to that of the other."""
    path = site / "index.html" if page == "" else site / page / "index.html"
    source = path.read_text(encoding="utf-8")
    if between is not None:
        start, end = (source.index(f'id="{anchor}"') for anchor in between)
        source = source[source.index(">", start) + 1:end]
    parser = _Text(whole=between is not None)
    parser.feed(source)
    return " ".join(html.unescape("".join(parser.parts)).split())


def squash(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    site = tmp_path_factory.mktemp("site")
    out, elapsed = mkdocs_build(ROOT / "mkdocs.yml", site)
    print(f"\nmkdocs build --strict: {elapsed:.1f} s")
    assert out.returncode == 0, out.stdout + out.stderr
    return site


def subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def test_cli_page_names_every_subcommand(site: Path) -> None:
    text = page_text(site, "cli")
    commands = subparsers(build_parser())
    assert len(commands) >= 5
    for name, sub in commands.items():
        assert f"gyroreq {name}" in text, name
        for action in sub._actions:  # every option string of every subcommand
            for option in action.option_strings:
                assert option in text, (name, option)


def test_cli_page_gives_every_option_of_report_with_help_and_default(site: Path) -> None:
    commands = list(subparsers(build_parser()))
    report = subparsers(build_parser())["report"]
    following = commands[commands.index("report") + 1]
    section = page_text(site, "cli", between=("gyroreq-report", f"gyroreq-{following}"))
    assert "usage: gyroreq report" in section
    assert squash(report.description or "") in section
    options = [a for a in report._actions if a.help != argparse.SUPPRESS]
    assert len(options) >= 5
    for action in options:
        for option in action.option_strings or [str(action.metavar or action.dest)]:
            assert option in section, option
        help_text = argparse.HelpFormatter(report.prog)._expand_help(action)  # as --help prints it
        assert squash(help_text) in section, help_text
        if action.option_strings and action.nargs != 0 and action.default not in (None, []):
            assert str(action.default) in section, (action.option_strings, action.default)
        for choice in action.choices or ():
            assert str(choice) in section, (action.option_strings, choice)


def _nested_paths(schema: dict[str, Any], prefix: str = "") -> list[str]:
    """Every dotted path reachable through ``properties`` (no $ref, no anyOf)."""
    paths = []
    for name, node in schema.get("properties", {}).items():
        path = f"{prefix}{name}"
        paths.append(path)
        paths += _nested_paths(node, path + ".")
    return paths


@pytest.mark.parametrize(("page", "schema"), [("spec-format", spec_schema()),
                                              ("datasheet-format", datasheet_schema())],
                         ids=["spec", "datasheet"])
def test_format_page_lists_every_field_of_the_schema(site: Path, page: str,
                                                     schema: dict[str, Any]) -> None:
    text = page_text(site, page)
    top = list(schema["properties"])
    for name in top:
        assert name in text, name
    paths = _nested_paths(schema)
    nested = [p for p in paths if p.count(".") >= 2]
    assert nested, "the schema has fields at depth 3"
    for path in paths:  # every field, however deep (sensors.gyro.bias_repeatability, ...)
        assert path in text, path
    gyro = schema["properties"]["sensors"]["properties"]["gyro"]["properties"]
    first = next(iter(gyro))
    assert squash(gyro[first]["description"]) in text
    for node in _walk(schema):  # every enum value and default is given
        for value in node.get("enum", []):
            assert str(value) in text, value
        if "default" in node:
            assert str(node["default"]).lower() in text.lower(), node["default"]


def _walk(node: Any) -> list[dict[str, Any]]:
    if isinstance(node, dict):
        return [node, *(n for v in node.values() for n in _walk(v))]
    if isinstance(node, list):
        return [n for v in node for n in _walk(v)]
    return []


def test_spec_page_gives_dimensions_and_defaults(site: Path) -> None:
    from gyroreq.inputs.schema import QUANTITY_FIELDS
    from gyroreq.inputs.units import describe_dimension

    text = page_text(site, "spec-format")
    alignment = spec_schema()["properties"]["alignment"]["properties"]
    row = text[text.index("alignment.max_tilt"):]
    row = row[:row.index("alignment.", len("alignment.max_tilt"))]
    assert QUANTITY_FIELDS["alignment.max_tilt"] in row
    assert describe_dimension(QUANTITY_FIELDS["alignment.max_tilt"]) in row
    assert alignment["max_tilt"]["default"] in row


def without_roles(text: str) -> str:
    """A docstring as rendered: ``:func:`~a.b``` shows ``b``, ``:func:`a``` shows ``a``."""
    return re.sub(r":[a-z]+:`(~?)([^`]+)`",
                  lambda m: m.group(2).rsplit(".", 1)[-1] if m.group(1) else m.group(2), text)


def test_api_page_renders_the_docstrings(site: Path) -> None:
    import gyroreq.api
    import gyroreq.terms

    text = page_text(site, "api")
    page = (site / "api" / "index.html").read_text(encoding="utf-8")
    for func in (gyroreq.api.report, gyroreq.api.budget, gyroreq.terms.term_index):
        doc = inspect.getdoc(func)
        assert doc is not None
        assert squash(without_roles(doc.replace("``", ""))) in text, func.__qualname__
        assert f'id="{func.__module__}.{func.__name__}"' in page
    assert 'id="gyroreq.model.alignment"' in page and 'id="gyroreq.model.strict"' in page
    assert ":func:" not in text and ":class:" not in text  # Sphinx roles became references


def test_model_and_home_pages(site: Path) -> None:
    model = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    title = re.search(r"^# (.+)$", model, re.MULTILINE)
    assert title is not None
    text = page_text(site, "model")
    assert title.group(1) in text
    for heading in re.findall(r"^## (.+)$", model, re.MULTILINE):
        assert heading in text, heading
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    home = page_text(site, "")
    for heading in re.findall(r"^## (.+)$", readme, re.MULTILINE):
        assert heading.replace("`", "") in home, heading
    assert 'href="model/' in (site / "index.html").read_text(encoding="utf-8")  # docs/ link rebased


def test_a_broken_reference_fails_the_strict_build(tmp_path: Path) -> None:
    """The same configuration with one more page that links to a missing page and to a
    missing anchor of the model: the strict build fails and names both."""
    docs = tmp_path / "docs"
    shutil.copytree(ROOT / "docs", docs, ignore=shutil.ignore_patterns("__pycache__"))
    (docs / "broken.md").write_text("# Broken\n\nSee [the missing page](no-such-page.md) and "
                                    "[a missing section](model.md#no-such-section).\n",
                                    encoding="utf-8")
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    config["docs_dir"] = str(docs)
    config["hooks"] = [str(ROOT / h) for h in config["hooks"]]
    config["nav"].append({"Broken": "broken.md"})
    for plugin in config["plugins"]:
        if isinstance(plugin, dict) and "mkdocstrings" in plugin:
            python = plugin["mkdocstrings"]["handlers"]["python"]
            python["paths"] = [str(ROOT / p) for p in python["paths"]]
            options = python["options"]
            options["extensions"] = [str(ROOT / e) for e in options.get("extensions", [])]
    (tmp_path / "mkdocs.yml").write_text(yaml.safe_dump(config, sort_keys=False), encoding="utf-8")

    out, elapsed = mkdocs_build(tmp_path / "mkdocs.yml", tmp_path / "site")
    print(f"\nmkdocs build --strict (broken page): {elapsed:.1f} s")
    assert out.returncode != 0
    assert "no-such-page.md" in out.stderr
    assert "no-such-section" in out.stderr
    assert "warnings in strict mode" in out.stdout + out.stderr
