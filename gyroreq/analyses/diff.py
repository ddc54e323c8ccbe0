"""``gyroreq diff OLD NEW``: what changed between two specs (or two stored JSON reports).

Each side is a spec (its report document is built, with the allocation when it states a
requirement) or a JSON report that ``gyroreq report --format json`` wrote. The difference
lists the operating point's changed fields, every term whose value, ΔA or balanced tolerance
changed, the totals and the verdict. The verdict got *worse* when it moved down the order
met → not assessed → not met → impossible, so a pull-request check can fail on it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from gyroreq.errors import InputError
from gyroreq.inputfiles import record as record_input

VERDICT_ORDER: dict[str | None, int] = {"met": 0, None: 1, "not_assessed": 1, "met (partial)": 1,
                                        "not_met": 2, "not_met (partial)": 2, "impossible": 3}
"""Rank of each verdict (higher is worse); ``None``: no requirement; a partial ``met`` (some
term not covered) ranks below ``met``."""

OPERATING_POINT_FIELDS = ("latitude_deg", "alignment_time_s", "max_tilt_deg", "heading",
                          "configuration", "model", "algorithm", "axes", "in_run",
                          "repeatability_law", "quantization", "gravity_mps2")


def load_side(path: str) -> dict[str, Any]:
    """The report document of ``path``: a JSON report as stored, or a spec's fresh report."""
    if path.lower().endswith(".json"):
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
            record_input(path, "JSON report")
        except FileNotFoundError:
            raise InputError("file not found", file=path) from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"not a JSON report ({str(exc)[:80]})", file=path) from None
        if not isinstance(doc, dict) or "terms" not in doc or "operating_point" not in doc \
                or doc.get("kind", "report") != "report":
            kind = doc.get("kind") if isinstance(doc, dict) else None
            raise InputError(f"expected a report written by gyroreq report --format json"
                             f"{f', got a {kind} document' if kind else ''}", file=path)
        return doc
    from gyroreq.analyses.reporting import build_report
    from gyroreq.inputs.spec import load_spec

    return build_report(load_spec(path)).document


def _changed(old: object, new: object) -> bool:
    if isinstance(old, float) and isinstance(new, float):
        return not math.isclose(old, new, rel_tol=1e-12, abs_tol=0.0)
    return old != new


def _verdict(doc: dict[str, Any]) -> str | None:
    req = doc.get("requirement")
    return req.get("verdict") if req else None


def diff_documents(old: dict[str, Any], new: dict[str, Any], *, old_name: str,
                   new_name: str) -> dict[str, Any]:
    """The ``diff`` document (JSON contract): operating point, terms, totals, verdict."""
    op_old, op_new = old["operating_point"], new["operating_point"]
    op = [{"field": f, "old": op_old.get(f), "new": op_new.get(f)} for f in OPERATING_POINT_FIELDS
          if _changed(op_old.get(f), op_new.get(f))]
    proc_old = (op_old.get("procedure") or {}).get("name", "1")
    proc_new = (op_new.get("procedure") or {}).get("name", "1")
    if proc_old != proc_new:
        op.append({"field": "procedure", "old": proc_old, "new": proc_new})
    terms_old = {t["id"]: t for t in old["terms"]}
    terms_new = {t["id"]: t for t in new["terms"]}
    terms = []
    for tid in [*terms_old, *[t for t in terms_new if t not in terms_old]]:
        a, b = terms_old.get(tid, {}), terms_new.get(tid, {})
        row = {"id": tid,
               "value_old": a.get("value"), "value_new": b.get("value"),
               "unit_old": a.get("unit"), "unit_new": b.get("unit"),
               "azimuth_error_arcmin_old": a.get("azimuth_error_arcmin"),
               "azimuth_error_arcmin_new": b.get("azimuth_error_arcmin"),
               "tolerance_old": a.get("tolerance"), "tolerance_new": b.get("tolerance"),
               "tolerance_unit": b.get("tolerance_unit") or a.get("tolerance_unit")}
        if any(_changed(row[f"{k}_old"], row[f"{k}_new"])
               for k in ("value", "unit", "azimuth_error_arcmin", "tolerance")):
            terms.append(row)
    v_old, v_new = _verdict(old), _verdict(new)
    return {
        "kind": "diff",
        "old": old_name, "new": new_name,
        "old_name": old.get("name"), "new_name": new.get("name"),
        "operating_point": op,
        "terms": terms,
        "total": {"rss_arcmin_old": old["total"].get("rss_arcmin"),
                  "rss_arcmin_new": new["total"].get("rss_arcmin"),
                  "sum_arcmin_old": old["total"].get("sum_arcmin"),
                  "sum_arcmin_new": new["total"].get("sum_arcmin")},
        "verdict": {"old": v_old, "new": v_new,
                    "worse": VERDICT_ORDER.get(v_new, 1) > VERDICT_ORDER.get(v_old, 1)},
        "statistical_level": new.get("statistical_level"),
    }
