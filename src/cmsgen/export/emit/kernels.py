"""cmsgen's hand-written C kernels, reached from CasADi graphs as external functions.

The kernels are real C in the package (``c/kernels/``: ``cmsgen_kernels.c`` and its
headers), compiled as their own translation unit with :data:`KERNEL_CFLAGS` (``-Wall
-Wextra -Werror``). A kernel is instantiated for one model by a :class:`Plan`: a constant
integer array (sizes, sparsity patterns, index maps) and a constant double array (values),
written as data into a C file of one line of code, ``CMSGEN_EXTERNAL(symbol, plan, data)``
(``c/kernels/cmsgen_external.h``), which defines the CasADi-convention entry points. So

    f = external(plan)          # casadi.external of the plan, compiled for this process

is a CasADi function that the virtual machine evaluates by calling the C, and that CasADi's
code generator emits as a call to ``symbol``: :func:`cmsgen.export.emit.codegen.generate_library`
links the kernels and the plans (:func:`plans_of`) into ``lib<name>.so``. CasADi's emitted
text is never edited.

The kernels run portable C, or the same C compiled for AVX2/FMA where the processor has them
(chosen at run time; ``cmsgen_kernels_select`` in ``cmsgen_kernels.h``).
"""

from __future__ import annotations

import atexit
import hashlib
import shutil
import subprocess
import tempfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from cmsgen.errors import CmsgenError, ModelError

__all__ = ["KERNEL_CFLAGS", "KERNEL_DIR", "KERNEL_FILES", "Plan", "external", "kernel_flags",
           "make_plan", "plans_of"]

KERNEL_DIR = Path(__file__).parent.parent / "c" / "kernels"
#: The kernels' C files (compiled) and headers, copied into every generated library folder.
KERNEL_FILES = ("cmsgen_kernels.c", "cmsgen_kernels.h", "cmsgen_kernels_impl.h",
                "cmsgen_external.h")
#: The kernels' own flags: warnings are errors, -O3 for the vectoriser.
KERNEL_CFLAGS = ("-O3", "-fPIC", "-std=c99", "-ffp-contract=fast", "-Wall", "-Wextra",
                 "-Werror")
KINDS = {"assemble": 1, "block_solve": 2, "quadratic": 3, "quadratic_fwd": 4,
         "quadratic_adj": 5, "gradient": 6}
_HEADER = 5

_PLANS: dict[str, Plan] = {}


def kernel_flags(cflags: Sequence[str] = ()) -> list[str]:
    """The flags of the kernels' translation unit: :data:`KERNEL_CFLAGS` and the target
    options of the caller's ``cflags`` (``-m…``, ``--target``, ``--sysroot``), which choose the
    machine, never the warnings or the optimisation.

    Examples
    --------
    >>> kernel_flags(["-O2", "-fPIC", "-march=native", "-DX"])[-1]
    '-march=native'
    """
    own = [f for f in cflags if f.startswith(("-m", "--target", "--sysroot"))]
    return [*KERNEL_CFLAGS, *own]


@dataclass(frozen=True, eq=False)
class Plan:
    """One kernel instance: ``ints`` (header, sparsity patterns, the kernel's part) and
    ``data`` (doubles), exported as ``symbol``."""

    symbol: str
    ints: np.ndarray
    data: np.ndarray
    companions: tuple[Plan, ...] = ()   # derivatives (fwd1_…, adj1_…), in the same C file

    def source(self) -> str:
        """The plan as a C file: two constant arrays and the entry points' macro (and those of
        its companions)."""
        return self._source() + "".join(c._source() for c in self.companions)

    def _source(self) -> str:
        ints = ",".join(str(int(v)) for v in self.ints)
        vals = ",".join(repr(float(v)) for v in self.data) or "0"
        return (f"/* cmsgen kernel plan {self.symbol}: data only (cmsgen_external.h) */\n"
                '#include "cmsgen_external.h"\n'
                f"static const cmsgen_int {self.symbol}_p[] = {{{ints}}};\n"
                f"static const double {self.symbol}_d[] = {{{vals}}};\n"
                f"CMSGEN_EXTERNAL({self.symbol}, {self.symbol}_p, {self.symbol}_d)\n")


def _sparsity(s: ca.Sparsity) -> list[int]:
    return [s.size1(), s.size2(), *s.colind(), *s.row()]


def make_plan(kind: str, inputs: Sequence[ca.Sparsity], outputs: Sequence[ca.Sparsity],
              work: int, part: Iterable[int], data: np.ndarray, *,
              companions: Sequence[tuple] = ()) -> Plan:
    """A :class:`Plan` of kernel ``kind`` with these input and output patterns, ``work``
    doubles of work vector and the kernel's own integers ``part`` (cmsgen_kernels_impl.h);
    its symbol is named after its content, so equal plans are one symbol. ``companions``
    are (prefix, kind, inputs, outputs, work) of its derivatives, exported as
    ``<prefix><symbol>`` (``fwd1_``, ``adj1_``: CasADi's names) with the same part and data.

    Examples
    --------
    >>> p = make_plan("assemble", [], [ca.Sparsity.dense(1, 1)], 1, [1, 0, 0, 1, 1, 0, 0, 0, 1],
    ...               np.array([2.5]))
    >>> p.symbol.startswith("cmsgen_assemble_"), p.ints[:5].tolist()
    (True, [1, 0, 1, 1, 11])
    """
    pats = [_sparsity(s) for s in (*inputs, *outputs)]
    offsets, at = [], _HEADER + len(pats)
    for s in pats:
        offsets.append(at)
        at += len(s)
    part = list(part)
    ints = np.array([KINDS[kind], len(inputs), len(outputs), int(work), at, *offsets,
                     *(v for s in pats for v in s), *part], dtype=np.int64)
    data = np.asarray(data, dtype=float).ravel()
    digest = hashlib.sha1(ints.tobytes() + data.tobytes()).hexdigest()[:16]
    symbol = f"cmsgen_{kind}_{digest}"
    if symbol in _PLANS:
        return _PLANS[symbol]
    comp = tuple(Plan(prefix + symbol, make_plan(k, i, o, w, part, np.zeros(0)).ints, data)
                 for prefix, k, i, o, w in companions)
    plan = Plan(symbol, ints, data, comp)
    for p in (plan, *comp):
        _PLANS[p.symbol] = plan
    return plan


_RUNTIME: dict[str, Path] = {}


def _run(cmd: list[str]) -> None:
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode:
        raise CmsgenError(f"compiling cmsgen's kernels failed ({' '.join(cmd)}):\n"
                          + run.stderr.strip()[-2000:])


def _runtime_object() -> Path:
    """The kernels compiled once per process (position-independent object)."""
    if "dir" not in _RUNTIME:
        if shutil.which("cc") is None:
            raise CmsgenError("cmsgen's C kernels need a C compiler 'cc' on PATH")
        d = Path(tempfile.mkdtemp(prefix="cmsgen-kernels-"))
        atexit.register(shutil.rmtree, d, True)
        obj = d / "cmsgen_kernels.o"
        _run(["cc", *KERNEL_CFLAGS, "-c", str(KERNEL_DIR / "cmsgen_kernels.c"), "-o",
              str(obj)])
        _RUNTIME["dir"], _RUNTIME["obj"] = d, obj
    return _RUNTIME["obj"]


def external(plan: Plan) -> ca.Function:
    """``casadi.external(plan.symbol, …)`` of the plan, compiled (once per process) into a
    library of this process's temporary folder with the kernels.

    Examples
    --------
    >>> p = make_plan("assemble", [], [ca.Sparsity.dense(1, 1)], 1, [1, 0, 0, 1, 1, 0, 0, 0, 1],
    ...               np.array([2.5]))
    >>> float(external(p)()["o0"])
    2.5
    """
    obj = _runtime_object()
    lib = obj.parent / f"lib{plan.symbol}.so"
    if not lib.exists():
        src = obj.parent / f"{plan.symbol}.c"
        src.write_text(plan.source())
        _run(["cc", *KERNEL_CFLAGS, f"-I{KERNEL_DIR}", "-shared", str(src), str(obj), "-o",
              str(lib), "-lm"])
    return ca.external(plan.symbol, str(lib))


def plans_of(functions: Iterable[ca.Function]) -> list[Plan]:
    """The kernel plans the functions call (nested external functions), each once.

    Raises :class:`ModelError` for an external function that is no cmsgen kernel (its C
    is not known, so the library could not be linked).

    Examples
    --------
    >>> from cmsgen.export.emit.kernel_plans import block_solve_plan
    >>> p = block_solve_plan(ca.Sparsity.diag(2), [])
    >>> m, r = ca.MX.sym("m", ca.Sparsity.diag(2)), ca.MX.sym("r", 2)
    >>> f = ca.Function("f", [m, r], [2 * external(p).call([m, r])[0]])
    >>> [q.symbol for q in plans_of([f])] == [p.symbol]
    True
    """
    out: dict[str, Plan] = {}
    for f in functions:
        for g in [f, *f.find_functions()]:
            if not g.is_a("External"):
                continue
            if g.name() not in _PLANS:
                raise ModelError(f"{g.name()} is an external function that is not a cmsgen "
                                 "kernel: its C cannot be linked into the library")
            out[_PLANS[g.name()].symbol] = _PLANS[g.name()]
    return list(out.values())
