"""Baselines the INL-MPC is compared with.

- :class:`PIDAutopilot` (``pid``): a classical cascaded autopilot, the kind flown today,
  within the same surface and rate bounds as the MPC; gains from
  ``autopilot/control/baselines/pid_gains.yaml`` written by ``tools/tune_pid.py``.
- :class:`JSBSimAutopilot` with :class:`C172xAutopilotPlant` (``jsbsim-ap``): JSBSim's
  own ``c172ap`` autopilot flying the c172x it belongs to (a different airframe).

The third baseline, ``lmpc``, is :class:`autopilot.control.mpc.LinearMPC`.
"""

from autopilot.control.baselines.jsbsim_ap import C172xAutopilotPlant, JSBSimAutopilot
from autopilot.control.baselines.pid import PIDAutopilot, PIDGains

__all__ = ["C172xAutopilotPlant", "JSBSimAutopilot", "PIDAutopilot", "PIDGains"]
