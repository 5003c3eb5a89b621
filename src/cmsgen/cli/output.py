"""Output helpers of the command line: JSON on standard output, atomic file writes
(:func:`cmsgen.tempfiles.atomic_write`, re-exported here)."""

from __future__ import annotations

import json
import sys
from typing import IO, Any

import numpy as np

from cmsgen.tempfiles import atomic_write

__all__ = ["atomic_write", "emit_json", "to_jsonable"]


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars and arrays (recursively) to plain JSON types.

    Examples
    --------
    >>> to_jsonable({"a": np.float64(1.5), "b": np.arange(2)})
    {'a': 1.5, 'b': [0, 1]}
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def emit_json(obj: Any, stream: IO[str] | None = None) -> None:
    """Write one JSON object (and a newline) to standard output."""
    out = sys.stdout if stream is None else stream
    out.write(json.dumps(to_jsonable(obj)) + "\n")
    out.flush()
