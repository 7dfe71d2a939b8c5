"""INL-MPC autopilot: iterative nonlinear MPC flying JSBSim's Cessna 172 (c172p).

Importing the package makes BLAS run on one thread, whatever the entry point (the
command line, the Python API, ``examples/``, ``tools/``): the controller multiplies
12x12 to ~300x300 matrices, where threaded BLAS only adds overhead and fights the
flight loop for the cores (docs/performance.md, "One BLAS thread"). A user who sets
any of :data:`BLAS_THREAD_KNOBS` chooses the threads: nothing is changed then.
"""

import os
import sys

__version__ = "0.1.0"

#: the environment variables that set BLAS's (and OpenMP's) thread count
BLAS_THREAD_KNOBS = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS",
                     "VECLIB_MAXIMUM_THREADS", "BLIS_NUM_THREADS")


def _one_blas_thread() -> None:
    if any(k in os.environ for k in BLAS_THREAD_KNOBS):
        return
    for k in BLAS_THREAD_KNOBS:   # read by a BLAS loaded later, here or in a child
        os.environ[k] = "1"
    if "numpy" in sys.modules:    # its BLAS is loaded already: too late for the variables
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1, user_api="blas")


_one_blas_thread()
