"""The sensor suite on real JSBSim truth: rates, latency, noise statistics, determinism."""

import math

import numpy as np
import pytest

from autopilot.core.states import PSI, VT, XN, H, wrap_pi
from autopilot.plant import JSBSimPlant
from autopilot.sensors import SensorSuite, advance_traced, read_truth, steady_history
from autopilot.sensors.config import REALISTIC
from autopilot.sensors.suite import interpolate


@pytest.fixture(scope="module")
def flight():
    """20 s of the real plant: trimmed, then a roll and yaw input for 2 s."""
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0, wind_ned_mps=(2.0, -3.0, 0.0))
    u = plant.trim_controls()
    traces = [advance_traced(plant, 0.5, u + (np.array([0.0, 0.0, 2.0, 1.0])
                                              if 4 <= k < 8 else 0.0)) for k in range(40)]
    full = np.concatenate([traces[0]] + [t[1:] for t in traces[1:]])
    return traces, full


def observe_all(suite, traces):
    """Every stream of every period, concatenated."""
    ms = [suite.observe(t) for t in traces]
    return {n: np.concatenate([getattr(m, n) for m in ms])
            for n in ("imu", "gps", "baro", "pitot", "mag")}, ms


def rms(a, axis=None):
    return np.sqrt(np.mean(np.square(a), axis=axis))


def test_every_sensor_samples_at_its_rate(flight):
    traces, _ = flight
    _, ms = observe_all(SensorSuite("realistic", seed=1), traces)
    for m, tr in zip(ms, traces, strict=True):
        assert m.t_s == tr["t_s"][-1]
        # 0.5 s: 50 IMU samples, 10 of the 20 Hz sensors; times n / rate in (t0, t1]
        assert len(m.imu) == 50 and len(m.baro) == len(m.pitot) == len(m.mag) == 10
        for stream, rate in ((m.imu, 100.0), (m.baro, 20.0), (m.mag, 20.0)):
            n = stream["t_s"] * rate
            assert np.allclose(n, np.round(n), atol=1e-9)
            assert stream["t_s"][0] > tr["t_s"][0] + 1e-6
            assert stream["t_s"][-1] <= tr["t_s"][-1] + 1e-6
    gps = np.concatenate([m.gps for m in ms])
    assert np.allclose(np.diff(gps["t_s"]), 0.2)          # 5 Hz, none lost or doubled
    assert np.allclose(gps["t_arrival_s"] - gps["t_s"], 0.1)


def test_a_gps_fix_describes_the_aircraft_latency_before_it_arrives(flight):
    traces, full = flight
    suite = SensorSuite({"gps_pos_noise_m": 0.0, "gps_alt_noise_m": 0.0,
                         "gps_vel_noise_mps": 0.0, "gps_latency_s": 0.1}, seed=1)
    _, ms = observe_all(suite, traces)
    for m in ms:
        # delivered in the period its arrival falls in ...
        assert np.all(m.gps["t_arrival_s"] <= m.t_s + 1e-9)
        assert np.all(m.gps["t_arrival_s"] > m.t_s - 0.5 + 1e-9)
    gps = np.concatenate([m.gps for m in ms])
    # ... and it is the truth at its own time, not at its arrival (the aircraft
    # moves 4.5 m in the 0.1 s)
    truth = interpolate(full["t_s"], full["x"][:, XN:H + 1], gps["t_s"])
    late = interpolate(full["t_s"], full["x"][:, XN:H + 1], gps["t_arrival_s"])
    assert np.max(np.abs(gps["pos_m"] - truth)) < 1e-9
    assert np.min(np.linalg.norm(gps["pos_m"] - late, axis=1)) > 4.0


def test_imu_pitot_and_magnetometer_noise_is_as_configured(flight):
    traces, full = flight
    s, _ = observe_all(SensorSuite("realistic", seed=3), traces)
    t = full["t_s"]
    gyro = s["imu"]["gyro_rps"] - interpolate(t, full["omega_body_rps"], s["imu"]["t_s"])
    accel = s["imu"]["accel_mps2"] - interpolate(t, full["f_body_mps2"], s["imu"]["t_s"])
    pitot = s["pitot"]["value"] - interpolate(t, full["x"][:, VT], s["pitot"]["t_s"])
    mag = wrap_pi(s["mag"]["value"] - interpolate(t, full["x"][:, PSI], s["mag"]["t_s"]))
    # 2000 samples x 3 axes; the bias walk adds < 0.3 % in 20 s
    assert np.allclose(rms(gyro, 0), REALISTIC.gyro_noise_rps, rtol=0.1)
    assert np.allclose(rms(accel, 0), REALISTIC.accel_noise_mps2, rtol=0.1)
    assert rms(pitot) == pytest.approx(REALISTIC.pitot_noise_mps, rel=0.1)
    assert rms(mag) == pytest.approx(math.radians(REALISTIC.mag_noise_deg), rel=0.1)
    assert np.all((s["mag"]["value"] >= 0.0) & (s["mag"]["value"] < 2.0 * math.pi))
    # the noise must not be the whole story: the IMU follows the manoeuvre
    assert np.ptp(s["imu"]["gyro_rps"][:, 0]) > 10 * REALISTIC.gyro_noise_rps


def test_gps_error_is_gauss_markov_with_the_configured_rms(flight):
    """Ensemble over 200 seeds (the error's correlation time, 30 s, is longer than
    the 20 s flown): RMS within 10 % and the correlation of a Gauss-Markov process."""
    traces, full = flight
    errs, vel = [], []
    for seed in range(200):
        s, _ = observe_all(SensorSuite("realistic", seed=seed), traces)
        errs.append(s["gps"]["pos_m"] - interpolate(full["t_s"], full["x"][:, XN:H + 1],
                                                    s["gps"]["t_s"]))
        vel.append(s["gps"]["vel_ned_mps"] - interpolate(full["t_s"], full["v_ned_mps"],
                                                        s["gps"]["t_s"]))
    e = np.array(errs)                                   # (seed, fix, axis)
    assert rms(e[:, :, :2]) == pytest.approx(REALISTIC.gps_pos_noise_m, rel=0.1)
    assert rms(e[:, :, 2]) == pytest.approx(REALISTIC.gps_alt_noise_m, rel=0.1)
    assert np.allclose(rms(np.array(vel), (0, 1)), REALISTIC.gps_vel_noise_mps, rtol=0.1)
    # 5 s apart the error keeps exp(-5 / 30) = 0.85 of itself (white noise: 0)
    corr = np.mean([np.corrcoef(e[:, 10, i], e[:, 35, i])[0, 1] for i in range(3)])
    assert corr == pytest.approx(math.exp(-5.0 / REALISTIC.gps_pos_tau_s), abs=0.06)


def test_barometer_noise_and_drift(flight):
    traces, full = flight
    s, _ = observe_all(SensorSuite("realistic", seed=5), traces)
    err = s["baro"]["value"] - interpolate(full["t_s"], full["x"][:, H], s["baro"]["t_s"])
    # white noise seen in the sample-to-sample differences (the drift moves 5 mm)
    assert rms(np.diff(err)) / math.sqrt(2.0) == pytest.approx(REALISTIC.baro_noise_m,
                                                               rel=0.1)
    # the drift: 10 minutes of steady flight on the plant's trimmed record, 300 seeds
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    hist = steady_history(read_truth(plant), 600.0)
    ends = []
    for seed in range(300):   # (the other sensors slowed down: they draw on their own)
        m = SensorSuite({"imu_rate_hz": 10.0, "gps_rate_hz": 0.2, "pitot_rate_hz": 0.2,
                         "mag_rate_hz": 0.2}, seed=seed).observe(hist)
        ends.append(np.mean(m.baro["value"][-20:] - hist["x"][-1, H]))
    # 1-sigma after 600 s: 0.5 m, plus the noise of a 20-sample mean
    expect = math.hypot(REALISTIC.baro_drift_10min_m, REALISTIC.baro_noise_m / math.sqrt(20))
    assert rms(ends) == pytest.approx(expect, rel=0.1)


def test_the_same_seed_gives_the_same_streams(flight):
    traces, _ = flight
    a, _ = observe_all(SensorSuite("realistic", seed=7), traces)
    b, _ = observe_all(SensorSuite("realistic", seed=7), traces)
    c, _ = observe_all(SensorSuite("realistic", seed=8), traces)
    for name in a:
        assert a[name].tobytes() == b[name].tobytes(), name
        assert a[name].tobytes() != c[name].tobytes(), name
    # one sensor's figure does not move another's noise
    d, _ = observe_all(SensorSuite({"pitot_noise_mps": 1.0}, seed=7), traces)
    assert d["mag"].tobytes() == a["mag"].tobytes()
    assert d["pitot"].tobytes() != a["pitot"].tobytes()


def test_ideal_sensors_pass_the_truth(flight):
    traces, _ = flight
    suite = SensorSuite("ideal", seed=1)
    for tr in traces[:3]:
        m = suite.observe(tr)
        assert m.ideal and len(m.imu) == len(m.gps) == len(m.baro) == 0
        assert np.array_equal(m.exact_x, tr["x"][-1])
        assert np.array_equal(m.exact_wind_ned_mps, tr["wind_ned_mps"][-1])
    real = SensorSuite("realistic", seed=1).observe(traces[0])
    assert not real.ideal and real.exact_x is None
