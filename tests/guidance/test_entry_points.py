"""The same behaviour from every entry point, and a wheel that carries what a flight needs.

Each check runs a fresh ``python`` on this checkout, as a user's script, a notebook or
the console script starts it: one BLAS thread at ``import autopilot`` (numpy imported
before or after it, a user's own setting kept), ``autopilot --help`` without numba,
plot modules that leave matplotlib's backend alone.  The wheel is built from the
checkout's files (setup.py's build step) and read as installed.
"""

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from autopilot import BLAS_THREAD_KNOBS, __version__
from autopilot.core.datafiles import checkout_root, data_dir

REPO = Path(__file__).resolve().parents[2]
#: the knobs and the BLAS libraries' thread counts, printed by a fresh interpreter
REPORT = ("import json, os, threadpoolctl; print(json.dumps({'env': {k: os.environ.get(k) "
          "for k in autopilot.BLAS_THREAD_KNOBS}, 'threads': [i['num_threads'] for i in "
          "threadpoolctl.threadpool_info() if i['user_api'] == 'blas']}))")


def _python(code: str, *, env=None, cwd=REPO, path=REPO) -> str:
    """Run ``code`` in a fresh interpreter that imports ``autopilot`` from ``path``, with
    no thread knob set (this process's import set them) but those of ``env``."""
    env = {**{k: v for k, v in os.environ.items() if k not in BLAS_THREAD_KNOBS},
           **(env or {}), "PYTHONPATH": str(path)}
    proc = subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def _blas(prelude: str, **env) -> dict:
    return json.loads(_python(prelude + "\n" + REPORT, env=env))


@pytest.mark.parametrize("prelude", ["import autopilot\nimport numpy",
                                     "import numpy\nimport autopilot",
                                     "import numpy, scipy.linalg\nimport autopilot.flight"])
def test_import_runs_blas_on_one_thread(prelude):
    report = _blas(prelude)
    assert report["env"] == {k: "1" for k in BLAS_THREAD_KNOBS}
    assert report["threads"] and set(report["threads"]) == {1}, report


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="BLAS caps its threads at the cores")
@pytest.mark.parametrize("prelude", ["import autopilot\nimport numpy",
                                     "import numpy\nimport autopilot"])
def test_a_users_thread_setting_wins(prelude):
    report = _blas(prelude, OPENBLAS_NUM_THREADS="2")
    assert report["env"]["OPENBLAS_NUM_THREADS"] == "2"
    assert report["env"]["OMP_NUM_THREADS"] is None   # nothing else set either
    assert 2 in report["threads"], report


@pytest.mark.parametrize("argv", [["--help"], ["fly", "--help"], ["bench", "--help"]])
def test_help_does_not_import_numba(argv):
    out = _python("import runpy, sys\n"
                  f"sys.argv = ['autopilot', *{argv!r}]\n"
                  "try:\n    runpy.run_module('autopilot', run_name='__main__')\n"
                  "except SystemExit as e:\n    assert e.code == 0, e.code\n"
                  "print('LOADED', sorted(m for m in sys.modules if m.split('.')[0] in "
                  "('numba', 'llvmlite', 'jsbsim', 'osqp', 'matplotlib', 'dask')))")
    assert "usage: autopilot" in out
    assert out.splitlines()[-1] == "LOADED []"


def test_plot_modules_leave_the_backend_alone(tmp_path):
    png = tmp_path / "drawn.png"
    out = _python(
        "import sys, matplotlib\nmatplotlib.use('svg')\n"
        "import autopilot.plots.run, autopilot.plots.overlay, autopilot.plots.route\n"
        "import autopilot.apps.campaign.plots, autopilot.apps.compare.plots\n"
        "import autopilot.apps.duel, autopilot.apps.cli\n"
        "from autopilot.plots.canvas import subplots\n"
        "fig, axes = subplots(2, 1, figsize=(3, 2), sharex=True)\n"
        "axes[1].plot([0, 1], [1, 0])\n"
        f"autopilot.plots.run.save_figure(fig, {str(png)!r})\n"
        "print(matplotlib.get_backend(), 'matplotlib.pyplot' in sys.modules)")
    assert out.split() == ["svg", "False"]   # still the user's; pyplot never loaded
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_checkout_reads_its_own_data_folders():
    assert checkout_root() == REPO
    assert data_dir("jsbsim_data") == REPO / "jsbsim_data"
    assert data_dir("missions") == REPO / "missions"
    with pytest.raises(ValueError, match="allowed: jsbsim_data, missions"):
        data_dir("campaigns")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel built from the checkout's files, and its contents unpacked."""
    src, work = tmp_path_factory.mktemp("src"), tmp_path_factory.mktemp("wheel")
    for name in ("autopilot", "jsbsim_data", "missions"):
        shutil.copytree(REPO / name, src / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md"):
        shutil.copy2(REPO / name, src / name)
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet",
                           "-w", str(work / "dist"), str(src)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (wheel,) = (work / "dist").glob("autopilot-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        z.extractall(work / "site")
    return names, work / "site"


def test_the_wheel_carries_the_data_a_flight_needs(installed):
    names, _ = installed
    shipped = {p.relative_to(REPO).as_posix() for d in ("jsbsim_data", "missions")
               for p in (REPO / d).rglob("*") if p.is_file()}
    assert {f"autopilot/_data/{p}" for p in shipped} <= names
    assert {"autopilot/_data/missions/heading-bank30.yaml",
            "autopilot/_data/jsbsim_data/flightgear_output.xml.template",
            "autopilot/control/baselines/pid_gains.yaml",
            "autopilot/model/speed_limits.yaml"} <= names
    assert not any(n.startswith(("jsbsim_data/", "missions/", "tests/")) for n in names)


def test_the_installed_package_finds_its_data_outside_a_checkout(installed, tmp_path):
    _, site = installed
    out = _python(
        "import json\nfrom autopilot.core.datafiles import checkout_root, data_dir\n"
        "from autopilot.apps.bench.measure import code_version, resolve_mission\n"
        "from autopilot.plant.outputs import CSV_TEMPLATE\n"
        "from autopilot.control.baselines.pid import DEFAULT_GAINS_FILE\n"
        "print(json.dumps({'root': checkout_root(), 'missions': str(data_dir('missions')),"
        " 'bank30': str(resolve_mission('heading-bank30')), 'csv': CSV_TEMPLATE.is_file(),"
        " 'gains': DEFAULT_GAINS_FILE.is_file(), 'code': code_version()}))",
        cwd=tmp_path, path=site)
    r = json.loads(out)
    assert r["root"] is None and r["csv"] and r["gains"]
    assert r["missions"] == str(site / "autopilot" / "_data" / "missions")
    assert r["bank30"] == str(site / "autopilot" / "_data" / "missions" / "heading-bank30.yaml")
    assert r["code"] == {"commit": "installed", "version": __version__,
                         "changed_files": []}
