"""Tasks on a Dask cluster (:mod:`cmsgen.runtime.cluster`): what is asked is where it runs,
results equal the serial run's, and errors, warnings and lost workers reach the caller.

The 2-process local cluster is the session's (``two_workers``, tests/conftest.py); one test
runs a ``dask scheduler`` and two ``dask worker`` processes of its own on localhost.
"""

from __future__ import annotations

import json
import operator
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from cmsgen import api
from cmsgen.cli.main import main
from cmsgen.errors import ClusterError, InputError
from cmsgen.runtime import cluster, threads
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.runtime.options import ENV, parse_workers, resolve_scheduler

from structures import MODELS, arm_on_beam, arm_with_payload

PLATFORM = MODELS / "platform_with_panels.toml"     # two distinct components, four panels
#: Same functions on the same numbers wherever they run; only the BLAS threads of dense work
#: of order >= LARGE_DENSE may differ (their partitioning of a sum: a few ulps), so 1e-12.
RTOL = 1e-12


@pytest.mark.parametrize(("value", "want"), [(None, None), ("1", 1), (2, 2), (" 3 ", 3)],
                         ids=["auto", "one", "int", "spaces"])
def test_parse_workers(value, want):
    assert parse_workers(value) == want


@pytest.mark.parametrize("value", ["0", "-1", "two", "1.5", ""], ids=["zero", "negative",
                                                                      "word", "float", "empty"])
def test_parse_workers_refuses(value):
    with pytest.raises(InputError, match=r"^--workers: must be an integer >= 1"):
        parse_workers(value, "--workers")


@pytest.mark.parametrize(("option", "env", "want"), [
    (None, {}, None), (None, {ENV: "tcp://h:1"}, "tcp://h:1"),
    ("tcp://a:2", {ENV: "tcp://h:1"}, "tcp://a:2"), ("  ", {}, None)],
    ids=["none", "environment", "option-beats-environment", "blank"])
def test_resolve_scheduler(option, env, want):
    assert resolve_scheduler(option, env) == want


BIG = cluster.AUTO_WORK


@pytest.mark.parametrize(("workers", "work", "want"), [
    (1, [BIG] * 8, 0), (2, [0.0], 2), (None, [BIG - 1, BIG - 1], 0), (None, [1e12], 0),
    (None, [1e12, BIG / 2, BIG / 2 - 1], 0)],
    ids=["one-is-here", "two-always", "auto-small", "auto-one-task",
         "auto-one-large-and-small-ones"])
def test_where_a_map_runs(workers, work, want):
    assert Runner(workers)._wants_cluster(work) == want


def test_auto_large_work_uses_the_cores():
    # all but the largest task reach AUTO_WORK: one process per core (at most one per task)
    want = threads.cores() if threads.cores() >= 2 else 0
    assert Runner()._wants_cluster([BIG / 2] * (threads.cores() + 2)) == want
    assert Runner()._wants_cluster([BIG, BIG]) == (2 if threads.cores() >= 2 else 0)


def test_workers_and_scheduler_together_refused():
    with pytest.raises(InputError, match=r"^workers: give a worker count or a scheduler"):
        with open_runner(2, "tcp://127.0.0.1:1"):
            pass


def test_workers_given_ignore_the_environment(monkeypatch):
    monkeypatch.setenv(ENV, "tcp://127.0.0.1:1")
    with open_runner(1) as run:
        assert run.scheduler is None and run.map(abs, [-2]) == [2] and not run.distributed


def test_unreachable_scheduler_is_bad_input(tmp_path, capsys):
    # Port 1 on localhost: nothing listens (connection refused at once).
    argv = ["eig", str(PLATFORM), "--modes", "4", "--scheduler", "tcp://127.0.0.1:1"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("cmsgen: error: --scheduler: cannot reach the Dask scheduler")
    assert err.count("\n") == 1


def test_a_scheduler_from_the_environment_is_named_in_errors(monkeypatch):
    monkeypatch.setenv(ENV, "tcp://nohost")
    with pytest.raises(InputError, match=r"^CMSGEN_SCHEDULER: 'tcp://nohost' is not of"):
        with open_runner() as run:
            run.map(abs, [1])


def test_tasks_run_in_order_on_two_processes(two_workers):
    pids = two_workers.map(operator.call, [os.getpid] * 8)
    assert two_workers.distributed and os.getpid() not in pids
    assert two_workers.map(pow, list(range(10)), shared=(3,)) == [3 ** k for k in range(10)]


def test_workers_share_the_cores(two_workers):
    counts = two_workers.map(operator.call, [threads.count] * 2)
    assert counts == [max(1, threads.cores() // 2)] * 2


def test_workers_start_with_glibc_default_malloc_and_their_blas_threads(two_workers):
    """Dask's MALLOC_TRIM_THRESHOLD_ (which freezes glibc's mmap threshold: every large
    array mapped and zeroed anew) is not in a local worker's environment; its BLAS pools
    are sized to its share of the cores when the libraries load."""
    env = two_workers.map(os.environ.get, ["MALLOC_TRIM_THRESHOLD_", "OPENBLAS_NUM_THREADS"])
    assert env == [None, str(max(1, threads.cores() // 2))]


def test_a_task_error_is_raised_as_it_was(two_workers):
    with pytest.raises(InputError) as err:
        two_workers.map(parse_workers, ["0"])
    assert err.value.key == "workers" and "got '0'" in err.value.message


def test_a_task_warning_is_reissued_here(two_workers):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        two_workers.map(warnings.warn, ["from a worker"])
    assert [str(w.message) for w in seen] == ["from a worker"]


def test_a_lost_worker_is_a_cluster_error(two_workers):
    with pytest.raises(ClusterError, match="a Dask worker was lost"):
        two_workers.map(os._exit, [3])
    assert two_workers.map(abs, [-1, -2]) == [1, 2]   # its nanny started a new one


def test_sweep_on_two_workers_equals_serial(two_workers):
    args = (PLATFORM, "panel_left", "y", "0:150:10", 10)      # 16 angles: 2 tasks
    serial = api.sweep(*args, workers=1)
    np.testing.assert_allclose(api.sweep(*args, workers=two_workers).cms_hz, serial.cms_hz,
                               rtol=RTOL, atol=0)


def test_frf_on_two_workers_equals_serial(two_workers):
    args = (PLATFORM, ["panel_left:25:uz"], ["panel_left:25:uz", "platform:1:ux"], 0.1, 6.0,
            20)
    serial = api.frf(*args, compare_fe=True, workers=1)
    para = api.frf(*args, compare_fe=True, workers=two_workers)
    for a, b in ((para.values, serial.values), (para.fe_values, serial.fe_values)):
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=0)


def test_component_modes_on_two_workers_equal_serial(two_workers):
    serial = api.component_modes(PLATFORM, "platform", workers=1)
    para = api.component_modes(PLATFORM, "platform", workers=two_workers)
    assert list(para.sets) == list(serial.sets)
    for name in serial.sets:
        np.testing.assert_allclose(para.sets[name], serial.sets[name], rtol=RTOL, atol=0)


def test_criterion_on_two_workers_equals_serial(two_workers):
    """The criterion's component spectra as tasks (each worker builds the component it
    solves): the same spectra, classes and ratios."""
    serial = api.criterion(PLATFORM, 6, workers=1)
    para = api.criterion(PLATFORM, 6, workers=two_workers)
    assert [c.level for c in para] == [c.level for c in serial]
    for a, b in zip(para, serial, strict=True):
        np.testing.assert_allclose(a.loaded_spectrum_hz, b.loaded_spectrum_hz, rtol=RTOL)
        for name in b.appendage_spectra_hz:
            np.testing.assert_allclose(a.appendage_spectra_hz[name],
                                       b.appendage_spectra_hz[name], rtol=RTOL)
        assert a.ratio == pytest.approx(b.ratio, rel=RTOL)


def _dask(*args: str) -> list[str]:
    exe = Path(sys.executable).with_name("dask")
    return [str(exe), *args] if exe.exists() else [sys.executable, "-m", "dask", *args]


def _stop(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def test_cli_on_a_scheduler_and_two_worker_processes(tmp_path, capsys):
    info = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "cwd": tmp_path}
    procs = [subprocess.Popen(_dask("scheduler", "--host", "127.0.0.1", "--port", "0",
                                    "--no-dashboard", "--scheduler-file", str(info)), **quiet)]
    try:
        while not info.exists():                  # written once the scheduler listens
            assert procs[0].poll() is None, "dask scheduler ended"
            time.sleep(0.05)
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")   # the port it chose, free at random
        procs += [subprocess.Popen(_dask("worker", address, "--nthreads", "1",
                                         "--no-dashboard"), **quiet)
                  for _ in range(2)]
        assert main(["eig", str(PLATFORM), "--modes", "12", "--json", "--scheduler",
                     address]) == 0
        out = capsys.readouterr()
        # nothing from Dask; cmsgen's own warnings only (the bundled panels' split root)
        assert [ln for ln in out.err.splitlines()
                if not ln.startswith("cmsgen: warning: ")] == []
        remote = json.loads(out.out)
        serial = api.eig(PLATFORM, 12, workers=1)
        np.testing.assert_allclose(remote["cms_hz"], serial.cms_hz, rtol=RTOL, atol=0)
        assert remote["reductions"] == {"done": 2, "reused": 3}
    finally:
        _stop(procs[1:])
        _stop(procs[:1])


def test_state_space_on_two_workers_equals_serial(two_workers):
    args = (PLATFORM, ["panel_left:25:uz"], ["panel_left:25:uz:velocity"])
    serial = api.state_space(*args, workers=1).system
    para = api.state_space(*args, workers=two_workers).system
    for name in "ABCD":
        a, b = np.asarray(getattr(para, name)), np.asarray(getattr(serial, name))
        np.testing.assert_allclose(a, b, rtol=0, atol=RTOL * max(np.abs(b).max(), 1e-300))


def test_a_script_without_a_main_guard_is_told_why(tmp_path) -> None:
    """Workers are started by multiprocessing's spawn, which re-runs an unguarded script: the
    cluster cannot start, and the error says what to do (not Dask's bare RuntimeError)."""
    script = tmp_path / "unguarded.py"
    script.write_text("from cmsgen.runtime.cluster import Runner\n"
                      "with Runner(workers=2) as run:\n"
                      "    run.map(abs, [-1])\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode != 0
    last = out.stderr.strip().splitlines()[-1]
    assert last.startswith("cmsgen.errors.ClusterError: cannot start a local Dask cluster")
    assert 'if __name__ == "__main__":' in last


def test_sweep_recomputing_a_mode_set_on_two_workers_equals_serial(two_workers):
    """A loaded parent's set depends on the arm's orientation: each of the 2 tasks builds the
    parent's component on its worker and recomputes the set at each of its angles."""
    s = arm_on_beam("loaded")
    args = (s, "a1", "z", "0:80:10", 8)                        # 9 angles: 2 tasks
    serial = api.sweep(*args, workers=1)
    para = api.sweep(*args, workers=two_workers)
    assert para.recomputed == serial.recomputed == ("base",)
    np.testing.assert_allclose(para.cms_hz, serial.cms_hz, rtol=RTOL, atol=0)


def test_export_component_on_two_workers_equals_serial(two_workers, tmp_path):
    """A payload with ``in_modes = false``: the reductions on workers leave it out of the
    arm's modes as the one in this process does, so the exported K_r, M_r are the same (they
    were not: 119.56 Hz against 115.79 Hz on the fault-finder's t4p)."""
    import scipy.io

    from cmsgen.api.export_component import export_component
    from cmsgen.model.loader import parse_structure

    s = parse_structure(arm_with_payload(False), tmp_path)
    out = {}
    for name, workers in (("serial", 1), ("para", two_workers)):
        export_component(s, "arm", tmp_path / name, workers=workers)
        out[name] = [scipy.io.mmread(tmp_path / name / f"arm_{m}.mtx").toarray()
                     for m in ("K", "M")]
    for a, b in zip(out["para"], out["serial"], strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=RTOL * np.abs(b).max())
