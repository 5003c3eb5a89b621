"""cmsgen's C kernels: their plans against numpy oracles, their translation unit strict and
sanitiser-clean, the AVX2/FMA path equal to the portable one to round-off."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import ModelError
from cmsgen.export.emit.codegen import load_function
from cmsgen.export.emit.kernel_plans import assembly_plan, block_solve_plan, mass_pattern
from cmsgen.export.emit.kernels import KERNEL_CFLAGS, KERNEL_DIR, external, plans_of
from cmsgen.export.emit.quadratic_plan import quadratic_plan

EPS = np.finfo(float).eps
DRIVER = Path(__file__).parents[3] / "codegen" / "driver.c"

# (n, const coordinates, bodies as (parent, joint, modal), links as (parent body, columns of
# Φ)): a root with modes, two leaves on it (one with joint axes and the parent's modal rows,
# one with a joint axis only), one grandchild; plus a root without parent chain.
LAYOUTS = {
    "tree": (14, [2, 3, 4, 7, 8, 9, 12, 13],
             [([0, 1], [], [2, 3, 4]), ([0, 1, 2], [5, 6], [7, 8]), ([0, 1], [9], []),
              ([0, 1, 2, 5, 6, 7], [10, 11], [12, 13])],
             [(-1, 0), (0, 1), (0, 0), (1, 1)]),
    "joint-only": (5, [3, 4], [([], [0, 1, 2], [3, 4])], [(-1, 0)]),
}


def _blocks(layout):
    n, const_ix, bodies, _ = LAYOUTS[layout]
    bodies = [tuple(np.array(v, dtype=np.int64) for v in b) for b in bodies]
    const = np.zeros((n, n))
    const[const_ix, const_ix] = 1.0 + np.arange(len(const_ix))
    return n, const, bodies


@pytest.mark.parametrize("layout", sorted(LAYOUTS), ids=sorted(LAYOUTS))
def test_assembly_equals_dense_oracle(layout):
    """M = M_c + Σ_i [J^P J^E 0]ᵀ𝕄_i[J^P J^E I] on the coordinates of body i, with
    J_i = [A_i J_parent, B_i Φ_i, E_i] (numpy, dense, every product of the definition), to
    round-off of its largest entry."""
    n, const, bodies = _blocks(layout)
    rng = np.random.default_rng(1)
    args, want, jacs, links = [], const.copy(), [], []
    for (par, joint, modal), (parent, mb) in zip(bodies, LAYOUTS[layout][3], strict=True):
        a_m, b_m = rng.normal(size=(6, 6)), rng.normal(size=(6, 6))
        phi = rng.normal(size=(6, mb))
        parts = ([a_m @ jacs[parent]] if parent >= 0 else []) + ([b_m @ phi] if mb else [])
        e = rng.normal(size=(6, par.size + joint.size - sum(x.shape[1] for x in parts)))
        k = np.hstack([*parts, e])
        jacs.append(k)
        links.append((parent, phi if mb else None))
        a = rng.normal(size=(6, 6))
        mrr, mrf = a @ a.T, rng.normal(size=(6, modal.size))
        args += [a_m if parent >= 0 else [], b_m if mb else [], e, mrr, mrf]
        ix = np.concatenate([par, joint, modal])
        t = np.zeros((ix.size, ix.size))
        t[:k.shape[1], :k.shape[1]] = k.T @ mrr @ k
        t[:k.shape[1], k.shape[1]:] = k.T @ mrf
        t[k.shape[1]:, :k.shape[1]] = (k.T @ mrf).T
        want[np.ix_(ix, ix)] += t
    f = external(assembly_plan(n, const, bodies, links))
    got = np.array(f(*args))
    assert f.sparsity_out(0) == mass_pattern(n, const, bodies)
    # each entry: sums of ≤ 4 bodies' products of ≤ 3 levels of 6 x 6 maps, 200 eps of the
    # largest entry is generous
    assert np.abs(got - want).max() <= 200 * EPS * np.abs(want).max()


def test_assembly_plan_refuses_a_link_that_does_not_fit():
    """A parent's Jacobian with more columns than the body's parent chain: ModelError."""
    bodies = [tuple(np.array(v, dtype=np.int64) for v in b)
              for b in (([0, 1], [], []), ([0], [2], []))]
    with pytest.raises(ModelError, match="link"):
        assembly_plan(3, np.zeros((3, 3)), bodies, [(-1, None), (0, None)])


def _spd(pattern: np.ndarray, rng) -> np.ndarray:
    """A random SPD matrix on a symmetric 0/1 pattern (diagonally dominant)."""
    a = rng.normal(size=pattern.shape) * pattern
    a = 0.5 * (a + a.T)
    return a + np.diag(np.abs(a).sum(axis=1) + 1.0)


@pytest.mark.parametrize("layout", sorted(LAYOUTS), ids=sorted(LAYOUTS))
def test_block_solve_equals_dense_solve(layout):
    """x = M⁻¹ r by leaf elimination equals LAPACK's solve, within cond(M) eps."""
    n, const, bodies = _blocks(layout)
    pattern = mass_pattern(n, const, bodies)
    dense = np.array(ca.DM(pattern, 1.0))
    m = _spd(dense, np.random.default_rng(2))
    kids = {tuple(b[0]) for b in bodies}
    leaves = [(np.concatenate([j, o]), p) for p, j, o in bodies
              if p.size and tuple(np.concatenate([p, j])) not in kids
              and not any(set(np.concatenate([j, o])) & set(q) for q, _, _ in bodies)]
    plan = block_solve_plan(pattern, leaves)
    assert plan is not None
    r = np.random.default_rng(3).normal(size=n)
    got = np.array(external(plan)(ca.DM(sp.csc_matrix(m * dense)), r)).ravel()
    want = np.linalg.solve(m, r)
    assert np.abs(got - want).max() <= 10 * np.linalg.cond(m) * EPS * np.abs(want).max()


def test_block_solve_refuses_a_leaf_coupled_outside_its_chain():
    """A leaf whose own coordinates couple to a coordinate outside its parent chain: no plan
    (the caller then warns and uses CasADi's LDLᵀ)."""
    a = np.eye(4)
    a[3, 0] = a[0, 3] = 0.1                 # own {3}, parent {1}: couples to 0
    a[3, 1] = a[1, 3] = 0.1
    assert block_solve_plan(ca.DM(sp.csc_matrix(a)).sparsity(),
                            [(np.array([3]), np.array([1]))]) is None


def test_quadratic_kernel_value_and_derivatives_equal_casadi():
    """A quadratic map's kernel and its fwd1/adj1 companions equal CasADi's own evaluation
    and AD of the same MX expression, to round-off."""
    rng = np.random.default_rng(4)
    m = 5
    e = ca.MX.sym("e", m)
    a, h = rng.normal(size=(12, m)), rng.normal(size=(6, m * m))
    quad = ca.mtimes(ca.DM(h), ca.vec(ca.mtimes(e, e.T)))
    f = ca.Function("q", [e], [ca.reshape(ca.mtimes(ca.DM(a[:6]), e) + quad, 2, 3),
                               ca.mtimes(ca.DM(a[6:]), e) + 1.0])
    g = external(quadratic_plan(f))
    x, d = ca.MX.sym("x", m), ca.MX.sym("d", m)
    for build in (lambda fn: fn(x)[0], lambda fn: ca.jtimes(ca.vec(fn(x)[0]), x, d),
                  lambda fn: ca.gradient(ca.sumsqr(fn(x)[0]) + ca.sum1(fn(x)[1]), x)):
        ev_k, ev_c = (ca.Function("t", [x, d], [build(fn)]) for fn in (g, f))
        p, s = rng.normal(size=m), rng.normal(size=m)
        got, want = np.array(ev_k(p, s)), np.array(ev_c(p, s))
        assert np.abs(got - want).max() <= 1e3 * EPS * max(1.0, np.abs(want).max())


def test_plans_of_refuses_a_foreign_external(tmp_path):
    """An external function that is no cmsgen kernel cannot be linked: said, not ignored."""
    src = tmp_path / "k.c"
    src.write_text("typedef long long int casadi_int;\n"
                   "int foreign(const double** a, double** r, casadi_int* i, double* w, int m)"
                   " { (void)i; (void)w; (void)m; r[0][0] = a[0][0]; return 0; }\n")
    subprocess.run(["cc", "-shared", "-fPIC", str(src), "-o", str(tmp_path / "libk.so")],
                   check=True)
    x = ca.MX.sym("x")
    f = ca.Function("f", [x], [ca.external("foreign", str(tmp_path / "libk.so"))(x)])
    with pytest.raises(ModelError, match="foreign"):
        plans_of([f])


@pytest.mark.parametrize("extra", [(), ("-Wpedantic", "-Wshadow", "-Wconversion")],
                         ids=["own-flags", "pedantic"])
def test_kernels_compile_without_warnings(tmp_path, extra):
    """The kernels' translation unit under its own flags (warnings are errors) and stricter
    ones still."""
    run = subprocess.run(["cc", *KERNEL_CFLAGS, *extra, "-Wno-sign-conversion", "-c",
                          str(KERNEL_DIR / "cmsgen_kernels.c"), "-o",
                          str(tmp_path / "k.o")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


def _select(lib: Path, isa: int) -> int:
    return ctypes.CDLL(str(lib)).cmsgen_kernels_select(isa)


def test_avx2_path_equals_portable_path(tree_library, tree_functions):
    """The same library with the kernels' portable C and with their AVX2/FMA build: equal to
    round-off (the two differ in FMA contraction and summation order of products of ≤ 50
    terms, so 1e3 eps of the largest entry bounds it). Needs a processor with AVX2/FMA."""
    lib = tree_library("free-root")
    model, _ = tree_functions("free-root")
    if _select(lib.library, 1) != 1:
        pytest.skip("this processor has no AVX2/FMA: only the portable path runs here")
    n = model.n_q
    rng = np.random.default_rng(5)
    x = np.r_[0.4 * rng.normal(size=n), rng.normal(size=n)]
    u = rng.normal(size=3)
    out = {}
    for isa in (0, 1):
        assert _select(lib.library, isa) == isa
        out[isa] = [np.array(load_function(lib, "mass_matrix")(x[:n])),
                    np.array(load_function(lib, "dynamics")(x, u))]
    _select(lib.library, -1)
    for p, v in zip(out[0], out[1], strict=True):
        assert np.abs(p - v).max() <= 1e3 * EPS * np.abs(p).max()
    # two different instruction streams ran (FMA rounds differently somewhere)
    assert any(not np.array_equal(p, v) for p, v in zip(out[0], out[1], strict=True))


def _sanitizer_runtime(tmp_path: Path) -> str | None:
    """None if cc links -fsanitize=address,undefined, else why not."""
    src = tmp_path / "probe.c"
    src.write_text("int main(void) { return 0; }\n")
    run = subprocess.run(["cc", "-fsanitize=address,undefined", str(src), "-o",
                          str(tmp_path / "probe")], capture_output=True, text=True)
    return None if run.returncode == 0 else run.stderr.strip().splitlines()[-1]


def test_generated_library_runs_clean_under_sanitizers(tree_library, tree_functions,
                                                       tmp_path):
    """Every C file of a generated library (CasADi's and the kernels' translation unit)
    rebuilt with -fsanitize=address,undefined, the C driver too, and the mass matrix and
    dynamics evaluated: no sanitizer report, and the values of the normal build."""
    why = _sanitizer_runtime(tmp_path)
    if why is not None:
        print(f"sanitizer runtimes missing: {why}")
        pytest.skip(f"the C compiler cannot link sanitizer runtimes: {why}")
    lib = tree_library("free-root")
    model, _ = tree_functions("free-root")
    flags = ["-O1", "-g", "-fno-omit-frame-pointer", "-fsanitize=address,undefined",
             "-fno-sanitize-recover=all"]
    for f in lib.directory.iterdir():
        if f.suffix in (".c", ".h"):
            shutil.copyfile(f, tmp_path / f.name)
    sources = sorted(p for p in tmp_path.glob("*.c") if p.name != "probe.c")
    so = tmp_path / "libsan.so"
    exe = tmp_path / "driver"
    # every translation unit and the driver compiled at once (as cmsgen's compile_sources
    # does), then the objects linked: the same flags and the same code as one cc command
    objects = [tmp_path / f"{k}_{p.stem}.o" for k, p in enumerate(sources)]
    compiles = [subprocess.Popen(["cc", *flags, "-fPIC", "-c", str(p), "-o", str(o)])
                for p, o in zip(sources, objects, strict=True)]
    compiles.append(subprocess.Popen(["cc", *flags, str(DRIVER), "-o", str(exe), "-ldl"]))
    assert [c.wait() for c in compiles] == [0] * len(compiles)
    subprocess.run(["cc", *flags, "-fPIC", "-shared", *map(str, objects), "-o", str(so),
                    "-lm"], check=True)
    n = model.n_q
    rng = np.random.default_rng(6)
    x = np.r_[0.4 * rng.normal(size=n), rng.normal(size=n)]
    for fn, inp in (("mass_matrix", [x[:n]]), ("dynamics", [x, rng.normal(size=3)])):
        run = subprocess.run([str(exe), str(so), f"{lib.name}_{fn}", "2"],
                             input="\n".join(" ".join(repr(float(v)) for v in a) for a in inp),
                             capture_output=True, text=True,
                             env={"ASAN_OPTIONS": "detect_leaks=0"})
        assert run.returncode == 0 and "runtime error" not in run.stderr \
            and "Sanitizer" not in run.stderr, run.stderr[-3000:]
        got = np.array(run.stdout.split(), dtype=float)
        want = np.concatenate([np.array(ca.DM(v).nonzeros()) for v in
                               load_function(lib, fn).call(inp)])
        # the same C at -O1 instead of -O2: equal to round-off (1e3 eps of the largest)
        assert got.shape == want.shape
        assert np.abs(got - want).max() <= 1e3 * EPS * np.abs(want).max()


def test_generated_text_is_casadis_own(tree_library, tree_functions, tmp_path):
    """No emitted text is edited: every ``<name>_<fn>.c`` of the library is byte for byte what
    CasADi's code generator writes for the function, and the kernels' files are the
    package's own."""
    from cmsgen.export.emit.codegen import _renamed
    from cmsgen.export.emit.kernels import KERNEL_FILES

    lib = tree_library("free-root")
    _, funcs = tree_functions("free-root")
    for fn, f in funcs.items():
        symbol = f"{lib.name}_{fn}"
        cg = ca.CodeGenerator(f"{symbol}.c", {"with_header": True})
        cg.add(_renamed(f, symbol))
        cg.generate(str(tmp_path) + "/")
        assert (lib.directory / f"{symbol}.c").read_text() == \
            (tmp_path / f"{symbol}.c").read_text()
    for name in KERNEL_FILES:
        assert (lib.directory / name).read_bytes() == (KERNEL_DIR / name).read_bytes()
    plans = (lib.directory / f"{lib.name}_kernels.c").read_text()
    assert "CMSGEN_EXTERNAL(" in plans and "for (" not in plans       # data, no code
