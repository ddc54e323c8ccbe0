import math
from pathlib import Path

import numpy as np
import pytest

from gyroreq.model import strict
from gyroreq.model.operating_point import OperatingPoint
from gyroreq.terms import TERM_IDS

ROOT = Path(__file__).resolve().parents[1]

SLOW_MODULES: dict[str, str] = {
    "test_latex_complete": "compiles the LaTeX report with pdflatex in every language",
    "test_latex_unicode": "compiles LaTeX documents with Cyrillic and unusual names",
    "test_print_browser": "prints HTML pages to PDF in headless Chromium",
    "test_report_browser": "renders the HTML report in headless Chromium",
    "test_compare_browser": "renders the comparison in headless Chromium",
    "test_whatif_browser": "drives the what-if page in headless Chromium",
    "test_report_ru_screenshot": "screenshots the Russian report in headless Chromium",
    "test_fuzz_inputs": "hypothesis properties over the parsers and the CLI",
    "test_fuzz_mutations": "the mutation fuzzer, every command on every mutant",
    "test_fuzz_allocation": "random allocations re-verified by independent paths",
    "test_dask": "a dask LocalCluster against local runs",
    "test_docs_site": "builds the documentation site with mkdocs",
    "test_locale": "renders every mode in every language and format",
    "test_simulate_positions": "the turntable simulator term by term, 2000 runs each",
    "test_simulate_per_term": "each term simulated alone against the one-pass per-term runs",
    "test_simulate_estimators": "the estimators simulated term by term",
    "test_compare_report": "every candidate rendered in every format and language",
}
"""The slow tier (marked ``slow``): what a contributor skips while working,
``pytest -m "not slow"``; the README's test command (and CI) runs everything."""


def tilt_cases(op: OperatingPoint) -> list[strict.Case]:
    """The four tilt sign cases the simulated runs meet (pitch, roll = ±θ), at the given heading."""
    assert op.heading is not None
    return [strict.Case(op.heading, p * op.max_tilt, r * op.max_tilt) for p in (1, -1) for r in (1, -1)]


def rms_relative_error(values: np.ndarray) -> float:
    """Relative standard error of the RMS of n values: √((m₄/m₂² − 1)/(4n)) (the delta
    method with the sample kurtosis; 1/√(2n) for normal values)."""
    m2, m4 = np.mean(values**2), np.mean(values**4)
    return math.sqrt((m4 / m2**2 - 1) / (4 * values.size))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if Path(str(item.fspath)).stem in SLOW_MODULES:
            item.add_marker(pytest.mark.slow)
ARCMIN = math.pi / (180 * 60)
ARCSEC = ARCMIN / 60
DEG_PER_H = math.pi / 180 / 3600

# Table 1, column 2 of Davydov & Dudko (2017), in SI, order of docs/model.md, "Error terms".
TABLE1_VALUES = {
    "gyro.bias_repeatability": 0.01 * DEG_PER_H, "gyro.in_run_bias": 0.01 * DEG_PER_H,
    "gyro.scale_factor": 1e-5, "gyro.misalignment": 15 * ARCSEC, "gyro.quantization": 0.5 * ARCSEC,
    "gyro.random_walk": 0.001 * math.radians(1) / 60,  # 0.001 deg/sqrt(h) in rad/sqrt(s)
    "accel.bias_repeatability": 1e-3, "accel.in_run_bias": 3e-4, "accel.scale_factor": 1e-4,
    "accel.misalignment": 15 * ARCSEC, "accel.quantization": 1e-4,
}
"""Table 1 column 2 of the paper (SI), the Cyclone-4 sensors: the paper's 11 terms."""
TABLE1_VALUES_SI = np.array([TABLE1_VALUES.get(tid, 0.0) for tid in TERM_IDS])
"""The same in TERMS order, 0 for the optional terms the paper does not give."""

EVERY_TERM_1SIGMA = {
    **TABLE1_VALUES,
    "gyro.g_sensitivity": 0.01 * DEG_PER_H / 9.81,        # 0.01 deg/h per g
    "gyro.rate_random_walk": 0.1 * DEG_PER_H / 60,        # 0.1 deg/h/√h
    "accel.velocity_random_walk": 0.01 / 60,              # 0.01 m/s/√h
    "indexing.angle_error": 20 * ARCSEC,
    "indexing.repeatability": 0.01 * DEG_PER_H,
}
"""A 1σ value (SI) for every term: Table 1 column 2 and plausible values for the others
(the simulation tests draw every error at once)."""


@pytest.fixture
def cyclone4_path() -> Path:
    return ROOT / "specs" / "cyclone4.yaml"


def _hand_arcmin() -> dict[str, float]:
    """Table 1 rows worked out here from docs/model.md's closed forms, apart from gyroreq.model.

    φ = 57°, T = 360 s, θ = 5°, ψ = 0 (c = 1), g = 9.81 m/s², w = ½; the sensor values are
    Table 1 column 2. Results in arcmin.
    """
    omega = 7.2921150e-5
    phi, theta, time, g = math.radians(57), math.radians(5), 360.0, 9.81
    w_h, t = omega * math.cos(phi), math.tan(phi)
    k_theta = 2 * math.sin(theta) * math.cos(theta)
    rad = {
        "gyro.bias_repeatability": 0.01 * DEG_PER_H / w_h,
        "gyro.random_walk": 0.001 * math.radians(1) / 60 / (w_h * math.sqrt(time)),
        "gyro.scale_factor": t * k_theta * 1e-5,
        "gyro.scale_factor, worst heading": (1 + t * math.sqrt(2) * k_theta) * 1e-5,
        "accel.in_run_bias": 0.5 * t / (g * math.cos(theta)) * 3e-4,
        "accel.misalignment": t * math.tan(theta) * 15 * ARCSEC,
    }
    return {k: v / ARCMIN for k, v in rad.items()}


HAND_ARCMIN = _hand_arcmin()


def one_line(capsys: pytest.CaptureFixture[str]) -> str:
    """The single line on stderr (asserts there is exactly one, and no traceback)."""
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def datasheet_with(tmp_path: Path, name: str = "sheet.yaml", **fields: object) -> Path:
    """The bundled HG9900 datasheet with top-level ``fields`` replaced, written to ``tmp_path``."""
    import yaml

    sheet = yaml.safe_load((ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml")
                           .read_text(encoding="utf-8"))
    sheet.update(fields)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(sheet, allow_unicode=True), encoding="utf-8")
    return path


def own_null_device(folder: Path, name: str = "null") -> Path:
    """A character device like /dev/null (major 1, minor 3) made in ``folder``: the tests aim
    commands at it, never at the machine's /dev/null. Skips without the right to make one."""
    import os
    import stat

    node = folder / name
    try:
        os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except (PermissionError, AttributeError, OSError) as exc:
        pytest.skip(f"cannot make a device node here ({exc}): needs root")
    return node


@pytest.fixture
def null_device(tmp_path: Path) -> Path:
    """:func:`own_null_device` in the test's temporary folder."""
    return own_null_device(tmp_path)
