"""Propulsion of any JSBSim aircraft for the controller's model: the entry point.

``load_propulsion("c182")`` reads the aircraft's engines and thrusters
(``xml``), takes the engine tables from the cache or measures them on the
engine test stand (``stand``, a few seconds; ``tables`` for the
cache), and returns a ``Propulsion``.  Its ``pack(cg_m)`` gives the float block the
compiled ``kernel.propulsion`` reads::

    prop = load_propulsion("737")
    P = prop.pack(cg_m)                      # or append it to the model's K at base
    out = np.zeros((prop.n_engines, layout.N_OUT))
    fx, fy, fz, l, m, n, hx, hy, hz = propulsion(P, 0, x, thtl, rho, a_mps, out)

In flight nothing here touches JSBSim: the tables were measured offline, once per
aircraft, engine files and version of the stand's code (``tables.cache_key``).
"""

from __future__ import annotations

import dataclasses
import difflib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from autopilot.aircraft.propulsion import tables as cache
from autopilot.aircraft.propulsion.layout import PropulsionOptions, pack
from autopilot.aircraft.propulsion.xml import PropulsionSpec, read_propulsion
from autopilot.core.errors import AutopilotError

__all__ = ["Propulsion", "cache_files", "load_propulsion", "locate"]


def _root() -> Path:
    import jsbsim

    return Path(jsbsim.get_default_root_dir())


def locate(aircraft) -> tuple[Path, Path]:
    """(aircraft file, engine folder) of a wheel aircraft name or an aircraft folder.

    Parameters
    ----------
    aircraft : str or Path
        A model name from the ``jsbsim`` wheel's ``aircraft/`` folder (``"c172p"``),
        or a folder holding ``<folder name>.xml`` (then engines are looked for in its
        own ``Engines/`` folder, then in the wheel's ``engine/``).

    Raises
    ------
    AutopilotError
        No such aircraft (with the closest wheel names).
    """
    root = _root()
    path = Path(aircraft)
    if path.is_dir():
        xml = path / f"{path.name}.xml"
        if not xml.is_file():
            raise AutopilotError(f"aircraft folder {path}: no {path.name}.xml in it")
        return xml, root / "engine"
    xml = root / "aircraft" / str(aircraft) / f"{aircraft}.xml"
    if not xml.is_file():
        names = sorted(p.name for p in (root / "aircraft").iterdir() if p.is_dir())
        close = difflib.get_close_matches(str(aircraft), names, n=3)
        hint = f"; closest: {', '.join(close)}" if close else ""
        raise AutopilotError(f"aircraft {str(aircraft)!r}: not a folder and not a model of "
                             f"the jsbsim wheel{hint}")
    return xml, root / "engine"


def cache_files(spec: PropulsionSpec) -> list[Path]:
    """The files the tables' cache key hashes: the aircraft folder's XML, engines, thrusters."""
    return sorted(set(spec.files) | set(spec.aircraft_dir.rglob("*.xml")))


@dataclass(frozen=True)
class Propulsion:
    """An aircraft's engines, thrusters and identified tables.

    Attributes
    ----------
    spec : xml.PropulsionSpec
    tables : tables.PropulsionTables
    """

    spec: PropulsionSpec
    tables: cache.PropulsionTables

    @property
    def n_engines(self) -> int:
        """Number of engines."""
        return len(self.spec.engines)

    @property
    def tau_s(self) -> float:
        """The aircraft's throttle lag: the mean of every engine's up and down fits, s."""
        taus = [t.tau_s for t in self.tables.engines]
        return float(np.nanmean(taus)) if taus else float("nan")

    def pack(self, cg_m, options: PropulsionOptions | None = None) -> np.ndarray:
        """The float block of ``layout`` for moments about ``cg_m``.

        Parameters
        ----------
        cg_m : sequence of 3 float
            The model's CG, JSBSim structural frame (x aft, y right, z up), m.
        options : PropulsionOptions, optional

        Returns
        -------
        ndarray of float64
        """
        return pack(self.spec.engines, self.tables.engines, cg_m, options)

    def describe(self) -> list[dict]:
        """One line of facts per engine (kind, files, thruster, lag), for docs and check."""
        rows = []
        for eng, tab in zip(self.spec.engines, self.tables.engines, strict=True):
            thr = eng.thruster
            row = {"engine": eng.index, "kind": eng.kind, "name": eng.name,
                   "thruster": thr.kind, "location_m": [round(v, 4) for v in thr.location_m],
                   "tau_up_s": round(tab.tau_up_s, 3), "tau_down_s": round(tab.tau_down_s, 3)}
            if thr.propeller is not None:
                pr = thr.propeller
                row.update(diameter_m=round(pr.diameter_m, 4), sense=pr.sense,
                           variable_pitch=pr.variable_pitch, constant_speed=pr.constant_speed,
                           gear_ratio=pr.gear_ratio, p_factor_in=pr.p_factor_in,
                           tip_mach_tables=pr.ct_mach is not None or pr.cp_mach is not None)
            rows.append(row)
        return rows


def load_propulsion(aircraft="c172p", recipe=None, use_cache: bool = True,
                    cache_root=None, mixture_gain: float | None = None) -> Propulsion:
    """Read an aircraft's propulsion and get its engine tables (cached, or measured).

    Parameters
    ----------
    aircraft : str or Path
        A ``jsbsim`` wheel model name or an aircraft folder (``locate``).
    recipe : stand.Recipe, optional
        How the stand measures (default: ``stand.default_recipe``).
    use_cache : bool
        False: measure again and overwrite the cached tables.
    cache_root : path, optional
        The cache's root folder (default: :func:`autopilot.core.cache.root`).
    mixture_gain : float, optional
        The pistons' mixture law the tables are measured with (``Aircraft
        .mixture_gain``); default the recipe's.

    Returns
    -------
    Propulsion

    Raises
    ------
    AutopilotError
        A missing aircraft or engine file, an engine or thruster the model does not
        take, a malformed table, or engines that do not run on the stand.
    """
    import jsbsim

    from autopilot.aircraft.propulsion.stand import default_recipe, identify

    aircraft_file, engine_dir = locate(aircraft)
    spec = read_propulsion(aircraft_file, engine_dir)
    recipe = recipe or default_recipe(spec)
    if mixture_gain is not None:
        recipe = dataclasses.replace(recipe, mixture_gain=float(mixture_gain))
    key = cache.cache_key(cache_files(spec), recipe.to_dict(), jsbsim.__version__)
    path = cache.cache_path(spec.aircraft_dir.name, key, cache_root)
    tables = cache.load(path) if use_cache else None
    if tables is None or tables.meta.get("key") != key:
        tables = identify(spec, recipe)
        tables.meta["key"] = key
        try:
            cache.save(tables, path)
        except OSError:
            pass                        # a read-only cache: measure again next time
    return Propulsion(spec, tables)
