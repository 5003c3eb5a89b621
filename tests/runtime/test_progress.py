"""Progress display: on standard error only when it is a terminal, silenced by --quiet, and
off in the library API."""

from __future__ import annotations

import fcntl
import json
import os
import pty
import struct
import subprocess
import sys
import termios
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from cmsgen.runtime import progress

MODEL = Path(__file__).parents[2] / "models" / "platform_with_panels.toml"
SWEEP = ["sweep", str(MODEL), "--attach", "panel_left", "--axis", "x", "--angles", "0:90:45",
         "--modes", "8", "--json"]
FRF = ["frf", str(MODEL), "--force", "panel_left:25:uz", "--response", "platform:41:uz",
       "--fmin", "0.1", "--fmax", "2", "--points", "20", "--compare-fe", "--threads", "1", "--json"]


def _run(args: list[str], tty: bool) -> tuple[int, str, str]:
    """Run cmsgen with standard error on a pseudo-terminal (``tty``) or a pipe."""
    cmd = [sys.executable, "-m", "cmsgen.cli.main", *args]
    if not tty:
        r = subprocess.run(cmd, capture_output=True, text=True)
        return r.returncode, r.stdout, r.stderr
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 100 columns
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=slave, text=True)
    os.close(slave)
    err = b""
    while True:                  # read the terminal until the child closes it
        try:
            chunk = os.read(master, 4096)
        except OSError:          # EIO: no writer left
            break
        if not chunk:
            break
        err += chunk
    out = proc.stdout.read()
    proc.stdout.close()
    os.close(master)
    return proc.wait(), out, err.decode(errors="replace")


def _besides_warnings(err: str) -> list[str]:
    """Standard-error lines other than cmsgen's warnings (the bundled model's panels keep
    12 normal modes, the thesis's count, which ends inside a repeated root: warned)."""
    return [ln for ln in err.splitlines() if not ln.startswith("cmsgen: warning: ")]


@pytest.mark.parametrize("args, shown", [
    (SWEEP, ("component reductions", "sweep angles")),
    (FRF, ("component reductions", "global FE assembly", "FE frequencies")),
], ids=["sweep", "frf"])
def test_progress_on_a_terminal_only(args, shown):
    # the three runs are independent processes: started together, checked in turn
    cases = ((args, True), ([*args, "--quiet"], True), (args, False))
    with ThreadPoolExecutor(len(cases)) as pool:
        runs = [pool.submit(_run, a, tty) for a, tty in cases]
        (code, out, err), (code_q, out_q, err_q), (code_p, out_p, err_p) = \
            [r.result() for r in runs]
    assert code == 0, err
    assert all(s in err for s in shown), err
    assert code_q == 0 and _besides_warnings(err_q) == []
    assert _results(out_q) == _results(out)      # the display does not change the results
    assert code_p == 0 and _besides_warnings(err_p) == [] and _results(out_p) == _results(out)


def _results(stdout: str) -> dict:
    return {k: v for k, v in json.loads(stdout).items() if k != "timing_s"}


def test_library_is_silent_by_default(capsys):
    assert not progress.enabled()
    assert list(progress.progress(range(3), "x")) == [0, 1, 2]
    with progress.stage("a stage"):
        pass
    assert capsys.readouterr() == ("", "")


def test_enable_needs_a_terminal(monkeypatch):
    monkeypatch.setattr(sys, "stderr", open(os.devnull, "w"))
    try:
        assert progress.enable(True) is False and not progress.enabled()
    finally:
        sys.stderr.close()
        progress.enable(False)
