"""The contracts between the flight's stages: the messages they pass and what each is.

Every stage package (plant, sensors, estimation, control, mission) imports its
contracts from here, and the flight (:mod:`autopilot.flight.loop`) calls only what
they name (docs/development.md, "The stage contracts").  One control period::

    Plant.state() -> truth -> Sensors.observe -> Estimator.update -> Estimate
    Sequencer.update(t, Estimate.x, wind) -> the leg's Target
    Guard.check(Estimate.x, u) -> CheckedEstimate    (a controller with a guard)
    Controller.step(CheckedEstimate or Estimate.x, u, Target) -> (u, StepDiagnostics)
    Guard.planned(StepDiagnostics)
    Actuators.command(u) -> Plant.apply -> Plant.advance(dT)

The messages:

* :class:`Target`: what a leg asks of the controller (set point, weights, bounds,
  path);
* :class:`Estimate`: what the estimator gives the sequencer and the controller for a
  period (the state, the wind, the estimator's flags);
* :class:`CheckedEstimate`: what the estimate guard hands the controller (the
  estimate as checked against the controller's model, the disturbances, the gusts);
* :class:`StepDiagnostics`: the controller's report of one step (its solver's status,
  its plan, its timing), logged and judged.

The stages, as :class:`typing.Protocol` classes (structural: a stage satisfies one by
having its members; a controller may also subclass :class:`Controller` to take its
defaults for what it does not do): :class:`Plant`, :class:`Sensors`,
:class:`Estimator`, :class:`Sensing` (the two composed, as the flight drives them),
:class:`Guard`, :class:`Sequencer`, :class:`Controller` and :class:`Actuators`.

The messages (:mod:`~autopilot.core.contracts.messages`), the stages
(:mod:`~autopilot.core.contracts.stages`) and the fault commands
(:mod:`~autopilot.core.contracts.faults`) are imported from here.
"""

from autopilot.core.contracts.faults import (
    EngineFailure,
    FaultCommand,
    FaultKind,
    FaultPhase,
    FaultReaction,
    InputJam,
    SensorFailure,
    SolverFailure,
)
from autopilot.core.contracts.messages import CheckedEstimate, Estimate, StepDiagnostics, Target
from autopilot.core.contracts.stages import (
    Actuators,
    Controller,
    Estimator,
    Guard,
    Plant,
    Sensing,
    Sensors,
    Sequencer,
)

__all__ = ["Actuators", "CheckedEstimate", "Controller", "EngineFailure", "Estimate",
           "Estimator", "FaultCommand", "FaultKind", "FaultPhase", "FaultReaction", "Guard",
           "InputJam", "Plant", "Sensing",
           "SensorFailure", "Sensors", "Sequencer", "SolverFailure", "StepDiagnostics",
           "Target"]
