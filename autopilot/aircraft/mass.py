"""Mass, CG and inertia of the default loading, as JSBSim's ``FGMassBalance`` computes them.

JSBSim (``src/models/FGMassBalance.cpp``, ``Load`` and ``Run``;
``src/models/FGPropulsion.cpp``, ``CalculateTankInertias``;
``src/models/propulsion/FGTank.cpp``):

* weight = empty weight + point masses + tank contents;
* CG = the weighted mean of the empty CG (``<location name="CG">``), the point
  masses and the tanks (a tank's centre moves from its drain location to its
  location as it fills: contents / capacity of the way);
* inertia about the CG, body axes: the base inertia of ``<mass_balance>`` (its
  products of inertia negated into the tensor unless
  ``negated_crossproduct_inertia="false"``), plus the parallel-axis terms of the empty
  mass at the empty CG, of every point mass and of every tank, plus each point mass's
  own inertia (its ``<form>`` shape, or its ``ixx``.. elements) and a tank's
  "shrinking snowball" inertia 0.4 m r^2 x inertia_factor where it has a radius.

Everything here is in JSBSim's units (lbs, slug, in, ft); ``MassProperties`` gives
SI views.  The products of inertia are reported in the Stevens-Lewis sign
(Jxz = +integral of x z dm, body axes), which is minus the tensor's (1, 3) entry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from autopilot.aircraft.metrics import structural_to_body_ft
from autopilot.aircraft.xml.tree import Node, child_value, refusal, triplet
from autopilot.core.units import KG_PER_LB, KGM2_PER_SLUGFT2, LBTOSLUG, SLUGTOLB


@dataclass(frozen=True)
class PointMass:
    """A ``<pointmass>``: name, weight (lbs), structural location (in), own inertia."""

    name: str
    weight_lbs: float
    location_in: tuple
    inertia_slugft2: np.ndarray


@dataclass(frozen=True)
class Tank:
    """A ``<tank>``: contents and capacity (lbs), centre (in), own inertia (slug ft^2)."""

    contents_lbs: float
    capacity_lbs: float
    location_in: tuple
    inertia_slugft2: tuple


@dataclass(frozen=True)
class MassProperties:
    """The default loading.

    Attributes
    ----------
    empty_weight_lbs : float
    weight_lbs : float
    cg_in : tuple of 3 float
        Structural frame (x aft, y right, z up), inches.
    J_slugft2 : ndarray (3, 3)
        Inertia tensor about the CG, body axes (JSBSim's ``mJ``, ``get_J()``).
    point_masses : tuple of PointMass
    tanks : tuple of Tank
    """

    empty_weight_lbs: float
    weight_lbs: float
    cg_in: tuple
    J_slugft2: np.ndarray
    point_masses: tuple
    tanks: tuple

    @property
    def mass_kg(self) -> float:
        """Total mass, kg."""
        return self.weight_lbs * KG_PER_LB

    @property
    def cg_m(self) -> tuple:
        """CG in the structural frame, m."""
        return tuple(c * 0.0254 for c in self.cg_in)

    def inertia_kgm2(self) -> dict[str, float]:
        """Jx, Jy, Jz and the products Jxy, Jxz, Jyz (Stevens-Lewis sign), kg m^2."""
        J = self.J_slugft2 * KGM2_PER_SLUGFT2
        return {"Jx": float(J[0, 0]), "Jy": float(J[1, 1]), "Jz": float(J[2, 2]),
                "Jxy": float(-J[0, 1]), "Jxz": float(-J[0, 2]), "Jyz": float(-J[1, 2])}


def _inertia_matrix(el: Node) -> np.ndarray:
    """``ReadInertiaMatrix``: the base inertia tensor of an element (slug ft^2)."""
    v = {k: child_value(el, k, "SLUG*FT2", 0.0)
         for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
    ixx, iyy, izz = v["ixx"], v["iyy"], v["izz"]
    ixy, ixz, iyz = v["ixy"], v["ixz"], v["iyz"]
    if el.get("negated_crossproduct_inertia") == "false":
        return np.array([[ixx, ixy, -ixz], [ixy, iyy, iyz], [-ixz, iyz, izz]])
    return np.array([[ixx, -ixy, ixz], [-ixy, iyy, -iyz], [ixz, -iyz, izz]])


def _parallel_axis(mass_slug: float, r_in, cg_in) -> np.ndarray:
    """``GetPointmassInertia``: a point mass's inertia about the CG (slug ft^2)."""
    v = np.array(structural_to_body_ft(r_in, cg_in))
    sv = mass_slug * v
    xx, yy, zz = sv[0] * v[0], sv[1] * v[1], sv[2] * v[2]
    xy, xz, yz = -sv[0] * v[1], -sv[0] * v[2], -sv[1] * v[2]
    return np.array([[yy + zz, xy, xz], [xy, xx + zz, yz], [xz, yz, xx + yy]])


_SHAPES = ("tube", "cylinder", "sphere", "ball")


def _point_mass(el: Node) -> PointMass:
    loc = el.find("location")
    if loc is None:
        raise refusal(el, "point mass without <location>", "<location unit=\"IN\">")
    w = child_value(el, "weight", "LBS")
    form = el.find("form")
    J = np.zeros((3, 3))
    if form is not None:
        shape = form.get("shape")
        if shape not in _SHAPES:
            raise refusal(form, f"shape {shape!r} unknown", ", ".join(_SHAPES))
        r = child_value(form, "radius", "FT", 0.0)
        length = child_value(form, "length", "FT", 0.0)
        m = w / SLUGTOLB
        if shape == "tube":
            J[0, 0] = m * r * r
            J[1, 1] = J[2, 2] = (w / (SLUGTOLB * 12.0)) * (6.0 * r * r + length * length)
        elif shape == "cylinder":
            J[0, 0] = (w / (SLUGTOLB * 2.0)) * r * r
            J[1, 1] = J[2, 2] = (w / (SLUGTOLB * 12.0)) * (3.0 * r * r + length * length)
        elif shape == "sphere":
            J[0, 0] = J[1, 1] = J[2, 2] = (w / (SLUGTOLB * 3.0)) * r * r * 2.0
        else:
            J[0, 0] = J[1, 1] = J[2, 2] = (w / (SLUGTOLB * 5.0)) * r * r * 2.0
    else:
        J = _inertia_matrix(el)
    return PointMass(el.get("name"), w, triplet(loc, "IN"), J)


def _tank(el: Node) -> Tank:
    if el.find("grain_config") is not None:
        raise refusal(el.find("grain_config"), "solid-propellant tanks are not modelled",
                      "liquid tanks")
    loc = el.find("location")
    xyz = triplet(loc, "IN") if loc is not None else (0.0, 0.0, 0.0)
    drain_el = el.find("drain_location")
    drain = triplet(drain_el, "IN") if drain_el is not None else xyz
    capacity = child_value(el, "capacity", "LBS", 0.00001)
    contents = child_value(el, "contents", "LBS", 0.0)
    if capacity == 0.0:
        capacity, contents = 0.00001, 0.0
    if contents > capacity:
        raise refusal(el.find("contents"), f"contents {contents:g} lbs exceed the "
                      f"capacity {capacity:g} lbs", f"0 to {capacity:g} lbs")
    frac = contents / capacity
    centre = tuple(d + frac * (x - d) for d, x in zip(drain, xyz, strict=True))
    radius_in = child_value(el, "radius", "IN", 0.0)
    factor = child_value(el, "inertia_factor", "", 1.0)
    i = (contents * LBTOSLUG * factor * 0.4 * radius_in * radius_in / 144.0
         if radius_in > 0.0 else 0.0)
    return Tank(contents, capacity, centre, (i, i, i))


def read_mass(mass_balance: Node, propulsion: Node | None) -> MassProperties:
    """The default loading from ``<mass_balance>`` and the tanks of ``<propulsion>``.

    Parameters
    ----------
    mass_balance : Node
    propulsion : Node or None

    Returns
    -------
    MassProperties
    """
    base_J = _inertia_matrix(mass_balance)
    empty = child_value(mass_balance, "emptywt", "LBS", 0.0)
    cg_el = next((e for e in mass_balance.findall("location") if e.get("name") == "CG"),
                 None)
    # without one, JSBSim puts the empty CG at the structural origin
    base_cg = triplet(cg_el, "IN") if cg_el is not None else (0.0, 0.0, 0.0)
    pms = tuple(_point_mass(e) for e in mass_balance.findall("pointmass"))
    tanks = tuple(_tank(e) for e in propulsion.findall("tank")) if propulsion else ()
    weight = empty + sum(t.contents_lbs for t in tanks) + sum(p.weight_lbs for p in pms)
    if not weight > 0.0:
        raise refusal(mass_balance, f"total weight {weight:g} lbs", "a positive weight")
    moment = np.array(base_cg) * empty
    moment = moment + sum((np.array(p.location_in) * p.weight_lbs for p in pms),
                          np.zeros(3))
    moment = moment + sum((np.array(t.location_in) * t.contents_lbs for t in tanks),
                          np.zeros(3))
    cg = tuple(float(c) for c in moment / weight)
    J = base_J + _parallel_axis(LBTOSLUG * empty, base_cg, cg)
    for p in pms:
        J = J + _parallel_axis(LBTOSLUG * p.weight_lbs, p.location_in, cg)
        J = J + p.inertia_slugft2
    for t in tanks:
        J = J + _parallel_axis(LBTOSLUG * t.contents_lbs, t.location_in, cg)
        J = J + np.diag(t.inertia_slugft2)
    return MassProperties(empty, weight, cg, J, pms, tanks)
