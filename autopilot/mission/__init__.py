"""Missions: the file format, the validated mission, its targets and the leg sequencer.

``from autopilot.mission import load_mission``; ``m = load_mission("missions/climb.yaml")``.

* :mod:`~autopilot.mission.keys`: the keys a file writes (``h_m``, ``de_deg``, ...);
* :mod:`~autopilot.mission.legs`: the validated mission as data;
* :mod:`~autopilot.mission.format`: loading and validating a file (one-line errors);
* :mod:`~autopilot.mission.legfile`: its legs and ``bounds:`` sections;
* :mod:`~autopilot.mission.faultfile`: the ``faults:`` list;
* :mod:`~autopilot.mission.targets`: what a leg asks of the controller, and the
  reactions to announced faults (glide, jams);
* :mod:`~autopilot.mission.sequencer`: walks the legs in flight.
"""

from autopilot.mission.format import load_mission, parse_mission
from autopilot.mission.keys import (
    INPUT_KEY_OF,
    INPUT_KEYS,
    RATE_KEY_OF,
    RATE_KEYS,
    STATE_KEY_OF,
    STATE_KEYS,
    setpoint_column,
)
from autopilot.mission.legs import (
    DEFAULT_HELD,
    FREE,
    EndCondition,
    InitialCondition,
    Leg,
    Mission,
    PlantLoading,
    SettledCondition,
)
from autopilot.mission.sequencer import ActiveLeg, LegRecord, Sequencer, state_errors
from autopilot.mission.targets import apply_bounds, bank_limit, make_target

__all__ = ["DEFAULT_HELD", "FREE", "INPUT_KEYS", "INPUT_KEY_OF", "RATE_KEYS", "RATE_KEY_OF",
           "STATE_KEYS", "STATE_KEY_OF", "ActiveLeg", "EndCondition", "InitialCondition",
           "Leg", "LegRecord", "Mission", "PlantLoading", "Sequencer", "SettledCondition",
           "apply_bounds", "bank_limit", "load_mission", "make_target", "parse_mission",
           "setpoint_column", "state_errors"]
