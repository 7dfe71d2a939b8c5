"""The one compiler setting of the compiled code (numba, cached on disk), and its cache.

``cache=True``: only the first run after an install compiles (seconds); later
processes load the machine code from ``__pycache__`` (or numba's user cache when
the package directory is read-only).  ``error_model="numpy"``: a division by zero
gives inf/NaN as numpy would, and the controller's finiteness checks take it from
there, instead of raising inside a rollout.  No ``fastmath``: the compiled physics
rounds in source order, like the numpy evaluator and definitions the tests hold it to
(tests/aircraft/test_aircraft_codegen.py, tests/model/test_model_compiled.py).

The cache is keyed on every source the kernels compile.  numba keys a cached
function on its own file only, so an edit to a function it calls from another module
(``eom`` of ``model/dynamics.py``, called by the entry points of ``model/drivers.py``)
would leave the old machine code running until the cache is deleted
(docs/performance.md).  Here every function
compiled from a file of this package is stamped with a digest of all the package's
compiled sources (:data:`COMPILED_SOURCES`): any edit to any of them is a cache miss
and a fresh compile.  An aircraft's model module, written outside the package, has
that digest in its file name (``autopilot.model.generated``).

Why numba's locator list is extended: numba offers no public way to stamp a cached
function with anything but its own file (its documentation says a change to another
file is not seen, and to delete the cache).  Its cache locators are classes of
``numba.core.caching`` picked from ``CacheImpl._locator_classes`` (``_CacheImpl`` and
``_...CacheLocator`` in older numba; the package supports numba >= 0.59).  The
setting ``NUMBA_CACHE_LOCATOR_CLASSES`` of recent numba only chooses among such
classes, holds for the whole process and would replace a user's own, and
``NUMBA_CACHE_DIR`` moves every library's cache without keying it.  So
three subclasses of numba's own locators, which claim only this package's files and
add the digest to numba's stamp, are put first in that list at import; every other
function is cached by numba as before (docs/development.md, "The cache").

Start-up: the first compiled call makes numba load its typing registries, and one of
them (numba.np.arraymath) probes for a BLAS by importing scipy.linalg, 60-150 ms of
a 1 s flight (measured on this project's 2-core machine).  The kernels use no BLAS
(no np.dot, no np.linalg), so that module is imported here with the probe's import
failing; numba then only lacks BLAS-backed functions inside jitted code, which the
model never calls, and scipy.linalg imports as usual for anyone who needs it.
"""

from __future__ import annotations

import functools
import hashlib
import os
import sys
from pathlib import Path

import numba
from numba.core import caching as _caching

#: the package's files the compiled kernels are made of (globs under ``autopilot/``)
COMPILED_SOURCES = ("core/jit.py", "model/*.py", "control/mpc/kernels.py", "aircraft/**/*.py",
                    "estimation/*.py")
#: the package directory this module belongs to
PACKAGE_DIR = Path(__file__).resolve().parent.parent


def _import_arraymath_without_blas_probe():
    name = "scipy.linalg.cython_blas"
    if name in sys.modules or "numba.np.arraymath" in sys.modules:
        return  # scipy.linalg is loaded already (the probe is free) or it has run
    sys.modules[name] = None  # makes "import scipy.linalg.cython_blas" fail at once
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules[name]


@functools.lru_cache(maxsize=8)
def sources_digest(package_dir: Path = PACKAGE_DIR) -> str:
    """A digest of every compiled source of the package at ``package_dir``.

    Parameters
    ----------
    package_dir : Path
        An ``autopilot`` package directory (the installed one by default).

    Returns
    -------
    str
        sha256 over the relative names and contents of :data:`COMPILED_SOURCES`.
    """
    h = hashlib.sha256()
    for pattern in COMPILED_SOURCES:
        for p in sorted(package_dir.glob(pattern)):
            h.update(p.relative_to(package_dir).as_posix().encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def package_of(py_file) -> Path | None:
    """The ``autopilot`` package directory a source file belongs to (None: not ours)."""
    for parent in Path(py_file).resolve().parents:
        if (parent / "core" / "jit.py").is_file() and parent.name == "autopilot":
            return parent
    return None


class _PackageStamp:
    """A cache locator mixin: functions of this package are stamped with the digest of
    all its compiled sources as well as their own file's."""

    @classmethod
    def from_function(cls, py_func, py_file):
        """Claim only the functions compiled from files of an ``autopilot`` package."""
        if package_of(py_file) is None:
            return None
        return super().from_function(py_func, py_file)

    def get_source_stamp(self):
        """numba's stamp of the function's file, and the package's digest."""
        return (super().get_source_stamp(), sources_digest(package_of(self._py_file)))


def _locator(base_name):
    base = getattr(_caching, base_name, None) or getattr(_caching, "_" + base_name)
    return type(f"Package{base_name}", (_PackageStamp, base), {})


def _install_locators():
    impl = getattr(_caching, "CacheImpl", None) or _caching._CacheImpl
    # in numba's own order: a user's NUMBA_CACHE_DIR first, then __pycache__, then the
    # user-wide cache
    ours = [_locator(n) for n in ("UserProvidedCacheLocator", "InTreeCacheLocator",
                                  "UserWideCacheLocator")]
    if not any(getattr(c, "__name__", "").startswith("Package") for c in
               impl._locator_classes):
        impl._locator_classes[0:0] = ours


def _marker() -> Path:
    """The file that says this package's kernels are compiled and cached."""
    name = f"compiled-{sources_digest()[:16]}-numba{numba.__version__}"
    in_tree = PACKAGE_DIR / "model" / "__pycache__"
    if os.access(in_tree if in_tree.exists() else in_tree.parent, os.W_OK):
        return in_tree / name
    # a read-only install: numba caches user-wide, and so do we
    from numba.misc.appdirs import AppDirs

    return Path(AppDirs(appname="numba", appauthor=False).user_cache_dir) / name


def cache_is_warm() -> bool:
    """Whether the compiled kernels of these sources are in the cache (a run after the
    first): a command can say "compiling" before a cold start's silent seconds."""
    return _marker().exists()


def mark_cache_warm() -> None:
    """Record that the kernels have been compiled and cached (after a first flight)."""
    try:
        marker = _marker()
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.touch()
        for old in marker.parent.glob("compiled-*"):
            if old != marker:
                old.unlink()    # the marker of older sources
    except OSError:
        pass   # no cache to speak of: the message comes again next time


_import_arraymath_without_blas_probe()
_install_locators()

jit = numba.njit(cache=True, error_model="numpy")
