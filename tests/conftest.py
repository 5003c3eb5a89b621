"""Shared fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

# Tests never time anything: no hypothesis deadlines, on any machine.
settings.register_profile("cmsgen", deadline=None)
settings.load_profile("cmsgen")


@pytest.fixture
def write_toml(tmp_path: Path):
    """Write a structure file into a temporary folder and return its path."""
    def _write(text: str, name: str = "s.toml") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p
    return _write
