"""ISA (1976 US Standard Atmosphere) troposphere and lower stratosphere.

Written against an ops namespace (``autopilot.model.ops``) so the same formulas run
on floats and on numpy arrays.  Altitude is geometric height above sea level; like
JSBSim's FGStdAtmosphere1976 the layers are defined in geopotential height
h_gp = R_E h / (R_E + h) with R_E = 6356766 m.  Valid below 20 km.
"""

from __future__ import annotations

import math

from . import ops as _ops

# 1976 US Standard Atmosphere constants (NOAA-S/T 76-1562), as used by JSBSim's
# FGStdAtmosphere1976 (JSBSim's gas constant Reng = 1716.56 ft lbf/(slug R)).
T0_K = 288.15
P0_PA = 101325.0
LAPSE_K_PER_M = -0.0065
H_TROPOPAUSE_M = 11000.0
G0_MPS2 = 9.80665
R_AIR = 1716.56 * 0.3048 * 0.3048 * 1.8  # J/(kg K): JSBSim Reng, ft^2/(s^2 R) in SI
GAMMA_AIR = 1.4
R_EARTH_GP_M = 6356766.0
_EXP_TROP = -G0_MPS2 / (LAPSE_K_PER_M * R_AIR)
T11_K = T0_K + LAPSE_K_PER_M * H_TROPOPAUSE_M
P11_PA = P0_PA * math.pow(T11_K / T0_K, _EXP_TROP)


def atmosphere(h_m, ops=_ops.SCALAR):
    """Air density, pressure, temperature and speed of sound at altitude h.

    Parameters
    ----------
    h_m : float or ndarray
        Geometric altitude above sea level, m.
    ops : namespace, optional
        ``ops.SCALAR`` for floats (default) or ``ops.NUMPY`` for arrays.

    Returns
    -------
    rho : density, kg/m^3
    p : static pressure, Pa
    T : temperature, K
    a : speed of sound, m/s
    """
    hg = R_EARTH_GP_M * h_m / (R_EARTH_GP_M + h_m)
    t_trop = T0_K + LAPSE_K_PER_M * hg
    trop = hg < H_TROPOPAUSE_M
    T = ops.where(trop, t_trop, T11_K)
    p_trop = P0_PA * ops.pow(ops.where(trop, t_trop, T0_K) / T0_K, _EXP_TROP)
    p_strat = P11_PA * ops.exp(-G0_MPS2 * (hg - H_TROPOPAUSE_M) / (R_AIR * T11_K))
    p = ops.where(trop, p_trop, p_strat)
    rho = p / (R_AIR * T)
    a = ops.sqrt(GAMMA_AIR * R_AIR * T)
    return rho, p, T, a
