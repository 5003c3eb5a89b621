"""Random finite-element bodies for the export tests (diagonal-band mass and stiffness,
orthonormal random modes)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from cmsgen.symbolic import BodyData


def random_body(name: str, parent: int | None, n_nodes: int, m: int, rng: np.random.Generator,
                joint=None, pmodes=None, axes=("free",) * 3, orient=None,
                viscous: bool = False) -> BodyData:
    """A body of ``n_nodes`` nodes along x with m random modes (zero at its first node), a
    modal damping of 0.3 and, if ``viscous``, a random SPD viscous matrix (6 + m, 6 + m)."""
    coords = np.c_[np.linspace(0, 1.5, n_nodes), 0.1 * rng.normal(size=(n_nodes, 2))]
    n = 6 * n_nodes
    d = 1.0 + rng.random(n)
    mass = sp.diags([d, 0.1 * d[6:], 0.1 * d[6:]], [0, 6, -6], format="csr")
    stiff = sp.diags([1e3 * d, -300 * d[6:], -300 * d[6:]], [0, 6, -6], format="csr")
    phi = np.linalg.qr(rng.normal(size=(n, m)))[0]
    phi[:6] = 0.0
    c = rng.normal(size=(6 + m, 6 + m)) if viscous else None
    orient = np.eye(3) if orient is None else orient
    return BodyData(name, parent, np.zeros(3) if joint is None else joint, pmodes, orient,
                    axes, mass, stiff, coords, phi, damping=np.eye(m) * 0.3,
                    viscous=None if c is None else c @ c.T)
