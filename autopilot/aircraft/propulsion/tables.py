"""The identified engine tables and their on-disk cache.

An ``EngineTable`` is what the test stand (``propulsion_stand``) measured for one
engine: on a grid of altitude, speed and throttle, the steady propeller rpm (and blade
pitch of a variable-pitch propeller), or the steady thrust of a direct thruster, and
the engine's first-order throttle lag.  ``PropulsionTables`` holds one per engine
and the facts of how they were made.

The cache: one ``<aircraft>_tables_<key>.npz`` per aircraft and key in the
``propulsion/`` folder of the package's cache (:mod:`autopilot.core.cache`).  The key
(:func:`cache_key`) hashes the jsbsim, numpy and scipy versions, the stand's recipe
(grid, mixture law, lag steps), the bytes of every file that defines the aircraft's
propulsion (the aircraft folder's XML files, the engine and thruster files) and the
source of the code that reads them and measures (:data:`PRODUCERS`, with every module
of the package they import), so editing any of them makes a new table.  A file that
does not load is measured again.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from autopilot.core import cache

#: the modules that read an aircraft's propulsion and measure its tables (each with
#: every module of the package it imports)
PRODUCERS = ("autopilot.aircraft.propulsion.xml", "autopilot.aircraft.propulsion.stand")
#: what an EngineTable's speed axis can be
SPEED_AXES = ("axial_mps", "vt_mps", "mach")


@dataclass(frozen=True)
class EngineTable:
    """One engine's identified steady-state table and lag.

    Attributes
    ----------
    speed_axis : str
        What the speed axis is: ``"axial_mps"`` the air speed along the thruster's
        axis, m/s (a propeller's J); ``"vt_mps"`` the true airspeed, m/s;
        ``"mach"`` the Mach number (a turbine's engine tables are in Mach).
    h_m, speed, thtl : ndarray
        The grid's axes: altitude above sea level (m), speed (``speed_axis``),
        throttle command.
    rpm : ndarray or None
        (n_h, n_speed, n_thtl) steady propeller rpm (propellers).
    pitch_deg : ndarray or None
        Same shape: steady blade pitch of a variable-pitch propeller.
    thrust_n : ndarray or None
        Same shape: steady thrust along the thrust line (direct thrusters).
    tau_up_s, tau_down_s : float
        First-order time constants fitted to the thrust after a throttle step up and
        down (``propulsion_stand``), s; NaN when not identified.
    """

    speed_axis: str
    h_m: np.ndarray
    speed: np.ndarray
    thtl: np.ndarray
    rpm: np.ndarray | None = None
    pitch_deg: np.ndarray | None = None
    thrust_n: np.ndarray | None = None
    tau_up_s: float = float("nan")
    tau_down_s: float = float("nan")

    def __post_init__(self):
        if self.speed_axis not in SPEED_AXES:
            raise ValueError(f"EngineTable.speed_axis {self.speed_axis!r}: allowed {SPEED_AXES}")
        shape = (len(self.h_m), len(self.speed), len(self.thtl))
        for name in ("rpm", "pitch_deg", "thrust_n"):
            arr = getattr(self, name)
            if arr is not None and np.shape(arr) != shape:
                raise ValueError(f"EngineTable.{name}: shape {np.shape(arr)}, axes {shape}")
        if (self.rpm is None) == (self.thrust_n is None):
            raise ValueError("EngineTable: give rpm (a propeller) or thrust_n (direct)")
        for name in ("h_m", "speed", "thtl"):
            ax = np.asarray(getattr(self, name))
            if ax.ndim != 1 or len(ax) < 2 or np.any(np.diff(ax) <= 0):
                raise ValueError(f"EngineTable.{name}: needs >= 2 increasing values")

    @property
    def tau_s(self) -> float:
        """The mean of the up and down time constants, s."""
        return 0.5 * (self.tau_up_s + self.tau_down_s)


@dataclass(frozen=True)
class PropulsionTables:
    """Every engine's table, with how and when it was made.

    Attributes
    ----------
    engines : tuple of EngineTable
    meta : dict
        JSON-able facts: aircraft, key, jsbsim version, recipe, timing.
    """

    engines: tuple
    meta: dict = field(default_factory=dict)


def cache_key(files, recipe: dict, jsbsim_version: str,
              package_dir=cache.PACKAGE_DIR) -> str:
    """The key of an aircraft's tables (:func:`autopilot.core.cache.key`).

    Parameters
    ----------
    files : iterable of Path
        Every file the tables depend on (sorted there, so the order does not matter).
    recipe : dict
        JSON-able description of the grid and the stand's settings.
    jsbsim_version : str
    package_dir : path
        The package whose sources are hashed (a test passes a copy).

    Returns
    -------
    str
    """
    return cache.key(parts=(f"jsbsim {jsbsim_version}", cache.versions("numpy", "scipy"),
                            json.dumps(recipe, sort_keys=True)),
                     files=files, code=PRODUCERS, package_dir=package_dir)


def cache_path(aircraft: str, key: str, root=None) -> Path:
    """Where the tables of ``aircraft`` with ``key`` are stored.

    Parameters
    ----------
    aircraft : str
    key : str
    root : path, optional
        A cache root to use instead of the environment's (its ``propulsion/``).

    Returns
    -------
    Path
    """
    return cache.folder("propulsion", root, create=False) / (
        f"{cache.safe_name(aircraft)}_tables_{key}.npz")


def save(tables: PropulsionTables, path: Path) -> Path:
    """Write the tables atomically (a temporary file renamed into place)."""
    arrays = {"meta": np.array(json.dumps(tables.meta, sort_keys=True))}
    for e, eng in enumerate(tables.engines):
        arrays[f"e{e}_speed_axis"] = np.array(eng.speed_axis)
        arrays[f"e{e}_tau"] = np.array([eng.tau_up_s, eng.tau_down_s])
        for name in ("h_m", "speed", "thtl", "rpm", "pitch_deg", "thrust_n"):
            value = getattr(eng, name)
            if value is not None:
                arrays[f"e{e}_{name}"] = np.asarray(value, dtype=np.float64)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return cache.write_atomic(path, buf.getvalue())


def load(path: Path) -> PropulsionTables | None:
    """Read tables written by ``save``; None if the file is missing or unreadable."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            engines = []
            for e in range(int(meta["n_engines"])):
                opt = {n: z[f"e{e}_{n}"] if f"e{e}_{n}" in z else None
                       for n in ("rpm", "pitch_deg", "thrust_n")}
                up, down = (float(v) for v in z[f"e{e}_tau"])
                engines.append(EngineTable(
                    speed_axis=str(z[f"e{e}_speed_axis"]), h_m=z[f"e{e}_h_m"],
                    speed=z[f"e{e}_speed"], thtl=z[f"e{e}_thtl"],
                    tau_up_s=up, tau_down_s=down, **opt))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile,
            json.JSONDecodeError):
        return None     # missing, half-written by a crash or broken: measure again
    cache.mark_used(path)
    return PropulsionTables(tuple(engines), meta)
