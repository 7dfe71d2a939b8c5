"""The truth record the sensors sample (autopilot.sensors.truth), on real JSBSim."""

import math

import numpy as np
import pytest

from autopilot.core.states import ALPHA, BETA, PHI, PSI, THETA, VT, XN, YE, H, P, R
from autopilot.model import ModelOptions
from autopilot.plant import JSBSimPlant
from autopilot.plant.truth import TRUTH_DTYPE
from autopilot.sensors.truth import advance_traced, read_truth, steady_history

#: the plant's effective gravity (JSBSim's WGS84 gravity at latitude 0 less the
#: earth's centrifugal term; autopilot.model.ModelOptions.g_mps2)
G_EFF = ModelOptions().g_mps2


def body_to_ned(phi, theta, psi):
    """Stevens-Lewis body-to-NED rotation matrix."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    return np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                     [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                     [-st, sf * ct, cf * ct]])


@pytest.fixture(scope="module")
def manoeuvre():
    """Two seconds after an aileron, elevator and rudder step from trim in a wind."""
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0, wind_ned_mps=(3.0, 4.0, 0.0))
    u = plant.trim_controls() + np.array([0.0, -2.0, 5.0, 3.0])
    return plant, advance_traced(plant, 2.0, u)


def test_a_trimmed_aircraft_feels_minus_gravity_in_body_axes():
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    rec = read_truth(plant)
    assert rec.dtype == TRUTH_DTYPE
    x = rec["x"]
    assert np.array_equal(x, plant.state())
    expect = -body_to_ned(x[PHI], x[THETA], x[PSI]).T @ np.array([0.0, 0.0, G_EFF])
    # trimmed: no acceleration, so the specific force is -g in body axes (measured
    # 0.355, -0.010, -9.770 m/s^2 at theta 2.08 deg)
    assert np.allclose(rec["f_body_mps2"], expect, atol=0.02)
    assert rec["f_body_mps2"][0] == pytest.approx(G_EFF * math.sin(x[THETA]), abs=0.01)
    # gyro rates: the earth-relative p, q, r plus the earth's rotation (7.29e-5 rad/s)
    assert np.max(np.abs(rec["omega_body_rps"] - x[P:R + 1])) < 1e-4
    assert np.max(np.abs(rec["omega_body_rps"] - x[P:R + 1])) > 1e-5


def test_specific_force_is_the_ground_velocity_rate_less_gravity(manoeuvre):
    """dv_ned/dt = R f + g: the central difference around each record (its own f)
    agrees to 0.004 m/s^2 RMS; the previous record's f (or the next one's) is 3.6x
    worse, so a record's state and forces are of one instant."""
    _, tr = manoeuvre
    dt = np.diff(tr["t_s"])[0]
    g = np.array([0.0, 0.0, G_EFF])

    def residual(shift):
        out = []
        for k in range(2, len(tr) - 1):
            a = (tr["v_ned_mps"][k + 1] - tr["v_ned_mps"][k - 1]) / (2.0 * dt)
            x = tr["x"][k]
            f = tr["f_body_mps2"][k - shift]
            out.append(a - g - body_to_ned(x[PHI], x[THETA], x[PSI]) @ f)
        return np.sqrt(np.mean(np.square(out)))

    assert np.ptp(tr["f_body_mps2"][:, 1]) > 0.3   # a real manoeuvre (m/s^2)
    assert residual(0) < 0.008    # measured 0.0036
    assert residual(1) > 2.5 * residual(0)    # measured 0.0130


def test_the_wind_is_ground_velocity_less_air_velocity():
    """In steady wind and in turbulence the recorded wind is what the aircraft is in."""
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0, wind_ned_mps=(-4.0, 2.0, 0.0),
                turbulence_severity=3, seed=2)
    tr = advance_traced(plant, 1.0, plant.trim_controls())
    worst = 0.0
    for rec in tr[1:]:
        x = rec["x"]
        ca, sa, cb, sb = (math.cos(x[ALPHA]), math.sin(x[ALPHA]), math.cos(x[BETA]),
                          math.sin(x[BETA]))
        v_air = x[VT] * np.array([ca * cb, sb, sa * cb])
        wind = rec["v_ned_mps"] - body_to_ned(x[PHI], x[THETA], x[PSI]) @ v_air
        worst = max(worst, float(np.max(np.abs(wind - rec["wind_ned_mps"]))))
    assert worst < 1e-6
    gust = tr["wind_ned_mps"][1:] - np.array([-4.0, 2.0, 0.0])
    assert np.max(np.abs(gust)) > 0.05      # the turbulence is in it, not only the steady part


def test_a_trace_is_every_step_of_one_period(manoeuvre):
    plant, tr = manoeuvre
    assert len(tr) == 241                    # 2 s at 120 Hz, and the record before
    assert np.allclose(np.diff(tr["t_s"]), plant.dt_s)
    assert np.array_equal(tr["x"][-1], plant.state())
    nxt = advance_traced(plant, 0.5)
    assert nxt["t_s"][0] == tr["t_s"][-1] and len(nxt) == 61
    assert np.array_equal(nxt["x"][0], tr["x"][-1])


def test_steady_history_flies_back_along_the_ground_velocity():
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0, psi_deg=30.0, wind_ned_mps=(0.0, 5.0, 0.0))
    rec = read_truth(plant)
    hist = steady_history(rec, 2.0)
    assert len(hist) == 241 and hist[-1] == rec
    assert hist["t_s"][0] == pytest.approx(float(rec["t_s"]) - 2.0)
    v = rec["v_ned_mps"]
    assert hist["x"][0, XN] == pytest.approx(rec["x"][XN] - 2.0 * v[0])
    assert hist["x"][0, YE] == pytest.approx(rec["x"][YE] - 2.0 * v[1])
    assert hist["x"][0, H] == pytest.approx(rec["x"][H] + 2.0 * v[2])
    assert np.all(hist["f_body_mps2"] == rec["f_body_mps2"])


def test_the_plant_stages_recorder_gives_read_truths_records(manoeuvre):
    """The flight's recorder (a step hook reading property nodes, converted in bulk)
    against the reference reader, record for record, in a manoeuvre in a wind; and the
    hook is off again after a traced period (the ideal path reads nothing more)."""
    plant, _ = manoeuvre
    from autopilot.plant.truth import TruthRecorder

    rec = TruthRecorder(plant)
    rec.install()
    ref = [read_truth(plant)]
    for _ in range(30):
        plant.advance(plant.dt_s)
        ref.append(read_truth(plant))
    got = rec.take()
    rec.uninstall()
    assert plant.step_hook is None and len(got) == 31
    for name in TRUTH_DTYPE.names:
        np.testing.assert_allclose(got[name], np.array([r[name] for r in ref]), rtol=1e-12,
                                   atol=1e-12, err_msg=name)
    assert got[-1]["t_s"] == pytest.approx(plant.t_s)
    # the next take starts on this one's last record
    plant.step_hook = rec.record
    plant.advance(2 * plant.dt_s)
    plant.step_hook = None
    nxt = rec.take()
    assert len(nxt) == 3 and nxt[0]["t_s"] == got[-1]["t_s"]
    advance_traced(plant, 0.5)
    assert plant.step_hook is None
