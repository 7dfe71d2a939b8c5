"""True, calibrated and Mach airspeed in the ISA: what a speed limit is compared in.

The controller holds the true airspeed (``vt``); an aircraft's operating limits are
calibrated airspeeds (Vmo, Vne, Vno in KCAS) and Mach numbers (Mmo).  Calibrated
airspeed is the speed a sea-level pitot-static system shows for the impact pressure
the aircraft meets (subsonic, isentropic: NASA TN D-822 / any air-data text):

    qc  = p ((1 + (gamma-1)/2 M^2)^(gamma/(gamma-1)) - 1)
    CAS = a0 sqrt(2/(gamma-1) ((qc/p0 + 1)^((gamma-1)/gamma) - 1))

with p and a the ISA's at the altitude (:func:`autopilot.model.atmosphere.atmosphere`)
and p0, a0 its sea-level values; above Mach 1 the same formula is used (it is only
ever past a limit there).  Plain Python: called a few times per mission check.
"""

from __future__ import annotations

import math

from autopilot.model.atmosphere import GAMMA_AIR, atmosphere

#: one knot, m/s (1852 m per hour)
KT_MPS = 1852.0 / 3600.0
_P0, _A0 = atmosphere(0.0)[1], atmosphere(0.0)[3]
_EXP = GAMMA_AIR / (GAMMA_AIR - 1.0)


def mach(vt_mps: float, h_m: float) -> float:
    """The Mach number of a true airspeed at altitude h (ISA).

    Parameters
    ----------
    vt_mps : float
        True airspeed, m/s.
    h_m : float
        Altitude, m.

    Returns
    -------
    float
    """
    return float(vt_mps) / atmosphere(float(h_m))[3]


def cas_of(vt_mps: float, h_m: float) -> float:
    """The calibrated airspeed (m/s) of a true airspeed at altitude h (ISA).

    Parameters
    ----------
    vt_mps : float
        True airspeed, m/s.
    h_m : float
        Altitude, m.

    Returns
    -------
    float
    """
    p = atmosphere(float(h_m))[1]
    qc = p * ((1.0 + 0.5 * (GAMMA_AIR - 1.0) * mach(vt_mps, h_m) ** 2) ** _EXP - 1.0)
    return _A0 * math.sqrt(2.0 / (GAMMA_AIR - 1.0) * ((qc / _P0 + 1.0) ** (1.0 / _EXP) - 1.0))


def tas_of_cas(cas_mps: float, h_m: float) -> float:
    """The true airspeed (m/s) of a calibrated airspeed at altitude h (ISA): the
    inverse of :func:`cas_of`.

    Parameters
    ----------
    cas_mps : float
        Calibrated airspeed, m/s.
    h_m : float
        Altitude, m.

    Returns
    -------
    float
    """
    _, p, _, a = atmosphere(float(h_m))
    qc = _P0 * ((1.0 + 0.5 * (GAMMA_AIR - 1.0) * (float(cas_mps) / _A0) ** 2) ** _EXP - 1.0)
    m = math.sqrt(2.0 / (GAMMA_AIR - 1.0) * ((qc / p + 1.0) ** (1.0 / _EXP) - 1.0))
    return m * a


def top_speed(vmo_kcas: float, mmo: float, h_m: float) -> tuple[float, str]:
    """The largest true airspeed a Vmo and an Mmo allow at altitude h, and which of
    them sets it.

    Parameters
    ----------
    vmo_kcas : float
        The calibrated-airspeed limit, kt (``inf``: none).
    mmo : float
        The Mach limit (``inf``: none).
    h_m : float
        Altitude, m.

    Returns
    -------
    (float, str)
        The true airspeed in m/s and ``"vmo"`` or ``"mmo"`` (``inf`` and ``""`` when
        neither limit is finite).
    """
    by_vmo = tas_of_cas(vmo_kcas * KT_MPS, h_m) if math.isfinite(vmo_kcas) else math.inf
    by_mmo = mmo * atmosphere(float(h_m))[3] if math.isfinite(mmo) else math.inf
    if not (math.isfinite(by_vmo) or math.isfinite(by_mmo)):
        return math.inf, ""
    return (by_vmo, "vmo") if by_vmo <= by_mmo else (by_mmo, "mmo")
