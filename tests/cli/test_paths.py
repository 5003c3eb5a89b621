"""Output paths checked before any computing (cmsgen.cli.paths)."""

from __future__ import annotations

import pytest

from cmsgen.cli.paths import check_output_dir, check_output_file, check_plot_format
from cmsgen.errors import InputError


def _setup(d):
    (d / "f").write_text("x")
    (d / "dir").mkdir()


FILES = [
    ("new", "a.csv", None),
    ("new-parents", "x/y/a.csv", None),
    ("existing-file", "f", None),
    ("onto-folder", "dir", "it is a folder"),
    ("under-file", "f/a.csv", "is a file, not a folder"),
    ("deep-under-file", "f/x/y/a.csv", "is a file, not a folder"),
    ("empty", "", "not a file name"),
]


@pytest.mark.parametrize(("rel", "fault"), [c[1:] for c in FILES], ids=[c[0] for c in FILES])
def test_check_output_file(tmp_path, rel, fault):
    _setup(tmp_path)
    path = tmp_path / rel if rel else ""
    if fault is None:
        assert check_output_file(path, "--csv") == path
    else:
        with pytest.raises(InputError, match=fault) as err:
            check_output_file(path, "--csv")
        assert err.value.key == "--csv"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir", "f"]   # no probe left


DIRS = [
    ("new", "gen", None),
    ("existing", "dir", None),
    ("onto-file", "f", "it is a file"),
    ("under-file", "f/gen", "is a file, not a folder"),
]


@pytest.mark.parametrize(("rel", "fault"), [c[1:] for c in DIRS], ids=[c[0] for c in DIRS])
def test_check_output_dir(tmp_path, rel, fault):
    _setup(tmp_path)
    if fault is None:
        assert check_output_dir(tmp_path / rel, "-o") == tmp_path / rel
    else:
        with pytest.raises(InputError, match=fault):
            check_output_dir(tmp_path / rel, "-o")
    assert not (tmp_path / "gen").exists()        # checking creates nothing


@pytest.mark.parametrize(("name", "fmt"), [("a.png", "png"), ("a.PDF", "pdf"), ("a", "png"),
                                           ("a.svg", "svg"), ("a.xyz", None), ("a.csv", None)],
                         ids=["png", "upper-case", "no-suffix", "svg", "xyz", "csv"])
def test_check_plot_format(name, fmt):
    if fmt is None:
        with pytest.raises(InputError, match="unknown image format"):
            check_plot_format(name)
    else:
        assert check_plot_format(name) == fmt


# --- the structure loaded once: for its inputs (the outputs' check) and for the run ---
ARM_FIXED = ("export-component", "s.toml", "--component", "arm", "-o", "arm.op4")
ONCE = {
    "frf": ("frf", "s.toml", "--force", "arm1:3:uz", "--response", "arm1:3:uz", "--fmin", "1",
            "--fmax", "2", "--points", "2", "--csv", "out.csv"),
    "ss": ("ss", "s.toml", "-o", "out.npz", "--input", "arm1:3:uz", "--output", "arm1:3:uz"),
    "equations": ("equations", "s.toml", "--latex", "-o", "t.tex", "--max-coordinates", "20"),
    "export-component": ARM_FIXED,
    "eig-cache": ("eig", "s.toml", "--modes", "2", "--cache", "c"),
}


def _count_loads(monkeypatch) -> list:
    import cmsgen.model.loader as loader

    calls, parse = [], loader.parse_structure
    monkeypatch.setattr(loader, "parse_structure",
                        lambda *a, **k: calls.append(a[-1]) or parse(*a, **k))
    return calls


@pytest.mark.parametrize("argv", ONCE.values(), ids=ONCE.keys())
def test_structure_is_loaded_once(tmp_path, monkeypatch, capsys, argv):
    # structure_keep loaded it to list its inputs, the command's API call again
    from cli.test_bad_input import BASE, FIXED_ARM
    from cmsgen.cli.main import main

    (tmp_path / "s.toml").write_text(BASE.replace(FIXED_ARM, "") if argv is ARM_FIXED
                                     else BASE)
    monkeypatch.chdir(tmp_path)
    calls = _count_loads(monkeypatch)
    assert main(list(argv)) == 0, capsys.readouterr().err
    assert len(calls) == 1


UNUSED = "\n[component.spare]\nfe = { generator = \"beam\", length = 1.0, elements = 1, " \
         "material = \"al\", section = \"tube\" }\n"


@pytest.mark.parametrize("csv, status, lines", [("out.csv", 0, 1), ("s.toml", 2, 1)],
                         ids=["run-warns-once", "refused-output-one-line"])
def test_load_warning_is_issued_once_when_the_command_runs(tmp_path, monkeypatch, capsys, csv,
                                                           status, lines):
    # the warning of the single load comes when the command runs on it, not before the
    # outputs are checked: a refused output is its one line of error alone
    from cli.test_bad_input import BASE
    from cmsgen.cli.main import main

    (tmp_path / "s.toml").write_text(BASE + UNUSED)
    monkeypatch.chdir(tmp_path)
    assert main([*ONCE["frf"][:-1], csv]) == status
    err = capsys.readouterr().err.splitlines()
    assert len(err) == lines
    assert ("no instance uses it" in err[0]) is (status == 0)


@pytest.mark.parametrize("name, refused", [("lib.so", True), ("K.mtx", False)],
                         ids=["written-there", "not-written"])
def test_output_dir_keeps_the_files_read(tmp_path, name, refused):
    # only a file the command writes in the folder (``writes``) is refused, not any input there
    keep = {"component.x.fe.stiffness, a file the structure reads": tmp_path / name}
    (tmp_path / name).write_text("x")
    if refused:
        with pytest.raises(InputError, match=r"lib\.so is component\.x\.fe\.stiffness") as err:
            check_output_dir(tmp_path, "-o", keep, {"lib.so"}.__contains__)
        assert err.value.key == "-o"
    else:
        assert check_output_dir(tmp_path, "-o", keep, {"lib.so"}.__contains__) == tmp_path


@pytest.mark.parametrize("name", [
    "a" * 240 + ".npz",          # 244 bytes: its temporary would have had 271
    "a" * 251 + ".npz",          # 255 bytes, the most a name may have
    "ü" * 122 + ".csv",          # 248 bytes of UTF-8
], ids=["ascii-244", "ascii-255", "utf8-248"])
def test_a_legal_long_name_is_written(tmp_path, name):
    """A name the file system holds was refused ('-o: cannot write aaaa…aaaa.npz: a name of
    244 bytes, and the temporary it is written through adds 27, above the 255 bytes'), though
    `touch` makes it: the temporary's copy of the name is shortened to fit instead."""
    from cmsgen.tempfiles import atomic_write, check_target

    path = check_target(tmp_path / name, "-o")
    atomic_write(path, lambda tmp: tmp.write_text("x"))
    assert [p.name for p in tmp_path.iterdir()] == [name]      # no temporary left
    assert path.read_text() == "x"
