"""Loading the plant through JSBSim's point masses (docs/jsbsim-c172p.md, "Loading").

A mission's ``plant:`` loading (payload and CG shift) is the plant's only: the
controller's model keeps its nominal mass.  Where an aircraft has three empty point
masses (the c172p: [1] front passenger, [2] and [3] rear seats, 0 lb by default), the
first carries the payload at the CG and the other two a +-LOADING_DIPOLE_LB pair on
either side of the CG that moves it without changing the mass.  An aircraft with fewer
empty ones (one occupied point mass, e.g. the c182's pilot) carries the payload on its
first point mass, moved so the mass's moment is as if the payload sat at the CG (plus
the CG shift): the same mass and CG, an inertia a little off from a seat moved.  An
aircraft without point masses cannot be loaded.

The ranges a mission may ask for are the c172p's (-80..235 kg, -0.13..0.18 m) scaled
by the aircraft's mass and mean chord (:func:`autopilot.core.bounds.loading_ranges`).
"""

from __future__ import annotations

from autopilot.core import props as jp
from autopilot.core.bounds import C172P_CG_X_M, C172P_PAYLOAD_KG
from autopilot.core.errors import AutopilotError
from autopilot.core.units import KGM2_PER_SLUGFT2
from autopilot.core.units import LB_PER_KG as KG_TO_LB
from autopilot.core.units import M_PER_IN as IN_TO_M
from autopilot.plant.session import Session

#: the dipole's weights, lb: the pair sits +-a from the CG with a = shift * W / (2 * 100)
#: (about 67 in for the largest shift, 0.18 m forward on the c172p)
LOADING_DIPOLE_LB = 100.0
_POINTMASS_PROPS = (jp.POINTMASS_WEIGHT_LBS, jp.POINTMASS_X_IN, jp.POINTMASS_Y_IN,
                    jp.POINTMASS_Z_IN)


class Loading:
    """The point masses that load the plant, and the mass properties they give.

    Parameters
    ----------
    session : Session
    ranges : dict, optional
        ``payload_kg`` and ``cg_x_m`` (lo, hi) (:func:`autopilot.core.bounds.loading_ranges`;
        default the c172p's).
    """

    def __init__(self, session: Session, ranges: dict | None = None):
        self.session = session
        self.aircraft = session.aircraft
        self.ranges = ranges or {"payload_kg": C172P_PAYLOAD_KG, "cg_x_m": C172P_CG_X_M}
        n = 0
        while session.has(jp.pointmass(jp.POINTMASS_WEIGHT_LBS, n)):
            n += 1
        self._defaults = {i: tuple(session.get(jp.pointmass(p, i)) for p in _POINTMASS_PROPS)
                          for i in range(n)}
        self._empty = [i for i, v in self._defaults.items() if v[0] == 0.0]

    def restore(self) -> None:
        """Put the point masses back to the aircraft file's values."""
        for i, values in self._defaults.items():
            for name, v in zip(_POINTMASS_PROPS, values, strict=True):
                self.session.set(jp.pointmass(name, i), v)

    def apply(self, payload_kg: float, cg_x_m: float) -> None:
        """Load the plant: ``payload_kg`` at the CG, the CG moved ``cg_x_m`` forward.

        With three empty point masses the payload is one of them at the current
        (default) CG, so the CG stays and its inertia contribution is zero (a negative
        payload is a negative point mass there, standing for removed load), and the
        CG shift a pair of +-100 lb point masses at the CG height, at x_cg -+ a in
        JSBSim's structural frame (x aft): it adds no mass, moves the CG by
        2 * 100 lb * a / W forward and changes Iyy by little (measured on the c172p:
        -0.8 % at 0.13 m, -1.5 % at 0.18 m).  Otherwise see the module docstring.
        Call after a ``run_ic`` with the default loading; JSBSim uses the masses from
        the next ``run()`` on.

        Parameters
        ----------
        payload_kg : float
            Within ``ranges["payload_kg"]``; negative lightens the aircraft.
        cg_x_m : float
            Within ``ranges["cg_x_m"]``, positive forward.

        Raises
        ------
        AutopilotError
            Outside the ranges, or on an aircraft that has no point mass to carry it.
        """
        payload_kg, cg_x_m = float(payload_kg), float(cg_x_m)
        for name, value, unit in (("payload_kg", payload_kg, "kg"), ("cg_x_m", cg_x_m, "m")):
            lo, hi = self.ranges[name]
            if not (lo <= value <= hi):
                raise AutopilotError(f"{name} = {value:g}: allowed {lo:g} to {hi:g} {unit}")
        if payload_kg == 0.0 and cg_x_m == 0.0:
            return
        s = self.session
        cg = [s.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN, jp.INERTIA_CG_Z_IN)]
        weight_lb = s.get(jp.INERTIA_WEIGHT_LBS) + payload_kg * KG_TO_LB
        if len(self._empty) >= 3:
            self._payload_and_dipole(payload_kg, cg_x_m, cg, weight_lb)
        elif self._defaults and payload_kg != 0.0:
            self._moved_seat(payload_kg, cg_x_m, cg, weight_lb)
        else:
            raise AutopilotError(
                f"{self.aircraft}: {len(self._defaults)} point mass(es), "
                f"{len(self._empty)} empty: no way to carry this loading; allowed: a "
                "payload on an aircraft with a point mass, a CG shift alone on one with "
                "three empty point masses (the c172p)")

    def _payload_and_dipole(self, payload_kg, cg_x_m, cg, weight_lb) -> None:
        """Three empty point masses: the payload at the CG, a +-100 lb pair for the shift."""
        # forward (body +x) is structural -x: a = shift * W / (2 * dipole weight)
        arm_in = cg_x_m / IN_TO_M * weight_lb / (2.0 * LOADING_DIPOLE_LB)
        payload, plus, minus = self._empty[:3]
        placed = ((payload, payload_kg * KG_TO_LB, cg[0]),
                  (plus, LOADING_DIPOLE_LB, cg[0] - arm_in),
                  (minus, -LOADING_DIPOLE_LB, cg[0] + arm_in))
        for i, w_lb, x_in in placed:
            if i != payload and cg_x_m == 0.0:
                continue
            self._place(i, w_lb, (x_in, cg[1], cg[2]))

    def _moved_seat(self, payload_kg, cg_x_m, cg, weight_lb) -> None:
        """One point mass takes the payload, moved so the CG stays (or shifts as asked)."""
        i = self._empty[0] if self._empty else 0
        w0, x0, y0, z0 = self._defaults[i]
        w = w0 + payload_kg * KG_TO_LB
        if w <= 0.0:
            raise AutopilotError(f"{self.aircraft}: payload_kg = {payload_kg:g} takes more "
                                 f"than point mass [{i}]'s {w0 / KG_TO_LB:.0f} kg; allowed: "
                                 f"at least {-w0 / KG_TO_LB:.0f} kg")
        pay = payload_kg * KG_TO_LB
        shift_in = cg_x_m / IN_TO_M * weight_lb    # the moment the shift asks, lb in

        def at(r0, c, extra=0.0):
            return (w0 * r0 + pay * c - extra) / w

        self._place(i, w, (at(x0, cg[0], shift_in), at(y0, cg[1]), at(z0, cg[2])))

    def _place(self, i, w_lb, r_in) -> None:
        s = self.session
        s.set(jp.pointmass(jp.POINTMASS_WEIGHT_LBS, i), w_lb)
        s.set(jp.pointmass(jp.POINTMASS_X_IN, i), r_in[0])
        s.set(jp.pointmass(jp.POINTMASS_Y_IN, i), r_in[1])
        s.set(jp.pointmass(jp.POINTMASS_Z_IN, i), r_in[2])

    def mass_properties(self) -> dict:
        """The plant's mass, CG and pitch inertia as JSBSim has them now.

        Returns
        -------
        dict
            ``mass_kg``; ``cg_in``: (x, y, z) in JSBSim's structural frame (inches, x
            aft, z up); ``iyy_kg_m2``.
        """
        s = self.session
        return {"mass_kg": s.get(jp.INERTIA_WEIGHT_LBS) / KG_TO_LB,
                "cg_in": tuple(s.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN,
                                                  jp.INERTIA_CG_Z_IN)),
                "iyy_kg_m2": s.get(jp.INERTIA_IYY_SLUGS_FT2) * KGM2_PER_SLUGFT2}
