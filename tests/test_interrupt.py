"""Ctrl-C that no library can lose (:mod:`cmsgen.interrupt`): the interrupt is recorded as
well as raised, so a library that swallows it or turns it into another exception cannot make
an interrupted command exit 0, print its results or rename its output into place."""

from __future__ import annotations

import io
import os
import signal

import pytest

from cmsgen import interrupt
from cmsgen.cli import main as cli
from cmsgen.tempfiles import atomic_write


def _ctrl_c_swallowed() -> None:
    """SIGINT to this process, its KeyboardInterrupt caught and dropped (as a library that
    checks for signals and clears the error does)."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):         # the handler runs between bytecodes, in this thread
            pass
    except KeyboardInterrupt:
        pass


def test_a_swallowed_interrupt_is_still_known():
    with interrupt.watch():
        assert not interrupt.interrupted()
        _ctrl_c_swallowed()
        assert interrupt.interrupted()
        with pytest.raises(KeyboardInterrupt):
            interrupt.check()
        with pytest.raises(KeyboardInterrupt):
            interrupt.GuardedStream(io.StringIO()).write("results")
    assert not interrupt.interrupted()               # outside watch(): nothing recorded
    interrupt.check()


def test_a_deferred_interrupt_is_raised_as_the_block_ends():
    reached = []
    with interrupt.watch(), pytest.raises(KeyboardInterrupt):
        with interrupt.deferred():
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):
                pass
            reached.append(True)                      # not raised inside the block
    assert reached == [True]


def test_nothing_is_renamed_into_place_after_an_interrupt(tmp_path):
    target = tmp_path / "out.txt"
    with interrupt.watch(), pytest.raises(KeyboardInterrupt):
        _ctrl_c_swallowed()
        atomic_write(target, lambda t: t.write_text("half"))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("after", ["returns", "import-error"], ids=["returns", "import-error"])
def test_the_command_line_exits_130_and_prints_nothing(monkeypatch, capsys, after):
    """Oracle: the contract's exit status 130 and its one line. The command swallows the
    interrupt and then either prints its results and returns 0, or fails with the ImportError
    a C extension makes of a KeyboardInterrupt inside its import."""
    def run(argv, state):
        _ctrl_c_swallowed()
        if after == "import-error":
            raise ImportError("numpy._core.multiarray failed to import")
        print("mode 1: 0.5 Hz")
        return 0

    monkeypatch.setattr(cli, "_run", run)
    assert cli.main(["fe-eig", "s.toml"]) == cli.EXIT_INTERRUPTED
    out, err = capsys.readouterr()
    assert out == "" and err == "cmsgen: interrupted\n"
