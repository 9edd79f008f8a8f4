"""The compiler for the engines' hot path: numba's nopython mode, cached on disk.

Every kernel is a plain Python function over floats, ints, tuples and flat float arrays (each
model's parameters packed once at load, e.g. cycle/turbofan_kernel.pack_turbofan), decorated
with `kernel`. Compiled, it runs as machine code; with NUMBA_DISABLE_JIT=1 in the environment the
very same function runs in the interpreter (tests/test_kernels.py runs both and compares). There
is no second copy of the physics. The kernels raise nothing: a point off the maps comes back as
non-finite values or a status, which their callers test (error_model "numpy": a division by zero
gives inf or nan, as in the arrays, not an exception).

A kernel is compiled at its first call and written to numba's disk cache (each module's
__pycache__, or numba's user cache directory where that is not writable, or NUMBA_CACHE_DIR);
later runs load it from there. The command line (plugin/__main__.py) imports every module with
kernels and, when the cache does not hold them all (the first run on a machine, or changed
code), says so (`announce`) and compiles them all before its command (cli/warm.py).
"""

from __future__ import annotations

import os

import numba

DISABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0")
_KERNELS: list = []


def kernel(fn):
    """A hot-path function: compiled (nopython, cached, no fast-math: the same IEEE arithmetic as
    the interpreter) unless NUMBA_DISABLE_JIT is set."""
    k = numba.njit(cache=True, nogil=True, error_model="numpy")(fn)
    _KERNELS.append(k)
    return k


def compiled() -> bool:
    return not DISABLED


def cached_everywhere(kernels) -> bool:
    """Whether every one of these kernels has an index in numba's disk cache."""
    for k in kernels:
        index = getattr(getattr(getattr(k, "_cache", None), "_cache_file", None), "_index_path",
                        None)
        if index is None or not os.path.exists(index):
            return False
    return True


def registered() -> list:
    """Every kernel of the modules imported so far."""
    return list(_KERNELS)


def announce(report) -> bool:
    """Tell report(message) when this run will compile kernels (the disk cache does not hold
    all those of the modules imported so far); True then."""
    if DISABLED or cached_everywhere(_KERNELS):
        return False
    report("compiling the engine kernels (first run on this machine, or changed code: a minute "
           "or two; later runs load them from the disk cache)")
    return True
