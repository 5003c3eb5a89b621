"""Temporaries named after their writer, and the removal of dead writers' ones."""

from __future__ import annotations

import os
import time

import pytest

from cmsgen.errors import InputError
from cmsgen.tempfiles import (
    STALE_AFTER_S,
    atomic_write_all,
    check_target,
    make_temp,
    remove_stale,
)

DEAD = 999_999_999       # above any pid_max: no such process


@pytest.mark.parametrize(("name", "age_s", "removed"), [
    (f".a.csv.{DEAD}.cmsgen-x.csv", 0, True),              # dead writer
    (".a.csv.{me}.cmsgen-x.csv", 0, False),               # live writer (this process)
    (".a.csv.{me}.cmsgen-x.csv", STALE_AFTER_S + 60, True),  # live pid, but a day old
    (f".a.csv.{DEAD}.other-x.csv", 0, False),             # not a cmsgen temporary
    ("a.csv", 0, False),                                  # an output file
    (f".k.{DEAD}.cmsgen-abc.tmp", 0, True),               # a cache temporary
], ids=["dead", "live", "live-but-old", "foreign", "output", "cache"])
def test_remove_stale(tmp_path, name, age_s, removed):
    p = tmp_path / name.format(me=os.getpid())
    p.write_text("x")
    if age_s:
        t = time.time() - age_s
        os.utime(p, (t, t))
    assert (p in remove_stale(tmp_path)) is removed
    assert p.exists() is not removed


def test_make_temp_names_the_writer_and_cleans_first(tmp_path):
    stale = tmp_path / f".out.npz.{DEAD}.cmsgen-q.npz"
    stale.write_text("half")
    t = make_temp(tmp_path, "out.npz", ".npz")
    assert t.name.startswith(f".out.npz.{os.getpid()}.cmsgen-") and t.suffix == ".npz"
    assert t.exists() and not stale.exists()


def test_remove_stale_of_missing_folder_is_empty(tmp_path):
    assert remove_stale(tmp_path / "none") == []


@pytest.mark.parametrize(("target", "setup", "match"), [
    ("a.csv", None, None),
    ("new/deeper/a.csv", None, None),
    ("a.csv", "file", None),
    ("a.csv", "link-to-folder", None),          # the rename replaces the link itself
    ("a.csv", "folder", "it is a folder"),
    ("a.csv", "fifo", "not a regular file"),
    ("f/a.csv", "parent-file", "is a file, not a folder"),
    ("..", None, "not a file name"),
], ids=["new", "new-folders", "existing-file", "symlink", "folder", "fifo", "under-file",
        "dot-dot"])
def test_check_target(tmp_path, target, setup, match):
    path = tmp_path / target
    if setup == "file":
        path.write_text("x")
    elif setup == "folder":
        path.mkdir()
    elif setup == "link-to-folder":
        (tmp_path / "d").mkdir()
        path.symlink_to(tmp_path / "d")
    elif setup == "fifo":
        os.mkfifo(path)
    elif setup == "parent-file":
        (tmp_path / "f").write_text("x")
    if match is None:
        assert check_target(path, "out") == path
    else:
        with pytest.raises(InputError, match=match) as err:
            check_target(path, "out")
        assert err.value.key == "out"


def _fail(tmp):
    tmp.write_text("half")
    raise OSError("disk full")


@pytest.mark.parametrize(("names", "failing"), [
    (["a.txt", "b.txt", "c.txt"], 0),
    (["a.txt", "b.txt", "c.txt"], 2),
    (["new/a.txt", "new/deeper/b.txt"], 1),
    (["a.txt", "b.txt"], None),
], ids=["first-fails", "last-fails", "in-new-folders", "all-written"])
def test_atomic_write_all_is_all_or_none(tmp_path, names, failing):
    """A failing writer leaves every destination as it was (old content kept, no new file,
    no temporary, no folder made for them); else all are renamed into place."""
    (tmp_path / "a.txt").write_text("old")
    writes = [(tmp_path / n, _fail if k == failing else
               (lambda t, n=n: t.write_text(f"new {n}"))) for k, n in enumerate(names)]
    if failing is None:
        assert atomic_write_all(writes) == [tmp_path / n for n in names]
        assert [(tmp_path / n).read_text() for n in names] == [f"new {n}" for n in names]
    else:
        with pytest.raises(OSError, match="disk full"):
            atomic_write_all(writes)
        assert [p.name for p in tmp_path.rglob("*")] == ["a.txt"]
        assert (tmp_path / "a.txt").read_text() == "old"
