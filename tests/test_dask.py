"""``--scheduler ADDRESS`` / ``--dask``: the independent units of work on a Dask cluster.

On a ``LocalCluster`` of two worker processes (so that the work items and results really
travel pickled) the documents of ``simulate`` (chunks of runs), ``sweep`` (points) and
``compare`` (candidates) equal those of the local run for the same seed, number for number.
An unreachable scheduler is one line and exit 2, quickly, before any work and without an
output file; without the extra the message says how to install it, and a plain run imports
neither dask nor distributed.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from conftest import ROOT

distributed = pytest.importorskip("distributed")

from gyroreq.analyses import executor as executor_module  # noqa: E402
from gyroreq.analyses.executor import DaskExecutor, LocalExecutor  # noqa: E402
from gyroreq.analyses.simulate import (  # noqa: E402
    ChunkTask,
    SimulationInputError,
    monte_carlo_terms,
    simulate_chunk,
    spec_levels,
)
from gyroreq.cli import main  # noqa: E402
from gyroreq.inputs.spec import load_spec  # noqa: E402
from gyroreq.model import ModelOptions  # noqa: E402

CYCLONE4 = ROOT / "specs" / "cyclone4.yaml"
NORTH_FINDER = ROOT / "specs" / "north-finder.yaml"
COMPARE_SPEC = ROOT / "specs" / "compare-45N.yaml"
UNREACHABLE = "tcp://127.0.0.1:1"
VOLATILE = ("run",)
"""Document keys that differ between any two runs (the elapsed time)."""


@pytest.fixture(scope="module")
def scheduler():
    """The address of a LocalCluster of two single-threaded worker processes."""
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0")
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def run_json(capsys, *args: str) -> tuple[int, dict]:
    code = main([*args, "--format", "json"])
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    for key in VOLATILE:
        doc.pop(key, None)
    return code, doc


@pytest.mark.parametrize(("spec", "extra"), [
    (CYCLONE4, ["--per-term"]),
    (NORTH_FINDER, ["--per-term"]),
])
def test_simulate_on_the_cluster_equals_the_local_run(scheduler, capsys, spec, extra):
    args = ["simulate", str(spec), "--runs", "150", "--rate", "5", "--seed", "3", *extra]
    local_code, local = run_json(capsys, *args)
    code, remote = run_json(capsys, *args, "--scheduler", scheduler)
    assert code == local_code
    assert remote["simulated"] == local["simulated"]  # mean, σ, 3σ, max, RMS, intervals
    assert remote["terms"] == local["terms"]          # each term alone, exactly
    assert remote["histogram"] == local["histogram"]
    assert remote == local


def test_monte_carlo_on_the_cluster_is_the_local_run_for_any_chunking(scheduler):
    spec = load_spec(CYCLONE4)
    levels, _ = spec_levels(spec)
    terms = ["gyro.random_walk", "gyro.quantization"]
    local, local_terms = monte_carlo_terms(spec.op, levels, 90, 7, 5.0, terms,
                                           options=spec.options, workers=2)
    with DaskExecutor(scheduler) as ex:
        remote, remote_terms = monte_carlo_terms(spec.op, levels, 90, 7, 5.0, terms,
                                                 options=spec.options, executor=ex,
                                                 chunk_bytes=8 * 1801 * 4)  # 4 runs a chunk
    np.testing.assert_array_equal(remote, local)
    for tid in terms:
        np.testing.assert_array_equal(remote_terms[tid], local_terms[tid])


def test_sweep_on_the_cluster_equals_the_local_run(scheduler, capsys):
    args = ["sweep", str(CYCLONE4), "--over", "site.latitude", "--from", "0 deg",
            "--to", "80 deg", "--steps", "9"]
    local_code, local = run_json(capsys, *args)
    code, remote = run_json(capsys, *args, "--scheduler", scheduler)
    assert (code, remote) == (local_code, local)


def test_sweep_reports_the_first_bad_point_from_the_cluster(scheduler, capsys):
    args = ["sweep", str(ROOT / "specs" / "single-axis.yaml"), "--over", "alignment.heading",
            "--from=0 deg", "--to=180 deg", "--steps", "5"]  # 90°: unobservable with one gyro
    local = main(args), capsys.readouterr().err
    remote = main([*args, "--scheduler", scheduler]), capsys.readouterr().err
    assert local[0] == 2 and "at 90 deg" in local[1]
    assert remote == local


def test_compare_on_the_cluster_equals_the_local_run(scheduler, capsys):
    local_code, local = run_json(capsys, "compare", str(COMPARE_SPEC))
    code, remote = run_json(capsys, "compare", str(COMPARE_SPEC), "--scheduler", scheduler)
    assert len(remote["candidates"]) > 3
    assert code == local_code  # the documents as text: NaN tolerances compare equal too
    assert json.dumps(remote, sort_keys=True) == json.dumps(local, sort_keys=True)


def test_compare_procedures_on_the_cluster_equals_the_local_run(scheduler, capsys):
    args = ("compare", str(ROOT / "specs" / "north-finder.yaml"), "catalogue:honeywell-hg9900",
            "catalogue:sensonor-stim300", "--procedures", "1,2,4")
    local_code, local = run_json(capsys, *args)
    code, remote = run_json(capsys, *args, "--scheduler", scheduler)
    assert code == local_code and len(remote["procedures"]["names"]) == 3
    assert json.dumps(remote, sort_keys=True) == json.dumps(local, sort_keys=True)


def test_a_work_items_error_comes_back_as_raised(scheduler):
    """SimulationInputError(message, field) does not pickle as cls(*args): it is rebuilt."""
    spec = load_spec(CYCLONE4)
    levels, _ = spec_levels(spec)
    task = ChunkTask(spec.op, levels, 0, 0, 2, 1e-3, ModelOptions())  # < 2 samples in 360 s
    with pytest.raises(SimulationInputError) as local:
        list(LocalExecutor().map(simulate_chunk, [task]))
    with DaskExecutor(scheduler) as ex, pytest.raises(SimulationInputError) as remote:
        list(ex.map(simulate_chunk, [task]))
    assert local.value.field == "rate"
    assert (str(remote.value), remote.value.field) == (str(local.value), local.value.field)


def test_dask_flag_starts_a_local_cluster(capsys):
    args = ["sweep", str(CYCLONE4), "--over", "alignment.time", "--from", "1 min",
            "--to", "10 min", "--steps", "4"]
    local_code, local = run_json(capsys, *args)
    code, remote = run_json(capsys, *args, "--dask")
    assert (code, remote) == (local_code, local)


@pytest.mark.parametrize("command", [
    ["simulate", str(CYCLONE4), "--runs", "20", "--rate", "5"],
    ["sweep", str(CYCLONE4), "--over", "site.latitude", "--from", "0 deg", "--to", "60 deg"],
    ["compare", str(COMPARE_SPEC)],
])
def test_an_unreachable_scheduler_is_one_line_and_exit_2(monkeypatch, tmp_path, capsys, command):
    monkeypatch.setattr(executor_module, "CONNECT_TIMEOUT_S", 1.0)
    out = tmp_path / "out.json"
    start = time.perf_counter()
    code = main([*command, "--scheduler", UNREACHABLE, "-o", str(out)])
    elapsed = time.perf_counter() - start
    captured = capsys.readouterr()
    assert code == 2
    assert captured.err.count("\n") == 1 and captured.err.startswith("gyroreq: --scheduler ")
    assert UNREACHABLE in captured.err and "Traceback" not in captured.err
    assert not out.exists() and captured.out == ""
    assert elapsed < 8.0


@pytest.mark.parametrize("address", ["scheduler", "http://127.0.0.1:8786"])
def test_a_malformed_address_is_one_line_and_exit_2(capsys, address):
    code = main(["sweep", str(CYCLONE4), "--over", "site.latitude", "--from", "0 deg", "--to",
                 "1 deg", "--scheduler", address])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and f"--scheduler {address}: " in err


def test_the_missing_extra_is_one_line_and_exit_2(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # `import distributed` fails
    code = main(["simulate", str(CYCLONE4), "--runs", "5", "--rate", "5", "--scheduler",
                 "tcp://scheduler:8786"])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.err == "gyroreq: --scheduler needs the dask extra: pip install 'gyroreq[dask]'\n"
    assert captured.out == ""


def test_scheduler_and_dask_are_exclusive(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["sweep", str(CYCLONE4), "--over", "site.latitude", "--from", "0 deg", "--to",
              "1 deg", "--dask", "--scheduler", UNREACHABLE])
    assert exit_.value.code == 2 and "not allowed with" in capsys.readouterr().err


HIDE_DASK = """
import importlib.machinery, sys

class NoDask(importlib.machinery.PathFinder):
    '''The environment without the extra: dask and distributed cannot be found.'''
    @classmethod
    def find_spec(cls, name, path=None, target=None):
        if name.split(".")[0] in ("dask", "distributed"):
            return None
        return super().find_spec(name, path, target)

sys.meta_path[:] = [NoDask if f is importlib.machinery.PathFinder else f for f in sys.meta_path]
"""

PLAIN_RUNS = """
import sys
from gyroreq.cli import main
codes = [main(["simulate", {spec!r}, "--runs", "20", "--rate", "5", "--per-term", "-o", {sim!r}]),
         main(["report", {spec!r}, "-o", {report!r}]),
         main(["sweep", {spec!r}, "--over", "site.latitude", "--from", "0 deg", "--to", "60 deg",
               "-o", {sweep!r}])]
print(codes, sorted(m for m in sys.modules if m.split(".")[0] in ("dask", "distributed")))
"""


@pytest.mark.parametrize("hidden", [True, False], ids=["without-the-extra", "with-the-extra"])
def test_a_plain_run_imports_no_dask(tmp_path, hidden):
    """Without the extra, simulate, report and sweep run and nothing imports dask. With the
    extra installed, gyroreq still imports neither (pint, a dependency, imports ``dask`` itself
    when it is installed, for its own dask integration; never ``distributed``)."""
    code = PLAIN_RUNS.format(spec=str(CYCLONE4), sim=str(tmp_path / "sim.json"),
                             report=str(tmp_path / "report.md"), sweep=str(tmp_path / "sweep.md"))
    if hidden:
        code = HIDE_DASK + code
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr
    codes, modules = proc.stdout.strip().split("] ", 1)
    assert codes.startswith("[") and all(c.strip() in ("0", "1") for c in codes[1:].split(","))
    loaded = eval(modules)  # a list of module names
    if hidden:
        assert loaded == []
    else:
        assert not any(m.split(".")[0] == "distributed" for m in loaded)
