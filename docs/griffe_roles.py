"""A griffe extension for the API reference: Sphinx roles in docstrings become links.

gyroreq's docstrings cite code with Sphinx roles (``:func:`level```,
``:class:`~gyroreq.inputs.spec.Spec```), which mkdocstrings would print literally. This
extension (``extensions:`` of the mkdocstrings handler in ``mkdocs.yml``) rewrites each role
into an *optional* cross-reference: the name is resolved in the scope of the object whose
docstring it is, linked when its target is documented on the site, and shown as code
otherwise (so a role never fails ``mkdocs build --strict``).
"""

from __future__ import annotations

import html
import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|attr|meth|exc|obj|const):"
                  r"`(~?)([^`<]+?)(?:\s*<([^`>]+)>)?`")
"""``:role:`name```, ``:role:`~name``` (shows the last component) or ``:role:`title <name>```."""


class SphinxRoles(griffe.Extension):
    """Rewrite Sphinx roles in every docstring into optional autorefs."""

    def on_object(self, *, obj: griffe.Object, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        """Runs on every object once the package is loaded (names can be resolved)."""
        if obj.docstring is not None and ":" in obj.docstring.value:
            obj.docstring.value = ROLE.sub(lambda m: _autoref(obj, m), obj.docstring.value)


def _autoref(obj: griffe.Object, match: re.Match[str]) -> str:
    short, name, target = match.group(1), match.group(2).strip(), match.group(3)
    if target is None:
        target, title = name, name.rsplit(".", 1)[-1] if short else name
    else:
        title = name
    identifier = resolve(obj, target.strip().lstrip("~"))
    return (f'<autoref identifier="{html.escape(identifier)}" optional>'
            f"<code>{html.escape(title)}</code></autoref>")


def resolve(obj: griffe.Object, name: str) -> str:
    """The full path of ``name`` as seen from ``obj`` (its members, imports and parents);
    ``name`` itself when it is already a full path or cannot be resolved."""
    head, _, rest = name.partition(".")
    try:
        return obj.resolve(head) + ("." + rest if rest else "")
    except griffe.NameResolutionError:
        return name
