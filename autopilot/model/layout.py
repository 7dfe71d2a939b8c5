"""The model's constants packed for the compiled physics: one float array, one int array.

The compiled kernels (``autopilot.model.kernels`` and the physics they call) take the
whole aircraft as two flat arrays, so one compiled function serves every model
instance (``ModelOptions`` switches are values here, not compile-time constants) and
a call passes two arrays instead of dozens of arguments:

* ``K`` (float64): the scalar constants at the fixed indices named below, followed by
  the tables' data;
* ``I`` (int64): where each table lives in ``K``.

A 1-D table ``t`` occupies ``K[s : s + 3 n - 1]`` with ``s, n = I[2 t], I[2 t + 1]``:
its n breakpoints, its n values and its n - 1 segment slopes.  The rpm table
(throttle axis extrapolated, see ``tables.interp3``) stores its three axes and its
values in C order; ``I[RPM_*]`` hold their starts and lengths.
"""

from __future__ import annotations

import math

import numpy as np

from .inertia import InertiaCoefficients

# -- scalar constants: indices into K --------------------------------------------------
_SCALARS = (
    # geometry, mass, gravity
    "S", "B", "CBAR", "MASS", "G",
    # Stevens-Lewis inertia coefficients c1..c9 (eq. 2.4-6)
    "C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8", "C9",
    # aero reference point and thruster location, body axes from the CG (m)
    "RX", "RY", "RZ", "TY", "TZ",
    # propeller
    "SENSE", "KPF", "D", "D4", "D5", "DISK_AREA", "IXX_PROP",
    # effect switches (1 on, 0 off) and the engine (1 running, 0 stopped)
    "K_TORQUE", "K_GYRO", "K_ADOT", "K_WASH", "K_ENGINE",
    # aero coefficients (c172p.xml)
    "CDO", "CDDE", "CDBETA", "CYDR", "CLDE", "CLADOT", "CLQ", "CLP", "CLDA", "CLDR",
    "CMO", "CMALPHA", "CMQ", "CMADOT", "CMDE", "CNP", "CNR", "CNDA", "CNDR",
)
(S, B, CBAR, MASS, G,
 C1, C2, C3, C4, C5, C6, C7, C8, C9,
 RX, RY, RZ, TY, TZ,
 SENSE, KPF, D, D4, D5, DISK_AREA, IXX_PROP,
 K_TORQUE, K_GYRO, K_ADOT, K_WASH, K_ENGINE,
 CDO, CDDE, CDBETA, CYDR, CLDE, CLADOT, CLQ, CLP, CLDA, CLDR,
 CMO, CMALPHA, CMQ, CMADOT, CMDE, CNP, CNR, CNDA, CNDR) = range(len(_SCALARS))
N_SCALARS = len(_SCALARS)

# -- 1-D tables: ids (I[2 id] = start in K, I[2 id + 1] = number of breakpoints) ------
TABLES_1D = ("CDwbh", "CYb", "CYp", "CYr", "CLwbh", "Clb", "Clr", "Cnb", "C_THRUST",
             "C_POWER")
(T_CDWBH, T_CYB, T_CYP, T_CYR, T_CLWBH, T_CLB, T_CLR, T_CNB, T_CT, T_CP) = range(
    len(TABLES_1D))
# -- the rpm table: starts and lengths of its axes (h_m, u_mps, thtl) and its values --
RPM_A, RPM_NA, RPM_B, RPM_NB, RPM_C, RPM_NC, RPM_V = (2 * len(TABLES_1D) + k
                                                      for k in range(7))
N_INTS = RPM_V + 1

#: names of the effect switches in K (for ModelOptions)
SWITCH_INDEX = {"prop_torque": "K_TORQUE", "gyroscopic": "K_GYRO", "alpha_dot": "K_ADOT",
                "propwash": "K_WASH"}


def struct_to_body(r, cg):
    """JSBSim structural (x aft, y right, z up) point -> body vector from the CG."""
    return (-(r[0] - cg[0]), r[1] - cg[1], -(r[2] - cg[2]))


def pack(raw: dict, opts) -> tuple[np.ndarray, np.ndarray, dict]:
    """Pack c172.yaml's contents and the option switches into (K, I).

    Parameters
    ----------
    raw : dict
        Contents of c172.yaml.
    opts : ModelOptions

    Returns
    -------
    K : ndarray of float64
    I : ndarray of int64
    named : dict
        The scalar constants by name (lower case), for Python-side users.
    """
    af, ae, pr, en = raw["airframe"], raw["aero"], raw["propeller"], raw["engine"]
    v = {k: e["value"] for k, e in ae.items() if "value" in e}
    val = {}
    val["S"], val["B"] = af["S_m2"]["value"], af["b_m"]["value"]
    val["CBAR"], val["MASS"] = af["cbar_m"]["value"], af["mass_kg"]["value"]
    val["G"] = float(opts.g_mps2)
    c = InertiaCoefficients.from_inertia(af["Jx_kgm2"]["value"], af["Jy_kgm2"]["value"],
                                         af["Jz_kgm2"]["value"], af["Jxz_kgm2"]["value"])
    for k in range(1, 10):
        val[f"C{k}"] = getattr(c, f"c{k}")
    cg = af["cg_m"]["value"]
    rp = (struct_to_body(af["aero_rp_m"]["value"], cg) if opts.moment_transfer
          else (0.0, 0.0, 0.0))
    val["RX"], val["RY"], val["RZ"] = (float(t) for t in rp)
    tl = (struct_to_body(pr["location_m"]["value"], cg) if opts.thrust_offset
          else (0.0, 0.0, 0.0))
    val["TY"], val["TZ"] = float(tl[1]), float(tl[2])
    val["SENSE"] = pr["sense"]["value"]
    # FGPropeller shifts the acting point by factor * (w, v) with factor in inch per
    # (ft/s) of tangential speed ratio: in SI the shift is p_factor * 0.0254 m/rad
    val["KPF"] = val["SENSE"] * pr["p_factor"]["value"] * 0.0254 if opts.p_factor else 0.0
    d = pr["diameter_m"]["value"]
    val["D"], val["D4"], val["D5"] = d, d ** 4, d ** 5
    val["DISK_AREA"] = 0.25 * math.pi * d * d
    val["IXX_PROP"] = pr["ixx_kgm2"]["value"]
    for field, key in SWITCH_INDEX.items():
        val[key] = 1.0 if getattr(opts, field) else 0.0
    val["K_ENGINE"] = 1.0
    for name in ("CDo", "CDDe", "CDbeta", "CYdr", "CLDe", "CLadot", "CLq", "Clp", "ClDa",
                 "Cldr", "Cmo", "Cmalpha", "Cmq", "Cmadot", "Cmde", "Cnp", "Cnr", "Cnda",
                 "Cndr"):
        val[name.upper()] = float(v[name])
    missing = set(_SCALARS) - set(val)
    if missing:
        raise ValueError(f"model layout: no value for {sorted(missing)}")
    head = np.array([float(val[n]) for n in _SCALARS])

    chunks, ints, pos = [head], np.zeros(N_INTS, dtype=np.int64), N_SCALARS
    sources = {"C_THRUST": pr["C_THRUST"], "C_POWER": pr["C_POWER"]}
    for t, name in enumerate(TABLES_1D):
        tab = sources.get(name) or ae[name]
        x = np.asarray(tab["x"], dtype=float)
        y = np.asarray(tab["y"], dtype=float)
        if x.ndim != 1 or x.shape != y.shape or len(x) < 2 or np.any(np.diff(x) <= 0):
            raise ValueError(f"model table {name}: needs >= 2 increasing breakpoints")
        slope = np.array([(y[i + 1] - y[i]) / (x[i + 1] - x[i]) for i in range(len(x) - 1)])
        ints[2 * t], ints[2 * t + 1] = pos, len(x)
        chunks += [x, y, slope]
        pos += 3 * len(x) - 1
    axes = [np.asarray(en[k], dtype=float) for k in ("h_m", "u_mps", "thtl")]
    values = np.asarray(en["rpm"], dtype=float)
    if values.shape != tuple(len(a) for a in axes):
        raise ValueError("model rpm table: its shape does not match its axes")
    for (start, length), ax in zip(((RPM_A, RPM_NA), (RPM_B, RPM_NB), (RPM_C, RPM_NC)),
                                   axes, strict=True):
        ints[start], ints[length] = pos, len(ax)
        chunks.append(ax)
        pos += len(ax)
    ints[RPM_V] = pos
    chunks.append(values.ravel())
    K = np.ascontiguousarray(np.concatenate(chunks))
    return K, ints, {n.lower(): float(val[n]) for n in _SCALARS}
