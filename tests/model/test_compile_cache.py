"""numba's cache is keyed on every source the kernels compile.

numba keys a cached function on its own file only.  An aircraft's model module
(``autopilot.model.generated``, written to the aircraft cache) calls the rigid body
``eom`` of ``model/dynamics.py``: an edit there would leave the module's old machine
code running, were the module's name not keyed on the source of every module it
imports (``autopilot.core.cache.key``).  A copy of the package builds the c172p's
model, ``dynamics.py`` is edited, and the model must see the change.
"""

import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from autopilot.aircraft import load
from autopilot.aircraft.propulsion.entry import load_propulsion
from autopilot.core.jit import package_of, sources_digest

PKG = Path(__file__).resolve().parents[2] / "autopilot"

PROBE = """
import numpy as np
from autopilot.model import AircraftModel
m = AircraftModel("c172p")
x = np.array([45.0, 0.05, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1000.0])
u = np.array([0.6, 0.0, 0.0, 0.0])
print(repr(float(m.f(x, u)[0])), sum(m.kernels.f_point.stats.cache_hits.values()))
"""


def _run(root: Path, cache: Path) -> tuple[float, int]:
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=root, capture_output=True,
                         text=True, timeout=600,
                         env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin",
                              "AUTOPILOT_CACHE_DIR": str(cache)})
    assert out.returncode == 0, out.stderr
    value, hits = out.stdout.split()[-2:]
    return float(value), int(hits)


@pytest.mark.slow
def test_an_edit_to_a_callee_is_compiled_not_the_cached_code(tmp_path):
    copy = tmp_path / "autopilot"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__", "*.nbi",
                                                             "*.nbc"))
    cache = tmp_path / "cache"             # the copy's generated modules and tables
    ac = load("c172p")
    load_propulsion("c172p", mixture_gain=ac.mixture_gain, cache_root=cache)
    vt_dot, _ = _run(tmp_path, cache)           # compiles and caches
    again, hits = _run(tmp_path, cache)         # the cache, unchanged sources
    assert again == vt_dot and hits >= 1
    dynamics = copy / "model" / "dynamics.py"
    text = dynamics.read_text()
    edited = text.replace("- g * sth + fx0 * inv_m", "- g * sth + (fx0 + 1000.0) * inv_m")
    assert edited != text
    dynamics.write_text(edited)                 # drivers.py, which calls eom, is untouched
    changed, hits = _run(tmp_path, cache)
    assert hits == 0                            # a miss: compiled afresh
    # +1000 N along body x at alpha 0.05, beta 0: vt_dot grows by 1000 cos(alpha) / m
    # (the c172p's alpha-dot terms are lift and pitch only: none along the wind)
    assert changed - vt_dot == pytest.approx(1000.0 * math.cos(0.05) / ac.mass.mass_kg,
                                             rel=1e-6)


def test_the_digest_covers_every_compiled_source_and_only_those(tmp_path):
    copy = tmp_path / "autopilot"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__"))
    d0 = sources_digest(copy)
    (copy / "control" / "mpc" / "inlmpc.py").write_text("# not compiled code\n")
    assert sources_digest.__wrapped__(copy) == d0
    kernels = copy / "control" / "mpc" / "kernels.py"
    kernels.write_text(kernels.read_text() + "#\n")
    assert sources_digest.__wrapped__(copy) != d0
    assert package_of(copy / "model" / "drivers.py") == copy.resolve()
    assert package_of(tmp_path / "elsewhere.py") is None
