"""The generated aero source on disk, keyed so stale machine code never runs.

The generated module is an entry of the package's cache (:mod:`autopilot.core.cache`),
in its ``aircraft/`` folder, named ``<aircraft>_aero_<key>.py``.  The key
(:func:`cache_key`) hashes everything the source and numba's machine code depend on:
the bytes of every definition file read, the configuration, the source of the code
that reads the definition and writes the module and of what the module imports
(:data:`PRODUCERS`, with every module they import), and the numba, numpy and Python
versions.  numba's own cache (``cache=True``) keys on the generated file alone and
would not see a changed helper it calls, hence the key in the name: a different
definition, configuration or translator gives a different file, compiled afresh.

The file is written atomically (a temporary file renamed), so processes that
translate the same aircraft at once (a campaign's workers) do not see half a file.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from autopilot.aircraft.codegen.source import generate
from autopilot.core import cache

#: the modules that read a definition and write its aero module, and what the module
#: imports (each with every module of the package it imports)
PRODUCERS = ("autopilot.aircraft.aircraft", "autopilot.aircraft.codegen.source",
             "autopilot.aircraft.codegen.kernels", "autopilot.core.jit")


def cache_key(aircraft, package_dir=cache.PACKAGE_DIR) -> str:
    """The key of an aircraft's aero module.

    Parameters
    ----------
    aircraft : Aircraft
    package_dir : path
        The package whose sources are hashed (a test passes a copy).

    Returns
    -------
    str
        :func:`autopilot.core.cache.key` of the definition's files, the
        configuration, :data:`PRODUCERS` and the numba and numpy versions.
    """
    return cache.key(parts=(json.dumps(sorted(aircraft.configuration.items())),
                            cache.versions("numba", "numpy")),
                     files=aircraft.definition.read_files, code=PRODUCERS,
                     package_dir=package_dir)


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


def import_generated(path: Path, source: str, modname: str):
    """Write ``source`` to ``path`` (unless it holds it already) and import it once per
    process as module ``modname``: a generated module's numba cache is keyed on that
    file (``autopilot.core.jit``).

    Returns
    -------
    module
    """
    if not path.is_file() or path.read_text(encoding="utf-8") != source:
        cache.write_atomic(path, source)
    else:
        cache.mark_used(path)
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
    stem = f"{cache.safe_name(aircraft.name)}_aero_{key}"
    path = cache.folder("aircraft") / f"{stem}.py"
    title = f"Aircraft {aircraft.name}; cache key {key}."
    source, K = generate(aircraft.aero, title)
    mod = import_generated(path, source, f"autopilot_aero_{stem}")
    if mod.K_SIZE != len(K):
        raise RuntimeError(f"{path}: its constant array has {mod.K_SIZE} entries, the "
                           f"translator built {len(K)}")
    return CompiledAero(mod.forces_moments, mod.definitions, K, path,
                        len(aircraft.aero.propulsion))
