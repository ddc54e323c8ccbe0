"""A MATLAB ``imuSensor`` snippet of gyroreq values (balanced tolerances or a spec's sensors), and
its parser.

The snippet builds ``gyroparams`` and ``accelparams`` objects (Sensor Fusion and Tracking /
Navigation Toolbox) and an ``imuSensor('accel-gyro', ...)``, so an allocation drops into an
``imuSensor`` Monte Carlo. Properties and units as MathWorks documents them (gyroparams and
accelparams reference pages):

==================== ======================= ======================= ================================
property             gyroparams unit         accelparams unit        gyroreq term → value
==================== ======================= ======================= ================================
ConstantBias         rad/s                   m/s²                    ``*.bias_repeatability`` as is
NoiseDensity         (rad/s)/√Hz             (m/s²)/√Hz              ``gyro.random_walk`` N,
                                                                     ``accel.velocity_random_walk``
RandomWalk           (rad/s)·√Hz             (m/s²)·√Hz              ``gyro.rate_random_walk`` K
BiasInstability      rad/s                   m/s²                    ``*.in_run_bias`` δω, δτ as is
AxesMisalignment     %                       %                       ``*.misalignment``: 100·α
Resolution           (rad/s)/LSB             (m/s²)/LSB              ``*.quantization``: μ·fs, q·fs
AccelerationBias     (rad/s)/(m/s²)          (none)                  ``gyro.g_sensitivity`` as is
==================== ======================= ======================= ================================

How ``imuSensor`` uses them (MathWorks' ``IMUSensorSimulator.m``, shared/positioning,
© 2017–2023: ``setupBandwidth``, ``setStdDev*``, ``stepQuantizationModel``):

* **NoiseType.** With ``"double-sided"`` (the default) the bandwidth is fs/2, otherwise
  (``"single-sided"``) fs; the white-noise sample σ is NoiseDensity·√bandwidth and the
  random-walk increment σ is RandomWalk/√bandwidth. gyroreq's N is the two-sided density of
  a continuous white noise (sample σ = N·√fs, as Kalibr's σ/√Δt) and K the Wiener-process
  strength (increment σ = K/√fs). So the snippet sets ``NoiseType = "single-sided"`` and
  writes N and K as they are; with ``noise_type="double-sided"`` (MATLAB's default kept) it
  writes √2·N and K/√2 instead: both produce the same noise. (Releases older than the
  ``NoiseType`` property were not checked here.)
* **AxesMisalignment** is in percent: the gain matrix is AxesMisalignment/100; a scalar a
  sets (gyroparams page) every off-diagonal element (cross-axis coupling a/100) with 100 on the diagonal, so a
  small non-orthogonality α (rad) is 100·α. A constant scale-factor error has no property of
  its own: in releases where AxesMisalignment takes a 3×3 matrix, its diagonal 100·(1 + Δμ)
  carries it (written as a comment, not as a line: a scalar is accepted by every release).
* **Resolution** rounds the *rate* (or force) output to a multiple of itself, once per sample.
  A pulse value μ (an angle per pulse) read over one sample period 1/fs is a rate step μ·fs,
  so Resolution needs the sample rate (``sample_rate``); without it no Resolution is written.
* **BiasInstability** is the σ of the white noise that drives the ``BiasInstabilityCoefficients``
  filter (the code scales it by √(2/(fs·τc)) with τc = 2/fs, i.e. by 1). With a fractal
  filter of P poles, ``fractalcoef(P)``, the output is flicker noise out to τ ≈ P/fs whose
  Allan floor is 0.6643·BiasInstability (a public Allan-deviation check of the toolbox,
  R2026a, reproduces it within 0.3 %): BiasInstability is then the IEEE Std 952 coefficient
  B, which is what gyroreq takes δω to be (docs/model.md, "Units"). The default
  coefficients, ``fractalcoef()`` = 1/(1 − ½z⁻¹), have a memory of about two samples and form
  no flicker floor, so the snippet suggests ``fractalcoef(ceil(fs*T))`` in a comment (its
  cost per sample grows with fs·T). gyroreq's in-run law (by default a ramp 0 → δω over T)
  is not MATLAB's flicker process either way.
* **ConstantBias** and **AxesMisalignment** are deterministic: the snippet writes the 1σ
  values; a Monte Carlo draws them per run (e.g. ``gyro.ConstantBias = s*randn(1,3)``).

Values are 1σ and in SI; a term without a value (NaN or absent) is left at MATLAB's default
(0, ideal) with a comment; an unbounded tolerance is not written. The terms of no IMU sensor
(the turntable's ``indexing.*``) have no property: their values are written as comments. The
parser (:func:`parse_matlab_snippet`) reads such a snippet back (``name = value;`` lines),
undoing each conversion, so that a round trip returns the values.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from gyroreq.errors import InputError
from gyroreq.terms import GROUP_NOUNS, TERM_BY_ID, TERMS

NOISE_TYPES = ("single-sided", "double-sided")
SENSORS: dict[str, str] = {"gyro": "gyroparams", "accel": "accelparams"}
"""gyroreq group → the MATLAB variable's class (the variable is named like the group)."""


@dataclass(frozen=True)
class MatlabProperty:
    """A gyroreq term's MATLAB property: ``rule`` says how the SI value converts.

    ``as_is`` ×1, ``percent`` ×100, ``per_sample`` ×fs, ``density`` ×1 (single-sided) or ×√2
    (double-sided), ``walk`` ×1 or ×1/√2.
    """

    term_id: str
    name: str
    unit: str
    rule: str


PROPERTIES: tuple[MatlabProperty, ...] = (
    MatlabProperty("gyro.bias_repeatability", "ConstantBias", "rad/s", "as_is"),
    MatlabProperty("gyro.random_walk", "NoiseDensity", "(rad/s)/sqrt(Hz)", "density"),
    MatlabProperty("gyro.rate_random_walk", "RandomWalk", "(rad/s)*sqrt(Hz)", "walk"),
    MatlabProperty("gyro.in_run_bias", "BiasInstability", "rad/s", "as_is"),
    MatlabProperty("gyro.misalignment", "AxesMisalignment", "percent", "percent"),
    MatlabProperty("gyro.quantization", "Resolution", "(rad/s)/LSB", "per_sample"),
    MatlabProperty("gyro.g_sensitivity", "AccelerationBias", "(rad/s)/(m/s^2)", "as_is"),
    MatlabProperty("accel.bias_repeatability", "ConstantBias", "m/s^2", "as_is"),
    MatlabProperty("accel.velocity_random_walk", "NoiseDensity", "(m/s^2)/sqrt(Hz)", "density"),
    MatlabProperty("accel.in_run_bias", "BiasInstability", "m/s^2", "as_is"),
    MatlabProperty("accel.misalignment", "AxesMisalignment", "percent", "percent"),
    MatlabProperty("accel.quantization", "Resolution", "(m/s^2)/LSB", "per_sample"),
)
"""The terms the snippet writes, in the order it writes them; the scale factors have none."""

PROPERTY_OF_TERM: dict[str, MatlabProperty] = {p.term_id: p for p in PROPERTIES}
NOT_WRITTEN: tuple[str, ...] = ("gyro.scale_factor", "accel.scale_factor")
"""Terms without a gyroparams/accelparams property (see the module docstring)."""


def factor(prop: MatlabProperty, *, sample_rate: float | None, noise_type: str) -> float:
    """MATLAB value / gyroreq SI value for ``prop``."""
    if prop.rule == "as_is":
        return 1.0
    if prop.rule == "percent":
        return 100.0
    if prop.rule == "per_sample":
        if sample_rate is None:
            raise ValueError("Resolution needs the sample rate")
        return float(sample_rate)
    double = _noise_type(noise_type) == "double-sided"
    if prop.rule == "density":
        return math.sqrt(2.0) if double else 1.0
    if prop.rule == "walk":
        return 1.0 / math.sqrt(2.0) if double else 1.0
    raise ValueError(f"unknown rule {prop.rule!r}")


def _noise_type(noise_type: str) -> str:
    if noise_type not in NOISE_TYPES:
        raise ValueError(f"noise_type must be one of {NOISE_TYPES}, got {noise_type!r}")
    return noise_type


# --------------------------------------------------------------------------- writing

def matlab_snippet(values: Mapping[str, float], *, sample_rate: float | None = None,
                   noise_type: str = "single-sided", header: Sequence[str] = (),
                   what: str = "value", alignment_time: float | None = None) -> str:
    """The MATLAB snippet of ``values`` (term id → 1σ SI value; NaN or absent: none).

    ``sample_rate`` (Hz) sets ``fs``, the imuSensor's SampleRate and the Resolution lines;
    ``header`` lines go on top as comments; ``what`` names the values in comments ("balanced
    tolerance"); ``alignment_time`` (s) sizes the suggested fractal filter.
    """
    _noise_type(noise_type)
    if sample_rate is not None and not (math.isfinite(sample_rate) and sample_rate > 0):
        raise ValueError(f"sample_rate must be positive, got {sample_rate!r}")
    out = [f"% {line}" if line else "%" for line in header]
    out.append("% Units: MathWorks gyroparams/accelparams; values at 1 sigma, SI. ConstantBias and "
               "AxesMisalignment")
    out.append("% are deterministic in imuSensor: a Monte Carlo draws them per run, "
               "e.g. gyro.ConstantBias = s*randn(1,3).")
    if sample_rate is not None:
        out.append(f"fs = {_number(sample_rate)};  % Hz, imuSensor SampleRate (Resolution = pulse "
                   "value x fs)")
    for group, cls in SENSORS.items():
        out += ["", f"{group} = {cls};",
                f'{group}.NoiseType = "{noise_type}";  % sample sigma = NoiseDensity*sqrt('
                f'{"fs" if noise_type == "single-sided" else "fs/2"}): gyroreq densities are '
                f'two-sided{"" if noise_type == "single-sided" else ", written x sqrt(2)"}']
        for prop in PROPERTIES:
            if prop.term_id.startswith(group + "."):
                out += _property_lines(group, prop, values, sample_rate, noise_type, what)
        out += _scale_factor_lines(group, values, what)
        out += _flicker_lines(group, values, sample_rate, alignment_time)
    out += _other_group_lines(values, what)
    rate = "'SampleRate', fs, " if sample_rate is not None else ""
    out += ["", f"imu = imuSensor('accel-gyro', {rate}'Gyroscope', gyro, 'Accelerometer', accel);"]
    if sample_rate is None:
        out.append("% no sample rate given: imuSensor's default SampleRate (100 Hz); no Resolution "
                   "written")
    return "\n".join(out) + "\n"


def _property_lines(group: str, prop: MatlabProperty, values: Mapping[str, float],
                    sample_rate: float | None, noise_type: str, what: str) -> list[str]:
    value = float(values.get(prop.term_id, math.nan))
    target = f"{group}.{prop.name}"
    term = TERM_BY_ID[prop.term_id]
    origin = f"{prop.term_id} ({term.name} {term.symbol})"
    if math.isnan(value):
        return [f"% {target}: no {what} of {origin}; left at its default 0"]
    if math.isinf(value):
        return [f"% {target}: the {what} of {origin} is unbounded (the azimuth does not depend "
                f"on it); not written"]
    if prop.rule == "per_sample" and sample_rate is None:
        return [f"% {target}: {origin} = {_number(value)} {term.si_unit} needs the sample rate "
                f"(Resolution = pulse value x fs); not written"]
    scaled = value * factor(prop, sample_rate=sample_rate, noise_type=noise_type)
    how = {"percent": " = 100 x alpha", "per_sample": " = pulse value x fs",
           "density": "" if noise_type == "single-sided" else " = sqrt(2) x N",
           "walk": "" if noise_type == "single-sided" else " = K / sqrt(2)"}.get(prop.rule, "")
    return [f"{target} = {_number(scaled)};  % {prop.unit}{how} <- {origin}"]


def _scale_factor_lines(group: str, values: Mapping[str, float], what: str) -> list[str]:
    tid = f"{group}.scale_factor"
    value = float(values.get(tid, math.nan))
    if not math.isfinite(value):
        return []
    alpha = float(values.get(f"{group}.misalignment", 0.0))
    alpha = alpha if math.isfinite(alpha) else 0.0
    d, a = _number(100.0 * (1.0 + value)), _number(100.0 * alpha)
    return [f"% {tid} ({what} {_number(value)}): no {SENSORS[group]} property; where "
            f"AxesMisalignment takes a 3x3 matrix:",
            f"% {group}.AxesMisalignment = [{d} {a} {a}; {a} {d} {a}; {a} {a} {d}];"]


def _other_group_lines(values: Mapping[str, float], what: str) -> list[str]:
    """The values of terms outside the IMU's sensors (the turntable's ``indexing.*``): no
    gyroparams/accelparams property takes them, so they are said in comments, not dropped."""
    lines = []
    for term in TERMS:
        value = float(values.get(term.id, math.nan))
        if term.group in SENSORS or math.isnan(value):
            continue
        shown = "unbounded" if math.isinf(value) else f"{_number(value)} {term.si_unit}"
        owner = GROUP_NOUNS.get(term.group, term.group)
        lines.append(f"% {term.id} (the {owner}'s {term.name} {term.symbol}): {what} {shown}; "
                     f"no imuSensor property, not written")
    return ["", *lines] if lines else []


def _flicker_lines(group: str, values: Mapping[str, float], sample_rate: float | None,
                   alignment_time: float | None) -> list[str]:
    if not math.isfinite(float(values.get(f"{group}.in_run_bias", math.nan))):
        return []
    poles = ("ceil(fs*T)" if sample_rate is None or alignment_time is None
             else str(math.ceil(sample_rate * alignment_time)))
    return [f"% {group}.BiasInstabilityCoefficients = fractalcoef({poles});  % flicker out to "
            f"tau = T (the default filter forms no flicker floor)"]


def _number(value: float) -> str:
    """Shortest round-trip text of a finite float (valid MATLAB: 1e-08, 0.5, 200)."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


# --------------------------------------------------------------------------- parsing

_STATEMENT = re.compile(r"^\s*(?P<lhs>[A-Za-z]\w*(?:\.[A-Za-z]\w*)?)\s*=\s*(?P<rhs>[^;]*?)\s*;\s*$")
_NUMBER = re.compile(r"^[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?$")
_STRING = re.compile(r"""^(?:"(?P<dq>[^"]*)"|'(?P<sq>[^']*)')$""")


@dataclass(frozen=True)
class MatlabSnippet:
    """What a snippet sets: ``fs``, each object's class, properties and NoiseType."""

    sample_rate: float | None
    objects: dict[str, str]
    """variable → ``gyro`` or ``accel`` (from ``VAR = gyroparams;`` / ``accelparams``)."""
    properties: dict[tuple[str, str], float]
    """(group, property) → the number as written."""
    noise_types: dict[str, str]
    """group → NoiseType (MATLAB's default ``double-sided`` where the snippet sets none)."""
    file: str | None = None
    lines: dict[tuple[str, str], int] = field(default_factory=dict, repr=False)

    def terms_si(self) -> dict[str, float]:
        """gyroreq term id → 1σ SI value, for every property with a term; the inverse of
        :func:`matlab_snippet`. A Resolution without ``fs`` is an :class:`InputError`."""
        out: dict[str, float] = {}
        for prop in PROPERTIES:
            group = prop.term_id.split(".", 1)[0]
            key = (group, prop.name)
            if key not in self.properties:
                continue
            if prop.rule == "per_sample" and self.sample_rate is None:
                var = next((v for v, g in self.objects.items() if g == group), group)
                raise InputError("Resolution needs the sample rate: expected a line 'fs = 200;' "
                                 "(Hz)", file=self.file or "<input>", field=f"{var}.{prop.name}",
                                 line=self.lines.get(key))
            scale = factor(prop, sample_rate=self.sample_rate,
                           noise_type=self.noise_types.get(group, "double-sided"))
            out[prop.term_id] = self.properties[key] / scale
        return out


def parse_matlab_snippet(text: str, *, file: str | None = None) -> MatlabSnippet:
    """Read the ``name = value;`` lines of a snippet such as :func:`matlab_snippet` writes.

    Comments (``% ...``) and statements of another form (the ``imuSensor`` call) are
    skipped. ``fs = N;`` is the sample rate; ``VAR = gyroparams;`` or ``accelparams`` declares
    an object; ``VAR.Prop = NUMBER;`` sets a property (``NoiseType`` takes a string). A
    property of an undeclared variable, or a value that is not a plain number, is an
    :class:`InputError` naming the file, the line and ``VAR.Prop``.
    """
    where = file or "<input>"
    sample_rate: float | None = None
    objects: dict[str, str] = {}
    properties: dict[tuple[str, str], float] = {}
    noise_types: dict[str, str] = {}
    lines: dict[tuple[str, str], int] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        match = _STATEMENT.match(raw.split("%", 1)[0])
        if match is None:
            continue
        lhs, rhs = match["lhs"], match["rhs"]
        if "." not in lhs:
            if rhs in ("gyroparams", "gyroparams()", "accelparams", "accelparams()"):
                objects[lhs] = "gyro" if rhs.startswith("gyro") else "accel"
            elif lhs == "fs":
                sample_rate = _parse_number(rhs, where, number, "fs")
                if not sample_rate > 0:
                    raise InputError(f"expected a positive sample rate in Hz, got {rhs}",
                                     file=where, field="fs", line=number)
            continue
        var, name = lhs.split(".", 1)
        if var not in objects:
            raise InputError(f"'{var}' is not declared: expected '{var} = gyroparams;' or "
                             f"'{var} = accelparams;' before it", file=where, field=lhs, line=number)
        group = objects[var]
        if name == "NoiseType":
            string = _STRING.match(rhs)
            if string is None or (string["dq"] or string["sq"]) not in NOISE_TYPES:
                raise InputError(f'expected "single-sided" or "double-sided", got {rhs}',
                                 file=where, field=lhs, line=number)
            noise_types[group] = string["dq"] or string["sq"]
            continue
        properties[(group, name)] = _parse_number(rhs, where, number, lhs)
        lines[(group, name)] = number
    if not objects:
        raise InputError("no gyroparams or accelparams object: expected a line such as "
                         "'gyro = gyroparams;'", file=where)
    return MatlabSnippet(sample_rate=sample_rate, objects=objects, properties=properties,
                         noise_types=noise_types, file=file, lines=lines)


def _parse_number(rhs: str, where: str, line: int, name: str) -> float:
    if _NUMBER.match(rhs) is None:
        raise InputError(f"expected a plain number (as gyroreq writes it), got {rhs!r}",
                         file=where, field=name, line=line)
    value = float(rhs)
    if not math.isfinite(value):
        raise InputError(f"expected a finite number, got {rhs!r}", file=where, field=name,
                         line=line)
    return value
