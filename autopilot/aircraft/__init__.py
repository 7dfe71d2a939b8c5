"""JSBSim aircraft definitions translated into the controller's model.

``load(name_or_path, configuration=None)`` gives an ``Aircraft``: metrics, mass and
inertia, the control maps between the autopilot's surface positions and the plant's
normalized commands, a numpy evaluator of the aerodynamics and, by ``compile()``,
the generated numba function of the aero forces and moments (docs/aircraft.md).
Its engines and thrusters: ``autopilot.aircraft.propulsion.entry.load_propulsion``
(docs/propulsion.md).
"""

from autopilot.aircraft.aircraft import Aircraft, load
from autopilot.aircraft.locate import locate, wheel_aircraft

__all__ = ["Aircraft", "load", "locate", "wheel_aircraft"]
