"""Where everything sits in the estimator's compiled arrays.

The EKF keeps a nominal state ``xs`` (21 floats) and the covariance ``P`` of a
20-entry error state (docs/sensors.md, "The EKF"):

=========  ==========================  ===========================================
error      nominal                     meaning
=========  ==========================  ===========================================
0..2       0..2   pos_ned              north, east, down from the start, m
3..5       3..5   vel_ned              ground velocity, m/s
6..8       6..9   quaternion (w,x,y,z) attitude, body to NED; its error is a small
                                       rotation about NED axes (R = (I + [e]x) R^)
9..11      10..12 gyro bias            rad/s
12..14     13..15 accel bias           m/s^2
15..17     16..18 wind north, east,    m/s, the direction the air moves toward (the
                  down                 horizontal part a random walk, the vertical a
                                       Gauss-Markov process: gusts, no mean)
18         19     baro bias            barometric altitude minus true altitude, m
19         20     lift bias            measured normal specific force less the
                                       model's, m/s^2 (a payload, a model error)
=========  ==========================  ===========================================

``prm`` holds the tuning (variances, gates, times) by the indices below; ``hs`` the
per-sensor health (one row per sensor in :data:`SENSOR_NAMES`); ``acc`` the running
sums and clock of the compiled loop.  Measurement rows (``ev``) are
``[t_s, kind, v0..v5]`` with kind one of ``EV_*``; IMU rows are
``[t_s, gyro(3), accel(3), u(4)]``.
"""

# --- nominal state ---------------------------------------------------------------
XS_POS, XS_VEL, XS_Q, XS_BG, XS_BA, XS_WIND, XS_BB, XS_LIFT = 0, 3, 6, 10, 13, 16, 19, 20
N_XS = 21
# --- error state -----------------------------------------------------------------
E_POS, E_VEL, E_ATT, E_BG, E_BA, E_WIND, E_BB, E_LIFT = 0, 3, 6, 9, 12, 15, 18, 19
N_ERR = 20
ERROR_STATE_NAMES = ("pos_n_m", "pos_e_m", "pos_d_m", "vel_n_mps", "vel_e_mps",
                     "vel_d_mps", "att_n_rad", "att_e_rad", "att_d_rad", "gyro_bias_x_rps",
                     "gyro_bias_y_rps", "gyro_bias_z_rps", "accel_bias_x_mps2",
                     "accel_bias_y_mps2", "accel_bias_z_mps2", "wind_n_mps", "wind_e_mps",
                     "wind_d_mps", "baro_bias_m", "lift_bias_mps2")

# --- measurement rows --------------------------------------------------------------
EV_GPS, EV_BARO, EV_PITOT, EV_MAG = 0, 1, 2, 3
N_EV_COLS = 8
N_IMU_COLS = 11

# --- sensors' health ----------------------------------------------------------------
SENSOR_NAMES = ("gps", "baro", "pitot", "mag", "aero")
S_GPS, S_BARO, S_PITOT, S_MAG, S_AERO = range(5)
N_SENSORS = 5
#: health fields: the last reading, when it last changed, the status, since when
#: it fails the gate (-1: it does not), since when it passes again while rejected,
#: when it was last seen, since when it is flagged (-1: not flagged)
H_LAST, H_CHANGED, H_STATUS, H_FAIL, H_PASS, H_SEEN, H_FLAG = range(7)
N_HEALTH = 7
ST_OK, ST_NAN, ST_FROZEN, ST_INCONSISTENT, ST_LOST = range(5)
STATUS_NAMES = ("ok", "nan", "frozen", "inconsistent", "lost")

# --- the compiled loop's running values ----------------------------------------------
#: the filter's time, the last good gyro (3) and accel (3), the aerodynamic aid's
#: sums (accel y, accel z, gyro p, q, r, count), the time of its last fusion, the
#: running mean of its normalized innovations and the gust level it has set
(A_T, A_GYRO, A_ACCEL, A_SUM_FY, A_SUM_FZ, A_SUM_P, A_SUM_Q, A_SUM_R, A_N,
 A_T_AID, A_NIS, A_GUST) = (0, 1, 4, 7, 8, 9, 10, 11, 12, 13, 14, 15)
N_ACC = 16

# --- tuning --------------------------------------------------------------------------
(P_G, P_Q_GYRO, P_Q_ACCEL, P_Q_BG, P_Q_BA, P_Q_WIND, P_Q_BB, P_Q_LIFT, P_GUST_MIN,
 P_GUST_MAX, P_GUST_TAU_S, P_GUST_RATE, P_NIS_TAU_S, P_R_GPS_H, P_R_GPS_V, P_R_GPS_VEL,
 P_R_BARO, P_R_PITOT, P_R_MAG, P_R_FY,
 P_R_FZ, P_R_BETA, P_GATE2, P_FLAT_S, P_FAIL_S, P_READMIT_S, P_BARO_RESET_S,
 P_GPS_TIMEOUT_S, P_AID_INTERVAL_S, P_AID, P_MASS, P_BB_RESET_VAR, P_NOISY_BARO,
 P_NOISY_PITOT, P_NOISY_MAG, P_NOISY_GPS) = range(36)
N_PRM = 36
#: P_AID values: no aerodynamic aid; the model's side force (sideslip) and normal
#: force (angle of attack, vertical wind); or beta = 0 assumed (no model)
AID_NONE, AID_MODEL, AID_ZERO_BETA = 0.0, 1.0, 2.0
