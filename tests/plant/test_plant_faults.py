"""Faults where they live, against real JSBSim (no mocks): the engine failure in the
plant, jams in the actuator stage, sensor faults in the sensor stage.

Expected figures are from docs/jsbsim-c172p.md ("Loading, engine failure, glide",
"Signs") unless said otherwise.
"""

import math

import c172p_facts as facts
import numpy as np
import pytest

from autopilot.core import props as jp
from autopilot.core.states import DA, DR, NX, PSI, VT, XN, H
from autopilot.flight.stages import Actuators
from autopilot.plant import JSBSimPlant
from autopilot.sensors.ideal import IdealSensors


@pytest.fixture(scope="module")
def plant():
    """One plant shared by the tests (a reset clears every fault)."""
    return JSBSimPlant()


def test_engine_failure_stops_the_propeller_and_the_flight_goes_on(plant):
    plant.reset(h_m=1500.0)
    assert plant.engine_running()
    plant.fail_engine()
    x = plant.advance(20.0)  # no PlantHealthError: an engine stop is not one any more
    assert not plant.engine_running()
    assert plant.get(jp.PROP_ENGINE_RPM) == 0.0  # no windmilling
    assert plant.get(jp.PROP_THRUST_LBS) == pytest.approx(0.0, abs=1e-6)
    assert x[H] < 1500.0 - 10.0 and x[XN] > 500.0  # without thrust it descends, flying
    assert np.all(np.isfinite(x))


def test_reset_restarts_a_failed_engine(plant):
    plant.reset()
    plant.fail_engine()
    plant.advance(5.0)
    plant.reset()
    plant.advance(1.0)
    assert plant.engine_running() and plant.get(jp.PROP_ENGINE_RPM) > 1500.0


def test_a_jammed_surface_stays_where_it_is_stuck_until_unjammed(plant):
    """The actuator stage sticks the input; the plant flies what it is sent."""
    plant.reset()
    act = Actuators(plant, facts.PHYSICAL_U_MIN, facts.PHYSICAL_U_MAX)
    u = plant.trim_controls()
    act.jam(DA, 3.0)
    asked = u.copy()
    asked[DA], asked[DR] = -10.0, 2.0
    flown = act.command(asked)
    assert flown[DA] == 3.0 and flown[DR] == 2.0 and asked[DA] == -10.0
    plant.advance(0.5)
    got = plant.controls()
    assert got[DA] == pytest.approx(3.0, abs=1e-3)  # the surface, read back (S-L)
    assert got[DR] == pytest.approx(2.0, abs=1e-3)  # the others follow their commands
    assert plant.commanded()[DA] == 3.0 and act.jammed == {DA: 3.0}
    assert plant.last_clipped == ()  # a jam is not a clip
    act.unjam(DA)
    np.testing.assert_array_equal(act.command(asked), asked)
    plant.advance(0.5)
    assert plant.controls()[DA] == pytest.approx(-10.0, abs=1e-3)
    assert act.jammed == {}


def test_a_jam_outside_the_physical_range_is_refused(plant):
    from autopilot.core.errors import AutopilotError

    act = Actuators(plant, facts.PHYSICAL_U_MIN, facts.PHYSICAL_U_MAX)
    with pytest.raises(AutopilotError, match=r"jam da at 25: allowed -14\.997.* to 19\.996"):
        act.jam(DA, 25.0)


def test_the_sensor_stage_reports_faults_while_the_plant_stays_the_truth(plant):
    plant.reset(psi_deg=359.0)
    sensors = IdealSensors()
    u = plant.trim_controls()
    u[DA] -= 2.0  # roll right: the heading moves
    plant.apply(u)
    x0 = plant.state()
    np.testing.assert_array_equal(sensors.observe(x0), x0)  # no fault: the truth
    sensors.fail(VT, "nan")
    sensors.fail(PSI, "freeze", x_now=x0)
    sensors.fail(H, "bias", 5.0)
    x1 = plant.advance(5.0)
    m = sensors.observe(x1)
    assert math.isnan(m[VT]) and math.isfinite(plant.state()[VT])
    assert m[PSI] == x0[PSI] and x1[PSI] != x0[PSI]  # stuck at the value at the start
    assert m[H] == pytest.approx(x1[H] + 5.0, abs=1e-9)
    others = [i for i in range(NX) if i not in (VT, PSI, H)]
    np.testing.assert_array_equal(m[others], x1[others])
    sensors.repair(VT)
    assert sensors.observe(x1)[VT] == x1[VT]
    sensors.repair()
    np.testing.assert_array_equal(sensors.observe(x1), x1)


def test_a_heading_bias_wraps_to_0_360(plant):
    x = plant.reset(psi_deg=359.0)
    sensors = IdealSensors()
    sensors.fail(PSI, "bias", math.radians(3.0))
    assert math.degrees(sensors.observe(x)[PSI]) == pytest.approx(2.0, abs=1e-6)
