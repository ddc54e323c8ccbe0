"""Text from the user (a spec's or a scenario's name, a datasheet's model, an axis's name) as
matplotlib draws it: as written, never as mathtext.

matplotlib reads a string with an even number of unescaped ``$`` as mathtext: ``$x^$``
or ``$\\frac{1}{0}$`` in a name would make it raise (a parse error that stops the plot) or
typeset the name as a formula. :func:`plain` is the one place where such strings are made
safe; every title, label, tick label, legend entry and annotation that holds user text goes
through it. Strings of the program's own (translations, units of the report) do not need it.
"""

from __future__ import annotations


def plain(text: object) -> str:
    """``text`` escaped for matplotlib so that it is drawn exactly as written.

    Each ``$`` becomes ``\\$``, which matplotlib draws as ``$`` and never counts as a math
    delimiter; so no part of the string is mathtext, whatever it holds. Backslashes need
    no escape: outside mathtext matplotlib draws them as they are (it turns ``\\$`` back
    into ``$`` only, so a user's own ``\\$`` comes out unchanged too). Other characters,
    line breaks included, are left as they are.
    """
    return str(text).replace("$", r"\$")
