"""The one compiler setting of the model's physics (numba, cached on disk).

``cache=True``: only the first run after an install compiles (seconds); later
processes load the machine code from ``__pycache__`` (or numba's user cache when
the package directory is read-only).  ``error_model="numpy"``: a division by zero
gives inf/NaN as numpy would, and the controller's finiteness checks take it from
there, instead of raising inside a rollout.  No ``fastmath``: the compiled physics
rounds exactly like the Python it replaced (tests/test_model_compiled.py).
"""

import numba

jit = numba.njit(cache=True, error_model="numpy")
