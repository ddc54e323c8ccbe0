"""Every command from Python: each returns a result with its JSON document and a DataFrame.

Run: python examples/commands_api.py (from the repository root).
"""

from pathlib import Path

import gyroreq
import gyroreq.api

ROOT = Path(__file__).resolve().parents[1]
BALANCED = str(ROOT / "specs" / "balanced.yaml")

tolerances = gyroreq.allocate(BALANCED).table
print(tolerances[["tolerance", "tolerance_unit", "ratio"]].to_string())

what_if = gyroreq.api.report(BALANCED, set=["gyro.bias_repeatability=0.02 deg/h"])
print("what-if RSS total:", round(what_if.document["total"]["rss_arcmin"], 3), "arcmin;",
      "met" if what_if.met else "not met")

ranking = gyroreq.compare(str(ROOT / "specs" / "compare-45N.yaml")).table
print(ranking[["rank", "total_rss_arcmin", "met"]].head(3).to_string())

points = gyroreq.sweep(BALANCED, "alignment.time", "2 min", "20 min", steps=4, log=True).table
print(points[["alignment.time (s)", "total_rss_arcmin", "met"]].to_string())

north = gyroreq.api.report(str(ROOT / "specs" / "north-finder.yaml"), solve_for="alignment.positions")
print(north.extra["procedures"][["positions", "readiness_s"]].to_string())

sheet = gyroreq.load_datasheet(str(ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml")).table
print(sheet[["value", "unit", "level", "term_si"]].to_string())
