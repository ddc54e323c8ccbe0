"""What a Monte Carlo run will hold in memory, checked before any work.

The estimates are upper bounds of the arrays the runs keep, from their shapes
(:mod:`gyroreq.analyses.simulate`, :mod:`gyroreq.analyses.noise_study`); a run whose
estimate exceeds :func:`memory_budget` is refused with one line naming the option to lower,
instead of swapping or ending in a MemoryError half-way.
"""

from __future__ import annotations

import os

from gyroreq.errors import InputError

BUDGET_FRACTION = 0.5
"""The share of the machine's physical memory one run may plan to use."""

MAX_WORKERS = 256
"""More threads than this only add overhead (and each holds a chunk of work arrays)."""

CHUNK_ARRAYS = 12
"""Work arrays of one chunk's size a worker holds at once (draws, signals, sums)."""

KEPT_COPIES = 4
"""Copies of the (terms × runs) result array the statistics make (sorting, quantiles)."""


def memory_budget() -> int:
    """Bytes a run may plan to use: :data:`BUDGET_FRACTION` of the physical memory."""
    try:
        total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # not POSIX: assume a small machine
        total = 4 * 1024**3
    return int(BUDGET_FRACTION * total)


def monte_carlo_bytes(runs: int, samples: int, series: int, workers: int,
                      chunk_bytes: int) -> tuple[int, int]:
    """(bytes the results take, bytes the workers take) of a Monte Carlo run.

    Results: ``series`` (1 + the terms simulated alone) float64 per run, times
    :data:`KEPT_COPIES`. Workers: each holds :data:`CHUNK_ARRAYS` arrays of one chunk, a
    chunk being ``chunk_bytes`` or, when one run is longer, one run of ``samples`` float64.
    """
    results = KEPT_COPIES * 8 * series * runs
    chunk = max(chunk_bytes, 8 * (samples + 1))
    return results, workers * CHUNK_ARRAYS * chunk


def check_monte_carlo(runs: int, samples: int, series: int, workers: int,
                      chunk_bytes: int, budget: int | None = None) -> None:
    """Refuse a run that would not fit: :class:`InputError` naming ``--workers`` (too many),
    ``--runs`` (the results dominate) or ``--rate`` (one run's samples dominate)."""
    if workers > MAX_WORKERS:
        raise InputError(f"expected at most {MAX_WORKERS} workers, got {workers}", field="--workers")
    budget = memory_budget() if budget is None else budget
    results, work = monte_carlo_bytes(runs, samples, series, workers, chunk_bytes)
    if results + work <= budget:
        return
    need = f"about {_gib(results + work)} GiB, more than the {_gib(budget)} GiB this machine allows"
    if results >= work:
        most = max(1, (budget - work) // (KEPT_COPIES * 8 * series))
        raise InputError(f"{runs} runs need {need}; expected at most {most} runs "
                         "(or fewer terms simulated alone)", field="--runs")
    if 8 * (samples + 1) > chunk_bytes:
        raise InputError(f"{samples} samples per run on {workers} workers need {need}; expected a "
                         "lower rate or fewer workers", field="--rate")
    raise InputError(f"{workers} workers need {need}; expected fewer workers", field="--workers")


def check_noise_study(records: int, outputs: int, samples: int, chunk: int, methods: int,
                      budget: int | None = None) -> None:
    """Refuse a noise study that would not fit: its A(t) series are ``records`` × ``outputs``
    × 3 axes per method (kept twice), plus ``chunk`` records of ``samples`` increments and
    their running sums."""
    budget = memory_budget() if budget is None else budget
    need = 8 * (2 * methods * records * outputs * 3 + CHUNK_ARRAYS * chunk * (samples + 1))
    if need > budget:
        per_record = 8 * 2 * methods * outputs * 3
        most = max(2, (budget - 8 * CHUNK_ARRAYS * chunk * (samples + 1)) // per_record)
        raise InputError(f"{records} records need about {_gib(need)} GiB, more than the "
                         f"{_gib(budget)} GiB this machine allows; expected at most {most} records",
                         field="--noise-records")


def _gib(n: int) -> str:
    return f"{n / 1024**3:.3g}"
