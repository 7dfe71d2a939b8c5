"""INL-MPC: iterative nonlinear MPC on iteratively linearized trajectories."""

from autopilot.mpc.inlmpc import INLMPC
from autopilot.mpc.lmpc import LinearMPC
from autopilot.mpc.settings import MPCSettings, StepDiagnostics
from autopilot.mpc.target import Target

__all__ = ["INLMPC", "LinearMPC", "MPCSettings", "StepDiagnostics", "Target"]
