"""The one compiler setting of the model's physics (numba, cached on disk).

``cache=True``: only the first run after an install compiles (seconds); later
processes load the machine code from ``__pycache__`` (or numba's user cache when
the package directory is read-only).  ``error_model="numpy"``: a division by zero
gives inf/NaN as numpy would, and the controller's finiteness checks take it from
there, instead of raising inside a rollout.  No ``fastmath``: the compiled physics
rounds exactly like the Python it replaced (tests/test_model_compiled.py).

Start-up: the first compiled call makes numba load its typing registries, and one of
them (numba.np.arraymath) probes for a BLAS by importing scipy.linalg, 60-150 ms of
a 1 s flight (measured on this project's 2-core machine).  The kernels use no BLAS
(no np.dot, no np.linalg), so that module is imported here with the probe's import
failing; numba then only lacks BLAS-backed functions inside jitted code, which the
model never calls, and scipy.linalg imports as usual for anyone who needs it.
"""

import sys

import numba


def _import_arraymath_without_blas_probe():
    name = "scipy.linalg.cython_blas"
    if name in sys.modules or "numba.np.arraymath" in sys.modules:
        return  # scipy.linalg is loaded already (the probe is free) or it has run
    sys.modules[name] = None  # makes "import scipy.linalg.cython_blas" fail at once
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules[name]


_import_arraymath_without_blas_probe()

jit = numba.njit(cache=True, error_model="numpy")
