"""``cmsgen eig / frf / sweep / criterion``: contract JSON, files, exit status 2 on bad input."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.cli.main import main

from structures import MODELS

PLATFORM = str(MODELS / "platform_with_panels.toml")


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_eig_json_with_compare_fe(capsys):
    out = _json(capsys, ["eig", PLATFORM, "--modes", "12", "--compare-fe", "--json"])
    assert {"name", "method", "cms_hz", "dof", "timing_s", "fe_hz", "difference_pct"} <= set(out)
    assert out["method"] == "III" and len(out["cms_hz"]) == len(out["fe_hz"]) == 12
    assert set(out["dof"]) == {"fe", "cms"} and out["dof"]["cms"] < out["dof"]["fe"]
    assert out["cms_hz"] == sorted(out["cms_hz"]) and out["difference_pct"][:6] == [None] * 6
    fe, cms = np.array(out["fe_hz"]), np.array(out["cms_hz"])
    np.testing.assert_allclose(out["difference_pct"][6:], 100 * (cms - fe)[6:] / fe[6:])
    assert out["mac"]["fe_mode"][6:] == list(range(7, 13))    # well separated: same order


def test_frf_json_csv_plot(capsys, tmp_path):
    argv = ["frf", PLATFORM, "--force", "panel_left:25:uz:2:30", "--response",
            "panel_left:25:uz", "--response", "platform:41:uy", "--fmin", "0.1", "--fmax",
            "2", "--points", "7", "--compare-fe", "--json", "--csv", str(tmp_path / "r.csv"),
            "--plot", str(tmp_path / "r.png")]
    out = _json(capsys, argv)
    assert len(out["freq_hz"]) == 7 and [r["dof"] for r in out["responses"]] == [
        "panel_left:25:uz", "platform:41:uy"]
    r = out["responses"][0]
    assert {"real", "imag", "fe_real", "fe_imag"} <= set(r)
    cms, fe = np.array(r["real"]) + 1j * np.array(r["imag"]), np.array(r["fe_real"]) + 1j * \
        np.array(r["fe_imag"])
    assert np.max(np.abs(cms - fe)) < 1e-2 * np.max(np.abs(fe))   # truncated but close
    rows = list(csv.reader((tmp_path / "r.csv").open()))
    assert len(rows) == 8 and rows[0][:3] == ["freq_hz", "panel_left:25:uz:real",
                                              "panel_left:25:uz:imag"]
    assert (tmp_path / "r.png").stat().st_size > 1000


@pytest.mark.parametrize(("quantity", "symbol"), [("displacement", "|x|"),
                                                   ("velocity", "|v|"),
                                                   ("acceleration", "|a|")],
                         ids=["displacement", "velocity", "acceleration"])
def test_frf_text_names_the_quantity(capsys, tmp_path, quantity, symbol):
    """The peak line said |x| for velocity and acceleration too."""
    p = tmp_path / "s.toml"
    p.write_text(BASE)
    assert main(["frf", str(p), "--force", "arm1:3:uz", "--response", "arm1:3:uz", "--fmin",
                 "1", "--fmax", "2", "--points", "2", "--quantity", quantity]) == 0
    assert f"arm1:3:uz: peak {symbol} " in capsys.readouterr().out


def test_sweep_json_angles_inclusive(capsys):
    out = _json(capsys, ["sweep", PLATFORM, "--attach", "panel_left", "--axis", "y",
                         "--angles", "0:90:45", "--modes", "8", "--json"])
    assert out["angles"] == [0.0, 45.0, 90.0] and np.shape(out["cms_hz"]) == (3, 8)
    nominal = _json(capsys, ["eig", PLATFORM, "--modes", "8", "--json"])
    np.testing.assert_allclose(out["cms_hz"][0], nominal["cms_hz"], rtol=1e-10, atol=1e-8)
    assert "timing_s" in out


def test_criterion_json(capsys):
    out = _json(capsys, ["criterion", PLATFORM, "--json"])
    (c,) = out["components"]
    assert c["instance"] == "platform" and c["level"] == "high"
    assert c["eigenvalue_ratio"] == pytest.approx((c["loaded_hz"] / min(
        c["appendage_hz"].values())) ** 2)


BAD = [
    (["eig", PLATFORM, "--at", "platform:x=10"], "--at"),
    (["eig", PLATFORM, "--at", "panel_left:x=10"], "--at"),
    (["eig", PLATFORM, "--modes", "0"], "--modes"),
    (["frf", PLATFORM, "--force", "panel_left:99:uz", "--response", "panel_left:25:uz",
      "--fmin", "0", "--fmax", "1", "--points", "3"], "--force"),
    (["frf", PLATFORM, "--force", "panel_left:25:uz:abc", "--response", "panel_left:25:uz",
      "--fmin", "0", "--fmax", "1", "--points", "3"], "--force"),
    (["frf", PLATFORM, "--force", "panel_left:25:uz", "--response", "panel_left:25:uq",
      "--fmin", "0", "--fmax", "1", "--points", "3"], "--response"),
    (["frf", PLATFORM, "--force", "panel_left:25:uz", "--response", "panel_left:25:uz",
      "--fmin", "2", "--fmax", "1", "--points", "3"], "--fmax"),
    (["frf", PLATFORM, "--force", "panel_left:25:uz", "--response", "panel_left:25:uz",
      "--fmin", "0", "--fmax", "1", "--points", "3", "--modal", "999"], "--modal"),
    (["sweep", PLATFORM, "--attach", "nope", "--axis", "x", "--angles", "0:10:5"], "--attach"),
    (["sweep", PLATFORM, "--attach", "panel_left", "--axis", "x", "--angles", "0:10"],
     "--angles"),
]


@pytest.mark.parametrize(("argv", "option"), BAD, ids=[f"{a[0]}-{o}-{i}" for i, (a, o) in
                                                       enumerate(BAD)])
def test_bad_input_exits_2_naming_the_option(capsys, argv, option):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert option in err and "Traceback" not in err


#: The bad-input corpus's base file: a model of order 11 (the hub's 6 and the arm's 4
#: fixed-interface modes, one free joint axis), below the default mode counts (20; cost 30),
#: whose FE model has 37 free DOFs.
SMALL = BASE


def _small(tmp_path):
    (tmp_path / "s.toml").write_text(SMALL)
    return str(tmp_path / "s.toml")


@pytest.mark.parametrize(("argv", "count", "warned"), [
    (["eig"], lambda o: len(o["cms_hz"]), "11 modes, not the default 20"),
    (["eig", "--compare-fe"], lambda o: len(o["fe_hz"]), "11 modes, not the default 20"),
    (["eig", "--method", "II"], lambda o: len(o["cms_hz"]), "modes, not the default 20"),
    (["eig", "--at", "arm1:z=30"], lambda o: len(o["cms_hz"]), "modes, not the default 20"),
    (["sweep", "--attach", "arm1", "--axis", "z", "--angles", "0:90:45"],
     lambda o: len(o["cms_hz"][0]), "11 modes, not the default 20"),
    (["cost"], lambda o: o["predicted"]["fe"]["eigenvalues"], "11 eigenvalues, not the default 30"),
    (["fe-eig"], lambda o: len(o["fe_hz"]), None),
], ids=["eig", "eig-compare-fe", "eig-method-II", "eig-at", "sweep", "cost", "fe-eig-enough"])
def test_a_default_mode_count_above_the_model_is_reduced_with_a_warning(
        capsys, tmp_path, argv, count, warned):
    """Without --modes the default (20; cost 30) becomes what the model has, and a warning
    says so; an explicit count above it stays an error (test_bad_input.py)."""
    assert main([argv[0], _small(tmp_path), *argv[1:], "--json", "--quiet"]) == 0
    captured = capsys.readouterr()
    out, err = json.loads(captured.out), captured.err
    if warned is None:
        assert count(out) == 20 and err == ""
    else:
        assert count(out) <= 11 and err.startswith("cmsgen: warning: ") and warned in err
        assert err.count("\n") == 1, err


@pytest.mark.parametrize("extra", [[], ["--at", "arm1:z=30"]], ids=["synthesis", "symbolic"])
def test_a_mode_set_from_the_cache_gives_the_warnings_of_its_reduction(
        capsys, tmp_path, extra):
    """The second run reads the hub's set from --cache and says what the first run's
    reduction said (one free-interface mode of the round tube splits its bending pair)."""
    argv = ["eig", _small(tmp_path), "--set", "hub=free:1", "--modes", "4", "--quiet",
            "--cache", str(tmp_path / "cache"), *extra]
    errs = []
    for _ in range(2):
        assert main(argv) == 0
        errs.append(capsys.readouterr().err)
    assert "component.hub.fe (beam generator): free set: the 1 normal modes kept end inside " \
           "a repeated root" in errs[0]
    assert errs[1] == errs[0]


@pytest.mark.parametrize(("angles", "want"), [
    (["--angles", "-90:90:90"], [-90.0, 0.0, 90.0]),
    (["--angles", "-.5:.5:.5"], [-0.5, 0.0, 0.5]),
    (["--angles", "-1e1:0:5"], [-10.0, -5.0, 0.0]),
    (["--angles=-90:90:90"], [-90.0, 0.0, 90.0]),
    (["--angles", "90:-90:-90"], [90.0, 0.0, -90.0]),
], ids=["negative-start", "negative-fraction", "negative-exponent", "equals-form",
        "negative-step"])
def test_sweep_angles_may_start_negative(capsys, angles, want):
    out = _json(capsys, ["sweep", PLATFORM, "--attach", "panel_left", "--axis", "x", *angles,
                         "--modes", "8", "--json", "--quiet"])
    assert out["angles"] == want and np.shape(out["cms_hz"]) == (3, 8)
