"""Nastran bulk-data geometry read with pyNastran: grids, displacement (CD) frames, a-set.

Each GRID has a position (CP frame, returned in the basic frame) and a displacement frame CD
whose axes at the grid, as columns of ``A`` (3, 3) in the basic frame, give the grid's six
DOFs in basic from those in CD:

    u_basic = A u_cd,  θ_basic = A θ_cd,     T = diag(A, A)  (6, 6) per grid
    K_basic = T K_cd Tᵀ,  M_basic = T M_cd Tᵀ      (T block-diagonal over the grids)

For a rectangular CD frame A is the transpose of pyNastran's ``beta()`` (its rows are the
frame's axes); for a cylindrical or spherical one A holds the local (r, θ, z) or (r, θ, φ)
directions at the grid. The a-set of a reduced (superelement) model lists, in ascending id
order, the ASET/ASET1 grids (all six components) and the QSET/QSET1 SPOINTs (modal
coordinates); a file without ASET has every GRID in the a-set, without QSET every SPOINT.
"""

from __future__ import annotations

import contextlib
import io
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.errors import InputError

__all__ = ["BdfGeometry", "bulk_deck", "cd_transform", "read_bdf_geometry"]


@dataclass(frozen=True, eq=False)
class BdfGeometry:
    """Grids, displacement frames and the a-set of a bulk-data file.

    Attributes
    ----------
    grid_ids : ndarray (n,)
        GRID ids, ascending.
    xyz : ndarray (n, 3)
        Positions in the basic frame.
    frames : ndarray (n, 3, 3)
        ``A`` per grid: its CD axes (columns) in the basic frame.
    spoints : ndarray (s,)
        SPOINT ids, ascending.
    a_grids : ndarray (g,)
        Grids of the a-set (ascending; all GRIDs when the file has no ASET).
    q_spoints : ndarray (q,)
        SPOINTs of the a-set (QSET; all SPOINTs when the file has none).
    explicit_aset : bool
        Whether ASET cards name the a-set: a reduced component's boundary, even without
        SPOINTs (a component reduced to its boundary DOFs, no modal coordinate).
    """

    grid_ids: np.ndarray
    xyz: np.ndarray
    frames: np.ndarray
    spoints: np.ndarray
    a_grids: np.ndarray
    q_spoints: np.ndarray
    cp_frames: np.ndarray | None = None
    """``A`` of each grid's CP (position) frame, (n, 3, 3)."""
    explicit_aset: bool = False

    def in_cp_frames(self) -> BdfGeometry:
        """The same geometry with each grid's CP frame axes as its displacement frame."""
        return BdfGeometry(self.grid_ids, self.xyz, self.cp_frames, self.spoints,
                           self.a_grids, self.q_spoints, self.cp_frames, self.explicit_aset)

    def a_set_labels(self) -> np.ndarray:
        """(grid or SPOINT id, component) of every a-set row in order, (6g + q, 2).

        Ascending id, a grid's six components together (1 … 6), an SPOINT with component 0.
        """
        rows = [(int(g), c) for g in self.a_grids for c in range(1, 7)]
        rows += [(int(s), 0) for s in self.q_spoints]
        rows.sort()
        return np.array(rows, dtype=np.int64).reshape(-1, 2)

    def frame_of(self, ids: np.ndarray) -> np.ndarray:
        """``A`` (k, 3, 3) of grids ``ids``."""
        pos = np.searchsorted(self.grid_ids, ids)
        return self.frames[pos]

    def position_of(self, ids: np.ndarray) -> np.ndarray:
        """Basic positions (k, 3) of grids ``ids``."""
        return self.xyz[np.searchsorted(self.grid_ids, ids)]


def cd_transform(frames: np.ndarray) -> sp.csr_matrix:
    """T = blockdiag(diag(A_k, A_k)) (6n, 6n) taking CD-frame DOFs to basic (module docstring).

    Examples
    --------
    >>> a = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])      # CD turned 90° about z
    >>> t = cd_transform(a[None])
    >>> (t @ np.array([1.0, 0, 0, 0, 0, 0])).tolist()           # CD x is basic y
    [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    """
    blocks = [sp.block_diag([a, a]) for a in np.asarray(frames, dtype=float)]
    if not blocks:
        return sp.csr_matrix((0, 0))
    return sp.block_diag(blocks, format="csr")


def _axes_at(coord: object, xyz: np.ndarray) -> np.ndarray:
    """Displacement directions (columns, basic) of frame ``coord`` at basic point ``xyz``."""
    beta = np.asarray(coord.beta(), dtype=float)              # rows: the frame's i, j, k
    kind = str(coord.type)[-1]
    if int(coord.cid) == 0 or kind == "R":
        return beta.T
    p = beta @ (np.asarray(xyz, float) - np.asarray(coord.origin, float))
    i, j, k = beta
    th = np.arctan2(p[1], p[0])
    e_r = np.cos(th) * i + np.sin(th) * j
    e_t = -np.sin(th) * i + np.cos(th) * j
    if kind == "C":
        return np.column_stack([e_r, e_t, k])
    ph = np.arctan2(np.hypot(p[0], p[1]), p[2])             # polar angle from k
    r = np.sin(ph) * e_r + np.cos(ph) * k
    e_ph = np.cos(ph) * e_r - np.sin(ph) * k
    return np.column_stack([r, e_ph, e_t])                  # (r, θ polar, φ azimuth)


_BEGIN_BULK = re.compile(r"^[ \t]*begin[ \t]+bulk\b.*$", re.IGNORECASE | re.MULTILINE)
_CEND = re.compile(r"^[ \t]*cend\b", re.IGNORECASE | re.MULTILINE)


def bulk_deck(text: str) -> tuple[str, bool]:
    """The text pyNastran is to read and whether as bulk data only (``punch``): a whole
    deck (executive and case control up to ``CEND``, then ``BEGIN BULK``) as it is; bulk
    data after a ``BEGIN BULK`` line with no control sections before it, from that line on;
    a file without ``BEGIN BULK``, as bulk data.

    Examples
    --------
    >>> bulk_deck("BEGIN BULK\\nGRID,1,,0.,0.,0.\\nENDDATA\\n")
    ('\\nGRID,1,,0.,0.,0.\\nENDDATA\\n', True)
    >>> bulk_deck("SOL 103\\nCEND\\nBEGIN BULK\\nENDDATA\\n")[1]
    False
    """
    begin = _BEGIN_BULK.search(text)
    if begin is None:
        return text, True
    if _CEND.search(text, 0, begin.start()):
        return text, False
    return text[begin.end():], True


def _read(path: Path, key: str) -> object:
    try:
        from pyNastran.bdf.bdf import BDF
    except ImportError:
        raise InputError("reading a BDF needs the optional package pyNastran "
                         "(pip install 'cmsgen[nastran]')", file=path, key=key) from None
    text, punch = bulk_deck(path.read_text(errors="replace"))
    # a superelement punch (BEGIN SUPER n) is read as the bulk data of that superelement
    text = "\n".join(line for line in text.splitlines()
                     if not line.upper().startswith("BEGIN SUPER"))
    if not any(line.strip() and not line.lstrip().startswith("$")
               for line in text.splitlines()):
        raise InputError("no bulk data: the file is empty (or holds only comments); expected "
                         "the GRID, ASET/QSET and SPOINT cards of the a-set",
                         file=path, key=key)
    model = BDF(debug=None)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            model.read_bdf(io.StringIO(text), punch=punch, xref=True)
    except Exception as exc:  # pyNastran raises many kinds on a malformed deck
        raise InputError(f"not a readable bulk-data file ({reader_fault(exc)})",
                         file=path, key=key) from None
    return model


#: Longest reader's message quoted (characters) and longest list kept whole in it.
_MAX_FAULT, _MAX_LIST = 200, 40
_LIST = re.compile(rf"\[[^\[\]]{{{_MAX_LIST},}}\]")
#: The repr of an object (pyNastran names its input stream so).
_OBJECT = re.compile(r"<[\w.]+ object at 0x[0-9a-fA-F]+>")


def reader_fault(exc: Exception) -> str:
    """``Type: message`` of a pyNastran failure on one line: the first line of its message
    (a KeyError's unquoted), long lists of ids cut to ``[…]``, at most 200 characters.

    Examples
    --------
    >>> reader_fault(KeyError("nids=[" + ", ".join(map(str, range(30))) + "] are not a GRID"
    ...                       "\\nnids=[1 2]"))
    'KeyError: nids=[…] are not a GRID'
    """
    text = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
    lines = str(text).strip().splitlines()
    first = _LIST.sub("[…]", " ".join(lines[0].split()) if lines else "")
    first = _OBJECT.sub("the file", first)         # no '<_io.StringIO object at 0x…>'

    if len(first) > _MAX_FAULT:
        first = first[:_MAX_FAULT - 1] + "…"
    return f"{type(exc).__name__}: {first}" if first else type(exc).__name__


def read_bdf_geometry(path: str | Path, key: str | None = None) -> BdfGeometry:
    """GRIDs (basic positions, CD frames), SPOINTs and the a-set of a bulk-data file.

    Raises
    ------
    InputError
        File missing or unreadable, an ASET grid with fewer than six components, an ASET
        or QSET naming a point the file does not define.

    Examples
    --------
    >>> import tempfile, os
    >>> p = os.path.join(tempfile.mkdtemp(), "g.bdf")
    >>> _ = open(p, "w").write("CORD2R,5,,0.,0.,0.,0.,0.,1.\\n,0.,1.,0.\\n"
    ...                        "GRID,7,,1.,2.,3.,5\\nSPOINT,100,101\\n")
    >>> g = read_bdf_geometry(p)
    >>> g.grid_ids.tolist(), g.xyz.tolist(), g.a_set_labels()[-2:].tolist()
    ([7], [[1.0, 2.0, 3.0]], [[100, 0], [101, 0]])
    >>> (np.round(g.frames[0], 12) + 0.0).tolist()      # CD x along basic y, CD y along -x
    [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("bulk-data file not found", file=path, key=key)
    model = _read(path, key or "")
    ids = np.array(sorted(model.nodes), dtype=np.int64)
    xyz = np.zeros((ids.size, 3))
    frames = np.zeros((ids.size, 3, 3))
    cp_frames = np.zeros((ids.size, 3, 3))
    for n, nid in enumerate(ids):
        grid = model.nodes[int(nid)]
        xyz[n] = grid.get_position()
        cd = int(grid.cd) if not hasattr(grid.cd, "cid") else int(grid.cd.cid)
        cp = int(grid.cp) if not hasattr(grid.cp, "cid") else int(grid.cp.cid)
        frames[n] = _axes_at(model.coords[cd], xyz[n])
        cp_frames[n] = _axes_at(model.coords[cp], xyz[n])
    spoints = np.array(sorted(model.spoints), dtype=np.int64)
    a_comps: dict[int, set[str]] = {}      # a grid's components over every ASET card
    for card in model.asets:
        for nid, comp in zip(*_ids_components(card), strict=True):
            if nid in model.spoints:
                raise InputError(f"ASET names SPOINT {nid}: give modal coordinates in QSET",
                                 file=path, key=key)
            if nid not in model.nodes:
                raise InputError(f"ASET names grid {nid}, which the file does not define",
                                 file=path, key=key)
            a_comps.setdefault(int(nid), set()).update(str(comp))
    for nid, comps in sorted(a_comps.items()):
        if sorted(comps) != list("123456"):
            raise InputError(f"ASET grid {nid} has components {''.join(sorted(comps))}: a "
                             "boundary grid of a reduced component needs all six (123456)",
                             file=path, key=key)
    a_grids = set(a_comps)
    q: set[int] = set()
    for card in model.qsets:
        for nid, _ in zip(*_ids_components(card), strict=True):
            if nid not in model.spoints:
                raise InputError(f"QSET names {nid}, which is no SPOINT of the file "
                                 "(only SPOINT modal coordinates are supported)",
                                 file=path, key=key)
            q.add(int(nid))
    return BdfGeometry(ids, xyz, frames, spoints,
                       np.array(sorted(a_grids), dtype=np.int64) if model.asets else ids,
                       np.array(sorted(q), dtype=np.int64) if model.qsets else spoints,
                       cp_frames, bool(model.asets))


def _ids_components(card: object) -> tuple[list[int], list[str]]:
    ids = [int(v) for v in card.node_ids]
    comps = card.components
    if isinstance(comps, (list, tuple)):
        return ids, [str(c) for c in comps]
    return ids, [str(comps)] * len(ids)
