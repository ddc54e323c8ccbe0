"""``gyroreq report SPEC --sensors SHEET`` / ``--gyro G`` / ``--accel A``: the datasheets'
values replace the spec's term by term, the spec's stay for the terms the sheets lack, every
row says where its value came from, and a verdict over fewer terms than the budget counts is
``met (partial)`` / ``not_met (partial)`` with a headline (docs/model.md, "What a verdict
covers").

The expected numbers are derived here: a sheet's value converted by hand (its unit, its
convention's factor, its statistical level to the requirement's), times the term's
sensitivity (a property of the operating point, read from the spec-only report of the same
spec); the spec's rows are the spec-only report's, number for number.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.terms import CORE_TERM_IDS

SPECS = ROOT / "specs"
SHEETS = SPECS / "datasheets"
CYCLONE4 = SPECS / "cyclone4.yaml"
BALANCED = SPECS / "balanced.yaml"
COMPARE = SPECS / "compare-45N.yaml"
EMCORE = "catalogue:emcore-dsp-1760"
HG9900 = "catalogue:honeywell-hg9900"

ARCMIN = math.pi / 10800            # rad
DEG_PER_SQRT_H = math.pi / 180 / 60  # rad/√s: 1 °/√h = (π/180) rad / √(3600 s)
DEG_PER_H = math.pi / 180 / 3600     # rad/s
MICRO_G = 9.80665e-6                 # m/s² (g0 = 9.80665 m/s²)


def report(tmp_path: Path, *args: str) -> tuple[int, dict]:
    out = tmp_path / f"r{len(list(tmp_path.glob('r*.json')))}.json"
    code = main(["report", *map(str, args), "--format", "json", "-o", str(out)])
    return code, json.loads(out.read_text(encoding="utf-8"))


def rows(doc: dict) -> dict[str, dict]:
    return {t["id"]: t for t in doc["terms"]}


def stated(sheet: str) -> set[str]:
    """The terms a bundled sheet states, read from its YAML (not through gyroreq)."""
    raw = yaml.safe_load((SHEETS / f"{sheet.split(':', 1)[1]}.yaml").read_text(encoding="utf-8"))
    return {f"{group}.{key}" for group, terms in raw["sensors"].items() for key in terms}


def expected_arcmin(row: dict, value_si: float) -> float:
    """ΔA = s·x (arcmin) for the value x (SI, at the requirement's level)."""
    return row["sensitivity_si"] * value_si / ARCMIN


def rss(doc: dict) -> float:
    return math.sqrt(sum(t["azimuth_error_arcmin"] ** 2 for t in doc["terms"]))


# --------------------------------------------------------------------------- the merge

def test_a_gyro_sheet_keeps_the_specs_accelerometers(tmp_path):
    """The issue's case: the DSP-1760 (gyro random walk only) on the Table-1 spec. Its accel
    rows are the spec-only report's; gyro.random_walk is the sheet's 0.012 °/√h (max, which its
    sigma_map reads as 1σ); the other gyro rows stay the spec's."""
    _, alone = report(tmp_path, CYCLONE4)
    code, merged = report(tmp_path, CYCLONE4, "--sensors", EMCORE)
    assert code == 1  # 0.012 °/√h is 12× the spec's 0.001 °/√h: 15.9′ > 3′
    a, m = rows(alone), rows(merged)
    assert set(m) == set(a) == set(CORE_TERM_IDS)
    assert stated(EMCORE) == {"gyro.random_walk"}
    for tid in CORE_TERM_IDS:
        if tid == "gyro.random_walk":
            continue
        assert m[tid]["given"] and m[tid]["value"] == a[tid]["value"], tid
        assert m[tid]["unit"] == a[tid]["unit"], tid
        assert m[tid]["azimuth_error_arcmin"] == pytest.approx(a[tid]["azimuth_error_arcmin"],
                                                              rel=1e-12), tid
        assert m[tid]["source"] == {"from": "spec", "file": str(CYCLONE4),
                                    "line": a[tid]["source"]["line"]}, tid
    accel = [tid for tid in CORE_TERM_IDS if tid.startswith("accel.")]
    assert all(m[tid]["azimuth_error_arcmin"] > 0 for tid in accel)  # not "counted as zero"
    rw = m["gyro.random_walk"]
    assert (rw["value"], rw["unit"]) == (0.012, "deg/sqrt(h)")
    assert rw["value_si"] == pytest.approx(0.012 * DEG_PER_SQRT_H, rel=1e-12)
    assert rw["azimuth_error_arcmin"] == pytest.approx(
        expected_arcmin(a["gyro.random_walk"], 0.012 * DEG_PER_SQRT_H), rel=1e-9)
    # 12× the spec's 0.001 °/√h: ΔA is linear in the value
    assert rw["azimuth_error_arcmin"] == pytest.approx(
        12 * a["gyro.random_walk"]["azimuth_error_arcmin"], rel=1e-9)
    assert rw["source"]["from"] == "datasheet" and rw["source"]["file"] == EMCORE
    assert merged["total"]["rss_arcmin"] == pytest.approx(rss(merged), rel=1e-9)
    # every term the budget counts has a value: complete, a plain verdict
    assert merged["coverage"] == {"assessed": "complete", "not_covered": []}
    assert merged["requirement"]["verdict"] == "not_met"
    assert merged["requirement"]["headline"] is None
    assert merged["datasheets"] == [{"file": EMCORE, "name": "EMCORE (formerly KVH Industries) "
                                     "DSP-1760", "groups": ["gyro"],
                                     "terms": ["gyro.random_walk"], "mark": "†"}]


GYRO_SHEET = """\
gyroreq_datasheet: 1
vendor: Test
model: G-1
kind: gyro
technology: FOG
grade: tactical
source: {title: test sheet, url: https://example.org/g1, revision: A, date: 2024-01}
sensors:
  gyro:
    random_walk:
      value: 0.6
      unit: deg/h/sqrt(Hz)
      sigma: 2
      kind: density_one_sided
      as_published: "0.6 deg/h/rtHz (2 sigma, one-sided)"
    in_run_bias:
      value: 0.05
      unit: deg/h
      statistic: limit
      kind: allan_minimum
      as_published: "< 0.05 deg/h (Allan minimum)"
"""

ACCEL_SHEET = """\
gyroreq_datasheet: 1
vendor: Test
model: A-1
kind: accelerometer
technology: MEMS
grade: tactical
source: {title: test sheet, url: https://example.org/a1, revision: A, date: 2024-01}
sensors:
  accel:
    scale_factor:
      value: 300
      unit: ppm
      statistic: min_max_3sigma
      as_published: "±300 ppm (3 sigma limits)"
"""


def _three_sigma_spec(tmp_path: Path) -> Path:
    """The Table-1 spec with its requirement at 3σ: every value is converted to 3σ."""
    text = CYCLONE4.read_text(encoding="utf-8")
    assert "  combine: rss\n  sigma: 1\n" in text
    spec = tmp_path / "spec3.yaml"
    spec.write_text(text.replace("  combine: rss\n  sigma: 1\n", "  combine: rss\n  sigma: 3\n"),
                    encoding="utf-8")
    return spec


def test_gyro_and_accel_take_their_groups_at_their_levels(tmp_path):
    """--gyro and --accel, each value through its own conventions, converted to the
    requirement's 3σ:

    * random walk 0.6 °/h/√Hz one-sided at 2σ: 0.6 °/h/√Hz = 0.01 °/√h, × 1/√2 (one-sided to
      the ARW), 2σ → 3σ × 3/2;
    * in-run bias < 0.05 °/h, an Allan minimum given as a limit: B = 0.05 / √(2 ln 2 / π)
      (IEEE Std 952 flicker floor), a bound ±a is 1σ = a/√3, → 3σ × 3;
    * accelerometer scale factor ±300 ppm as 3σ limits: 3σ as it stands.
    """
    spec = _three_sigma_spec(tmp_path)
    (tmp_path / "g.yaml").write_text(GYRO_SHEET, encoding="utf-8")
    (tmp_path / "a.yaml").write_text(ACCEL_SHEET, encoding="utf-8")
    _, alone = report(tmp_path, spec)
    code, merged = report(tmp_path, spec, "--gyro", tmp_path / "g.yaml",
                          "--accel", tmp_path / "a.yaml")
    assert code in (0, 1)
    a, m = rows(alone), rows(merged)
    arw = 0.01 * DEG_PER_SQRT_H / math.sqrt(2) * 3 / 2
    flicker = math.sqrt(2 * math.log(2) / math.pi)
    in_run = 0.05 / flicker / math.sqrt(3) * 3 * DEG_PER_H
    scale = 300e-6
    for tid, x in (("gyro.random_walk", arw), ("gyro.in_run_bias", in_run),
                   ("accel.scale_factor", scale)):
        assert m[tid]["value_si"] == pytest.approx(x, rel=1e-9), tid
        assert m[tid]["azimuth_error_arcmin"] == pytest.approx(expected_arcmin(a[tid], x),
                                                              rel=1e-9), tid
    assert m["gyro.random_walk"]["source"]["file"] == str(tmp_path / "g.yaml")
    assert m["accel.scale_factor"]["source"]["file"] == str(tmp_path / "a.yaml")
    for tid in set(CORE_TERM_IDS) - {"gyro.random_walk", "gyro.in_run_bias", "accel.scale_factor"}:
        assert m[tid]["source"]["from"] == "spec", tid
        assert m[tid]["azimuth_error_arcmin"] == pytest.approx(a[tid]["azimuth_error_arcmin"],
                                                              rel=1e-12), tid
    assert merged["coverage"]["assessed"] == "complete"
    assert [(d["file"], d["groups"], d["mark"]) for d in merged["datasheets"]] == [
        (str(tmp_path / "g.yaml"), ["gyro"], "†"), (str(tmp_path / "a.yaml"), ["accel"], "‡")]


def test_gyro_takes_only_the_gyros_of_an_imu_sheet(tmp_path):
    """--gyro HG9900 (an IMU): its gyro values replace the spec's, its accelerometer values do
    not; --accel HG9900 the other way round."""
    _, alone = report(tmp_path, BALANCED)
    _, gyro = report(tmp_path, BALANCED, "--gyro", HG9900)
    _, accel = report(tmp_path, BALANCED, "--accel", HG9900)
    a = rows(alone)
    stated_ids = stated(HG9900)
    for doc, group in ((gyro, "gyro"), (accel, "accel")):
        for tid, row in rows(doc).items():
            from_sheet = tid in stated_ids and tid.startswith(group + ".")
            assert row["source"]["from"] == ("datasheet" if from_sheet else "spec"), (group, tid)
            if not from_sheet:
                assert row["azimuth_error_arcmin"] == pytest.approx(
                    a[tid]["azimuth_error_arcmin"], rel=1e-12), (group, tid)
    g = rows(gyro)["gyro.bias_repeatability"]  # 0.0035 °/h at 1σ
    assert g["azimuth_error_arcmin"] == pytest.approx(
        expected_arcmin(a["gyro.bias_repeatability"], 0.0035 * DEG_PER_H), rel=1e-9)
    x = rows(accel)["accel.bias_repeatability"]  # 25 µg at 1σ
    assert x["azimuth_error_arcmin"] == pytest.approx(
        expected_arcmin(a["accel.bias_repeatability"], 25 * MICRO_G), rel=1e-9)
    assert gyro["datasheets"][0]["groups"] == ["gyro"]
    assert accel["datasheets"][0]["groups"] == ["accel"]


# --------------------------------------------------------------------------- coverage

def test_a_sheet_leaving_terms_unstated_on_a_spec_without_values_is_met_partial(tmp_path, capsys):
    """The HG9900 on the comparison spec (which gives no sensor values) meets 3′ on the terms it
    states (1.95′ RSS): the verdict is met (partial), the exit code 1, and the headline names the
    terms no one gives (the 11 terms less those of the sheet's YAML)."""
    missing = sorted(set(CORE_TERM_IDS) - stated(HG9900), key=CORE_TERM_IDS.index)
    assert len(missing) == 6
    code, doc = report(tmp_path, COMPARE, "--sensors", HG9900)
    assert code == 1
    req = doc["requirement"]
    assert req["met"] is True and req["margin_arcmin"] > 0
    assert req["verdict"] == "met (partial)"
    assert doc["coverage"] == {"assessed": "partial", "not_covered": missing}
    assert req["headline"] == (f"Partial: 6 of 11 terms have no value from a datasheet or the "
                               f"spec and count as zero, so the verdict does not cover them: "
                               f"{', '.join(missing)}.")
    for tid in missing:
        assert rows(doc)[tid]["source"] == {"from": "not_given", "file": None, "line": None}
    md = tmp_path / "r.md"
    assert main(["report", str(COMPARE), "--sensors", HG9900, "-o", str(md)]) == 1
    text = md.read_text(encoding="utf-8")
    assert "**Verdict: met (partial)**" in text and "**Verdict: met**" not in text
    head = text.split("**Operating point.**")[0]
    assert "**Partial: 6 of 11 terms" in head and all(tid in head for tid in missing)
    html = tmp_path / "r.html"
    assert main(["report", str(COMPARE), "--sensors", HG9900, "-o", str(html)]) == 1
    page = html.read_text(encoding="utf-8")
    assert '<p class="verdict partial">' in page and "<strong>met (partial)</strong>" in page
    assert '<p class="headline partial">' in page
    tex = tmp_path / "r.tex"
    assert main(["report", str(COMPARE), "--sensors", HG9900, "--standalone", "-o", str(tex)]) == 1
    latex = tex.read_text(encoding="utf-8")
    assert r"\textbf{Verdict: met (partial)}" in latex and r"\textbf{Partial: 6 of 11" in latex


def test_gyro_only_on_a_spec_without_accelerometers_is_partial(tmp_path):
    """--gyro DSP-1760 on the comparison spec with a 20′ requirement: the random walk alone
    (9.50′, the figure compare gives that candidate) meets it, but 10 of 11 terms have no
    value: met (partial), exit 1, as compare words the same unit."""
    code, doc = report(tmp_path, COMPARE, "--gyro", EMCORE, "--set", "requirement.azimuth=20 arcmin")
    assert code == 1
    assert doc["requirement"]["verdict"] == "met (partial)"
    assert doc["coverage"]["not_covered"] == [t for t in CORE_TERM_IDS if t != "gyro.random_walk"]
    out = tmp_path / "c.json"
    main(["compare", str(COMPARE), EMCORE, "--set", "requirement.azimuth=20 arcmin",
          "--format", "json", "-o", str(out)])
    cand = json.loads(out.read_text(encoding="utf-8"))["candidates"][0]
    assert cand["verdict"] == doc["requirement"]["verdict"]
    assert cand["total_arcmin"] == pytest.approx(doc["total"]["rss_arcmin"], rel=1e-9)
    # at 3′ the same unit fails: not_met (partial), a definite failure
    code, doc = report(tmp_path, COMPARE, "--gyro", EMCORE)
    assert (code, doc["requirement"]["verdict"]) == (1, "not_met (partial)")


def test_a_complete_merge_that_meets_is_a_plain_met_and_exits_0(tmp_path):
    """A sheet that states only the random walk, on a spec that gives every term: complete."""
    sheet = tmp_path / "g.yaml"
    sheet.write_text(GYRO_SHEET.split("    in_run_bias:")[0].replace("      value: 0.6\n",
                                                                  "      value: 0.01\n"),
                     encoding="utf-8")
    code, doc = report(tmp_path, BALANCED, "--gyro", sheet)
    assert doc["coverage"] == {"assessed": "complete", "not_covered": []}
    assert doc["requirement"]["verdict"] == "met"
    assert code == 0


def test_the_spec_alone_is_not_qualified(tmp_path):
    """Without datasheets the spec states the sensors: the north finder's 8 terms it leaves out
    count as zero and the verdict stays met (exit 0)."""
    code, doc = report(tmp_path, SPECS / "north-finder.yaml")
    assert code == 0
    assert doc["requirement"]["verdict"] == "met"
    assert doc["coverage"] == {"assessed": "complete", "not_covered": []}
    assert doc["datasheets"] == []
    assert sum(not t["given"] for t in doc["terms"]) == 8


# --------------------------------------------------------------------------- provenance

def test_the_tables_mark_the_datasheets_values(tmp_path):
    """† / ‡ after the values of the first / second sheet, unmarked the spec's, and the note
    under the table naming each sheet and its groups."""
    out = tmp_path / "r.md"
    main(["report", str(CYCLONE4), "--gyro", EMCORE, "--accel", HG9900, "-o", str(out)])
    text = out.read_text(encoding="utf-8").replace("\xa0", " ")  # no-break spaces as spaces
    lines: dict[str, str] = {}  # the budget table's row of each term (the first one)
    for line in text.splitlines():
        if line.startswith("| ") and line.count("`") >= 2:
            lines.setdefault(line.split("`")[1], line)
    assert "0.012 °/√h †" in lines["gyro.random_walk"]
    assert "25 µg ‡" in lines["accel.bias_repeatability"]
    assert "100 ppm ‡" in lines["accel.scale_factor"]
    for tid in ("gyro.bias_repeatability", "gyro.scale_factor", "accel.in_run_bias"):
        assert "†" not in lines[tid] and "‡" not in lines[tid], tid
    assert (f"**Where the values come from.** † from the datasheet `{EMCORE}` (gyros); ‡ from the "
            f"datasheet `{HG9900}` (accelerometers); unmarked: from the spec;") in text
    html = tmp_path / "r.html"
    main(["report", str(CYCLONE4), "--gyro", EMCORE, "--accel", HG9900, "-o", str(html)])
    page = html.read_text(encoding="utf-8")
    assert f'<span class="source-mark" title="{EMCORE}">†</span>' in page
    assert f"<code>{HG9900}</code> (accelerometers)" in page
    tex = tmp_path / "r.tex"
    main(["report", str(CYCLONE4), "--gyro", EMCORE, "-o", str(tex)])
    assert f"† from the datasheet {EMCORE} (gyros)" in tex.read_text(encoding="utf-8")
    plain = tmp_path / "plain.md"
    main(["report", str(CYCLONE4), "-o", str(plain)])
    assert "Where the values come from" not in plain.read_text(encoding="utf-8")


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize(("args", "fragments"), [
    (["--sensors", EMCORE, "--gyro", EMCORE], ["--sensors", "not both"]),
    (["--sensors", HG9900, "--accel", HG9900], ["--sensors", "not both"]),
    (["--gyro", "no-such-sheet.yaml"], ["no-such-sheet.yaml", "--gyro", "not found"]),
    (["--accel", "no-such-sheet.yaml"], ["no-such-sheet.yaml", "--accel", "not found"]),
    (["--sensors", "no-such-sheet.yaml"], ["no-such-sheet.yaml", "--sensors", "not found"]),
    (["--accel", EMCORE], [EMCORE, "--accel", "has no accelerometers"]),
    (["--gyro", "catalogue:no-such-sheet"], ["catalogue:no-such-sheet", "--gyro", "bundled"]),
    (["--gyro", "catalogue:*"], ["--gyro", "expected one datasheet"]),
    (["--sensors", str(SPECS)], [str(SPECS), "--sensors", "directory"]),
])
def test_bad_sheet_options_are_one_line_exit_2(tmp_path, capsys, args, fragments):
    out = tmp_path / "r.json"
    code = main(["report", str(CYCLONE4), *args, "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and err.startswith("gyroreq: "), err
    assert all(f in err for f in fragments), err
    assert not out.exists()


def test_output_onto_a_sheet_is_refused(tmp_path, capsys):
    """-o naming the --gyro file: one line, the sheet left as it was."""
    sheet = tmp_path / "g.yaml"
    sheet.write_text(GYRO_SHEET, encoding="utf-8")
    assert main(["report", str(CYCLONE4), "--gyro", str(sheet), "-o", str(sheet)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"gyroreq: {sheet}: --output: is also the command's input (gyro); expected "
                   "another file")
    assert sheet.read_text(encoding="utf-8") == GYRO_SHEET


def test_an_accelerometer_sheet_given_as_gyro_names_the_option(tmp_path, capsys):
    """An accelerometer-only sheet as --gyro."""
    sheet = tmp_path / "a.yaml"
    sheet.write_text(ACCEL_SHEET, encoding="utf-8")
    assert main(["report", str(CYCLONE4), "--gyro", str(sheet)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"gyroreq: {sheet}: --gyro: Test A-1 is an accelerometer datasheet: it has no "
                   "gyros")


def test_a_bundled_sheet_is_named_as_given(tmp_path):
    """A catalogue sheet is catalogue:NAME in the notes and the provenance, not a path that
    depends on where gyroreq is installed."""
    _, doc = report(tmp_path, COMPARE, "--sensors", HG9900)
    assert doc["notes"].startswith(f"Sensor values from the datasheet {HG9900} (")
    assert {t["source"]["file"] for t in doc["terms"] if t["given"]} == {HG9900}


# --------------------------------------------------------------------------- diff

def test_diff_ranks_a_partial_verdict(tmp_path):
    """`gyroreq diff` of two JSON reports: met → met (partial) is worse (the verdict no longer
    covers every term), and so is met (partial) → not_met (partial)."""
    from gyroreq.analyses.diff import diff_documents

    _, partial_met = report(tmp_path, COMPARE, "--sensors", HG9900)
    _, partial_not_met = report(tmp_path, COMPARE, "--gyro", EMCORE)
    full = json.loads(json.dumps(partial_met))
    full["requirement"]["verdict"] = "met"

    def worse(old: dict, new: dict) -> bool:
        return diff_documents(old, new, old_name="old", new_name="new")["verdict"]["worse"]

    assert worse(full, partial_met) and not worse(partial_met, full)
    assert worse(partial_met, partial_not_met) and not worse(partial_not_met, partial_met)
