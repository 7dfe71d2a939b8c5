"""The safe attitude hold: what the controller stage flies in a storm of failed steps.

When no QP of a step solves, INL-MPC applies its previous plan's next control
(``INLMPC.fallback_step``).  That is a good guess for a step or two, since the plan
was optimal from a state a step old, but it is open loop: replayed for longer, the
shifted plan ends in its last control held, and nothing answers a gust or a wrong
prediction.  So after :data:`HOLD_AFTER` failed steps in a row the controller stage
(:class:`autopilot.flight.stages.GuardedController`) stops replaying the plan and
holds a safe attitude with the cascaded PID's inner loops
(:class:`autopilot.control.baselines.PIDAutopilot`, engaged bumplessly at the control
applied then): wings level, the rudder to zero sideslip, the climb rate to zero about
the pitch attitude at engagement (within the PID's 12 deg), and the throttle to the
airspeed the leg holds (else the airspeed at engagement), every input rate-limited
within the leg's input and rate bounds.  The step is still flagged ``fallback`` (its
``qp_status`` ends in ``; safe attitude hold``) and the controller is still asked
every step: the first step whose QP solves flies the QP's control again.

Why 3 steps (1.5 s at the paper's 0.5 s): a failed step or two inside a manoeuvre is
better flown on the plan, which knows the manoeuvre, than on a wings-level hold; past
1.5 s the plan's open-loop controls are older than the c172p's short-period
oscillation (period 1.3 s) and its Dutch roll's half period (1.5 s; eigenvalues
-3.61 +- 4.68j and -0.41 +- 2.04j: docs/jsbsim-c172p.md, Modes at 45 m/s, 1000 m),
and the hold is engaged well before the verdict's limit of 6 failed steps in a row
(:data:`autopilot.analysis.verdict.MAX_FALLBACK_RUN`).
The PID's gains are the c172p's (``autopilot/control/baselines/pid_gains.yaml``); on another
aircraft they are a rough hold, as in ``autopilot duel``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from autopilot.control.baselines.pid import PIDAutopilot
from autopilot.core.states import PHI, VT

#: failed steps in a row flown on the previous plan; the next ones are held
HOLD_AFTER = 3
#: what a held step's ``qp_status`` ends in
HOLD_STATUS = "; safe attitude hold"


class SafeHold:
    """Counts failed steps in a row and flies the hold past :data:`HOLD_AFTER`.

    Parameters
    ----------
    settings : autopilot.control.mpc.settings.MPCSettings
        The controller's settings (the control period and the default input bounds).
    after : int
        Failed steps in a row flown as the controller gave them.

    Attributes
    ----------
    run : int
        Failed steps in a row so far.
    holding : bool
        Whether the last step was held.
    """

    def __init__(self, settings, after: int = HOLD_AFTER):
        self.pid = PIDAutopilot(settings)
        self.after = int(after)
        self.run = 0
        self.holding = False
        self._vt_hold = None
        self._x_last = None

    def target(self, target, x):
        """The hold's target: wings level, airspeed held, altitude and heading free."""
        q = np.zeros_like(np.asarray(target.q, dtype=float))
        x_sp = np.array(target.x_sp, dtype=float)
        q[VT] = 1.0
        x_sp[VT] = float(target.x_sp[VT]) if target.q[VT] > 0 else self._vt_hold
        x_sp[PHI] = 0.0
        return dataclasses.replace(target, q=q, x_sp=x_sp, path=None)

    def apply(self, x, u_prev, target, u, diag):
        """The control to fly after the controller's step ``(u, diag)``.

        Parameters
        ----------
        x : (12,) array
            The state estimate the step was given.
        u_prev : (4,) array
            The control applied now.
        target : autopilot.control.mpc.Target
        u : (4,) array
            The controller's control.
        diag : StepDiagnostics
            Its diagnostics; a held step's ``qp_status`` gains :data:`HOLD_STATUS`.

        Returns
        -------
        (4,) array
            ``u`` itself, or the hold's control from the :data:`HOLD_AFTER`-th + 1
            failed step in a row on.
        """
        x = np.asarray(x, dtype=float)
        if np.all(np.isfinite(x)):
            self._x_last = x.copy()
        if not diag.fallback:
            self.run, self.holding = 0, False
            return u
        self.run += 1
        if self.run <= self.after or self._x_last is None:
            return u
        xs = np.where(np.isfinite(x), x, self._x_last)   # a lost sensor: its last value
        if not self.holding:
            self.pid.reset()                # engages at u_prev: bumpless
            self._vt_hold = float(xs[VT])
            self.holding = True
        held, _ = self.pid.step(xs, np.asarray(u_prev, dtype=float), self.target(target, xs))
        diag.qp_status = f"{diag.qp_status}{HOLD_STATUS}"
        return held
