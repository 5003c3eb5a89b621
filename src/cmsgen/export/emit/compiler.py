"""The system C compiler: probed before a model is built, then run on generated sources.

``check_compiler`` compiles and links a one-line file shaped like CasADi's output, so that a
missing compiler or flags it refuses are an input error (``--cc``, ``--cflags``) before any
work. ``compile_sources`` compiles every source in parallel, one process each (cmsgen's own
kernels with warnings as errors), and links them: a shared library or an executable.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

from cmsgen.errors import CmsgenError, InputError
from cmsgen.export.emit.kernels import kernel_flags
from cmsgen.runtime.progress import stage

__all__ = ["check_compiler", "compile_sources"]


#: A C file shaped like the generated code (math, static helpers and tables, some unused).
_PROBE = """#include <math.h>
typedef long long int casadi_int;
static const casadi_int probe_s0[3] = {1, 2, 3};
static double probe_helper(double x) { return sqrt(fabs(x)); }
double cmsgen_probe(const double* x) { return probe_helper(x[0]) + (double)probe_s0[0]; }
"""


def _first_error(stderr: str) -> str:
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    first = next((ln for ln in lines if "error" in ln.lower()), lines[0] if lines else "")
    return first[:300] or "no message"


#: The flags the library is compiled with unless others are given.
DEFAULT_CFLAGS = ("-O2", "-fPIC")


def _probe(cc: str, cflags: Sequence[str]) -> str | None:
    """Compile and link :data:`_PROBE` with ``cc cflags``: None if it builds, else what went
    wrong (the compiler's first error line, or its exit status when it says nothing)."""
    with tempfile.TemporaryDirectory(prefix="cmsgen-cc-") as tmp:
        src = Path(tmp) / "probe.c"
        src.write_text(_PROBE)
        for cmd in ([cc, *cflags, "-c", str(src), "-o", str(src.with_suffix(".o"))],
                    [cc, *cflags, "-shared", str(src.with_suffix(".o")), "-o",
                     str(Path(tmp) / "libprobe.so")]):
            try:
                run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            except (OSError, subprocess.TimeoutExpired) as exc:
                raise InputError(f"cannot run {cc!r}: {exc}", key="cc") from None
            if run.returncode:
                if not (run.stderr.strip() or run.stdout.strip()):
                    return f"it exits with status {run.returncode} and no message"
                return _first_error(run.stderr or run.stdout)
    return None


def check_compiler(cc: str = "cc", cflags: Sequence[str] = DEFAULT_CFLAGS) -> None:
    """Compile and link a one-line C file with ``cc cflags``: refuse a compiler or flags that
    cannot build the library, before any model is built.

    Raises :class:`InputError` naming ``--cc`` (no such compiler, or one that cannot build
    the file with the default flags either) or ``--cflags`` (flags other than the default
    that the compiler refuses, where it builds the file with the default ones), with the
    compiler's first error line.

    Examples
    --------
    >>> check_compiler("cc", ("-O2", "-fPIC"))
    >>> check_compiler("cc", ("-fno-such-flag",))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: cflags: 'cc -fno-such-flag' cannot compile C: ...
    >>> check_compiler("false")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: cc: 'false' cannot compile and link C (with -O2 -fPIC): it \
exits with status 1 and no message
    """
    if shutil.which(cc) is None:
        raise InputError(f"no C compiler {cc!r} found on PATH (install gcc or clang, or name "
                         "one)", key="cc")
    error = _probe(cc, cflags)
    if error is None:
        return
    if tuple(cflags) != DEFAULT_CFLAGS and _probe(cc, DEFAULT_CFLAGS) is None:
        raise InputError(f"{' '.join([cc, *cflags])!r} cannot compile C: {error}",
                         key="cflags")
    tried = " ".join(cflags) + ("" if tuple(cflags) == DEFAULT_CFLAGS else
                                f", nor with the default {' '.join(DEFAULT_CFLAGS)}")
    raise InputError(f"{cc!r} cannot compile and link C (with {tried}): {error}", key="cc")


@stage("C compilation")
def compile_sources(sources: Sequence[Path], library: Path, *, cc: str = "cc",
                    cflags: Sequence[str] = DEFAULT_CFLAGS,
                    link: Sequence[str] = ("-shared",),
                    kernels: Sequence[Path] = (),
                    defaults: Sequence[str] = DEFAULT_CFLAGS) -> Path:
    """Compile C ``sources`` (in parallel, one process each) and link them into ``library``.

    ``cc cflags -c`` compiles each source; ``kernels`` are cmsgen's own C files
    (:mod:`cmsgen.export.emit.kernels`), each its own translation unit compiled with
    :func:`~cmsgen.export.emit.kernels.kernel_flags` of ``cflags`` (warnings are errors) by the
    same ``cc``. ``cc cflags link OBJECTS -o library -lm`` links: a shared library by
    default, a (static) executable with ``link=("-static",)`` — e.g. a cross compiler's
    build of the library's sources with a driver's ``main``.

    Raises :class:`InputError` (key ``cc``) when there is no such compiler, and
    :class:`CmsgenError` when it fails (its message quoted; :class:`InputError` keyed
    ``cflags`` when the flags are not ``defaults``, the ones cmsgen chose: the caller's
    flags are then at fault).

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> (d / "a.c").write_text("int one(void) { return 1; }\\n")
    28
    >>> compile_sources([d / "a.c"], d / "liba.so").name
    'liba.so'
    >>> (d / "main.c").write_text("int one(void);\\nint main(void) { return one() - 1; }\\n")
    52
    >>> exe = compile_sources([d / "a.c", d / "main.c"], d / "one", link=())
    >>> subprocess.run([str(exe)]).returncode
    0
    """
    if shutil.which(cc) is None:
        raise InputError(f"no C compiler {cc!r} found on PATH (install gcc or clang, or name "
                         "one)", key="cc")
    library = Path(library)
    own = kernel_flags(cflags)
    jobs = [(Path(s), list(cflags)) for s in sources] + [(Path(k), own) for k in kernels]
    with tempfile.TemporaryDirectory(dir=library.parent, prefix=".objects.") as tmp:
        # objects beside the output, not the sources (whose folders may not be ours)
        objects = [Path(tmp) / f"{k}_{s.stem}.o" for k, (s, _) in enumerate(jobs)]
        procs = [subprocess.Popen([cc, *flags, "-c", str(s), "-o", str(o)],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for (s, flags), o in zip(jobs, objects, strict=True)]
        errors, kernel_errors = [], []
        for (s, flags), p in zip(jobs, procs, strict=True):
            _, err = p.communicate()
            if p.returncode:
                (kernel_errors if flags is own else errors).append(
                    f"{s.name}: {err.strip()[-2000:]}")
        if kernel_errors:
            raise CmsgenError(f"cmsgen's C kernels failed to compile ({cc} {' '.join(own)}):\n"
                              + "\n".join(kernel_errors))
        if errors:
            if tuple(cflags) != tuple(defaults):     # the user's flags: their input at fault
                raise InputError(f"C compilation failed with {' '.join([cc, *cflags])!r}: "
                                 f"{_first_error(chr(10).join(errors))}", key="cflags")
            raise CmsgenError(f"C compilation failed ({cc} {' '.join(cflags)}):\n"
                              + "\n".join(errors))
        linked = subprocess.run([cc, *cflags, *link, *map(str, objects), "-o", str(library),
                                 "-lm"], capture_output=True, text=True)
    if linked.returncode:
        raise CmsgenError(f"linking {library.name} failed: {linked.stderr.strip()[-2000:]}")
    return library
