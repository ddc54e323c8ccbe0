"""Kalibr ``imu.yaml`` ⇄ gyroreq: import a Kalibr IMU configuration as a datasheet, export one.

Kalibr's convention (ethz-asl/kalibr wiki, "IMU Noise Model"; the keys of its "YAML formats"
page). Each sensor axis is modelled on its own as ω̃(t) = ω(t) + b(t) + n(t):

``gyroscope_noise_density`` σ_g [rad/s/√Hz], ``accelerometer_noise_density`` σ_a [m/s²/√Hz]
    the strength of the *continuous-time* white noise n(t), E[n(t₁)n(t₂)] = σ²·δ(t₁ − t₂),
    i.e. the two-sided white-noise density. Kalibr discretises it at the IMU rate as
    σ_d = σ/√Δt (Δt = 1/update_rate), which assumes an ideal decimation filter at the
    Nyquist frequency.
``gyroscope_random_walk`` σ_bg [rad/s²/√Hz], ``accelerometer_random_walk`` σ_ba [m/s³/√Hz]
    the strength of the white noise whose integral is the bias b(t) (a Brownian motion,
    ḃ = σ_b·w(t)); discretised as σ_bd = σ_b·√Δt.
``update_rate`` [Hz], ``rostopic``
    the IMU's message rate (the Δt above) and its ROS topic.

All four strengths are 1σ values. In gyroreq's terms (docs/model.md, "Units"):

============================== ============================== ==================================
Kalibr key                     gyroreq term                   conversion
============================== ============================== ==================================
gyroscope_noise_density        ``gyro.random_walk`` N         kind ``density_two_sided``: the ARW
                                                              N equals the two-sided density;
                                                              1 rad/s/√Hz = 1 rad/√s
accelerometer_noise_density    ``accel.velocity_random_walk`` 1 m/s²/√Hz = 1 m/s/√s = 1 m/s^1.5
gyroscope_random_walk          ``gyro.rate_random_walk`` K    1 rad/s²/√Hz = 1 rad/s^1.5; the
                                                              model's b(t) = K·B(t) is Kalibr's
                                                              ḃ = σ_bg·w(t)
accelerometer_random_walk      none                           an accelerometer bias random walk
                                                              (m/s^2.5) is not a term of the
                                                              alignment model: recorded under
                                                              ``other``, not assessed
update_rate, rostopic          none                           recorded under ``other``
============================== ============================== ==================================

Every factor is exactly 1 in SI, so a round trip is exact. A Kalibr file lacking one of the
six keys, or with a non-positive or non-numeric value, is an :class:`InputError` naming the
file, the line and the key. A file from Kalibr's calibration output, where the block sits
under one ``imu0:`` key, is read too (its fields are then named ``imu0.KEY``).

Note: Kalibr's wiki advises inflating Allan-variance values before a calibration; a file
tuned that way describes the calibration's weighting, not the sensor's datasheet.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gyroreq.errors import InputError, show_value
from gyroreq.inputs.units import convert
from gyroreq.inputs.yamlio import load_source

if TYPE_CHECKING:
    from gyroreq.inputs.datasheet import Datasheet

WIKI_URL = "https://github.com/ethz-asl/kalibr/wiki/IMU-Noise-Model"
"""Kalibr's statement of its noise model and units."""


@dataclass(frozen=True)
class KalibrKey:
    """One numeric key of a Kalibr ``imu.yaml``: its unit (as gyroreq's registry spells it),
    pint dimension, the gyroreq term it maps to (None: no term) and what it is."""

    key: str
    unit: str
    dimension: str
    term_id: str | None
    meaning: str
    example: str


KEYS: tuple[KalibrKey, ...] = (
    KalibrKey("accelerometer_noise_density", "m/s^2/sqrt(Hz)", "[length] / [time] ** 1.5",
              "accel.velocity_random_walk", "accelerometer white-noise density σ_a", "1.86e-03"),
    KalibrKey("accelerometer_random_walk", "m/s^3/sqrt(Hz)", "[length] / [time] ** 2.5",
              None, "accelerometer bias random walk σ_ba", "4.33e-04"),
    KalibrKey("gyroscope_noise_density", "rad/s/sqrt(Hz)", "[angle] / [time] ** 0.5",
              "gyro.random_walk", "gyroscope white-noise density σ_g", "1.87e-04"),
    KalibrKey("gyroscope_random_walk", "rad/s^2/sqrt(Hz)", "[angle] / [time] ** 1.5",
              "gyro.rate_random_walk", "gyroscope bias random walk σ_bg", "2.66e-05"),
    KalibrKey("update_rate", "Hz", "1 / [time]", None, "IMU rate", "200.0"),
)
"""The numeric keys, in Kalibr's (alphabetical) order; ``rostopic`` is the sixth key."""

KEY_BY_NAME: dict[str, KalibrKey] = {k.key: k for k in KEYS}
KEY_OF_TERM: dict[str, KalibrKey] = {k.term_id: k for k in KEYS if k.term_id is not None}
"""gyroreq term id → the Kalibr key that carries it."""

ROSTOPIC = "rostopic"
DEFAULT_ROSTOPIC = "/imu0"
ALL_KEYS: tuple[str, ...] = (*(k.key for k in KEYS), ROSTOPIC)

# names of the `other` entries of an imported datasheet (read back by kalibr_from_datasheet)
OTHER_ACCEL_RANDOM_WALK = "accelerometer bias random walk (Kalibr accelerometer_random_walk)"
OTHER_UPDATE_RATE = "update rate (Kalibr update_rate)"
OTHER_ROSTOPIC = "ROS topic (Kalibr rostopic)"


@dataclass(frozen=True)
class KalibrImu:
    """A Kalibr IMU configuration, values in SI (which are Kalibr's own units)."""

    accelerometer_noise_density: float
    accelerometer_random_walk: float
    gyroscope_noise_density: float
    gyroscope_random_walk: float
    update_rate: float
    rostopic: str = DEFAULT_ROSTOPIC
    file: str | None = field(default=None, compare=False)
    sha256: str | None = field(default=None, compare=False)
    ignored: tuple[str, ...] = field(default=(), compare=False)
    """Keys of the file that are not among the six (not imported)."""
    prefix: str = field(default="", compare=False)
    """``"imu0."`` when the block was nested under one IMU key."""

    def value(self, key: str) -> float:
        return float(getattr(self, key))

    def terms_si(self) -> dict[str, float]:
        """gyroreq term id → value in SI, for the three keys that are gyroreq terms."""
        return {k.term_id: self.value(k.key) for k in KEYS if k.term_id is not None}


# --------------------------------------------------------------------------- reading

def read_kalibr(source: str | os.PathLike[str] | Mapping[str, Any], *,
                file: str | None = None) -> KalibrImu:
    """Read and check a Kalibr ``imu.yaml`` (a path or an already parsed mapping).

    Raises :class:`InputError` (one line: the file, the line, the key and what was expected)
    for a file that is not YAML, lacks a key, or has a non-positive or non-numeric value.
    """
    raw, lines, file = load_source(source, file=file, what="Kalibr imu.yaml")
    where = file or "<input>"
    block, prefix = _imu_block(raw, lines, where)
    values: dict[str, float] = {}
    for key in KEYS:
        values[key.key] = _number(block, key, prefix, lines, where)
    topic = _rostopic(block, prefix, lines, where)
    ignored = tuple(prefix + str(k) for k in block if str(k) not in ALL_KEYS)
    digest = None
    if isinstance(source, (str, os.PathLike)):
        try:
            digest = hashlib.sha256(Path(source).read_bytes()).hexdigest()
        except OSError:
            digest = None
    return KalibrImu(**values, rostopic=topic, file=file, sha256=digest, ignored=ignored,
                     prefix=prefix)


def _imu_block(raw: dict[str, Any], lines: Mapping[str, int],
               where: str) -> tuple[dict[str, Any], str]:
    """The mapping holding the keys: the document, or its single ``imuN:`` block."""
    if any(k in raw for k in ALL_KEYS):
        return raw, ""
    nested = [str(k) for k, v in raw.items() if re.fullmatch(r"imu\d+", str(k)) and isinstance(v, dict)]
    if len(nested) == 1:
        return raw[nested[0]], f"{nested[0]}."
    if len(nested) > 1:
        raise InputError(f"several IMUs ({', '.join(nested)}); expected one Kalibr IMU per file",
                         file=where, field=nested[1], line=lines.get(nested[1]))
    first = KEYS[2]  # the gyroscope noise density: the key a reader looks for first
    raise InputError(f"missing key '{first.key}' and every other Kalibr IMU key; expected a "
                     f"Kalibr imu.yaml with {', '.join(ALL_KEYS)} (e.g. '{first.key}: "
                     f"{first.example}', {first.unit})", file=where, field=first.key,
                     line=lines.get(""))


def _number(block: Mapping[str, Any], key: KalibrKey, prefix: str, lines: Mapping[str, int],
            where: str) -> float:
    dotted = prefix + key.key
    if key.key not in block:
        raise InputError(f"missing key: Kalibr's {key.meaning} in {key.unit} is required, "
                         f"e.g. '{key.key}: {key.example}' ({WIKI_URL})", file=where,
                         field=dotted, line=lines.get(prefix.rstrip(".")))
    raw = block[key.key]
    line = lines.get(dotted)
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise InputError(f"expected a number in {key.unit} (Kalibr writes the bare number), got "
                         f"{show_value(raw)}", file=where, field=dotted, line=line)
    value = float(raw)
    if not value > 0:
        raise InputError(f"expected a positive number in {key.unit}, got {show_value(raw)} "
                         f"(a noise strength or rate is > 0)", file=where, field=dotted, line=line)
    try:
        return convert(f"{value!r} {key.unit}", key.dimension, field=dotted).value_si
    except InputError as err:  # out of the registry's range
        raise err.located(file=where, line=line) from None


def _rostopic(block: Mapping[str, Any], prefix: str, lines: Mapping[str, int], where: str) -> str:
    dotted = prefix + ROSTOPIC
    if ROSTOPIC not in block:
        raise InputError(f"missing key: Kalibr needs the IMU's ROS topic, e.g. "
                         f"'{ROSTOPIC}: {DEFAULT_ROSTOPIC}'", file=where, field=dotted,
                         line=lines.get(prefix.rstrip(".")))
    topic = block[ROSTOPIC]
    if not isinstance(topic, str) or not topic.strip():
        raise InputError(f"expected a ROS topic name such as '{DEFAULT_ROSTOPIC}', got "
                         f"{show_value(topic)}", file=where, field=dotted, line=lines.get(dotted))
    return topic


# --------------------------------------------------------------------------- to a datasheet

def datasheet_mapping(imu: KalibrImu, *, model: str | None = None, vendor: str = "Kalibr",
                      grade: str = "industrial", technology: str = "other") -> dict[str, Any]:
    """The gyroreq datasheet (a mapping in the ``gyroreq_datasheet: 1`` format) of ``imu``.

    A Kalibr file names no vendor, grade or technology: ``vendor`` defaults to ``Kalibr``
    (the source format, not a manufacturer), ``grade`` to ``industrial`` and ``technology``
    to ``other``; the notes say so. The terms are 1σ values (Kalibr's strengths are standard
    deviations).
    """
    name = Path(imu.file).name if imu.file else "imu.yaml"
    model = model or (Path(imu.file).stem if imu.file else "imu")
    ignored = f" Keys not imported: {', '.join(imu.ignored)}." if imu.ignored else ""
    notes = (f"Imported by `gyroreq import kalibr` from the Kalibr IMU configuration {name} "
             f"(Kalibr's continuous-time noise model, {WIKI_URL}). The file states no vendor, "
             f"grade or technology: vendor '{vendor}', grade '{grade}' and technology "
             f"'{technology}' were set by the importer. Kalibr's wiki advises inflating the "
             f"Allan-variance values for a calibration: a file tuned so is not the sensor's "
             f"datasheet.{ignored}")
    revision = (f"sha256 {imu.sha256[:16]} of the imported file (a Kalibr file carries no "
                f"revision)" if imu.sha256 else "not stated (a Kalibr file carries no revision)")
    sensors: dict[str, dict[str, Any]] = {"gyro": {}, "accel": {}}
    for key in KEYS:
        if key.term_id is None:
            continue
        group, term = key.term_id.split(".", 1)
        entry: dict[str, Any] = {
            "value": imu.value(key.key), "unit": key.unit, "sigma": 1,
            "as_published": f"{imu.prefix}{key.key}: {_yaml_float(imu.value(key.key))} "
                            f"({key.unit}, continuous-time)"}
        if key.term_id == "gyro.random_walk":
            entry["kind"] = "density_two_sided"
            entry["assumption"] = ("Kalibr's noise density is the strength σ_g of continuous-time "
                                   "white noise, E[n(t1)n(t2)] = σ_g²·δ(t1 − t2), discretised as "
                                   "σ_g/√Δt: the two-sided density, equal to the ARW N")
        sensors[group][term] = entry
    arw = KEY_BY_NAME["accelerometer_random_walk"]
    rate = KEY_BY_NAME["update_rate"]
    other = [
        {"name": OTHER_ACCEL_RANDOM_WALK,
         "as_published": f"{imu.prefix}{arw.key}: {_yaml_float(imu.accelerometer_random_walk)}",
         "value": imu.accelerometer_random_walk, "unit": arw.unit,
         "note": ("an accelerometer bias random walk (m/s^2.5): the alignment model has no such "
                  "term (its only bias random walk is the gyros' rate_random_walk); recorded, "
                  "not assessed")},
        {"name": OTHER_UPDATE_RATE,
         "as_published": f"{imu.prefix}{rate.key}: {_yaml_float(imu.update_rate)}",
         "value": imu.update_rate, "unit": rate.unit,
         "note": "the rate Kalibr discretises the densities at (σ_d = σ·√rate); not an error term"},
        {"name": OTHER_ROSTOPIC, "as_published": f"{imu.prefix}{ROSTOPIC}: {imu.rostopic}"},
    ]
    return {
        "gyroreq_datasheet": 1,
        "vendor": vendor,
        "model": model,
        "kind": "imu",
        "technology": technology,
        "grade": grade,
        "source": {"title": f"Kalibr IMU configuration {name}",
                   "url": imu.file or "<input>", "revision": revision,
                   "date": "not stated (a Kalibr file carries no date)"},
        "notes": notes,
        "sensors": sensors,
        "other": other,
    }


def datasheet_yaml(mapping: Mapping[str, Any], *, header: Sequence[str] = ()) -> str:
    """``mapping`` as datasheet YAML text, with ``header`` lines as comments on top."""
    import yaml

    body = yaml.safe_dump(dict(mapping), sort_keys=False, allow_unicode=True, width=100,
                          default_flow_style=False)
    return "".join(f"# {line}\n" if line else "#\n" for line in header) + body


def kalibr_from_datasheet(sheet: Datasheet, *, update_rate: float | None = None,
                          accelerometer_random_walk: float | None = None,
                          rostopic: str | None = None) -> KalibrImu:
    """A Kalibr configuration from a datasheet's 1σ terms (an imported one gives its file back).

    The accelerometer random walk, rate and topic come from the arguments, else from the
    datasheet's ``other`` entries an import recorded.
    """
    others = {o.name: o for o in sheet.other}

    def from_other(name: str, given: float | None) -> float | None:
        if given is not None:
            return given
        item = others.get(name)
        return None if item is None else item.value_si

    values = {tid: v.at_level(1.0) for tid, v in sheet.values.items()}
    topic = rostopic or (others[OTHER_ROSTOPIC].as_published.split(":", 1)[1].strip()
                         if OTHER_ROSTOPIC in others else DEFAULT_ROSTOPIC)
    return kalibr_from_terms(values, update_rate=from_other(OTHER_UPDATE_RATE, update_rate),
                             accelerometer_random_walk=from_other(OTHER_ACCEL_RANDOM_WALK,
                                                                  accelerometer_random_walk),
                             rostopic=topic, file=sheet.file, what="value")


# --------------------------------------------------------------------------- export

def kalibr_from_terms(values: Mapping[str, float], *, update_rate: float | None,
                      accelerometer_random_walk: float | None, rostopic: str = DEFAULT_ROSTOPIC,
                      file: str | None = None, what: str = "value") -> KalibrImu:
    """A Kalibr configuration from 1σ term values in SI (term id → value; NaN or absent: none).

    ``what`` names the values in messages ("value", "balanced tolerance"). Every Kalibr key
    needs a positive finite number: a term without one is an :class:`InputError` naming the
    spec's field ``sensors.TERM``; the rate and the accelerometer random walk (no gyroreq
    term) name the options ``--rate`` and ``--accel-random-walk``.
    """
    numbers: dict[str, float] = {}
    for key in KEYS:
        if key.term_id is not None:
            numbers[key.key] = _term_value(values.get(key.term_id, math.nan), key, file, what)
    if update_rate is None or not (math.isfinite(update_rate) and update_rate > 0):
        raise InputError("Kalibr's update_rate (the IMU rate its densities are discretised at) "
                         "is required; expected a positive rate such as --rate 200", field="--rate")
    if accelerometer_random_walk is None or not (math.isfinite(accelerometer_random_walk)
                                                 and accelerometer_random_walk > 0):
        raise InputError("Kalibr's accelerometer_random_walk has no gyroreq term, so it must be "
                         "given; expected a positive value such as --accel-random-walk "
                         "'4.33e-4 m/s^3/sqrt(Hz)'", field="--accel-random-walk")
    if not rostopic.strip():
        raise InputError(f"expected a ROS topic name such as '{DEFAULT_ROSTOPIC}'",
                         field="--rostopic")
    return KalibrImu(accelerometer_noise_density=numbers["accelerometer_noise_density"],
                     gyroscope_noise_density=numbers["gyroscope_noise_density"],
                     gyroscope_random_walk=numbers["gyroscope_random_walk"],
                     accelerometer_random_walk=float(accelerometer_random_walk),
                     update_rate=float(update_rate), rostopic=rostopic, file=file)


def _term_value(value: float, key: KalibrKey, file: str | None, what: str) -> float:
    tid = key.term_id
    assert tid is not None
    dotted = f"sensors.{tid}"
    if math.isnan(value):
        raise InputError(f"no {what} of {tid}: Kalibr's {key.key} needs one (give {tid} under "
                         f"sensors; a given optional term is also allocated)", file=file,
                         field=dotted)
    if math.isinf(value):
        raise InputError(f"the {what} of {tid} is unbounded (the azimuth does not depend on it); "
                         f"Kalibr's {key.key} needs a finite value", file=file, field=dotted)
    if not value > 0:
        raise InputError(f"the {what} of {tid} is {value:g}; Kalibr's {key.key} needs a positive "
                         f"noise strength (zero makes its covariance singular)", file=file,
                         field=dotted)
    return float(value)


def kalibr_yaml(imu: KalibrImu, *, header: Sequence[str] = ()) -> str:
    """The Kalibr ``imu.yaml`` text of ``imu``: Kalibr's six keys, each with its unit.

    Numbers are written so that YAML 1.1 (PyYAML, which Kalibr reads with) takes them as
    floats: a mantissa with a dot and a signed exponent (``1.0e-05``, never ``1e-05``).
    """
    origin = {k.key: (f" <- {k.term_id}" if k.term_id else "") for k in KEYS}
    origin["accelerometer_random_walk"] = " (no gyroreq term)"
    lines = [f"# {line}" if line else "#" for line in header]
    for key in KEYS:
        text = f"{key.key}: {_yaml_float(imu.value(key.key))}"
        lines.append(f"{text:<46}  # {key.unit}{origin[key.key]}")  # a comment needs a space before "#"
    lines.append(f"{ROSTOPIC}: {json.dumps(imu.rostopic)}")
    return "\n".join(lines) + "\n"


def _yaml_float(value: float) -> str:
    """The shortest round-trip text of a finite float that YAML 1.1 also reads as a float."""
    text = repr(float(value))
    if "e" in text:
        mantissa, exponent = text.split("e")
        if "." not in mantissa:
            mantissa += ".0"
        if exponent[0] not in "+-":
            exponent = "+" + exponent
        return f"{mantissa}e{exponent}"
    return text if "." in text else text + ".0"
