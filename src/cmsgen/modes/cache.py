"""Share mode sets between identical components, in memory and optionally on disk.

A mode set is a function of its inputs only, so it is keyed by a content hash

    key = SHA-256(K, M, node ids, coordinates, absent mask, interfaces, B, set, count, H)

and computed once per distinct key. On disk each result is one ``<key>.npz`` written to a
temporary file in the same folder and renamed into place (atomic, so runs sharing the
folder never see a partial file; the temporaries of killed runs are removed by the next
write, :mod:`cmsgen.tempfiles`). An entry that is unreadable, a folder, or does not match
the model (another key, row count or column count) is rebuilt with a visible
:class:`~cmsgen.errors.NumericalWarning`; a cache folder that cannot be written gives a
warning, never a lost answer.

A mode set read from disk issues again the warnings its reduction issued (its
:attr:`~cmsgen.modes.modeset.ModeSet.notes`, :func:`~cmsgen.modes.notes.issue_notes`):
a rank-deficient basis or a split repeated root is reported on every run, not only on the
run that computed it. An entry written before the notes were kept is rebuilt (a visible
warning), since what its reduction said is not known.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import warnings
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import NumericalWarning
from cmsgen.fe.model import FEModel
from cmsgen.modes.characterisation import Characterisation
from cmsgen.modes.dofsets import DofSets
from cmsgen.modes.interface import Interface
from cmsgen.modes.modeset import ModeSet, reduce_component
from cmsgen.modes.notes import issue_notes
from cmsgen.tempfiles import make_temp

__all__ = ["ModeSetCache", "fe_digest", "is_entry", "mode_set_key"]

_VERSION = "cmsgen-modes-4"
_ARRAYS = ("boundary", "interface", "nonredundant", "redundant", "imaginary", "internal",
           "inboard", "interface_owner")


_ENTRY = re.compile(r"[0-9a-f]{64}\.npz")


def is_entry(name: str) -> bool:
    """Whether a file named ``name`` is an entry of a cache folder (``<key>.npz``, the key a
    :func:`mode_set_key`), which the cache writes or rebuilds.

    Examples
    --------
    >>> is_entry("0" * 64 + ".npz"), is_entry("K.npz")
    (True, False)
    """
    return _ENTRY.fullmatch(name) is not None


def _update_sparse(h: hashlib._Hash, a: sp.spmatrix) -> None:
    m = sp.csr_matrix(a, dtype=float, copy=True)
    m.sum_duplicates()
    m.sort_indices()
    for arr in (m.indptr.astype(np.int64), m.indices.astype(np.int64), m.data):
        h.update(np.ascontiguousarray(arr).tobytes())


def fe_digest(fe: FEModel) -> str:
    """Hex SHA-256 of a model's matrices, node ids, coordinates and absent DOFs (the part of
    :func:`mode_set_key` that needs the model: a worker that holds it sends this back).

    Examples
    --------
    >>> fe = FEModel(sp.identity(6, format="csr"), sp.identity(6, format="csr"),
    ...              np.array([1]), np.zeros((1, 3)))
    >>> len(fe_digest(fe))
    64
    """
    h = hashlib.sha256(_VERSION.encode())
    _update_sparse(h, fe.stiffness)
    _update_sparse(h, fe.mass)
    for arr in (fe.node_ids, fe.coords, fe.absent):
        h.update(np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def mode_set_key(fe: FEModel | str, interfaces: Sequence[Interface], boundary: Sequence[int],
                 set: str, normal: int | None, imaginary: Sequence[int] | None) -> str:
    """Hex SHA-256 of everything a mode set depends on (not the model's source name); ``fe``
    is the model or its :func:`fe_digest`.

    Examples
    --------
    >>> fe = FEModel(sp.identity(6, format="csr"), sp.identity(6, format="csr"),
    ...              np.array([1]), np.zeros((1, 3)), source="a")
    >>> fe2 = FEModel(fe.stiffness, fe.mass, fe.node_ids, fe.coords, source="b")
    >>> mode_set_key(fe, [], [1], "fixed", 3, None) == mode_set_key(fe2, [], [1], "fixed", 3,
    ...                                                             None)
    True
    >>> mode_set_key(fe_digest(fe), [], [1], "fixed", 3, None) == mode_set_key(
    ...     fe, [], [1], "fixed", 3, None)
    True
    """
    h = hashlib.sha256(_VERSION.encode())
    h.update((fe if isinstance(fe, str) else fe_digest(fe)).encode())
    for j in interfaces:
        h.update(json.dumps([j.node, list(j.locked), j.inboard, list(j.driven)]).encode())
        h.update(np.ascontiguousarray(j.frame).tobytes())
        if j.appended_mass is not None:
            h.update(np.ascontiguousarray(j.appended_mass).tobytes())
    extra = [sorted(int(b) for b in boundary), set, normal,
             None if imaginary is None else [int(v) for v in imaginary]]
    h.update(json.dumps(extra).encode())
    return h.hexdigest()


def _to_arrays(key: str, ms: ModeSet) -> dict[str, np.ndarray]:
    d = ms.dof_sets
    t = d.transform.tocsr()
    meta = {"key": key, "set": ms.set, "n_rigid": ms.n_rigid, "n_removed": ms.n_removed,
            "kinds": list(ms.kinds), "characterisation": asdict(ms.characterisation),
            "imaginary_nodes": list(d.imaginary_nodes), "shape": list(t.shape),
            "notes": [list(n) for n in ms.notes], "source": ms.source}
    out = {"meta": np.array(json.dumps(meta)), "vectors": ms.vectors,
           "frequencies_hz": ms.frequencies_hz, "t_data": t.data,
           "t_indices": t.indices, "t_indptr": t.indptr}
    out.update({f"dof_{name}": getattr(d, name) for name in _ARRAYS})
    return out


def _from_arrays(data: np.lib.npyio.NpzFile, key: str, n_dof: int | None = None) -> ModeSet:
    meta = json.loads(str(data["meta"]))
    if meta["key"] != key:
        raise ValueError("cache file holds another key")
    if "notes" not in meta:
        raise ValueError("written by an older cmsgen, without the warnings of its reduction")
    t = sp.csr_matrix((data["t_data"], data["t_indices"], data["t_indptr"]),
                      shape=tuple(meta["shape"]))
    dof = DofSets(transform=t, imaginary_nodes=tuple(meta["imaginary_nodes"]),
                  **{name: np.array(data[f"dof_{name}"]) for name in _ARRAYS})
    vectors = np.array(data["vectors"])
    if vectors.ndim != 2 or vectors.shape[1] != len(meta["kinds"]):
        raise ValueError(f"{vectors.shape} mode vectors for {len(meta['kinds'])} kinds")
    if n_dof is not None and (vectors.shape[0] != n_dof or t.shape[0] != n_dof):
        raise ValueError(f"{vectors.shape[0]} rows, the model has {n_dof} DOFs")
    return ModeSet(vectors=vectors, kinds=tuple(meta["kinds"]),
                   frequencies_hz=np.array(data["frequencies_hz"]), set=meta["set"],
                   n_rigid=int(meta["n_rigid"]), dof_sets=dof,
                   characterisation=Characterisation(**meta["characterisation"]),
                   n_removed=int(meta["n_removed"]),
                   notes=tuple((str(c), str(m)) for c, m in meta["notes"]),
                   source=str(meta["source"]))


class ModeSetCache:
    """Mode sets by content hash: computed once, shared by every identical component.

    Parameters
    ----------
    directory : str or Path, optional
        Folder of an on-disk cache shared between runs (created if missing).

    Attributes
    ----------
    reductions : int
        Mode sets computed.
    reused : int
        Requests answered from memory or disk.
    rebuilt : int
        Unreadable cache files ignored (and rewritten).

    Examples
    --------
    >>> cache = ModeSetCache()
    >>> fe = FEModel(sp.identity(12, format="csr"), sp.identity(12, format="csr"),
    ...              np.array([1, 2]), np.array([[0.0, 0, 0], [1, 0, 0]]))
    >>> a = cache.get_or_compute(fe, [], [1, 2], "fixed", 0, None)
    >>> b = cache.get_or_compute(fe, [], [1, 2], "fixed", 0, None)
    >>> (a is b, cache.reductions, cache.reused)
    (True, 1, 1)
    """

    def __init__(self, directory: str | Path | None = None) -> None:
        self.directory = None if directory is None else Path(directory)
        self._memory: dict[str, ModeSet] = {}
        self.reductions = 0
        self.reused = 0
        self.rebuilt = 0

    def summary(self) -> str:
        """One line: reductions done and reused."""
        return f"{self.reductions} reduction(s) done, {self.reused} reused"

    def _rebuild(self, path: Path, why: str) -> None:
        self.rebuilt += 1
        warnings.warn(f"mode-set cache entry {path} is unusable ({why}): rebuilt",
                      NumericalWarning, stacklevel=3)
        try:
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path)
            else:
                path.unlink(missing_ok=True)
        except OSError:
            pass                          # _store then warns that it cannot replace it

    def _load(self, key: str, n_dof: int | None = None) -> ModeSet | None:
        """The mode set of ``key`` on disk, or None (absent, or unusable: rebuilt)."""
        if self.directory is None:
            return None
        path = self.directory / f"{key}.npz"
        if not os.path.lexists(path):
            return None
        if path.is_dir():
            self._rebuild(path, "a folder, not a file")
            return None
        try:
            with np.load(path, allow_pickle=False) as data:
                return _from_arrays(data, key, n_dof)
        except Exception as exc:  # any unreadable or mismatching file is rebuilt
            self._rebuild(path, " ".join(str(exc).split())[:200] or type(exc).__name__)
            return None

    def _store(self, key: str, ms: ModeSet) -> None:
        if self.directory is None:
            return
        tmp = None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            tmp = make_temp(self.directory, key[:16], ".tmp")
            with open(tmp, "wb") as f:
                np.savez(f, **_to_arrays(key, ms))
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.directory / f"{key}.npz")
        except OSError as exc:            # the answer is kept; only the cache entry is lost
            if tmp is not None:
                tmp.unlink(missing_ok=True)
            warnings.warn(f"cannot write the mode-set cache in {self.directory}: "
                          f"{exc.strerror or exc}", NumericalWarning, stacklevel=3)
        except BaseException:
            if tmp is not None:
                tmp.unlink(missing_ok=True)
            raise

    def lookup(self, key: str, n_dof: int | None = None,
               source: str | None = None) -> ModeSet | None:
        """The mode set of ``key`` from memory or disk (counted as reused), else None.

        A set read from disk issues the warnings of its reduction again
        (:func:`~cmsgen.modes.notes.issue_notes`, naming ``source``, the model it is now
        for, if given); one from memory was computed or read, and said so, in this run.

        Examples
        --------
        >>> ModeSetCache().lookup("0" * 64) is None
        True
        """
        if key in self._memory:
            self.reused += 1
            return self._memory[key]
        ms = self._load(key, n_dof)
        if ms is not None:
            self.reused += 1
            self._memory[key] = ms
            issue_notes(ms, source)
        return ms

    def add(self, key: str, ms: ModeSet) -> ModeSet:
        """Keep ``ms``, reduced now, as the mode set of ``key`` (counted as a reduction)."""
        self.reductions += 1
        self._store(key, ms)
        self._memory[key] = ms
        return ms

    def get_or_compute(self, fe: FEModel, interfaces: Sequence[Interface],
                       boundary: Sequence[int], set: str, normal: int | None,
                       imaginary: Sequence[int] | None,
                       before: Callable[[], None] | None = None) -> ModeSet:
        """The mode set for these inputs: from memory, from disk, or reduced now (after
        ``before()``, if given: checks that only a new reduction needs)."""
        key = mode_set_key(fe, interfaces, boundary, set, normal, imaginary)
        ms = self.lookup(key, fe.n_dof, str(fe.source))
        if ms is None:
            if before is not None:
                before()
            ms = self.add(key, reduce_component(fe, interfaces, boundary, set, normal,
                                                imaginary))
        return ms
