"""The generated aero source on disk, keyed so stale machine code never runs.

The generated module goes to ``$AUTOPILOT_CACHE_DIR/aircraft/`` (default: the user
cache, ``$XDG_CACHE_HOME/autopilot`` or ``~/.cache/autopilot``), named
``<aircraft>_<key>.py``.  The key hashes everything the source and numba's machine
code depend on: the bytes of every definition file read, the configuration, the
translator's own sources (``autopilot/aircraft/*.py`` and the compiler setting
``autopilot/core/jit.py``), and the numba, numpy and Python versions.  numba's own
cache (``cache=True``) keys on the generated file alone and would not see a changed
helper it calls, hence the key in the name: a different definition, configuration
or translator gives a different file, compiled afresh.

The file is written atomically (a temporary file renamed), so processes that
translate the same aircraft at once (a campaign's workers) do not see half a file.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from autopilot.aircraft.codegen.source import generate

#: the environment variable that moves the cache (tests point it at a temp folder)
CACHE_ENV = "AUTOPILOT_CACHE_DIR"
_PACKAGE = Path(__file__).resolve().parents[2]   # autopilot/


def cache_dir() -> Path:
    """The folder for generated aero modules (created on demand)."""
    base = os.environ.get(CACHE_ENV)
    if base:
        root = Path(base)
    else:
        xdg = os.environ.get("XDG_CACHE_HOME")
        root = (Path(xdg) if xdg else Path.home() / ".cache") / "autopilot"
    d = root / "aircraft"
    d.mkdir(parents=True, exist_ok=True)
    return d


def translator_sources() -> list[Path]:
    """The files whose change must regenerate the code."""
    return sorted((_PACKAGE / "aircraft").rglob("*.py")) + [_PACKAGE / "core" / "jit.py"]


def cache_key(aircraft) -> str:
    """The hash of the definition, configuration, translator and compiler versions."""
    h = hashlib.sha256()
    for path in aircraft.definition.read_files:
        h.update(str(Path(path).name).encode())
        h.update(Path(path).read_bytes())
    h.update(json.dumps(sorted(aircraft.configuration.items())).encode())
    for path in translator_sources():
        h.update(path.name.encode())
        h.update(path.read_bytes())
    h.update(f"numba {numba.__version__} numpy {np.__version__} "
             f"python {sys.version}".encode())
    return h.hexdigest()[:24]


@dataclass(frozen=True)
class CompiledAero:
    """The compiled aero function of one aircraft.

    Attributes
    ----------
    forces_moments : numba dispatcher
        ``forces_moments(K, x, u, atm, prop)`` -> 13-tuple (see ``codegen``).
    definitions : numba dispatcher
        ``definitions(K, x, u, atm, prop, d0, d1)``.
    K : ndarray
        The aero constant array the function reads.
    path : Path
        The generated source file.
    n_prop : int
        Length of the ``prop`` array.
    """

    forces_moments: object
    definitions: object
    K: np.ndarray
    path: Path
    n_prop: int


def safe_name(name: str) -> str:
    """``name`` with every character but letters and digits made ``_`` (file names)."""
    return "".join(ch if ch.isalnum() else "_" for ch in name)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def import_generated(path: Path, source: str, modname: str):
    """Write ``source`` to ``path`` (unless it holds it already) and import it once per
    process as module ``modname``: a generated module's numba cache is keyed on that
    file (``autopilot.core.jit``).

    Returns
    -------
    module
    """
    if not path.is_file() or path.read_text(encoding="utf-8") != source:
        write_atomic(path, source)
    mod = sys.modules.get(modname)
    if mod is None:
        spec = importlib.util.spec_from_file_location(modname, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[modname] = mod
        spec.loader.exec_module(mod)
    return mod


def compiled_aero(aircraft) -> CompiledAero:
    """Generate (or reuse) and import the aero module of an aircraft.

    Parameters
    ----------
    aircraft : Aircraft

    Returns
    -------
    CompiledAero
    """
    key = cache_key(aircraft)
    stem = f"{safe_name(aircraft.name)}_{key}"
    path = cache_dir() / f"{stem}.py"
    title = f"Aircraft {aircraft.name}; cache key {key}."
    source, K = generate(aircraft.aero, title)
    mod = import_generated(path, source, f"autopilot_aero_{stem}")
    if mod.K_SIZE != len(K):
        raise RuntimeError(f"{path}: its constant array has {mod.K_SIZE} entries, the "
                           f"translator built {len(K)}")
    return CompiledAero(mod.forces_moments, mod.definitions, K, path,
                        len(aircraft.aero.propulsion))
