"""Memory estimates checked before the work (cmsgen.memory)."""

from __future__ import annotations

import pytest

from cmsgen.errors import InputError
from cmsgen.memory import (
    available_memory,
    check_memory,
    dense_bytes,
    format_bytes,
    frame_bytes,
    solid_bytes,
    sparse_bytes,
)


@pytest.mark.parametrize(("got", "expected"), [
    (sparse_bytes(0, 0), 24),                           # 3 · 8 · (0 + 1)
    (sparse_bytes(5, 7), 3 * (24 * 7 + 8 * 6)),
    (dense_bytes(3, 4), 96),
    (frame_bytes(1), 2 * 144 * 36),
    (solid_bytes(1), 2 * 576 * 44),
    (format_bytes(2**30), "1 GiB"),
    (format_bytes(1023), "1023 B"),
], ids=["sparse-empty", "sparse", "dense", "frame", "solid", "GiB", "bytes"])
def test_estimates_follow_their_formulas(got, expected):
    assert got == expected


@pytest.mark.parametrize(("need", "avail", "refused"), [
    (10, 10, False), (11, 10, True), (0, 0, False), (10**15, 2**34, True),
], ids=["equal", "one-above", "zero", "far-above"])
def test_check_memory_refuses_only_above_available(need, avail, refused):
    if refused:
        with pytest.raises(InputError, match=r"would need about .* more than the") as err:
            check_memory(need, "it", key="k", file="f.toml", available=avail)
        assert str(err.value).startswith("f.toml: k: it would need")
    else:
        check_memory(need, "it", available=avail)


def test_available_memory_is_positive_when_known():
    m = available_memory()
    assert m is None or m > 0
