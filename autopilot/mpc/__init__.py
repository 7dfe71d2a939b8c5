"""INL-MPC: iterative nonlinear MPC on iteratively linearized trajectories."""

from autopilot.mpc.settings import MPCSettings, StepDiagnostics
from autopilot.mpc.target import Target

__all__ = ["MPCSettings", "StepDiagnostics", "Target"]
