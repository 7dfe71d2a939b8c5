"""The estimation stage: measurements -> the controller's state, the wind, the biases.

:class:`Estimator` (``estimator``) runs an error-state EKF compiled with numba
(``ins``: the strapdown prediction and covariance, ``fusion``: the measurement
updates, sensor health and the period loop; ``layout``: where everything sits;
``tuning``: how much it trusts what).  docs/sensors.md describes it.
"""

from autopilot.estimation.estimator import Estimator, estimator_for
from autopilot.estimation.layout import ERROR_STATE_NAMES, SENSOR_NAMES
from autopilot.estimation.tuning import EKFTuning

__all__ = ["ERROR_STATE_NAMES", "EKFTuning", "Estimator", "SENSOR_NAMES",
           "estimator_for"]
