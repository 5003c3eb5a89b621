"""The CasADi versions cmsgen's generated code is tested with.

The generated C is CasADi's code generator's output, compiled as written, calling cmsgen's
kernels through external functions (:mod:`cmsgen.export.emit.kernels`); the behaviour this
relies on (external functions in code generation, their ``_work`` and ``_sparsity_in``
companions, the calling convention) is tested with the versions in :data:`TESTED` — the
bounds of ``casadi`` in pyproject.toml.
"""

from __future__ import annotations

import warnings

import casadi as ca

from cmsgen.errors import FastPathWarning

__all__ = ["TESTED", "casadi_version", "check_casadi_version"]

#: Tested CasADi releases: lowest included, highest excluded (pyproject.toml agrees).
TESTED = ((3, 8), (3, 9))


def casadi_version(text: str | None = None) -> tuple[int, int]:
    """(major, minor) of the installed CasADi (or of ``text``).

    Examples
    --------
    >>> casadi_version("3.8.2"), casadi_version("3.10.0rc1")
    ((3, 8), (3, 10))
    """
    major, minor = (text if text is not None else ca.__version__).split(".")[:2]
    return int(major), int("".join(c for c in minor if c.isdigit()) or 0)


def check_casadi_version(text: str | None = None) -> bool:
    """Whether CasADi (``text``, default the installed one) is in the tested range; a
    :class:`~cmsgen.errors.FastPathWarning` naming the range when it is not.

    Examples
    --------
    >>> check_casadi_version("3.8.2")
    True
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     check_casadi_version("3.9.0"), str(w[0].message)[:40]
    (False, 'CasADi 3.9.0 is outside the tested range')
    """
    v = casadi_version(text)
    lo, hi = TESTED
    if lo <= v < hi:
        return True
    warnings.warn(f"CasADi {text or ca.__version__} is outside the tested range "
                  f">={lo[0]}.{lo[1]},<{hi[0]}.{hi[1]} of cmsgen's generated code: it may "
                  "build, but is not tested", FastPathWarning, stacklevel=2)
    return False
