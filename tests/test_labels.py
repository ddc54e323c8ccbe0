"""Group and configuration labels true to the sensors' technology, in every language.

The paper's "Laser gyros (LG)" / "Accelerometers (AC)" and "3 LG + 3 AC" are for RLG gyros
only (the paper's spec says ``technology: {gyro: RLG}``); a spec or datasheet of another
technology says so ("Gyros (FOG)", "Gyros (MEMS)"); a spec that states none says "Gyros" /
"Accelerometers" and "three gyros + three accelerometers". A datasheet's technology goes
into the spec of ``report --sensors``; in a comparison each candidate is labelled by its
own datasheets.
"""

from __future__ import annotations

import json
import re

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.errors import InputError
from gyroreq.inputs.datasheet import load_datasheet, spec_with_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.report.i18n import Translator

CYCLONE4 = ROOT / "specs" / "cyclone4.yaml"
BALANCED = ROOT / "specs" / "balanced.yaml"
COMPARE = ROOT / "specs" / "compare-45N.yaml"
MEMS = "catalogue:adi-adis16465-1"
LASER = re.compile(r"Laser|\bLG\b|\bAC\b|Лазерн|ЛГ|АК")


def run(tmp_path, *args: str, fmt: str = "md", lang: str = "en") -> str:
    out = tmp_path / f"out-{lang}-{len(list(tmp_path.iterdir()))}.{fmt}"
    assert main([*args, "--format", fmt, "--lang", lang, "-o", str(out)]) in (0, 1)
    return out.read_text(encoding="utf-8")


@pytest.mark.parametrize(("lang", "gyros", "accels", "configuration"), [
    ("en", "Laser gyros (LG)", "Accelerometers (AC)", "three-axis (3 LG + 3 AC)"),
    ("ru", "Лазерные гироскопы (ЛГ)", "Акселерометры (АК)", "трёхосный (3 ЛГ + 3 АК)"),
    ("uk", "Лазерні гіроскопи (ЛГ)", "Акселерометри (АК)", "трьохосьовий (3 ЛГ + 3 АК)"),
])
def test_the_papers_spec_keeps_its_laser_gyros(tmp_path, lang, gyros, accels, configuration):
    for fmt in ("md", "html"):
        page = run(tmp_path, "report", str(CYCLONE4), fmt=fmt, lang=lang)
        assert gyros in page and accels in page and configuration in page


@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
@pytest.mark.parametrize("fmt", ["md", "html"])
def test_a_mems_datasheets_report_never_says_laser(tmp_path, lang, fmt):
    page = run(tmp_path, "report", str(COMPARE), "--sensors", MEMS, fmt=fmt, lang=lang)
    assert LASER.findall(page) == []
    expected = {"en": ("Gyros (MEMS)", "Accelerometers (MEMS)"),
                "ru": ("Гироскопы (МЭМС)", "Акселерометры (МЭМС)"),
                "uk": ("Гіроскопи (МЕМС)", "Акселерометри (МЕМС)")}[lang]
    assert all(label in page for label in expected)


@pytest.mark.parametrize(("lang", "gyros", "accels", "configuration"), [
    ("en", "Gyros", "Accelerometers", "three-axis: three gyros + three accelerometers"),
    ("ru", "Гироскопы", "Акселерометры", "трёхосный: три гироскопа + три акселерометра"),
    ("uk", "Гіроскопи", "Акселерометри", "трьохосьовий: три гіроскопи + три акселерометри"),
])
def test_a_spec_without_technology_says_gyros(tmp_path, lang, gyros, accels, configuration):
    page = run(tmp_path, "report", str(BALANCED), lang=lang)
    assert f"| ***{gyros}*** |" in page and f"| ***{accels}*** |" in page
    assert configuration in page
    assert LASER.findall(page) == []


def test_the_labels_by_technology():
    en, ru = Translator("en"), Translator("ru")
    assert en.group_label("gyro", {"gyro": "FOG"}) == "Gyros (FOG)"
    assert en.group_label("gyro", {"gyro": "MEMS"}) == "Gyros (MEMS)"
    assert en.group_label("accel", {"gyro": "FOG", "accel": "quartz"}) == "Accelerometers (quartz)"
    assert en.group_label("accel", {"gyro": "FOG"}) == "Accelerometers"
    assert en.group_label("gyro", {"gyro": "other"}) == "Gyros"
    assert en.group_label("gyro", None) == "Gyros"
    assert ru.group_label("gyro", {"gyro": "FOG"}) == "Гироскопы (ВОГ)"
    assert en.configuration("single-axis", {"gyro": "RLG"}) == "single-axis (1 LG + 1 AC)"
    assert en.configuration("three-axis", {"gyro": "FOG", "accel": "quartz"}) == \
        "three-axis: three gyros (FOG) + three accelerometers (quartz)"
    assert ru.configuration("single-axis", {}) == "одноосный: один гироскоп + один акселерометр"


def test_the_spec_field(tmp_path):
    assert load_spec(CYCLONE4).technology == {"gyro": "RLG"}
    assert load_spec(BALANCED).technology == {}
    data = yaml.safe_load(BALANCED.read_text(encoding="utf-8"))
    data["technology"] = {"gyro": "FOG", "accel": "quartz"}
    assert load_spec(data).technology == {"gyro": "FOG", "accel": "quartz"}
    data["technology"] = {"gyro": "laser"}
    with pytest.raises(InputError, match="technology"):
        load_spec(data)


def test_a_datasheets_technology_goes_into_the_spec():
    spec = load_spec(COMPARE)
    imu = spec_with_datasheet(spec, load_datasheet(ROOT / "specs" / "datasheets" / "adi-adis16465-1.yaml"))
    assert imu.technology == {"gyro": "MEMS", "accel": "MEMS"}
    gyro = spec_with_datasheet(spec, load_datasheet(ROOT / "specs" / "datasheets" / "emcore-dsp-1760.yaml"))
    assert gyro.technology == {"gyro": "FOG"}


def test_the_documents_carry_the_technology(tmp_path):
    doc = json.loads(run(tmp_path, "report", str(CYCLONE4), fmt="json"))
    assert doc["technology"] == {"gyro": "RLG", "accel": None}
    doc = json.loads(run(tmp_path, "report", str(COMPARE), "--sensors", MEMS, fmt="json"))
    assert doc["technology"] == {"gyro": "MEMS", "accel": "MEMS"}


def test_each_candidate_is_labelled_by_its_own_datasheets(tmp_path):
    doc = json.loads(run(tmp_path, "compare", str(COMPARE), fmt="json"))
    by_name = {c["name"]: c for c in doc["candidates"]}
    assert by_name["Honeywell HG9900"]["technology"]["gyro"] == "RLG"
    assert by_name["DSP-1760 gyros + HG9900 accelerometers"]["technology"]["gyro"] == "FOG"
    assert by_name["Analog Devices ADIS16465-1"]["technology"] == {"gyro": "MEMS", "accel": "MEMS"}
    page = run(tmp_path, "compare", str(COMPARE), fmt="html")
    section = r'<section class="candidate" id="c\d+">\s*<h2>\d+\. ([^<]+?)(?: <span|</h2>)(.*?)</section>'
    sections = dict(re.findall(section, page, flags=re.S))
    assert "Laser gyros (LG)" in sections["Honeywell HG9900"]
    assert "Gyros (FOG)" in sections["DSP-1760 gyros + HG9900 accelerometers"]
    mems = sections["Analog Devices ADIS16465-1"]
    assert "Gyros (MEMS)" in mems and "Accelerometers (MEMS)" in mems and not LASER.findall(mems)
