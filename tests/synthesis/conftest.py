"""Small generated trees of beams for the synthesis tests."""

from __future__ import annotations

import pytest

from structures import beam_tree_toml


@pytest.fixture
def tree(write_toml):
    """Write :func:`beam_tree_toml` (keyword arguments passed on) and return its path."""
    return lambda **kw: write_toml(beam_tree_toml(**kw))
