"""The identified engine tables and their on-disk cache.

An ``EngineTable`` is what the test stand (``propulsion_stand``) measured for one
engine: on a grid of altitude, speed and throttle, the steady propeller rpm (and blade
pitch of a variable-pitch propeller), or the steady thrust of a direct thruster, and
the engine's first-order throttle lag.  ``PropulsionTables`` holds one per engine
and the facts of how they were made.

The cache: one ``.npz`` file per aircraft and key, under ``cache_dir()``
(``$AUTOPILOT_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/autopilot``, else
``~/.cache/autopilot``), in ``propulsion/``.  The key is a SHA-256 of the stand's
code version, the jsbsim version, the stand's recipe (grid, mixture law, lag
steps) and the bytes of every file that defines the aircraft's propulsion (the
aircraft folder's XML files, the engine and thruster files), so editing any of them
or the stand makes a new table.  A file that does not load is measured again.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: environment variable naming the cache folder (tests point it at a temporary one)
CACHE_ENV = "AUTOPILOT_CACHE_DIR"
#: bump when the stand measures anything differently: old tables are then not used
STAND_VERSION = "1"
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


def cache_dir(root=None) -> Path:
    """The folder holding cached propulsion tables (created on first write).

    Parameters
    ----------
    root : path, optional
        A cache root to use instead of the environment's (its ``propulsion/``).
    """
    if root is not None:
        return Path(root) / "propulsion"
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env) / "propulsion"
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg else Path.home() / ".cache"
    return base / "autopilot" / "propulsion"


def cache_key(files, recipe: dict, jsbsim_version: str) -> str:
    """SHA-256 (hex) of the stand's version, the recipe and the files' bytes.

    Parameters
    ----------
    files : iterable of Path
        Every file the tables depend on (sorted here, so the order does not matter).
    recipe : dict
        JSON-able description of the grid and the stand's settings.
    jsbsim_version : str
    """
    digest = hashlib.sha256()
    digest.update(f"stand {STAND_VERSION} jsbsim {jsbsim_version}\n".encode())
    digest.update(json.dumps(recipe, sort_keys=True).encode())
    for path in sorted({Path(p).resolve() for p in files}):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_path(aircraft: str, key: str, root=None) -> Path:
    """Where the tables of ``aircraft`` with ``key`` are stored (``cache_dir(root)``)."""
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in aircraft)
    return cache_dir(root) / f"{safe}-{key[:20]}.npz"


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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz.tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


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
    except (OSError, ValueError, KeyError, json.JSONDecodeError):
        return None
    return PropulsionTables(tuple(engines), meta)
