"""INL-MPC: iterative nonlinear MPC on iteratively linearized trajectories."""

from autopilot.control.mpc.inlmpc import INLMPC
from autopilot.control.mpc.lmpc import LinearMPC
from autopilot.control.mpc.settings import MPCSettings
from autopilot.core.contracts import Target

__all__ = ["INLMPC", "LinearMPC", "MPCSettings", "Target"]
