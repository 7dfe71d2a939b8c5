"""ISA (1976 US Standard Atmosphere) troposphere and lower stratosphere, compiled.

Altitude is geometric height above sea level; like JSBSim's FGStdAtmosphere1976 the
layers are defined in geopotential height h_gp = R_E h / (R_E + h) with
R_E = 6356766 m.  Valid below 20 km.  ``atmosphere`` is a compiled function callable
from Python with a float as well.
"""

from __future__ import annotations

import math

from autopilot.core.jit import jit
from autopilot.core.units import G0_MPS2

# 1976 US Standard Atmosphere constants (NOAA-S/T 76-1562), as used by JSBSim's
# FGStdAtmosphere1976 (JSBSim's gas constant Reng = 1716.56 ft lbf/(slug R)).
T0_K = 288.15
P0_PA = 101325.0
LAPSE_K_PER_M = -0.0065
H_TROPOPAUSE_M = 11000.0
R_AIR = 1716.56 * 0.3048 * 0.3048 * 1.8  # J/(kg K): JSBSim Reng, ft^2/(s^2 R) in SI
GAMMA_AIR = 1.4
R_EARTH_GP_M = 6356766.0
_EXP_TROP = -G0_MPS2 / (LAPSE_K_PER_M * R_AIR)
T11_K = T0_K + LAPSE_K_PER_M * H_TROPOPAUSE_M
P11_PA = P0_PA * math.pow(T11_K / T0_K, _EXP_TROP)


@jit
def atmosphere(h_m):
    """Air density, pressure, temperature and speed of sound at altitude h.

    Parameters
    ----------
    h_m : float
        Geometric altitude above sea level, m.

    Returns
    -------
    rho : density, kg/m^3
    p : static pressure, Pa
    T : temperature, K
    a : speed of sound, m/s
    """
    hg = R_EARTH_GP_M * h_m / (R_EARTH_GP_M + h_m)
    t_trop = T0_K + LAPSE_K_PER_M * hg
    if hg < H_TROPOPAUSE_M:
        T = t_trop
        p = P0_PA * math.pow(t_trop / T0_K, _EXP_TROP)
    else:
        T = T11_K
        p = P11_PA * math.exp(-G0_MPS2 * (hg - H_TROPOPAUSE_M) / (R_AIR * T11_K))
    rho = p / (R_AIR * T)
    a = math.sqrt(GAMMA_AIR * R_AIR * T)
    return rho, p, T, a
