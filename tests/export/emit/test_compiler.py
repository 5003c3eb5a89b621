"""The compiler probe (:func:`cmsgen.export.emit.compiler.check_compiler`): which option a
compiler or flags that cannot build C is reported against."""

from __future__ import annotations

import shutil

import pytest

from cmsgen.errors import InputError
from cmsgen.export.emit.compiler import check_compiler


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
