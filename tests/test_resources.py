"""simulate's options are bounded by what memory allows: a run that would not fit is one line
naming the option, exit 2, before any work; and the work queue never holds more than a few
chunks, however many runs are asked for."""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence

import pytest
from conftest import ROOT, one_line

from gyroreq.analyses.executor import LocalExecutor
from gyroreq.analyses.resources import (
    CHUNK_ARRAYS,
    KEPT_COPIES,
    MAX_WORKERS,
    check_monte_carlo,
    check_noise_study,
    memory_budget,
)
from gyroreq.cli import main
from gyroreq.errors import InputError

SPEC = str(ROOT / "specs" / "cyclone4.yaml")
GIB = 1024**3


def test_the_estimate_is_the_arrays_the_run_keeps():
    # 10^6 runs, 17 series (all terms + 16 alone): 4 copies × 8 B × 17 × 10^6 = 544 MB of
    # results; 4 workers × 12 arrays × max(2 MiB, one 36001-sample run)
    runs, series, workers, samples, chunk = 10**6, 17, 4, 36_000, 2 * 1024 * 1024
    results = KEPT_COPIES * 8 * series * runs
    work = workers * CHUNK_ARRAYS * max(chunk, 8 * (samples + 1))
    check_monte_carlo(runs, samples, series, workers, chunk, budget=results + work)  # fits exactly
    with pytest.raises(InputError) as err:
        check_monte_carlo(runs, samples, series, workers, chunk, budget=results + work - 1)
    assert err.value.field == "--runs"
    most = (results + work - 1 - work) // (KEPT_COPIES * 8 * series)
    assert f"expected at most {most} runs" in err.value.message


def test_long_runs_name_the_rate_and_many_workers_name_the_workers():
    with pytest.raises(InputError) as err:
        check_monte_carlo(2, 18_000_000, 1, 200, 2 * 1024 * 1024, budget=GIB)
    assert err.value.field == "--rate"
    with pytest.raises(InputError) as err:
        check_monte_carlo(10, 100, 1, 200, 2 * 1024 * 1024, budget=GIB)
    assert err.value.field == "--workers"
    with pytest.raises(InputError) as err:
        check_monte_carlo(10, 100, 1, MAX_WORKERS + 1, 1024)
    assert err.value.field == "--workers"


def test_the_noise_study_is_bounded_by_its_records():
    with pytest.raises(InputError) as err:
        check_noise_study(10**7, 2001, 400_001, 4, 5, budget=GIB)
    assert err.value.field == "--noise-records"
    check_noise_study(32, 2001, 400_001, 4, 5, budget=GIB)  # the paper's study fits in 1 GiB


def test_the_budget_is_half_the_machine():
    import os

    total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    assert memory_budget() == int(0.5 * total)


@pytest.mark.parametrize(("args", "option"), [
    (["--runs", str(10**11)], "--runs"),
    (["--runs", str(10**9), "--per-term"], "--runs"),
    (["--workers", "100000", "--runs", "10"], "--workers"),
    (["--workers", "200", "--rate", "50000", "--runs", "2"], "--rate"),
    (["--noise-study", "--noise-records", str(10**8), "--runs", "10"], "--noise-records"),
])
def test_a_run_too_large_is_refused_before_any_work(tmp_path, capsys, args, option):
    out = tmp_path / "sim.json"
    start = time.perf_counter()
    assert main(["simulate", SPEC, *args, "--no-progress", "-o", str(out)]) == 2
    assert time.perf_counter() - start < 10  # refused, not attempted
    line = one_line(capsys)
    assert line.startswith(f"gyroreq: {option}:") and "expected" in line
    assert list(tmp_path.iterdir()) == []


class CountingItems(Sequence[int]):
    """A lazy sequence of n items that records how far ahead of the consumer it was read."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.fetched = 0
        self.lock = threading.Lock()

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(self.n))]
        if not 0 <= index < self.n:
            raise IndexError(index)
        with self.lock:
            self.fetched = max(self.fetched, index + 1)
        return index


def test_the_local_pool_holds_a_bounded_number_of_items():
    items = CountingItems(100_000)
    workers = 3
    ahead = 0
    for consumed, value in enumerate(LocalExecutor(workers).map(lambda i: i * 2, items), start=1):
        assert value == 2 * (consumed - 1)  # in order
        ahead = max(ahead, items.fetched - consumed)
    assert consumed == 100_000
    assert ahead <= LocalExecutor.IN_FLIGHT * workers
