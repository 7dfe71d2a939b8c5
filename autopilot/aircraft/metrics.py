"""The aircraft's reference geometry from ``<metrics>`` (JSBSim ``FGAircraft::Load``).

JSBSim reads the wing area, span and chord, the wing incidence, the tail areas and
arms and the locations AERORP, EYEPOINT and VRP (``src/models/FGAircraft.cpp``) and
publishes them as ``metrics/*`` properties, which the aerodynamics reads as
constants.  The model needs the wing area, span and chord and the aerodynamic
reference point; a definition without them is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.aircraft.xml.tree import Node, child_value, refusal, triplet
from autopilot.core.units import FTTOM, INCHTOFT, RADTODEG


@dataclass(frozen=True)
class Metrics:
    """Reference geometry in JSBSim's units (ft, in, rad), structural frame.

    Attributes
    ----------
    wingarea_ft2, wingspan_ft, chord_ft : float
    wing_incidence_rad : float
    htailarea_ft2, htailarm_ft, vtailarea_ft2, vtailarm_ft : float
    aero_rp_in, eyepoint_in, vrp_in : tuple of 3 float
        Structural frame (x aft, y right, z up), inches.
    """

    wingarea_ft2: float
    wingspan_ft: float
    chord_ft: float
    wing_incidence_rad: float
    htailarea_ft2: float
    htailarm_ft: float
    vtailarea_ft2: float
    vtailarm_ft: float
    aero_rp_in: tuple
    eyepoint_in: tuple
    vrp_in: tuple

    @property
    def S_m2(self) -> float:
        """Wing area, m^2."""
        return self.wingarea_ft2 * FTTOM * FTTOM

    @property
    def b_m(self) -> float:
        """Wing span, m."""
        return self.wingspan_ft * FTTOM

    @property
    def cbar_m(self) -> float:
        """Mean aerodynamic chord, m."""
        return self.chord_ft * FTTOM

    def properties(self) -> dict[str, float]:
        """The ``metrics/*`` properties JSBSim publishes (``FGAircraft::bind``)."""
        c, s, b = self.chord_ft, self.wingarea_ft2, self.wingspan_ft
        lbarh = self.htailarm_ft / c if c else 0.0
        lbarv = self.vtailarm_ft / c if c else 0.0
        vbarh = self.htailarm_ft * self.htailarea_ft2 / (c * s) if c and s else 0.0
        vbarv = self.vtailarm_ft * self.vtailarea_ft2 / (b * s) if c and s else 0.0
        out = {
            "metrics/Sw-sqft": s, "metrics/bw-ft": b, "metrics/cbarw-ft": c,
            "metrics/iw-rad": self.wing_incidence_rad,
            "metrics/iw-deg": self.wing_incidence_rad * RADTODEG,
            "metrics/Sh-sqft": self.htailarea_ft2, "metrics/lh-ft": self.htailarm_ft,
            "metrics/Sv-sqft": self.vtailarea_ft2, "metrics/lv-ft": self.vtailarm_ft,
            "metrics/lh-norm": lbarh, "metrics/lv-norm": lbarv,
            "metrics/vbarh-norm": vbarh, "metrics/vbarv-norm": vbarv,
        }
        for prefix, loc in (("aero-rp", self.aero_rp_in), ("eyepoint", self.eyepoint_in),
                            ("visualrefpoint", self.vrp_in)):
            for axis, v in zip("xyz", loc, strict=True):
                out[f"metrics/{prefix}-{axis}-in"] = v
        return out


def read_metrics(el: Node) -> Metrics:
    """Read ``<metrics>``; refuse it without wing area, span, chord or AERORP.

    Parameters
    ----------
    el : Node
        The ``<metrics>`` section.

    Returns
    -------
    Metrics
    """
    vals = {}
    for tag in ("wingarea", "wingspan", "chord"):
        unit = "FT2" if tag == "wingarea" else "FT"
        v = child_value(el, tag, unit)
        if not v > 0.0 or not math.isfinite(v):
            raise refusal(el.find(tag), f"{tag} must be a positive number, got {v:g}")
        vals[tag] = v
    locs = {}
    for loc in el.findall("location"):
        locs.setdefault(loc.get("name"), triplet(loc, "IN"))
    if "AERORP" not in locs:
        raise refusal(el, "no <location name=\"AERORP\"> (the aerodynamic reference "
                      "point)", "<location name=\"AERORP\" unit=\"IN\"> with x, y, z")
    return Metrics(
        wingarea_ft2=vals["wingarea"], wingspan_ft=vals["wingspan"], chord_ft=vals["chord"],
        wing_incidence_rad=child_value(el, "wing_incidence", "RAD", 0.0),
        htailarea_ft2=child_value(el, "htailarea", "FT2", 0.0),
        htailarm_ft=child_value(el, "htailarm", "FT", 0.0),
        vtailarea_ft2=child_value(el, "vtailarea", "FT2", 0.0),
        vtailarm_ft=child_value(el, "vtailarm", "FT", 0.0),
        aero_rp_in=locs["AERORP"], eyepoint_in=locs.get("EYEPOINT", (0.0, 0.0, 0.0)),
        vrp_in=locs.get("VRP", (0.0, 0.0, 0.0)))


def structural_to_body_ft(r_in, cg_in) -> tuple[float, float, float]:
    """A structural point (in) as a body-axis vector from the CG (ft).

    JSBSim ``FGMassBalance::StructuralToBody``: x forward, y right, z down.
    """
    return (INCHTOFT * (cg_in[0] - r_in[0]), INCHTOFT * (r_in[1] - cg_in[1]),
            INCHTOFT * (cg_in[2] - r_in[2]))
