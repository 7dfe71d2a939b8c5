"""The controller's own prediction model of a JSBSim aircraft (Stevens-Lewis, 12 states).

``from autopilot.model import AircraftModel``; ``m = AircraftModel("c172p")``;
``m.f(x, u)``, ``m.jacobians(X, U)``, ``m.trim(vt_mps, h_m)``, ``m.trim_turn(...)``,
``m.modes(x, u)``.  ``model_for(aircraft)`` shares one per process.  The hand-written
c172p model (``C172Model``) remains for the estimator's aid until it is retired.
"""

from .aircraft_model import AircraftModel, CompiledModel, ModelOptions, model_for
from .c172 import C172Model

__all__ = ["AircraftModel", "C172Model", "CompiledModel", "ModelOptions", "model_for"]
