"""The README's example structure file is valid and runs end to end."""

from __future__ import annotations

import json
import re

import numpy as np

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
