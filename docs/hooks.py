"""MkDocs hooks of the gyroreq documentation site (``hooks:`` in ``mkdocs.yml``).

At every build they generate four pages from the sources, so none can go stale:

* ``index.md``, the user guide: README.md with its links into ``docs/`` made relative to
  the site (a link elsewhere in the repository stays as it is, and ``--strict`` fails on it);
* ``spec-format.md`` and ``datasheet-format.md``: every field of the JSON Schemas of
  :mod:`gyroreq.inputs.schema` (``gyroreq schema [--datasheet]``), recursively, with its
  type, dimension, allowed values, default and description;
* ``cli.md``: every subcommand of the argparse parser of :mod:`gyroreq.cli`, with its usage,
  description and every argument with its help and default.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from mkdocs.config.defaults import MkDocsConfig
from mkdocs.livereload import LiveReloadServer
from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parent.parent
"""The repository: README.md and the ``gyroreq`` package documented are taken from here."""

if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

USAGE_WIDTH = 78
"""Line width of the generated usage lines (argparse would take the terminal's)."""


# --------------------------------------------------------------------------- hooks

def on_files(files: Files, config: MkDocsConfig) -> Files:
    """Add the generated pages to the site (they exist only in memory)."""
    pages = {
        "index.md": readme_markdown(),
        "spec-format.md": spec_format_markdown(),
        "datasheet-format.md": datasheet_format_markdown(),
        "cli.md": cli_markdown(),
    }
    for uri, content in pages.items():
        existing = files.get_file_from_path(uri)
        if existing is not None:
            files.remove(existing)
        files.append(File.generated(config, uri, content=content))
    return files


def on_serve(server: LiveReloadServer, config: MkDocsConfig,
             builder: Callable[[], None]) -> LiveReloadServer:
    """``mkdocs serve``: rebuild when the README changes too (the schema and CLI pages follow
    the code at the next start of ``mkdocs serve``)."""
    server.watch(str(ROOT / "README.md"))
    return server


# --------------------------------------------------------------------------- Markdown helpers

_ESCAPE = re.compile(r"([\\*_\[\]|#+!])")


def escape(text: str) -> str:
    """Plain text for Markdown (also inside a table cell): code spans in backticks are kept
    as code, everything else is taken literally."""
    parts = re.split(r"(`[^`]+`)", text)
    out = []
    for i, part in enumerate(parts):
        if i % 2:  # a code span (a pipe in it does not split a table row)
            out.append(part)
        else:
            part = _ESCAPE.sub(r"\\\1", part)
            out.append(part.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;"))
    return " ".join("".join(out).split())


def code(text: str) -> str:
    """``text`` as a code span."""
    fence = "`" * (max((len(m) for m in re.findall(r"`+", text)), default=0) + 1)
    pad = " " if text.startswith("`") or text.endswith("`") else ""
    return f"{fence}{pad}{text}{pad}{fence}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A Markdown table (cells already escaped), with a blank line after it."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell or " " for cell in row) + " |" for row in rows]
    return [*lines, ""]


# --------------------------------------------------------------------------- user guide

_LINK = re.compile(r"(!?\[[^\]]*\]\()([^)\s]+)(\))")
_CODE_SPAN = re.compile(r"(`+)(.+?)\1")


def readme_markdown() -> str:
    """README.md as the site's home page, its relative links rebased onto ``docs/``.

    The README's first heading is the page title; a later level-1 heading (the title of the
    report it embeds) becomes a bold line, so that it does not end the page's table of contents.
    """
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.split(r"(^(?:```|~~~).*?^(?:```|~~~)[ \t]*$)", text, flags=re.MULTILINE | re.DOTALL)
    out, titled = [], False
    for i, block in enumerate(blocks):
        if not i % 2:
            block = _readme_prose(block)
            for heading in re.findall(r"^# .*$", block, flags=re.MULTILINE):
                if titled:
                    block = block.replace(heading, f"**{heading[2:].strip()}**", 1)
                titled = True
        out.append(block)
    return "".join(out)


def _readme_prose(text: str) -> str:
    """Rebase the links; in table rows, GitHub's ``\\|`` inside a code span is a plain pipe
    (Python-Markdown does not split a row at a pipe inside a code span anyway)."""
    text = _LINK.sub(_rebase_link, text)
    return re.sub(r"^\|.*$", lambda row: _CODE_SPAN.sub(
        lambda span: span.group(0).replace("\\|", "|"), row.group(0)), text, flags=re.MULTILINE)


def _rebase_link(match: re.Match[str]) -> str:
    target = match.group(2)
    if re.match(r"^([a-z][a-z0-9+.-]*:|#|/)", target, re.IGNORECASE):
        return match.group(0)  # absolute, an anchor or site-absolute: left to mkdocs
    path, _, anchor = target.partition("#")
    resolved = (ROOT / path).resolve()
    try:
        inside = resolved.relative_to(ROOT / "docs").as_posix()
    except ValueError:
        return match.group(0)  # outside docs/: --strict reports it as a broken link
    return match.group(1) + inside + ("#" + anchor if anchor else "") + match.group(3)


# --------------------------------------------------------------------------- schemas

def spec_format_markdown() -> str:
    """The spec format page, from :func:`gyroreq.inputs.schema.spec_schema`."""
    from gyroreq.inputs.schema import QUANTITY_FIELDS, spec_schema

    return schema_markdown(
        spec_schema(), "Spec format", QUANTITY_FIELDS, command="gyroreq schema",
        intro="A spec is a YAML file; `gyroreq check` validates it. Units, dimensions and "
              "physical ranges are checked beyond the schema by the spec loader.")


def datasheet_format_markdown() -> str:
    """The datasheet format page, from :func:`gyroreq.inputs.schema.datasheet_schema`."""
    from gyroreq.inputs.schema import DATASHEET_QUANTITY_FIELDS, datasheet_schema

    return schema_markdown(
        datasheet_schema(), "Datasheet format", DATASHEET_QUANTITY_FIELDS,
        command="gyroreq schema --datasheet",
        intro="A vendor datasheet is a YAML file with a top-level `gyroreq_datasheet:` key "
              "(the bundled ones are in `specs/datasheets/`, `catalogue:NAME`).")


def schema_markdown(schema: Mapping[str, Any], title: str, dimensions: Mapping[str, str], *,
                    command: str, intro: str) -> str:
    """A page listing every field of ``schema``: a table of the top-level keys, then one
    section per top-level object with all its fields, then the shared value forms
    (``$defs``). ``dimensions`` maps dotted field paths to pint dimensions."""
    walker = _SchemaWalker(schema.get("$defs", {}), dimensions)
    lines = [f"# {title}", "",
             "Generated from the JSON Schema that " + code(command) + " prints ("
             + code(str(schema.get("$schema", ""))) + "); this page is rebuilt with the site.",
             "", escape(intro), ""]
    if schema.get("description"):
        lines += ["!!! abstract " + json.dumps(str(schema.get("title", title))), "",
                  "    " + escape(schema["description"]), ""]
    header = ["Field", "Type", "Unit / dimension", "Allowed", "Default", "Required", "Description"]
    required = set(schema.get("required", []))
    properties: Mapping[str, Any] = schema.get("properties", {})
    lines += ["## Top-level keys", ""]
    lines += table(header, [walker.row(name, node, name in required) for name, node in properties.items()])
    for name, node in properties.items():
        rows = list(walker.rows(name, node, name in required))[1:]  # the first is in the table above
        if rows:
            lines += [f"## `{name}` {{#{_anchor(name)}}}", ""]
            if node.get("description"):
                text = escape(node["description"]).rstrip(".") + "."
                lines += [text[:1].upper() + text[1:], ""]
            lines += table(header, rows)
    defs: Mapping[str, Any] = schema.get("$defs", {})
    if defs:
        lines += ["## Value forms {#value-forms}", "",
                  "Fields whose type links here take one of these forms.", ""]
        for name, node in defs.items():
            lines += [f"### `{name}` {{#{_def_anchor(name)}}}", ""]
            lines += table(header, list(walker.rows(name, node, False)))
    return "\n".join(lines)


def _anchor(path: str) -> str:
    return "field-" + re.sub(r"[^a-z0-9]+", "-", path.lower()).strip("-")


def _def_anchor(name: str) -> str:
    return "def-" + re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


class _SchemaWalker:
    """Rows of the field tables, one per field path, depth first."""

    def __init__(self, defs: Mapping[str, Any], dimensions: Mapping[str, str]) -> None:
        self.defs = defs
        self.dimensions = dimensions

    def rows(self, path: str, node: Mapping[str, Any], required: bool | str,
             seen: set[str] | None = None) -> Iterator[list[str]]:
        """The row of ``path`` and those of all its sub-fields."""
        seen = set() if seen is None else seen
        if path not in seen:
            seen.add(path)
            yield self.row(path, node, required)
        for child, sub, req in self._children(path, node):
            yield from self.rows(child, sub, req, seen)

    def _children(self, path: str, node: Mapping[str, Any]) -> Iterator[tuple[str, Mapping[str, Any],
                                                                               bool | str]]:
        required = set(node.get("required", []))
        for name, sub in node.get("properties", {}).items():
            yield f"{path}.{name}", sub, name in required
        extra = node.get("additionalProperties")
        if isinstance(extra, Mapping):
            yield f"{path}.<key>", extra, False
        items = node.get("items")
        if isinstance(items, Mapping):
            yield f"{path}[]", items, False
        for alternative in node.get("anyOf", []):
            for child, sub, req in self._children(path, alternative):
                yield child, sub, "in its form" if req else False

    def row(self, path: str, node: Mapping[str, Any], required: bool | str) -> list[str]:
        """Field, type, dimension, allowed values, default, required, description."""
        default = code(json.dumps(node["default"], ensure_ascii=False)) if "default" in node else ""
        req = "yes" if required is True else escape(required) if required else ""
        return [code(path), self._type(node), self._dimension(path), self._allowed(node), default,
                req, self._description(node)]

    def _type(self, node: Mapping[str, Any]) -> str:
        if "$ref" in node:
            name = node["$ref"].rsplit("/", 1)[-1]
            return f"[{name}](#{_def_anchor(name)})"
        if "anyOf" in node:
            return " or ".join(dict.fromkeys(self._type(alt) for alt in node["anyOf"]))
        if "const" in node:
            return _json_type(node["const"])
        if "enum" in node and "type" not in node:
            return " or ".join(dict.fromkeys(_json_type(v) for v in node["enum"]))
        kind = node.get("type", "any")
        kinds = kind if isinstance(kind, list) else [kind]
        out = []
        for k in kinds:
            if k == "array" and isinstance(node.get("items"), Mapping):
                out.append("array of " + _group(self._type(node["items"])))
            elif k == "object" and "properties" not in node and isinstance(
                    node.get("additionalProperties"), Mapping):
                out.append("map of " + _group(self._type(node["additionalProperties"])))
            else:
                out.append(k)
        return " or ".join(out)

    def _dimension(self, path: str) -> str:
        from gyroreq.inputs.units import describe_dimension

        plain = path.replace("[]", "")
        for field, dimension in self.dimensions.items():
            if plain == field or plain.endswith("." + field):
                return escape(describe_dimension(dimension)) + " (" + code(dimension or "1") + ")"
        return ""

    def _allowed(self, node: Mapping[str, Any]) -> str:
        parts = []
        if "const" in node:
            parts.append(code(json.dumps(node["const"], ensure_ascii=False)))
        if "enum" in node:
            parts.append("one of " + ", ".join(code(json.dumps(v, ensure_ascii=False))
                                               for v in node["enum"]))
        for key, sign in (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"),
                          ("exclusiveMaximum", "<")):
            if key in node:
                parts.append(f"{sign} {node[key]:g}")
        if node.get("minLength"):
            parts.append("non-empty")
        lo, hi = node.get("minItems"), node.get("maxItems")
        if lo is not None and lo == hi:
            parts.append(f"exactly {lo} items")
        else:
            if lo:
                parts.append(f"at least {lo} item{'s' * (lo != 1)}")
            if hi is not None:
                parts.append(f"at most {hi} items")
        names = node.get("propertyNames", {})
        if "enum" in names:
            parts.append("keys: " + ", ".join(code(str(v)) for v in names["enum"]))
        if node.get("additionalProperties") is False and "properties" in node:
            parts.append("no other keys")
        for alternative in node.get("anyOf", []):
            allowed = self._allowed(alternative)
            if allowed:
                parts.append(f"{self._type(alternative)}: {allowed}")
        return "; ".join(parts)

    def _description(self, node: Mapping[str, Any]) -> str:
        text = escape(node.get("description", ""))
        forms = [f"{self._type(alt)}: {escape(alt['description'])}"
                 for alt in node.get("anyOf", []) if alt.get("description")]
        if forms:
            text = (text + " — " if text else "") + "; ".join(forms)
        return text


def _group(kind: str) -> str:
    return f"({kind})" if " or " in kind else kind


def _json_type(value: Any) -> str:
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    return "string" if isinstance(value, str) else "null" if value is None else "any"


# --------------------------------------------------------------------------- CLI

def cli_markdown() -> str:
    """The CLI reference page, from :func:`gyroreq.cli.build_parser`."""
    from gyroreq.cli import build_parser

    parser = build_parser()
    commands = list(subcommands(parser))
    lines = ["# CLI reference", "",
             "Generated from the argparse parser of `gyroreq` (the text of `gyroreq COMMAND "
             "--help`); this page is rebuilt with the site.", "",
             escape(parser.description or ""), "", "```text", usage(parser), "```", ""]
    lines += table(["Command", "What it does"],
                   [[f"[{code(sub.prog)}](#{_command_anchor(sub.prog)})", escape(summary)]
                    for _, summary, sub in commands])
    lines += arguments_table(parser)
    for _, summary, sub in commands:
        lines += command_section(sub, summary, level=2)
    return "\n".join(lines)


def subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, str, argparse.ArgumentParser]]:
    """(name, one-line help, parser) of every subcommand of ``parser``, in order."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help or "" for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name, ""), sub


def usage(parser: argparse.ArgumentParser) -> str:
    """The usage lines of ``parser``, wrapped at :data:`USAGE_WIDTH`."""
    formatter = argparse.HelpFormatter(parser.prog, width=USAGE_WIDTH)
    formatter.add_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups)
    return formatter.format_help().strip()


def command_section(parser: argparse.ArgumentParser, summary: str, level: int) -> list[str]:
    """Heading, summary, description, usage and arguments of one (sub)command."""
    lines = ["#" * level + f" `{parser.prog}` {{#{_command_anchor(parser.prog)}}}", ""]
    if summary:
        lines += [escape(summary[:1].upper() + summary[1:]).rstrip(".") + ".", ""]
    if parser.description and parser.description != summary:
        lines += [escape(parser.description), ""]
    lines += ["```text", usage(parser), "```", ""]
    lines += arguments_table(parser)
    if parser.epilog:
        lines += [escape(parser.epilog), ""]
    for _, sub_summary, sub in subcommands(parser):
        lines += command_section(sub, sub_summary, level + 1)
    return lines


def arguments_table(parser: argparse.ArgumentParser) -> list[str]:
    """One row per argument: its flags (with the metavar), help, allowed values, default."""
    rows = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) or action.help == argparse.SUPPRESS:
            continue
        rows.append([_flags(action), escape(_help(parser, action)), _choices(action),
                     _default(action)])
    return table(["Argument", "Description", "Values", "Default"], rows) if rows else []


def _flags(action: argparse.Action) -> str:
    if not action.option_strings:
        return code(str(action.metavar or action.dest))
    if action.nargs == 0:
        return ", ".join(code(s) for s in action.option_strings)
    metavar = action.metavar or action.dest.upper()  # the choices are in their own column
    if isinstance(metavar, tuple):
        metavar = " ".join(metavar)
    return ", ".join(code(f"{s} {metavar}") for s in action.option_strings)


def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    # argparse's own expansion of %(default)s, %(choices)s, %(prog)s, ... as in --help
    text = argparse.HelpFormatter(parser.prog)._expand_help(action) if action.help else ""
    if action.nargs in ("*", "+"):
        text += " (one or more)" if action.nargs == "+" else " (any number)"
    elif isinstance(action, argparse._AppendAction):
        text += " (repeatable)" if "repeatable" not in text else ""
    return text


def _choices(action: argparse.Action) -> str:
    if action.choices is None or isinstance(action, argparse._SubParsersAction):
        return ""
    return ", ".join(code(str(c)) for c in action.choices)


def _default(action: argparse.Action) -> str:
    default = action.default
    if (default is None or default is argparse.SUPPRESS or default == []
            or action.nargs == 0 or not action.option_strings):
        return ""
    return code(str(default))


def _command_anchor(prog: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", prog.lower()).strip("-")
