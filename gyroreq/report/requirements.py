"""``--format reqs``: the balanced tolerances as a requirements table a supplier can be given.

One row per sensor requirement of the allocation (the report document's terms with a
tolerance): an id, the "shall" text, the value and unit at the requirement's statistical
level, the rationale (the term's share of the budget, the ratio to the spec's value, what
binds it) and the verification method (the datasheet figure, or the test that measures it).
Every row carries the tool version, the spec's SHA-256 and the method's reference, so a row
pasted elsewhere still says where it came from. Formatting only: the numbers are the document's.
"""

from __future__ import annotations

import csv
import io
from typing import Any

from gyroreq import CITATION as REFERENCE
from gyroreq.number_format import format_number
from gyroreq.report.formats import spreadsheet_safe
from gyroreq.terms import GROUP_NOUNS

VERIFICATION: dict[str, str] = {
    "bias_repeatability": "turn-on to turn-on test: 1σ of the bias over repeated turn-ons "
                          "(datasheet: run-to-run bias repeatability)",
    "in_run_bias": "Allan deviation: bias-instability coefficient B at or below the value "
                   "(gyroreq allan LOG --mask SPEC; datasheet: in-run bias stability as IEEE B)",
    "scale_factor": "rate-table or multi-position scale-factor calibration (datasheet: "
                    "scale-factor error)",
    "misalignment": "multi-position calibration (datasheet: axis misalignment or cross-axis "
                    "sensitivity)",
    "quantization": "datasheet pulse weight (angle or velocity per pulse), or the Allan "
                    "quantisation coefficient Q × √12",
    "random_walk": "Allan deviation: angle random walk N (−½ slope at τ = 1 h) at or below the "
                   "value (gyroreq allan LOG --mask SPEC)",
    "g_sensitivity": "g-sensitivity test in several orientations (datasheet: g-dependent bias)",
    "rate_random_walk": "Allan deviation: rate random walk K (+½ slope) at or below the value "
                        "(gyroreq allan LOG --mask SPEC)",
    "velocity_random_walk": "Allan deviation of the accelerometer: velocity random walk at or "
                            "below the value",
    "angle_error": "turntable indexing accuracy per stop (autocollimator or encoder test)",
    "repeatability": "gyro bias before and after a turn, repeated (1σ of the change)",
}
"""How each kind of term is verified (keyed by the term id's second part)."""

COLUMNS = ("id", "term", "shall", "value", "unit", "statistic", "rationale", "verification",
           "tool", "spec_sha256", "reference")


def requirement_rows(document: dict[str, Any]) -> list[dict[str, Any]]:
    """The rows of the requirements table from a report document with an allocation."""
    if "allocation" not in document:
        raise ValueError("a requirements table needs the allocation (a spec with a requirement)")
    level = document["statistical_level"]
    req = document["requirement"]
    target = document["allocation"].get("target_arcmin", req["azimuth_arcmin"])
    provenance = document.get("provenance", {})
    rows = []
    for t in document["terms"]:
        if "tolerance_si" not in t:
            continue
        group, key = t["id"].split(".", 1)
        subject = f"The {GROUP_NOUNS.get(group, group)} {t['name']} ({t['symbol']})"
        unbounded = t.get("tolerance") is None
        if unbounded:
            shall = (f"{subject} is not constrained by the azimuth requirement (the procedure "
                     f"cancels it to first order).")
        else:
            shall = (f"{subject} shall not exceed {format_number(t['tolerance'])} "
                     f"{t['tolerance_unit']} ({level}).")
        rationale = [f"ΔA at the tolerance {format_number(t['contribution_arcmin'])}′ "
                     f"({_share(t['contribution_arcmin'], target, req['combine'])})"]
        if t.get("ratio") is not None:
            rationale.append(f"tolerance/spec value {format_number(t['ratio'])}")
        if t.get("binding"):
            rationale.append(f"held at its {t['binding']} bound")
        rows.append({
            "id": f"GYROREQ-{t['id'].upper().replace('.', '-')}",
            "term": t["id"],
            "shall": shall,
            "value": "" if unbounded else t["tolerance"],
            "unit": t["tolerance_unit"],
            "statistic": level,
            "rationale": "; ".join(rationale),
            "verification": VERIFICATION.get(key, "datasheet value"),
            "tool": provenance.get("tool", ""),
            "spec_sha256": provenance.get("spec_sha256", ""),
            "reference": REFERENCE,
        })
    return rows


def _share(contribution: float, target: float, combine: str) -> str:
    """The term's share of the target: of its variance (RSS) or of its sum."""
    if combine == "rss":
        return (f"{(contribution / target) ** 2:.1%} of the variance of the "
                f"{format_number(target)}′ RSS target")
    return f"{contribution / target:.1%} of the {format_number(target)}′ sum target"


def render_requirements(document: dict[str, Any]) -> str:
    """The requirements table as CSV (numbers as numbers, UTF-8, a header row)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(COLUMNS), lineterminator="\n")
    writer.writeheader()
    for row in requirement_rows(document):
        writer.writerow({k: spreadsheet_safe(v) for k, v in row.items()})
    return buf.getvalue()
