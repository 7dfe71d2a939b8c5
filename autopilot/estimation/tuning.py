"""The EKF's tuning: how much it trusts each sensor and the model, derived from the
sensor figures it is told (a datasheet, ``autopilot.sensors.config``).

:class:`EKFTuning` holds the choices that are the filter's own (inflation of the
sensors' figures, process noise of the wind, gates, fault-detection times, the
initial uncertainty); :func:`parameters` turns a tuning and a sensor configuration
into the compiled loop's ``prm`` array (:mod:`autopilot.estimation.layout`).
docs/sensors.md, "Tuning", says why each number is what it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.estimation import layout as L
from autopilot.sensors.config import SensorConfig

AIDS = {"none": L.AID_NONE, "model": L.AID_MODEL, "zero-beta": L.AID_ZERO_BETA}


@dataclass(frozen=True)
class EKFTuning:
    """The estimator's own settings (defaults: docs/sensors.md, "Tuning").

    Attributes
    ----------
    noise_inflation : float
        The white noise the filter assumes for IMU, GPS velocity, barometer, pitot
        and magnetometer, as a multiple of the configured figure (covers the
        interpolated IMU, the earth's rate and Coriolis the INS leaves out).
    bias_walk_inflation : float
        The filter's bias random walks as a multiple of the configured ones.
    gyro_bias_walk_min_rps, accel_bias_walk_min_mps2, baro_drift_min_m : float
        Floors of those random walks (their 10-minute 1-sigma), so a sensor
        configured without drift still lets the filter learn a bias slowly.
    wind_walk_mps : float
        Random walk of the horizontal wind, m/s per sqrt(s): how fast the filter lets
        the wind change (ArduPilot EKF3's ``EK3_WIND_P_NSE`` plays this role).
    gust_min_mps, gust_max_mps, gust_tau_s : float
        The vertical wind: a Gauss-Markov process (gusts; its mean is 0) of this
        correlation time, whose 1-sigma the aid sets between the two bounds from
        its innovations (``aero_aid.adapt_gust``); the horizontal wind's random walk
        follows it.
    gust_rate : float
        How fast the gust level adapts (log per second at twice the expected
        innovations).
    nis_tau_s : float
        The time constant of the innovations' running mean.
    aid : str
        The aerodynamic aid (``autopilot.estimation.aero_aid``): ``model`` (the
        controller's model of the side and normal force against the accelerometer),
        ``zero-beta`` (beta = 0 assumed, ArduPilot/PX4's synthetic sideslip) or
        ``none``.
    aid_interval_s : float
        How often the aid is fused (the length of its accelerometer mean).
    aero_model_y_mps2, aero_model_z_mps2 : float
        The force model's own error, 1-sigma, m/s^2, lateral and normal (added to
        the accelerometer mean's noise).
    lift_walk_10min_mps2 : float
        Random walk of the lift bias: its 1-sigma after 600 s (fuel burn, a slow
        change of loading).
    beta_noise_deg : float
        The ``zero-beta`` aid's 1-sigma sideslip.
    gate_sigma : float
        Innovation gate, in standard deviations of the innovation.
    flat_s, fail_s, readmit_s : float
        A noisy sensor unchanged this long is frozen; a sensor whose innovations
        stay outside the gate this long is inconsistent, until they pass for
        ``readmit_s``.
    baro_reset_s : float
        An inconsistent barometer is re-zeroed on the filter's altitude after this.
    gps_timeout_s : float
        No GPS fix for this long: GPS lost (the wind is then held).
    rate_window_s : float
        The body rates are the gyro's mean over this window, less the bias.
    init_att_deg, init_heading_deg, init_vel_mps, init_wind_mps : float
        1-sigma of the alignment's roll/pitch, heading, velocity and wind.
    init_gyro_bias_rps, init_accel_bias_mps2, init_baro_bias_m : float
        Floors of the initial bias uncertainty (the configured turn-on figure is
        used when larger).
    init_lift_mps2 : float
        1-sigma of the lift bias at the start (3 m/s^2: a third of the mass unknown).
    init_gust_mps : float
        1-sigma of the vertical gust at the start.
    """

    noise_inflation: float = 1.2
    bias_walk_inflation: float = 2.0
    gyro_bias_walk_min_rps: float = 1e-4
    accel_bias_walk_min_mps2: float = 2e-3
    baro_drift_min_m: float = 0.2
    wind_walk_mps: float = 0.05
    gust_min_mps: float = 0.05
    gust_max_mps: float = 3.0
    gust_tau_s: float = 3.0
    gust_rate: float = 0.5
    nis_tau_s: float = 2.0
    aid: str = "model"
    aid_interval_s: float = 0.05
    aero_model_y_mps2: float = 0.03
    aero_model_z_mps2: float = 0.08
    lift_walk_10min_mps2: float = 0.1
    beta_noise_deg: float = 3.0
    gate_sigma: float = 5.0
    flat_s: float = 0.2
    fail_s: float = 1.0
    readmit_s: float = 1.0
    baro_reset_s: float = 5.0
    gps_timeout_s: float = 1.0
    rate_window_s: float = 0.05
    init_att_deg: float = 1.0
    init_heading_deg: float = 2.0
    init_vel_mps: float = 0.3
    init_wind_mps: float = 2.0
    init_gyro_bias_rps: float = 1e-3
    init_accel_bias_mps2: float = 0.02
    init_baro_bias_m: float = 0.1
    init_lift_mps2: float = 3.0
    init_gust_mps: float = 0.3


def gauss_markov_variance(sigma: float, rate_hz: float, tau_s: float) -> float:
    """The white-noise variance that carries a Gauss-Markov error's information.

    Samples of a first-order Gauss-Markov error (stationary 1-sigma ``sigma``,
    correlation time ``tau_s``) taken at ``rate_hz`` tell as much about a constant
    as white noise of variance sigma^2 (1 + a) / (1 - a), a = exp(-1 / (rate tau))
    (the variance of the mean of n correlated samples, n large).  Fusing them as
    white noise of variance sigma^2 would make the filter trust the GPS altitude
    ~ 2 tau rate times too much.
    """
    a = math.exp(-1.0 / (rate_hz * tau_s))
    return sigma * sigma * (1.0 + a) / (1.0 - a)


def parameters(cfg: SensorConfig, tuning: EKFTuning, g_mps2: float,
               mass_kg: float) -> np.ndarray:
    """The compiled loop's ``prm`` array for these sensors and this tuning.

    Parameters
    ----------
    cfg : SensorConfig
        The sensors' figures (not ideal).
    tuning : EKFTuning
    g_mps2 : float
        The gravity of the INS (the controller's model's, ``ModelOptions.g_mps2``).
    mass_kg : float
        The mass of the side-force model (the controller's model's).

    Returns
    -------
    numpy.ndarray, shape (layout.N_PRM,)
    """
    k, t = tuning.noise_inflation, tuning
    walk = SensorConfig.walk_density
    prm = np.zeros(L.N_PRM)
    prm[L.P_G] = g_mps2
    prm[L.P_Q_GYRO] = (k * cfg.gyro_noise_rps) ** 2
    prm[L.P_Q_ACCEL] = (k * cfg.accel_noise_mps2) ** 2
    prm[L.P_Q_BG] = walk(max(t.gyro_bias_walk_min_rps,
                             t.bias_walk_inflation * cfg.gyro_bias_10min_rps)) ** 2
    prm[L.P_Q_BA] = walk(max(t.accel_bias_walk_min_mps2,
                             t.bias_walk_inflation * cfg.accel_bias_10min_mps2)) ** 2
    prm[L.P_Q_BB] = walk(max(t.baro_drift_min_m,
                             t.bias_walk_inflation * cfg.baro_drift_10min_m)) ** 2
    prm[L.P_Q_WIND] = t.wind_walk_mps ** 2
    prm[L.P_Q_LIFT] = walk(t.lift_walk_10min_mps2) ** 2
    prm[L.P_GUST_MIN] = t.gust_min_mps
    prm[L.P_GUST_MAX] = t.gust_max_mps
    prm[L.P_GUST_TAU_S] = t.gust_tau_s
    prm[L.P_GUST_RATE] = t.gust_rate
    prm[L.P_NIS_TAU_S] = t.nis_tau_s
    floor = 0.05   # m, m/s: no sensor is trusted beyond this, whatever its figure
    prm[L.P_R_GPS_H] = gauss_markov_variance(max(floor, cfg.gps_pos_noise_m),
                                             cfg.gps_rate_hz, cfg.gps_pos_tau_s)
    prm[L.P_R_GPS_V] = gauss_markov_variance(max(floor, cfg.gps_alt_noise_m),
                                             cfg.gps_rate_hz, cfg.gps_pos_tau_s)
    prm[L.P_R_GPS_VEL] = max(floor, k * cfg.gps_vel_noise_mps) ** 2
    prm[L.P_R_BARO] = max(floor, k * cfg.baro_noise_m) ** 2
    prm[L.P_R_PITOT] = max(floor, k * cfg.pitot_noise_mps) ** 2
    prm[L.P_R_MAG] = max(math.radians(0.1), k * math.radians(cfg.mag_noise_deg)) ** 2
    n_aid = max(1.0, cfg.imu_rate_hz * t.aid_interval_s)
    mean_var = (k * cfg.accel_noise_mps2) ** 2 / n_aid   # of the accelerometer's mean
    prm[L.P_R_FY] = mean_var + t.aero_model_y_mps2 ** 2
    prm[L.P_R_FZ] = mean_var + t.aero_model_z_mps2 ** 2
    prm[L.P_R_BETA] = math.radians(t.beta_noise_deg) ** 2
    prm[L.P_GATE2] = t.gate_sigma ** 2
    prm[L.P_FLAT_S] = t.flat_s
    prm[L.P_FAIL_S] = t.fail_s
    prm[L.P_READMIT_S] = t.readmit_s
    prm[L.P_BARO_RESET_S] = t.baro_reset_s
    prm[L.P_GPS_TIMEOUT_S] = t.gps_timeout_s
    prm[L.P_AID_INTERVAL_S] = t.aid_interval_s
    prm[L.P_AID] = AIDS[t.aid]
    prm[L.P_MASS] = mass_kg
    prm[L.P_BB_RESET_VAR] = prm[L.P_R_BARO]
    prm[L.P_NOISY_BARO] = float(cfg.baro_noise_m > 0.0)
    prm[L.P_NOISY_PITOT] = float(cfg.pitot_noise_mps > 0.0)
    prm[L.P_NOISY_MAG] = float(cfg.mag_noise_deg > 0.0)
    prm[L.P_NOISY_GPS] = float(cfg.gps_vel_noise_mps > 0.0 or cfg.gps_pos_noise_m > 0.0)
    return prm


def initial_covariance(cfg: SensorConfig, tuning: EKFTuning) -> np.ndarray:
    """The error covariance right after the alignment (diagonal)."""
    t = tuning
    d = np.zeros(L.N_ERR)
    d[L.E_POS:L.E_POS + 2] = max(cfg.gps_pos_noise_m, 0.5) ** 2
    d[L.E_POS + 2] = max(cfg.baro_noise_m, 0.1) ** 2
    d[L.E_VEL:L.E_VEL + 3] = t.init_vel_mps ** 2
    d[L.E_ATT:L.E_ATT + 2] = math.radians(t.init_att_deg) ** 2
    d[L.E_ATT + 2] = math.radians(t.init_heading_deg) ** 2
    d[L.E_BG:L.E_BG + 3] = max(t.init_gyro_bias_rps, cfg.gyro_bias_rps) ** 2
    d[L.E_BA:L.E_BA + 3] = max(t.init_accel_bias_mps2, cfg.accel_bias_mps2) ** 2
    d[L.E_WIND:L.E_WIND + 2] = t.init_wind_mps ** 2
    d[L.E_WIND + 2] = t.init_gust_mps ** 2
    d[L.E_BB] = t.init_baro_bias_m ** 2
    d[L.E_LIFT] = t.init_lift_mps2 ** 2
    return np.diag(d)
