"""The compiler probe (:func:`cmsgen.export.emit.compiler.check_compiler`): which option a
compiler or flags that cannot build C is reported against."""

from __future__ import annotations

import shutil

import pytest

from cmsgen.errors import CmsgenError, InputError
from cmsgen.export.emit.compiler import check_compiler, compile_sources


@pytest.mark.parametrize(("cc", "cflags", "key", "match"), [
    ("cc", ("-O2", "-fPIC"), None, None),
    ("false", ("-O2", "-fPIC"), "cc", "'false' cannot compile and link C .*no message"),
    ("false", ("-O3",), "cc", "nor with the default -O2 -fPIC"),
    ("cc", ("-fno-such-flag-x",), "cflags", "-fno-such-flag-x"),
    ("no-such-cc-x", ("-O2", "-fPIC"), "cc", "no C compiler"),
], ids=["works", "failing-compiler", "failing-compiler-own-flags", "bad-flags", "missing"])
def test_check_compiler_names_what_is_at_fault(cc, cflags, key, match):
    """A compiler that exists but cannot build C is ``cc``'s fault whatever the flags (the
    default flags fail too); flags are at fault only where the default ones build."""
    if shutil.which("cc") is None or shutil.which("false") is None:
        pytest.skip("needs cc and false on PATH")
    if key is None:
        assert check_compiler(cc, cflags) is None
        return
    with pytest.raises(InputError, match=match) as err:
        check_compiler(cc, cflags)
    assert err.value.key == key


@pytest.mark.parametrize(("cflags", "defaults", "error", "key"), [
    (("-O2", "-fPIC"), ("-O2", "-fPIC"), CmsgenError, None),
    (("-O2", "-fPIC", "-Iinc"), ("-O2", "-fPIC"), InputError, "cflags"),
    (("-O2", "-fPIC", "-Iinc"), ("-O2", "-fPIC", "-Iinc"), CmsgenError, None),
], ids=["default-flags", "caller-flags", "flags-cmsgen-chose"])
def test_compile_error_blames_the_flags_only_when_the_caller_chose_them(tmp_path, cflags,
                                                                        defaults, error, key):
    """A source that does not compile is the caller's ``cflags`` fault only when the flags
    are not the ones cmsgen chose (``defaults``): the FMU wrapper is built with cmsgen's
    flags plus its own include folder, and its failure is no option's fault."""
    if shutil.which("cc") is None:
        pytest.skip("needs cc on PATH")
    (tmp_path / "bad.c").write_text("int f(void) { return }\n")
    with pytest.raises(CmsgenError, match="compilation failed") as err:
        compile_sources([tmp_path / "bad.c"], tmp_path / "libbad.so", cflags=cflags,
                        defaults=defaults)
    assert type(err.value) is error
    assert getattr(err.value, "key", None) == key
