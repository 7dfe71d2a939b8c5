"""INL-MPC autopilot: iterative nonlinear MPC flying JSBSim's Cessna 172 (c172p)."""

__version__ = "0.1.0"
