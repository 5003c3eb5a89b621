"""The optimisation level of the C that cmsgen writes itself into a generated file.

A generated file is compiled with the caller's flags (``-O2 -fPIC`` by default). The code
cmsgen writes into it — the dense product kernels (:mod:`cmsgen.export.csimd`), the block
moves (:mod:`cmsgen.export.cmoves`) and the direct bodies of the assembly, Gram and
body-mass functions — is loops over small dense blocks with arguments that are constants at
every call site, where GCC's ``-O3`` (cloning for constant arguments, loop unswitching and
peeling, the dynamic vectoriser cost model) pays: the platform with 8 panels of
``benchmarks/bench_codegen.py`` evaluates ``mass_matrix`` in 17.2 µs with these regions at
``-O3`` against 20.5 µs with all of the file at ``-O2`` (the whole file at ``-O3``: 17.4 µs,
and a compile 20 % longer). So those regions, and only those, are wrapped in

    CMSGEN_O3_BEGIN … CMSGEN_O3_END

which is GCC's ``#pragma GCC optimize("O3")`` between ``push_options`` and ``pop_options``;
the code CasADi emits (the kinematics, every other nested function) keeps the caller's
flags. GCC's warning that an iteration of a loop of a clone for constant arguments would
overflow an index (``-Waggressive-loop-optimizations``, for trip counts no call has) is
silenced inside the regions. Other compilers (Clang included), and ``-DCMSGEN_NO_O3``,
get empty macros: the caller's flags everywhere. All of cmsgen's code must sit inside the
regions: GCC does not inline a function into one compiled with other optimisation options.
"""

from __future__ import annotations

__all__ = ["O3_MACROS", "at_o3"]

O3_MACROS = r"""#ifndef CMSGEN_O3_BEGIN
#if defined(__GNUC__) && !defined(__clang__) && !defined(CMSGEN_NO_O3)
#define CMSGEN_O3_BEGIN _Pragma("GCC push_options") _Pragma("GCC optimize(\"O3\")") \
  _Pragma("GCC diagnostic push") \
  _Pragma("GCC diagnostic ignored \"-Waggressive-loop-optimizations\"")
#define CMSGEN_O3_END _Pragma("GCC diagnostic pop") _Pragma("GCC pop_options")
#else
#define CMSGEN_O3_BEGIN
#define CMSGEN_O3_END
#endif
#endif
"""


def at_o3(code: str) -> str:
    """``code`` (C written by cmsgen) between ``CMSGEN_O3_BEGIN`` and ``CMSGEN_O3_END``,
    preceded by their (guarded) definitions :data:`O3_MACROS`; ``""`` stays ``""``.

    Examples
    --------
    >>> print(at_o3("static int one(void) { return 1; }\\n").splitlines()[-3:])
    ['CMSGEN_O3_BEGIN', 'static int one(void) { return 1; }', 'CMSGEN_O3_END']
    >>> at_o3("")
    ''
    """
    if not code:
        return code
    return O3_MACROS + "CMSGEN_O3_BEGIN\n" + code + ("" if code.endswith("\n") else "\n") \
        + "CMSGEN_O3_END\n"
