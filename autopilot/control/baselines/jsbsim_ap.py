"""JSBSim's own c172x autopilot (``c172ap``) as the ``jsbsim-ap`` baseline.

JSBSim's stock c172p has no autopilot; only c172x loads ``systems/c172ap.xml``
(docs/jsbsim-c172p.md, Stock autopilot).  So this baseline flies **a different airframe**: the
c172x (other mass, engine and an FCS with actuator lag and hysteresis), trimmed by the
same :class:`autopilot.plant.JSBSimPlant` code (``aircraft="c172x"``).  It is the
reference of what a JSBSim user gets out of the box, not a like-for-like comparison.

How a leg is flown (c172ap has only altitude hold, heading hold and a wing leveler):

* **altitude**: ``ap/altitude_hold`` on ``ap/altitude_setpoint``.  c172ap compares the
  set point with the height above ground (``position/h-agl-ft``; c172ap.xml
  "fcs/altitude-error"), so the set point written is h_sp minus the terrain elevation
  under the aircraft, in ft.  The set point is written BEFORE the hold is engaged
  (docs/jsbsim-c172p.md, Stock autopilot: otherwise it kicks the elevator).  A leg without an
  altitude set point
  holds the altitude at the leg's start.
* **heading** (``q[psi] > 0``): ``ap/heading_hold`` with ``ap/heading_setpoint`` = psi_sp
  in degrees true.
* **bank** (``q[phi] > 0`` without psi): c172ap has no bank hold.  Its heading hold turns
  the heading error (deg, clipped at +-30) into a bank command at 1 deg of bank per deg
  of error (c172ap.xml: "fcs/heading-corrected" clipto +-30, gain 0.01745 to radians,
  lag, minus phi).  So the heading set point is advanced continuously: every control
  step it is put phi_sp degrees ahead of the current heading, plus the heading the
  aircraft will turn through in half a step (psi_dot * dT / 2), so the mean bank
  command over the step is phi_sp.  phi_sp = 0 is a wing leveler on the heading.
* **airspeed**: c172ap has no autothrottle.  The throttle is fixed per leg: the c172x
  trim throttle at the mission's initial condition, or full throttle (1.0) on a leg
  whose altitude set point is more than ``CLIMB_THRESHOLD_M`` above the altitude at
  the leg's start (at trim throttle c172ap cannot climb 500 m: docs/jsbsim-c172p.md,
  Stock autopilot).
* **rudder**: c172ap has no yaw damper; the rudder stays at the c172x trim.

The surfaces c172ap moves are not bounded by the paper's rate limits (the c172x
aileron actuator is rate-limited at 1.57 rad/s, c172x.xml): the metrics report that as
rate-bound violations.  The logged controls are the c172x surface positions read back
at each control step (``JSBSimPlant.controls``) and the throttle held from then on.
"""

from __future__ import annotations

import math
import time

import numpy as np

from autopilot.control.mpc.settings import StepDiagnostics
from autopilot.core import props as jp
from autopilot.core.contracts import Target
from autopilot.core.states import PHI, PSI, THETA, THTL, H, Q, R, wrap_2pi
from autopilot.plant import M_TO_FT, JSBSimPlant

#: a leg whose altitude set point is this far above the altitude at its start is a
#: climb leg and gets full throttle
CLIMB_THRESHOLD_M = 30.0
#: the throttle of a climb leg
CLIMB_THROTTLE = 1.0
#: c172ap's bank-command clip, deg (c172ap.xml "fcs/heading-corrected" clipto +-30)
C172AP_BANK_LIMIT_DEG = 30.0


class C172xAutopilotPlant(JSBSimPlant):
    """JSBSim's stock c172x as a plant whose surfaces its own c172ap autopilot moves.

    Same boundary as :class:`JSBSimPlant` (states in SI, controls in Stevens-Lewis
    degrees), except :meth:`apply`: only the throttle is commanded; elevator, aileron
    and rudder commands keep the trim values the reset left (c172ap adds its
    ``ap/elevator_cmd`` and ``ap/aileron_cmd`` to them; c172x.xml "fcs/pitch-trim-sum",
    "fcs/roll-trim-sum").

    Parameters
    ----------
    run_dir : str or pathlib.Path, optional
        As for :class:`JSBSimPlant`.
    """

    #: c172ap moves the surfaces (through the trim sums), so a jam cannot be sent as
    #: the surface command: the flight runner refuses a jam fault on this plant
    can_jam = False

    def __init__(self, run_dir=None):
        super().__init__(aircraft="c172x", run_dir=run_dir, lean_mixture=True,
                         controls_of="c172p")   # the same airframe and surfaces

    def reset(self, *args, **kwargs) -> np.ndarray:
        """Reset and trim as :meth:`JSBSimPlant.reset`, with every c172ap hold off."""
        for name in (jp.AP_ALTITUDE_HOLD, jp.AP_HEADING_HOLD, jp.AP_ATTITUDE_HOLD):
            self.set(name, 0.0)
        return super().reset(*args, **kwargs)

    def apply(self, u) -> tuple[str, ...]:
        """Command the throttle ``u[0]`` (clipped to 0..1); the surfaces are c172ap's.

        Returns
        -------
        tuple of str
            ``("thtl",)`` if the throttle was clipped, else ``()``.
        """
        u = np.asarray(u, dtype=float).reshape(-1)
        thtl = float(u[THTL])
        if not math.isfinite(thtl):
            raise ValueError(f"apply: non-finite throttle {thtl}")
        clipped = min(1.0, max(0.0, thtl))
        self.set(jp.FCS_THROTTLE_CMD_NORM, clipped)
        self._u = self.controls()
        self._u[THTL] = clipped
        self.last_clipped = ("thtl",) if clipped != thtl else ()
        return self.last_clipped

    def terrain_ft(self) -> float:
        """Terrain elevation under the aircraft, ft (h above sea level minus h AGL)."""
        return self.state()[H] * M_TO_FT - self.get(jp.H_AGL_FT)

    def engage(self, altitude_m: float, heading_deg: float) -> None:
        """Write c172ap's set points, then engage altitude hold and heading hold.

        Parameters
        ----------
        altitude_m : float
            Altitude set point above sea level, m (converted to c172ap's ft AGL).
        heading_deg : float
            Heading set point, degrees true.
        """
        # set the set point BEFORE engaging, or it kicks the elevator (docs/jsbsim-c172p.md,
        # Stock autopilot)
        self.set(jp.AP_ALTITUDE_SETPOINT_FT, altitude_m * M_TO_FT - self.terrain_ft())
        self.set(jp.AP_HEADING_SETPOINT_DEG, heading_deg % 360.0)
        self.set(jp.AP_ALTITUDE_HOLD, 1.0)
        self.set(jp.AP_HEADING_HOLD, 1.0)


class JSBSimAutopilot:
    """Sets c172ap's holds from each leg's target: the ``jsbsim-ap`` "controller".

    This is the one controller that talks to JSBSim: the autopilot it drives lives
    inside the c172x model.  It needs the :class:`C172xAutopilotPlant` it flies.

    Parameters
    ----------
    plant : C172xAutopilotPlant
    dt_s : float
        Control period, s (the flight runner's dT; used for the heading lead).

    Attributes
    ----------
    last : dict
        The set points written at the last step and the throttle held.
    """

    name = "jsbsim-ap"
    #: c172ap holds headings and altitudes; it has no path to follow (route legs refuse it)
    follows_paths = False

    def __init__(self, plant: C172xAutopilotPlant, dt_s: float = 0.5):
        self.plant = plant
        self.dt_s = float(dt_s)
        self.last: dict = {}
        self.reset()

    def reset(self) -> None:
        """Forget the current leg and the trim throttle (re-read at the next step)."""
        self._leg_target = None
        self._throttle = None
        self._trim_throttle = None
        self._h_hold_m = None

    def step(self, x, u_prev, target: Target):
        """Update c172ap's set points for this leg; return the controls flown.

        Parameters
        ----------
        x : (12,) array
            c172x state (SI, radians).
        u_prev : (4,) array
            The controls of the last step; at the first step, the trim controls.
        target : autopilot.control.mpc.Target

        Returns
        -------
        u : (4,) array
            [fixed throttle, c172x surface positions now (S-L degrees)].
        diag : StepDiagnostics
            ``qp_status`` ``"jsbsim-ap"``.
        """
        t0 = time.perf_counter()
        x = np.asarray(x, dtype=float)
        if self._trim_throttle is None:
            self._trim_throttle = float(u_prev[THTL])
        q, sp = target.q, target.x_sp
        if target is not self._leg_target:  # a new leg: decide its throttle and altitude
            self._leg_target = target
            self._h_hold_m = float(sp[H]) if q[H] > 0 else float(x[H])
            climb = self._h_hold_m - float(x[H]) > CLIMB_THRESHOLD_M
            self._throttle = CLIMB_THROTTLE if climb else self._trim_throttle
        if q[PSI] > 0:
            heading_deg = math.degrees(float(sp[PSI]))
            mode = "heading"
        else:
            phi_sp_deg = math.degrees(float(sp[PHI])) if q[PHI] > 0 else 0.0
            phi_sp_deg = min(max(phi_sp_deg, -C172AP_BANK_LIMIT_DEG), C172AP_BANK_LIMIT_DEG)
            phi, th = float(x[PHI]), float(x[THETA])
            psi_dot = (float(x[Q]) * math.sin(phi) + float(x[R]) * math.cos(phi)) / math.cos(th)
            heading_deg = math.degrees(wrap_2pi(float(x[PSI]) + 0.5 * psi_dot * self.dt_s)) \
                + phi_sp_deg
            mode = "bank" if q[PHI] > 0 else "wings-level"
        self.plant.engage(self._h_hold_m, heading_deg)
        u = self.plant.controls()
        u[THTL] = self._throttle
        self.last = {"heading_setpoint_deg": heading_deg % 360.0,
                     "altitude_setpoint_m": self._h_hold_m, "throttle": self._throttle,
                     "mode_lat": mode}
        diag = StepDiagnostics(iterations=0, qp_status="jsbsim-ap",
                               t_total_ms=(time.perf_counter() - t0) * 1e3)
        return u, diag


__all__ = ["CLIMB_THROTTLE", "CLIMB_THRESHOLD_M", "C172xAutopilotPlant", "JSBSimAutopilot"]
