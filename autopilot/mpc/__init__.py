"""INL-MPC: iterative nonlinear MPC on iteratively linearized trajectories."""

from autopilot.mpc.inlmpc import INLMPC
from autopilot.mpc.settings import MPCSettings, StepDiagnostics
from autopilot.mpc.target import Target

__all__ = ["INLMPC", "MPCSettings", "StepDiagnostics", "Target"]
