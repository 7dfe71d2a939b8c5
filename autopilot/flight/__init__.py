"""A flight: the stages of a control period composed, and the mission flown to its end.

``from autopilot.flight import fly``; ``fly(load_mission("missions/climb.yaml"), "runs/c")``.

* :mod:`~autopilot.flight.loop`: :class:`Flight` (the stages composed) and :func:`fly`;
* :mod:`~autopilot.flight.stages`: sensors, estimate, actuators, the controller's guard;
* :mod:`~autopilot.flight.faults`: the fault schedule, each fault to its stage.
"""

from autopilot.flight.loop import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_PLANT_HEALTH,
    EXIT_USER_ERROR,
    Flight,
    FlightResult,
    controller_for,
    fly,
    make_controller,
    make_plant,
)

__all__ = ["EXIT_INTERRUPTED", "EXIT_OK", "EXIT_PLANT_HEALTH", "EXIT_USER_ERROR", "Flight",
           "FlightResult", "controller_for", "fly", "make_controller", "make_plant"]
