"""Loading the plant through JSBSim's point masses (docs/jsbsim-c172p.md, "Loading").

A mission's ``plant:`` loading (payload and CG shift) is the plant's only: the
controller's model keeps its nominal mass.  On the c172p, point masses [1] (front
passenger), [2] and [3] (rear seats) are 0 lb by default: [1] carries the payload at
the CG, [2] and [3] a +-LOADING_DIPOLE_LB pair on either side of the CG that moves it
without changing the mass.
"""

from __future__ import annotations

from autopilot import jsbsim_props as jp
from autopilot import limits
from autopilot.errors import AutopilotError
from autopilot.plant.session import FT_TO_M, IN_TO_M, KG_TO_LB, Session

#: the point masses that carry the loading (see the module docstring)
PAYLOAD_POINTMASS = 1
DIPOLE_POINTMASSES = (2, 3)
#: the dipole's weights, lb: the pair sits +-a from the CG with a = shift * W / (2 * 100)
#: (about 67 in for the largest shift, 0.18 m forward)
LOADING_DIPOLE_LB = 100.0

_POINTMASS_PROPS = (jp.POINTMASS_WEIGHT_LBS, jp.POINTMASS_X_IN, jp.POINTMASS_Y_IN,
                    jp.POINTMASS_Z_IN)


class Loading:
    """The point masses that load the plant, and the mass properties they give.

    Parameters
    ----------
    session : Session
    """

    def __init__(self, session: Session):
        self.session = session
        self.aircraft = session.aircraft
        self._defaults = {
            i: tuple(session.get(jp.pointmass(n, i)) for n in _POINTMASS_PROPS)
            for i in (PAYLOAD_POINTMASS, *DIPOLE_POINTMASSES)}

    def restore(self) -> None:
        """Put the loading point masses back to the aircraft file's values."""
        for i, values in self._defaults.items():
            for name, v in zip(_POINTMASS_PROPS, values, strict=True):
                self.session.set(jp.pointmass(name, i), v)

    def apply(self, payload_kg: float, cg_x_m: float) -> None:
        """Load the plant: ``payload_kg`` at the CG, the CG moved ``cg_x_m`` forward.

        The payload is one point mass at the current (default) CG, so the CG stays and
        its inertia contribution is zero; a negative payload is a negative point mass
        there, standing for removed load.  The CG shift is a pair of +-100 lb point
        masses at the CG height, at x_cg -+ a in JSBSim's structural frame (x aft): it
        adds no mass, moves the CG by 2 * 100 lb * a / W forward and changes Iyy by
        little (measured: -0.8 % at 0.13 m, -1.5 % at 0.18 m).  Call after a
        ``run_ic`` with the default loading; JSBSim uses the masses from the next
        ``run()`` on.

        Parameters
        ----------
        payload_kg : float
            ``limits.PAYLOAD_KG``; negative lightens the aircraft.
        cg_x_m : float
            ``limits.CG_X_M``, positive forward.

        Raises
        ------
        AutopilotError
            Outside the ranges, or on an aircraft whose point masses carry load already.
        """
        s = self.session
        payload_kg, cg_x_m = float(payload_kg), float(cg_x_m)
        for name, value, (lo, hi), unit in (("payload_kg", payload_kg, limits.PAYLOAD_KG,
                                             "kg"), ("cg_x_m", cg_x_m, limits.CG_X_M, "m")):
            if not (lo <= value <= hi):
                raise AutopilotError(f"{name} = {value:g}: allowed {lo:g} to {hi:g} {unit}")
        if payload_kg == 0.0 and cg_x_m == 0.0:
            return
        if any(self._defaults[i][0] != 0.0 for i in self._defaults):
            raise AutopilotError(f"{self.aircraft}: point masses {sorted(self._defaults)} "
                                 "carry load already; allowed: plant loading on c172p only")
        cg = [s.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN, jp.INERTIA_CG_Z_IN)]
        weight_lb = s.get(jp.INERTIA_WEIGHT_LBS) + payload_kg * KG_TO_LB
        # forward (body +x) is structural -x: a = shift * W / (2 * dipole weight)
        arm_in = cg_x_m / IN_TO_M * weight_lb / (2.0 * LOADING_DIPOLE_LB)
        placed = ((PAYLOAD_POINTMASS, payload_kg * KG_TO_LB, cg[0]),
                  (DIPOLE_POINTMASSES[0], LOADING_DIPOLE_LB, cg[0] - arm_in),
                  (DIPOLE_POINTMASSES[1], -LOADING_DIPOLE_LB, cg[0] + arm_in))
        for i, w_lb, x_in in placed:
            if i in DIPOLE_POINTMASSES and cg_x_m == 0.0:
                continue
            s.set(jp.pointmass(jp.POINTMASS_WEIGHT_LBS, i), w_lb)
            s.set(jp.pointmass(jp.POINTMASS_X_IN, i), x_in)
            s.set(jp.pointmass(jp.POINTMASS_Y_IN, i), cg[1])
            s.set(jp.pointmass(jp.POINTMASS_Z_IN, i), cg[2])

    def mass_properties(self) -> dict:
        """The plant's mass, CG and pitch inertia as JSBSim has them now.

        Returns
        -------
        dict
            ``mass_kg``; ``cg_in``: (x, y, z) in JSBSim's structural frame (inches, x
            aft, z up); ``iyy_kg_m2``.
        """
        s = self.session
        slug_ft2_to_kg_m2 = 14.59390294 * FT_TO_M ** 2  # 1 slug = 14.5939 kg
        return {"mass_kg": s.get(jp.INERTIA_WEIGHT_LBS) / KG_TO_LB,
                "cg_in": tuple(s.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN,
                                                  jp.INERTIA_CG_Z_IN)),
                "iyy_kg_m2": s.get(jp.INERTIA_IYY_SLUGS_FT2) * slug_ft2_to_kg_m2}
