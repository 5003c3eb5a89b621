"""The README's example structure file is valid and runs end to end."""

from __future__ import annotations

import json
import re
import shlex

import numpy as np
import pytest

from cmsgen.cli.main import main

from structures import ROOT


def test_readme_toml_example_runs(tmp_path, capsys):
    text = (ROOT / "README.md").read_text()
    example = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    path = tmp_path / "example.toml"
    path.write_text(example)
    assert main(["check", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["ok"]
    assert main(["eig", str(path), "--modes", "10", "--compare-fe", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    hz = np.array(data["cms_hz"])
    assert np.sum(hz < 1e-3) == 7                  # free platform + the panel's free x axis
    flexible = [d for d in data["difference_pct"] if d is not None]
    assert flexible and max(abs(d) for d in flexible) < 5.0


def readme_commands() -> list[tuple[str, list[str]]]:
    """(id, argv after ``cmsgen``) of every command of the README's ``cmsgen`` bash block,
    continuation lines joined and comments dropped; ids number repeated commands."""
    text = (ROOT / "README.md").read_text()
    block = next(b for b in re.findall(r"```bash\n(.*?)```", text, re.S)
                 if "cmsgen check models/" in b)
    out: list[tuple[str, list[str]]] = []
    for line in block.replace("\\\n", " ").splitlines():
        argv = shlex.split(line, comments=True)
        if not argv:
            continue
        assert argv[0] == "cmsgen", line
        seen = sum(1 for _, a in out if a[0] == argv[1])
        out.append((f"{argv[1]}-{seen}" if seen else argv[1], argv[1:]))
    return out


COMMANDS = readme_commands()


@pytest.mark.parametrize("argv", [a for _, a in COMMANDS], ids=[i for i, _ in COMMANDS])
def test_readme_command_runs(tmp_path, monkeypatch, capsys, argv):
    """Every command of the README's command block exits 0, run from a folder whose
    ``models`` is the repository's (so the files it writes land in tmp_path)."""
    (tmp_path / "models").symlink_to(ROOT / "models")
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--quiet"]) == 0, capsys.readouterr().err
    if argv[0] == "equations":
        out = capsys.readouterr().out
        assert r"\begin{document}" in out and r"\ddot{q}_{8}" in out


def test_readme_commands_are_all_found():
    assert {a[0] for _, a in COMMANDS} >= {"check", "fe-eig", "eig", "codegen", "equations"}


def test_readme_error_example_is_the_real_message(tmp_path, monkeypatch, capsys):
    """The README's bad-input example: its own structure file with the sequence it shows
    ('zzx' for 'zyx') gives exactly the message it prints, and exit status 2."""
    text = (ROOT / "README.md").read_text()
    shown = re.search(r"```\n\$ cmsgen (check broken\.toml)\n(cmsgen: error: .*)\n```", text)
    assert shown, "the README's bad-input example is missing"
    bad = re.search(r"sequence: '(\w+)'", shown.group(2)).group(1)
    example = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    assert 'sequence = "zyx"' in example
    monkeypatch.chdir(tmp_path)
    (tmp_path / "broken.toml").write_text(example.replace('sequence = "zyx"',
                                                          f'sequence = "{bad}"', 1))
    assert main(shown.group(1).split()) == 2
    assert capsys.readouterr().err.strip() == shown.group(2)


def test_truncation_compliance_figures_are_measured():
    """The README's truncated-model compliance is what its named model and flags give (it
    said 3.42e-4 with 2 modes against 3.53e-4 with all, which no bundled cantilever gives);
    with all modes it is the static L³/3EI of the clamped beam."""
    import control

    from cmsgen.api import state_space

    text = " ".join((ROOT / "README.md").read_text().split())
    found = re.search(r"`models/timoshenko_beam\.toml`, `--input beam:41:uz --output "
                      r"beam:41:uz`: tip compliance ([\d.e-]+) m/N with `--truncate 2` against "
                      r"([\d.e-]+) with all 40 modes, L³/3EI", text)
    assert found, "the README's truncation figures are missing"
    model = ROOT / "models" / "timoshenko_beam.toml"
    for truncate, figure in ((2, found.group(1)), (None, found.group(2))):
        sys = state_space(model, ["beam:41:uz"], ["beam:41:uz"], truncate=truncate).system
        assert float(f"{float(np.squeeze(control.dcgain(sys))):.4g}") == float(figure)
    assert float(f"{30.0**3 / (3 * 7.2e10 * 7.52e-5):.4g}") == float(found.group(2))
