"""The aircraft a comparison is made on, and part 0: its trim, model against JSBSim.

:class:`Scenario` names the aircraft of ``autopilot compare`` (issue 21) and where
every part looks at it: its cruise point (parts 0 and 3), the speeds of part 4's
trims and its envelope (part 1's samples), with the controller's default settings,
its model and a plant of it.  :func:`trim_comparison` is part 0: the model's
straight-and-level trim against JSBSim's, with issue 21's guards
(:data:`autopilot.compare.names.TRIM_LIMITS`).
"""

from __future__ import annotations

import dataclasses
import math

from autopilot.compare.names import MODE_TRIM_FRACTIONS, MODE_TRIM_ROUND_MPS, TRIM_LIMITS
from autopilot.model import AircraftModel
from autopilot.mpc.settings import MPCSettings


@dataclasses.dataclass
class Scenario:
    """The aircraft a comparison is made on, and where: its cruise point and envelope.

    Attributes
    ----------
    aircraft : str
        A wheel model name or an aircraft folder.
    configuration : dict or None
    limits : autopilot.limits.AircraftLimits
    name : str
        The aircraft's name.
    """

    aircraft: str
    configuration: dict | None
    limits: object
    name: str

    @classmethod
    def of(cls, aircraft="c172p", configuration: dict | None = None) -> Scenario:
        """The scenario of an aircraft (its limits derived or read from the cache)."""
        from autopilot.model.envelope import limits_for

        lim = limits_for(aircraft, configuration)
        return cls(str(aircraft), configuration or None, lim, lim.aircraft)

    @property
    def trim_h_m(self) -> float:
        """The cruise altitude: every trim of parts 0, 3 and 4."""
        return float(self.limits.cruise[0])

    @property
    def cruise_vt_mps(self) -> float:
        """The cruise speed: parts 0 and 3."""
        return float(self.limits.cruise[1])

    @property
    def mode_trims_mps(self) -> tuple:
        """Part 4's speeds: MODE_TRIM_FRACTIONS of the cruise speed, rounded to
        MODE_TRIM_ROUND_MPS, kept within the envelope's speeds (35, 45, 55 m/s on the
        c172p)."""
        lo, hi = self.limits.envelope["vt"]
        out = []
        for f in MODE_TRIM_FRACTIONS:
            v = MODE_TRIM_ROUND_MPS * round(f * self.cruise_vt_mps / MODE_TRIM_ROUND_MPS)
            v = float(min(max(v, MODE_TRIM_ROUND_MPS * math.ceil(lo / MODE_TRIM_ROUND_MPS)),
                          hi))
            if v not in out:
                out.append(v)
        return tuple(out)

    def settings(self) -> MPCSettings:
        """The controller's default settings for the aircraft (horizon, substeps,
        engine lag, typical deviations)."""
        return MPCSettings.for_aircraft(self.limits)

    def model(self, **options) -> AircraftModel:
        """The aircraft's model, with ``ModelOptions`` fields overridden."""
        from autopilot.model import model_for

        if not options:
            return model_for(self.aircraft, self.configuration)
        return AircraftModel(self.aircraft, configuration=self.configuration, **options)

    def plant(self, run_dir):
        """A JSBSim plant of the aircraft in its configuration."""
        from autopilot.plant import JSBSimPlant

        return JSBSimPlant(aircraft=self.aircraft, run_dir=run_dir,
                           configuration=self.configuration)


def trim_comparison(model, plant, h_m: float, vt_mps: float) -> dict:
    """Part 0: the model's level trim against JSBSim's at (h, vt), with issue 21's guards.

    Returns
    -------
    dict
        ``model`` and ``jsbsim``: {thtl, de_deg, da_deg, dr_deg, alpha_deg}; ``diff``
        (model minus JSBSim); ``guards``: {name: {value, limit, ok}} for
        :data:`TRIM_LIMITS`; ``ok``; ``h_m``, ``vt_mps``.
    """
    x, u = model.trim(vt_mps=vt_mps, h_m=h_m)
    xp = plant.reset(h_m=h_m, vt_mps=vt_mps)
    up = plant.trim_controls()

    def row(xx, uu):
        return {"thtl": float(uu[0]), "de_deg": float(uu[1]), "da_deg": float(uu[2]),
                "dr_deg": float(uu[3]), "alpha_deg": math.degrees(float(xx[1]))}
    ours, theirs = row(x, u), row(xp, up)
    diff = {k: ours[k] - theirs[k] for k in ours}
    guards = {k: {"value": abs(diff[k]), "limit": lim_, "ok": bool(abs(diff[k]) <= lim_)}
              for k, lim_ in TRIM_LIMITS.items()}
    return {"h_m": h_m, "vt_mps": vt_mps, "model": ours, "jsbsim": theirs, "diff": diff,
            "guards": guards, "ok": all(g["ok"] for g in guards.values())}


__all__ = ["Scenario", "trim_comparison"]
