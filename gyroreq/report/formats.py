"""Output formats of the report layer and the file suffixes that name them."""

SUFFIX_FORMATS = {".md": "md", ".markdown": "md", ".json": "json", ".html": "html",
                  ".htm": "html", ".tex": "tex", ".csv": "csv", ".xlsx": "xlsx",
                  ".reqif": "reqif"}


def spreadsheet_safe(value: object) -> object:
    """A CSV cell a spreadsheet will not run as a formula: text starting with ``=``, ``+``,
    ``-``, ``@``, tab or carriage return gets a leading apostrophe (numbers are left as they are)."""
    if isinstance(value, str) and value[:1] in ("=", "+", "-", "@", "\t", "\r"):
        return "'" + value
    return value
