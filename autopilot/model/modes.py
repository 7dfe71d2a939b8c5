"""Linear modes of the c172 model at a trim point.

The Jacobian A is reduced to the 8 states [vt, alpha, theta, q, beta, phi, p, r]
(dropping psi, xN, yE and h, the states JSBSim's FGLinearization comparison drops;
see docs/jsbsim-c172p.md, "Modes at 45 m/s, 1000 m"). Each eigenvalue is labelled by
where its eigenvector lives: longitudinal (vt, alpha, theta, q) or lateral (beta,
phi, p, r), with the states scaled to typical sizes (5 m/s, 1 rad...) so units do
not decide. Longitudinal complex pairs: the faster is the short period, the slower
the phugoid; the lateral complex pair is the Dutch roll; of the lateral real poles
the fastest is the roll subsidence and the slowest the spiral.
"""

from __future__ import annotations

import numpy as np

from autopilot.core.states import ALPHA, BETA, PHI, THETA, VT, P, Q, R

MODE_STATES = (VT, ALPHA, THETA, Q, BETA, PHI, P, R)
_LON = slice(0, 4)
_LAT = slice(4, 8)
_SCALE = np.array([10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])


def modes(model, x, u):
    """Eigenvalues of the named modes at (x, u).

    Parameters
    ----------
    model : AircraftModel
    x : array_like (12,)
    u : array_like (4,)

    Returns
    -------
    dict
        ``short_period``, ``phugoid``, ``dutch_roll`` (complex, positive imaginary
        part), ``roll``, ``spiral`` (real parts as complex with 0j), and
        ``eigenvalues`` (all 8, ndarray).
    """
    A, _ = model.jacobians(np.asarray(x, float), np.asarray(u, float))
    idx = list(MODE_STATES)
    a = A[np.ix_(idx, idx)]
    lam, vec = np.linalg.eig(a)
    vec = vec / _SCALE[:, None]
    lon_share = (np.abs(vec[_LON]) ** 2).sum(0) / (np.abs(vec) ** 2).sum(0)
    lon_c = [lam[i] for i in range(8) if lon_share[i] > 0.5 and lam[i].imag > 1e-9]
    lat_c = [lam[i] for i in range(8) if lon_share[i] <= 0.5 and lam[i].imag > 1e-9]
    lat_r = [lam[i] for i in range(8) if lon_share[i] <= 0.5 and abs(lam[i].imag) <= 1e-9]
    out = {"eigenvalues": lam}
    if len(lon_c) >= 2:
        lon_c.sort(key=abs)
        out["phugoid"], out["short_period"] = complex(lon_c[0]), complex(lon_c[-1])
    if lat_c:
        out["dutch_roll"] = complex(max(lat_c, key=abs))
    if len(lat_r) >= 2:
        lat_r.sort(key=lambda z: abs(z.real))
        out["spiral"], out["roll"] = complex(lat_r[0].real), complex(lat_r[-1].real)
    return out
