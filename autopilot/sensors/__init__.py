"""The sensor stage: the truth a plant gives, and what the aircraft's sensors make of it.

``truth`` (one record per JSBSim step and the trace of a control period),
``config`` (the ``ideal`` and ``realistic`` presets, the ``sensors:`` keys),
``suite`` (:class:`SensorSuite`: IMU, GPS, barometer, pitot, magnetometer) and
``faults`` (sensor faults on those sensors).  docs/sensors.md has the figures.
"""

from autopilot.sensors.config import IDEAL, REALISTIC, SensorConfig, sensor_config
from autopilot.sensors.faults import SensorFault, from_state_fault, parse_sensor_fault
from autopilot.sensors.suite import Measurements, SensorSuite

#: the truth's names, imported on first use: ``truth`` reads a JSBSim plant, and a
#: mission's validation (which needs ``config``) should not load JSBSim
_TRUTH_NAMES = ("TRUTH_DTYPE", "advance_traced", "read_truth", "steady_history")


def __getattr__(name):
    if name in _TRUTH_NAMES:
        from autopilot.sensors import truth

        return getattr(truth, name)
    raise AttributeError(f"module 'autopilot.sensors' has no attribute {name!r}")

__all__ = ["IDEAL", "REALISTIC", "TRUTH_DTYPE", "Measurements", "SensorConfig",
           "SensorFault", "SensorSuite", "advance_traced", "from_state_fault",
           "parse_sensor_fault", "read_truth", "sensor_config", "steady_history"]
