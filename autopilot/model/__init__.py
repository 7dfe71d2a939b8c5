"""The controller's own prediction model of a JSBSim aircraft (Stevens-Lewis, 12 states).

``from autopilot.model import AircraftModel``; ``m = AircraftModel("c172p")``;
``m.f(x, u)``, ``m.jacobians(X, U)``, ``m.trim(vt_mps, h_m)``, ``m.trim_turn(...)``,
``m.modes(x, u)``.  ``model_for(aircraft)`` shares one per process.  The model is
generated from the aircraft's own JSBSim files (:mod:`autopilot.model.aircraft_model`).

The names are imported on first use: the compiled code of ``autopilot.aircraft``
(``autopilot.aircraft.propulsion.kernel``) imports ``autopilot.core.jit``, and the model
imports that kernel, so importing the kernel first must not load the model.
"""

_MODEL_NAMES = ("AircraftModel", "CompiledModel", "ModelOptions", "model_for")


def __getattr__(name):
    if name in _MODEL_NAMES:
        from autopilot.model import aircraft_model

        return getattr(aircraft_model, name)
    raise AttributeError(f"module 'autopilot.model' has no attribute {name!r}")


__all__ = ["AircraftModel", "CompiledModel", "ModelOptions", "model_for"]
