"""The EKF (autopilot.estimation) against the truth, on short real flights.

Each flight is a shipped mission flown with ``autopilot.flight.fly`` and today's
controller on the true state; the sensors and the estimator run alongside on the
truth (``ShadowPlant``).  Floors sit near twice what was measured (the figures of
``python tools/estimator_figures.py``, docs/sensors.md), and each is tighter than
the estimation floor (docs/sensors.md).
"""

import dataclasses
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

from autopilot.core.states import STATE_NAMES
from autopilot.estimation import EKFTuning, Estimator
from autopilot.estimation.aero_aid import aero_force, chain, force_table
from autopilot.estimation.ins import air_body, dcm, inject, set_euler
from autopilot.estimation.layout import E_LIFT, E_WIND, N_ERR, N_XS, XS_VEL, XS_WIND
from autopilot.estimation.shadow import ShadowPlant
from autopilot.flight import fly, make_plant
from autopilot.mission import PlantLoading, load_mission
from autopilot.model import model_for
from autopilot.sensors import SensorFault, SensorSuite

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
#: shown in degrees (and deg/s)
ANGLES = ("alpha", "beta", "phi", "theta", "psi", "p", "q", "r")


def shadowed(mission_file, stop_s, config="realistic", seed=0, faults=(), wind=None,
             loading=None, preroll_s=10.0):
    """Fly ``stop_s`` of a mission with sensors and the estimator alongside."""
    mission = load_mission(MISSIONS / mission_file)
    if wind is not None:
        mission = dataclasses.replace(mission, initial=dataclasses.replace(
            mission.initial, wind_ned_mps=tuple(wind)))
    if loading is not None:
        mission = dataclasses.replace(mission, plant=loading)
    out = Path(tempfile.mkdtemp(prefix="test-estimation-"))
    plant = ShadowPlant(make_plant(run_dir=out / ".jsbsim"),
                        SensorSuite(config, seed=seed, faults=faults), Estimator(config),
                        preroll_s=preroll_s)
    fly(mission, out, plant=plant, plots=False, stop_after_s=stop_s)
    return plant


def rms_errors(shadow, after_s=0.0):
    """RMS estimation error per state (deg, deg/s for angles, rates) from ``after_s``."""
    err = shadow.errors()
    keep = err["t_s"] >= after_s
    out = {}
    for i, n in enumerate(STATE_NAMES):
        e = err["x"][keep, i]
        out[n] = float(np.sqrt(np.mean(np.square(np.degrees(e) if n in ANGLES else e))))
    return out


@pytest.fixture(scope="module")
def heading_flight():
    """The first 60 s of the paper's heading change (the 90 deg turn included)."""
    return shadowed("heading.yaml", 60.0)


def test_ideal_sensors_give_the_truth_exactly():
    shadow = shadowed("heading.yaml", 10.0, config="ideal")
    assert len(shadow.rows) == 20
    for r in shadow.rows:
        assert np.array_equal(r["x_est"], r["x_true"])
        assert np.array_equal(r["wind_est"], r["wind_true"])
        assert not r["flags"]


def test_realistic_sensors_calm_air_meet_the_floors(heading_flight):
    e = rms_errors(heading_flight)
    # measured (seed 0): vt 0.042 m/s, alpha 0.105, beta 0.085, phi 0.088, theta
    # 0.121, psi 0.084 deg, h 0.07 m; floors 0.2 m/s, 0.3 deg (1 for psi), 0.5 m
    floors = {"vt": 0.09, "alpha": 0.21, "beta": 0.17, "phi": 0.18, "theta": 0.25,
              "psi": 0.17, "h": 0.15}
    for name, floor in floors.items():
        assert e[name] <= floor, (name, e[name])
    # the rates are the gyro's 50 ms mean less the bias: 0.26 deg/s of noise (0.57
    # deg/s per sample over 5 samples; measured 0.28)
    assert max(e["p"], e["q"], e["r"]) < 0.5
    assert max(e["xN"], e["yE"]) < 3.0            # the GPS's Gauss-Markov error, 0.8 m
    assert not any(r["flags"] for r in heading_flight.rows)


def test_the_estimate_is_not_the_truth_by_accident(heading_flight):
    """The errors are there, of the size the sensors make (the test above could pass
    on an estimator that copied the truth)."""
    e = rms_errors(heading_flight)
    assert e["vt"] > 0.01 and e["theta"] > 0.02 and e["xN"] > 0.1
    p = np.array([r["p_diag"] for r in heading_flight.rows])
    assert np.all(p > 0.0) and np.all(np.isfinite(p))


def test_an_8_mps_wind_is_known_within_half_a_metre_per_second_after_60_s():
    wind = (-8.0 / math.sqrt(2.0), -8.0 / math.sqrt(2.0), 0.0)
    shadow = shadowed("heading.yaml", 80.0, wind=wind)
    err = shadow.errors()
    true_wind = np.array([r["wind_true"] for r in shadow.rows])
    assert np.allclose(true_wind, wind, atol=1e-9)      # the plant's own wind
    late = err["t_s"] >= 60.0
    worst = float(np.max(np.hypot(err["wind"][late, 0], err["wind"][late, 1])))
    assert worst <= 0.4                                 # measured 0.20 m/s; floor 0.5


def test_gps_lost_for_60_s_dead_reckons_on_the_wind_estimate():
    shadow = shadowed("heading.yaml", 81.0, wind=(0.0, -5.0, 0.0),
                      faults=(SensorFault("gps", "lost", 20.0, 60.0),))
    err = shadow.errors()
    t = err["t_s"]
    k = int(np.argmin(np.abs(t - 79.5)))                # the last period without GPS
    assert np.hypot(*err["x"][k, 9:11]) <= 9.0          # measured 4.4 m; floor 30 m
    lost = [r["t_s"] for r in shadow.rows if r["flags"].get("gps") == "lost"]
    assert min(lost) <= 22.0 and max(lost) <= 80.5     # flagged, and over once it is back
    e = rms_errors(shadow)
    assert e["vt"] <= 0.09 and e["alpha"] <= 0.21 and e["h"] <= 0.27   # 0.042, 0.106, 0.133


def test_a_frozen_pitot_is_found_and_the_airspeed_comes_from_gps_and_wind():
    shadow = shadowed("envelope/speed-up.yaml", 30.0,
                      faults=(SensorFault("pitot", "freeze", 10.0),))
    since = [r["since"]["pitot"] for r in shadow.rows if r["flags"].get("pitot") == "frozen"]
    assert since and min(since) - 10.0 <= 0.4           # measured 0.2 s; floor 5 s
    err = shadow.errors()
    after = err["t_s"] >= 10.0
    vt_err = err["x"][after, 0]
    truth_change = np.ptp([r["x_true"][0] for r in shadow.rows if r["t_s"] >= 10.0])
    assert truth_change > 1.0           # it speeds up after the freeze (1.8 m/s)
    assert np.sqrt(np.mean(vt_err ** 2)) <= 0.3         # measured 0.14 m/s


def test_the_gps_latency_is_handled_not_ignored():
    """GPS 0.3 s late (the aircraft flies 13.5 m meanwhile): fused at the time a fix
    describes, the position stays within the GPS's own error; fused as if it were
    current, it trails (measured RMS 1.2 m against 2.9 m over the turn)."""
    def flown(told_s):
        out = Path(tempfile.mkdtemp(prefix="test-estimation-"))
        plant = ShadowPlant(make_plant(run_dir=out / ".jsbsim"),
                            SensorSuite({"gps_latency_s": 0.3}, seed=0),
                            Estimator({"gps_latency_s": told_s}))
        fly(load_mission(MISSIONS / "heading.yaml"), out, plant=plant, plots=False,
            stop_after_s=60.0)
        e = rms_errors(plant)
        return math.hypot(e["xN"], e["yE"])

    assert flown(0.3) < 0.7 * flown(0.0)


def test_the_same_seed_gives_the_same_estimates():
    a = shadowed("heading.yaml", 10.0, seed=3)
    b = shadowed("heading.yaml", 10.0, seed=3)
    c = shadowed("heading.yaml", 10.0, seed=4)
    xa, xb, xc = (np.array([r["x_est"] for r in s.rows]) for s in (a, b, c))
    assert xa.tobytes() == xb.tobytes()
    assert not np.array_equal(xa, xc)


def test_a_payload_the_model_does_not_know_goes_into_the_lift_bias():
    shadow = shadowed("heading.yaml", 40.0, loading=PlantLoading(150.0, 0.08))
    e = rms_errors(shadow)
    assert e["alpha"] <= 0.27 and e["beta"] <= 0.27     # measured 0.137, 0.135 deg
    lift = shadow.rows[-1]["estimate"].lift_bias_mps2
    # 150 kg more than the model's 853: at the aircraft's alpha the model's lift
    # over its own mass is 18 % more than the -g the accelerometer feels, so the
    # measurement is +0.18 g = +1.7 m/s^2 above the model (measured 1.67)
    assert 1.0 < lift < 2.4
    unloaded = shadowed("heading.yaml", 20.0).rows[-1]["estimate"].lift_bias_mps2
    assert abs(unloaded) < 0.3                          # measured 0.07


def test_the_gust_level_follows_the_turbulence():
    calm = shadowed("heading.yaml", 20.0)
    gusty = shadowed("envelope/gusty-changes.yaml", 40.0)
    assert max(r["estimate"].gust_mps for r in calm.rows[4:]) < 0.17   # measured 0.083
    level = np.median([r["estimate"].gust_mps for r in gusty.rows[20:]])
    assert 0.8 < level < 2.5        # measured 1.51; severity 3 is ~1.5 m/s
    e = rms_errors(gusty, after_s=10.0)
    # measured alpha 0.62, beta 0.53 deg, vt 0.43 m/s; the kinematic alpha alone (no
    # gust state) was 2 deg off
    assert e["alpha"] <= 1.25 and e["beta"] <= 1.1 and e["vt"] <= 0.85


def test_no_estimate_until_the_sensors_can_align_it():
    shadow = shadowed("heading.yaml", 3.0, preroll_s=0.0,
                      faults=(SensorFault("gps", "lost", 0.0, 1.6),))
    first, later = shadow.rows[0], shadow.rows[-1]
    assert np.all(np.isnan(first["x_est"])) and first["flags"] == {"estimator": "aligning"}
    assert np.all(np.isfinite(later["x_est"])) and "estimator" not in later["flags"]


def test_the_aerodynamic_aid_rows_are_the_derivatives_of_its_prediction():
    """The chained measurement rows against central differences on the error state."""
    model = model_for("c172p")
    xs = np.zeros(N_XS)
    set_euler(xs, 0.2, 0.05, 0.7)
    xs[XS_VEL:XS_VEL + 3] = (30.0, 25.0, -1.0)
    xs[XS_WIND:XS_WIND + 3] = (3.0, -2.0, 0.3)
    xs[2] = -1000.0
    u, rates = np.array([0.6, 1.0, 0.5, 2.0]), np.array([0.02, 0.03, -0.01])
    R, va = np.zeros((3, 3)), np.zeros(3)
    dcm(xs, R)
    air_body(xs, R, va)
    table = force_table(model, va.copy(), rates, 1000.0, u)

    def forces(x):
        return np.array(aero_force(x, R, va, rates, u, table, np.zeros(3)))

    grads = np.zeros((2, 3))
    for k in range(3):
        dv = np.zeros(3)
        dv[k] = 0.01
        hi = aero_force(xs, R, va, rates, u, table, dv)
        dv[k] = -0.01
        lo = aero_force(xs, R, va, rates, u, table, dv)
        grads[:, k] = (np.array(hi) - np.array(lo)) / 0.02
    dcm(xs, R)
    an, ae, ad = air_body(xs, R, va)
    rows = np.zeros((2, N_ERR))
    for j in range(2):
        chain(R, grads[j], an, ae, ad, rows[j])
    numeric = np.zeros((2, N_ERR))
    for i in range(N_ERR):
        dx = np.zeros(N_ERR)
        dx[i] = 1e-5
        xp, xm = xs.copy(), xs.copy()
        inject(xp, dx)
        inject(xm, -dx)
        numeric[:, i] = (forces(xp) - forces(xm)) / 2e-5
    # the table leaves out the air density's change with height (0.04 N per m)
    assert np.all(numeric[:, 2] == 0.0)
    assert np.allclose(rows, numeric, rtol=1e-4, atol=1e-2)
    assert np.abs(rows[1, E_WIND + 2]) > 1000.0         # N per m/s of vertical gust
    assert rows[0, E_LIFT] == 0.0                       # (the bias columns are added later)
    # a wrong chain (the attitude's sign flipped) is caught by the same comparison
    bad = rows.copy()
    bad[:, 6:9] *= -1.0
    assert not np.allclose(bad, numeric, rtol=1e-4, atol=1e-2)


def test_tuning_choices_are_honoured():
    """The 'none' aid loses the crosswind and sideslip in straight flight: beta then
    comes from the wind the filter guessed (the test that the aid does the work)."""
    with_aid = rms_errors(shadowed("heading.yaml", 30.0, wind=(0.0, -8.0, 0.0)))
    est = Estimator("realistic", tuning=EKFTuning(aid="none"))
    assert est.tuning.aid == "none"
    mission = load_mission(MISSIONS / "heading.yaml")
    mission = dataclasses.replace(mission, initial=dataclasses.replace(
        mission.initial, wind_ned_mps=(0.0, -8.0, 0.0)))
    out = Path(tempfile.mkdtemp(prefix="test-estimation-"))
    plant = ShadowPlant(make_plant(run_dir=out / ".jsbsim"), SensorSuite("realistic", seed=0),
                        est)
    fly(mission, out, plant=plant, plots=False, stop_after_s=30.0)
    without = rms_errors(plant)
    assert without["beta"] > 1.5 * with_aid["beta"]


def test_the_force_table_is_the_model_at_its_point_and_linear_near_it():
    """At the table's point the aid's force is the model's own (``body_forces``); a
    period's worth away (1 m/s of side velocity, 1.3 deg of sideslip; 0.05 rad/s of
    roll rate; 2 deg of rudder) the linear table stays within 0.5 % of the model's
    side force change, the part the aid measures sideslip with."""
    model = model_for("c172p")
    x, u = model.trim(45.0, 1000.0)
    va = np.array([45.0 * np.cos(x[1]), 0.0, 45.0 * np.sin(x[1])])
    rates = np.zeros(3)
    table = force_table(model, va, rates, 1000.0, u)
    xs = np.zeros(N_XS)
    set_euler(xs, 0.0, 0.0, 0.0)
    xs[XS_VEL:XS_VEL + 3] = va          # level, heading north: body = NED
    xs[2] = -1000.0
    R, scratch = np.zeros((3, 3)), np.zeros(3)
    fy0, fz0 = aero_force(xs, R, scratch, rates, u, table, np.zeros(3))
    F = model.body_forces(x, u)[0]
    assert (fy0, fz0) == pytest.approx((F[1], F[2]), rel=1e-12)
    for dv, drates, du in (((0.0, 1.0, 0.0), (0, 0, 0), (0, 0, 0, 0)),
                           ((0.0, 0.0, 0.0), (0.05, 0, 0), (0, 0, 0, 0)),
                           ((0.0, 0.0, 0.0), (0, 0, 0), (0, 0, 0, 2.0))):
        v = va + np.array(dv)
        vt = np.linalg.norm(v)
        xp = x.copy()
        xp[0], xp[1], xp[2] = vt, np.arctan2(v[2], v[0]), np.arcsin(v[1] / vt)
        xp[6:9] = drates
        up = u + np.array(du)
        exact = model.body_forces(xp, up)[0, 1] - F[1]
        lin = aero_force(xs, R, scratch, np.array(drates, float), up, table,
                         np.array(dv))[0] - fy0
        assert abs(exact) > 5.0                       # N: a change the aid sees
        assert lin == pytest.approx(exact, rel=5e-3)
