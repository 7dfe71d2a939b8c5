"""Sensor faults on the real sensors (autopilot.sensors.faults) and in the suite."""

import math

import numpy as np
import pytest

from autopilot.core.errors import AutopilotError
from autopilot.core.states import PSI, VT, H, R
from autopilot.core.yamldoc import Checker
from autopilot.mission.faultfile import Fault
from autopilot.plant import JSBSimPlant
from autopilot.sensors import SensorFault, SensorSuite, advance_traced
from autopilot.sensors.faults import from_state_fault, parse_sensor_fault, state_index
from autopilot.sensors.suite import interpolate


@pytest.fixture(scope="module")
def traces():
    """6 s of the real plant, speeding up (the airspeed moves)."""
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    u = plant.trim_controls() + np.array([0.3, 0.0, 0.0, 0.0])
    return [advance_traced(plant, 0.5, u) for _ in range(12)]


def run(faults, traces, config="realistic"):
    suite = SensorSuite(config, seed=4, faults=faults)
    ms = [suite.observe(t) for t in traces]
    return {n: np.concatenate([getattr(m, n) for m in ms])
            for n in ("imu", "gps", "baro", "pitot", "mag")}, ms


def test_a_frozen_pitot_reads_its_value_at_the_fault_from_then_on(traces):
    clean, _ = run((), traces)
    s, _ = run((SensorFault("pitot", "freeze", 2.0, 2.0),), traces)
    t, v = s["pitot"]["t_s"], s["pitot"]["value"]
    on = (t >= 2.0 - 1e-9) & (t < 4.0 - 1e-9)
    assert np.all(v[on] == clean["pitot"]["value"][on][0])    # stuck at its first reading
    assert np.array_equal(v[~on], clean["pitot"]["value"][~on])
    # the aircraft did speed up meanwhile (~0.3 m/s in the 2 s)
    assert np.ptp(clean["pitot"]["value"][on]) > 0.3


def test_nan_bias_and_lost(traces):
    clean, _ = run((), traces)
    faults = (SensorFault("baro", "nan", 1.0, 1.0),
              SensorFault("mag", "bias", 0.0, None, math.radians(10.0)),
              SensorFault("gps", "lost", 2.0, 2.0),
              SensorFault("gyro", "bias", 3.0, None, 0.05, axis=2))
    s, ms = run(faults, traces)
    t = s["baro"]["t_s"]
    nan = np.isnan(s["baro"]["value"])
    assert np.array_equal(nan, (t >= 1.0 - 1e-9) & (t < 2.0 - 1e-9))
    d = (s["mag"]["value"] - clean["mag"]["value"]) % (2 * math.pi)
    assert np.allclose(d, math.radians(10.0))
    fixes = s["gps"]["t_s"]
    assert not np.any((fixes >= 2.0 - 1e-9) & (fixes < 4.0 - 1e-9))
    assert np.any(fixes >= 4.0 - 1e-9) and np.any(fixes < 2.0)   # before and after: fixes
    assert len(fixes) == len(clean["gps"]) - 10
    g = s["imu"]["gyro_rps"] - clean["imu"]["gyro_rps"]
    late = s["imu"]["t_s"] >= 3.0 - 1e-9
    assert np.allclose(g[late, 2], 0.05) and np.all(g[~late] == 0) and np.all(g[:, :2] == 0)
    assert ms[0].t_s == traces[0]["t_s"][-1]


def test_a_gps_position_bias_leaves_its_velocity_alone(traces):
    clean, _ = run((), traces)
    s, _ = run((SensorFault("gps", "bias", 0.0, None, 25.0, axis=0),), traces)
    assert np.allclose(s["gps"]["pos_m"][:, 0] - clean["gps"]["pos_m"][:, 0], 25.0)
    assert np.array_equal(s["gps"]["pos_m"][:, 1:], clean["gps"]["pos_m"][:, 1:])
    assert np.array_equal(s["gps"]["vel_ned_mps"], clean["gps"]["vel_ned_mps"])


def test_with_ideal_sensors_a_fault_acts_on_the_state_its_sensor_measures(traces):
    faults = (SensorFault("pitot", "bias", 1.0, 2.0, 3.0),
              SensorFault("mag", "freeze", 2.0))
    _, ms = run(faults, traces, "ideal")
    for m, tr in zip(ms, traces, strict=True):
        x = tr["x"][-1]
        on = 1.0 - 1e-6 <= m.t_s < 3.0 - 1e-6     # (the clock sums 1/120 s steps)
        assert m.exact_x[VT] == pytest.approx(x[VT] + (3.0 if on else 0.0))
        if m.t_s >= 2.0 - 1e-6:
            assert m.exact_x[PSI] == ms[3].exact_x[PSI]        # frozen at t = 2.0
        assert m.exact_x[H] == x[H]


def test_issue_14_faults_map_onto_the_sensors():
    f = from_state_fault(Fault(0, "sensor", 30.0, 5.0, state="vt", mode="nan"))
    assert (f.sensor, f.mode, f.at_s, f.for_s, f.axis) == ("pitot", "nan", 30.0, 5.0, None)
    f = from_state_fault(Fault(1, "sensor", 10.0, state="psi", mode="bias", value=10.0))
    assert (f.sensor, f.value) == ("mag", pytest.approx(math.radians(10.0)))
    f = from_state_fault(Fault(2, "sensor", 10.0, state="r", mode="bias", value=2.0))
    assert (f.sensor, f.axis, f.value) == ("gyro", 2, pytest.approx(math.radians(2.0)))
    assert state_index(f) == R
    assert from_state_fault(Fault(3, "sensor", 1.0, state="h", mode="freeze")).sensor == "baro"
    with pytest.raises(AutopilotError) as exc:
        from_state_fault(Fault(4, "sensor", 1.0, state="alpha", mode="nan"), "m.yaml")
    msg = str(exc.value)
    assert msg.startswith("m.yaml: faults[4].state: alpha_deg has no sensor of its own")
    assert "allowed: vt_mps, psi_deg, h_m" in msg and "\n" not in msg


def test_the_proposed_sensor_syntax():
    c = Checker("m.yaml")
    f = parse_sensor_fault(c, {"at_s": 30, "kind": "sensor", "sensor": "gps", "mode": "lost",
                               "for_s": 60}, "faults[0]")
    assert f == SensorFault("gps", "lost", 30.0, 60.0)
    f = parse_sensor_fault(c, {"at_s": 5, "kind": "sensor", "sensor": "mag", "mode": "bias",
                               "value": 10}, "faults[1]")
    assert f.value == pytest.approx(math.radians(10.0)) and f.for_s is None
    f = parse_sensor_fault(c, {"at_s": 5, "kind": "sensor", "sensor": "gyro", "mode": "bias",
                               "axis": "q_dps", "value": 1}, "faults[2]")
    assert f.axis == 1 and f.value == pytest.approx(math.radians(1.0))


@pytest.mark.parametrize("raw, expect", [
    ({"sensor": "radar", "mode": "lost"}, "faults[0].sensor: 'radar' is not a sensor; "
                                          "allowed: gps, pitot, baro, mag, gyro, accel"),
    ({"sensor": "gyro", "mode": "lost", "axis": "p_dps"},
     "faults[0].mode: 'lost' is not a mode of gyro; allowed: nan, freeze, bias"),
    ({"sensor": "mag", "mode": "bias"}, "faults[0].value: missing; mode bias needs it"),
    ({"sensor": "pitot", "mode": "nan", "value": 3}, "faults[0].value: has no meaning for "
                                                     "mode nan"),
    ({"sensor": "pitot", "mode": "bias", "value": 500}, "faults[0].value: 500 is out of "
                                                        "range; allowed: from -100 to 100 m/s"),
    ({"sensor": "gyro", "mode": "nan"}, "faults[0].axis: missing; gyro nan needs it"),
    ({"sensor": "baro", "mode": "nan", "axis": "h_m"}, "faults[0].axis: baro has one reading"),
    ({"sensor": "gps", "mode": "lost", "for_s": 0}, "faults[0].for_s: 0 is out of range"),
    ({"sensor": "gps", "mode": "lost", "color": 1}, "faults[0].color: unknown key"),
])
def test_a_bad_sensor_fault_is_one_line(raw, expect):
    with pytest.raises(AutopilotError) as exc:
        parse_sensor_fault(Checker("m.yaml"), {"at_s": 3, "kind": "sensor", **raw},
                           "faults[0]")
    msg = str(exc.value)
    assert msg.startswith("m.yaml: ") and "\n" not in msg
    assert expect in msg, msg


def test_interpolation_is_linear_between_records(traces):
    tr = traces[0]
    mid = 0.5 * (tr["t_s"][3] + tr["t_s"][4])
    v = interpolate(tr["t_s"], tr["x"][:, VT], np.array([mid, tr["t_s"][5]]))
    assert v[0] == pytest.approx(0.5 * (tr["x"][3, VT] + tr["x"][4, VT]))
    assert v[1] == tr["x"][5, VT]
