"""The propulsion model against JSBSim at live steady states, per aircraft (real JSBSim).

Each aircraft is trimmed as JSBSim trims it (docs/propulsion.md), its engines settled there,
and the model (tables measured on the engine stand) compared with JSBSim: at the trim,
at the trim throttle +- 0.2, and with body rates (p, q, r = 0.1, 0.2, -0.1 rad/s) and
5 % sideslip.  The floors are about twice the largest error measured here (MEASURED;
docs/propulsion.md lists them).  pa28 flies with FGPiston's best-power mixture law
(gain 1.145): with c172x's P/P_SL it has not the power to trim at 1000 m, 50 m/s.
t6texan2's PT6A-68 is a JSBSim turbine with a direct thruster (no propeller, rpm or
torque); DHC6 is the wheel's turboprop (FGTurboProp with a constant-speed propeller).
"""

import numpy as np
import pytest
from stand_cache import propulsion_of

from autopilot.apps.compare.propulsion import (
    CHECK_POINTS,
    compare_live,
    lag_stand_and_live,
    summarize,
)

CASES = CHECK_POINTS
#: the largest error over the comparisons, measured: relative for thrust, force,
#: moment and torque (to the largest JSBSim value), absolute rpm for the propeller
MEASURED = {
    "c172p": {"thrust_n": 0.0017, "force_n": 0.0017, "moment_nm": 0.0026, "prop_rpm": 1.41,
              "torque_nm": 0.0028},
    "c182": {"thrust_n": 0.0031, "force_n": 0.0031, "moment_nm": 0.0028, "prop_rpm": 1.90,
             "torque_nm": 0.0025},
    "pa28": {"thrust_n": 0.0042, "force_n": 0.0042, "moment_nm": 0.0037, "prop_rpm": 2.25,
             "torque_nm": 0.0037},
    "J3Cub": {"thrust_n": 0.0047, "force_n": 0.0047, "moment_nm": 0.0041, "prop_rpm": 2.80,
              "torque_nm": 0.0041},
    "t6texan2": {"thrust_n": 0.00076, "force_n": 0.00076, "moment_nm": 0.00076},
    "737": {"thrust_n": 0.0021, "force_n": 0.0021, "moment_nm": 0.0021},
    "DHC6": {"thrust_n": 0.0082, "force_n": 0.0082, "moment_nm": 0.0043, "prop_rpm": 1.61,
             "torque_nm": 0.0043},
}
#: |1 - live tau / stand tau| measured for the step up and the step down
MEASURED_LAG = {"c172p": (0.023, 0.111), "c182": (0.013, 0.106), "pa28": (0.024, 0.064),
                "J3Cub": (0.037, 0.215), "t6texan2": (0.097, 0.050), "737": (0.002, 0.011),
                "DHC6": (0.053, 0.038)}


@pytest.mark.parametrize("name", list(CASES))
def test_thrust_rpm_torque_force_and_moment_agree_with_jsbsim(name):
    gain, points = CASES[name]
    comparisons = compare_live(propulsion_of(name, gain), points, gain)
    assert len(comparisons) == 4 * len(points)
    worst = summarize(comparisons)
    assert set(worst) == set(MEASURED[name])
    for key, measured in MEASURED[name].items():
        floor = 2.0 * measured if key != "prop_rpm" else max(2.0, 2.0 * measured)
        assert worst[key] <= floor, (key, worst[key], measured)
    # the comparisons move: other throttles give other thrust; on a propeller the rates
    # (P-factor, gyroscopic moment) give other moments (a turbine's depend on Mach only)
    thrust = [c.jsbsim["thrust_n"][0] for c in comparisons[:3]]
    assert thrust[1] < thrust[0] < thrust[2]
    moved = not np.allclose(comparisons[3].jsbsim["moment_nm"],
                            comparisons[0].jsbsim["moment_nm"], rtol=1e-3)
    assert moved == ("prop_rpm" in MEASURED[name])


@pytest.mark.parametrize("name", list(CASES))
def test_lag_on_the_stand_equals_a_throttle_step_in_flight(name):
    """The stand's fit at the trim and a free-flight step (6 s records, steps of 0.15)."""
    gain, points = CASES[name]
    lag = lag_stand_and_live(propulsion_of(name, gain), *points[0], gain)
    for stand, live, measured in zip(lag["stand"], lag["live"], MEASURED_LAG[name],
                                     strict=True):
        assert abs(1.0 - live / stand) <= max(0.05, 2.0 * measured), (stand, live)
