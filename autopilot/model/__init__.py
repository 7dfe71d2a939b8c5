"""The controller's own prediction model of JSBSim's c172p (Stevens-Lewis, 12 states).

``from autopilot.model import C172Model``; ``m = C172Model()``; ``m.f(x, u)``,
``m.jacobians(X, U)``, ``m.trim(vt_mps, h_m)``, ``m.trim_turn(...)``, ``m.modes(x, u)``.
"""

from .c172 import C172Model, ModelOptions

__all__ = ["C172Model", "ModelOptions"]
