"""numba's cache is keyed on every source the kernels compile (issue 20).

numba keys a cached function on its own file only: an edit to ``model/forces.py``
(called from ``model/kernels.py``) would leave the old machine code running.  A copy
of the package is compiled, a callee edited, and the kernel must see the change.
"""

import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from autopilot.model import C172Model
from autopilot.model.jit import package_of, sources_digest

PKG = Path(__file__).resolve().parent.parent / "autopilot"

PROBE = """
import numpy as np
from autopilot.model import C172Model
from autopilot.model import kernels
m = C172Model()
x = np.array([45.0, 0.05, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1000.0])
u = np.array([0.6, 0.0, 0.0, 0.0])
print(repr(float(m.f(x, u)[0])), sum(kernels.f_point.stats.cache_hits.values()))
"""


def _run(root: Path) -> tuple[float, int]:
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=root, capture_output=True,
                         text=True, env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"},
                         timeout=600)
    assert out.returncode == 0, out.stderr
    value, hits = out.stdout.split()[-2:]
    return float(value), int(hits)


@pytest.mark.slow
def test_an_edit_to_a_callee_is_compiled_not_the_cached_code(tmp_path):
    copy = tmp_path / "autopilot"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__", "*.nbi",
                                                             "*.nbc"))
    vt_dot, _ = _run(tmp_path)                  # compiles and caches
    again, hits = _run(tmp_path)                # the cache, unchanged sources
    assert again == vt_dot and hits >= 1
    forces = copy / "model" / "forces.py"
    text = forces.read_text()
    edited = text.replace("return (fx + thrust, fy, fz,", "return (fx + thrust + 1000.0, fy, fz,")
    assert edited != text
    forces.write_text(edited)                   # kernels.py itself is untouched
    changed, hits = _run(tmp_path)
    assert hits == 0                            # a miss: compiled afresh
    # +1000 N along body x at alpha 0.05: vt_dot grows by 1000 cos(alpha) / m
    mass = C172Model().data.mass
    assert changed - vt_dot == pytest.approx(1000.0 * math.cos(0.05) / mass, rel=1e-6)


def test_the_digest_covers_every_compiled_source_and_only_those(tmp_path):
    copy = tmp_path / "autopilot"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__"))
    d0 = sources_digest(copy)
    (copy / "mpc" / "inlmpc.py").write_text("# not compiled code\n")
    assert sources_digest.__wrapped__(copy) == d0
    (copy / "mpc" / "kernels.py").write_text((copy / "mpc" / "kernels.py").read_text() + "#\n")
    assert sources_digest.__wrapped__(copy) != d0
    assert package_of(copy / "model" / "kernels.py") == copy.resolve()
    assert package_of(tmp_path / "elsewhere.py") is None
