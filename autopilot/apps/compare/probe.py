"""JSBSim's own derivatives at a state: what the comparison tool holds the model against.

The plant is put at a state (:meth:`autopilot.plant.JSBSimPlant.set_state`) and JSBSim
computes its accelerations there by zero-length passes
(:meth:`autopilot.plant.session.Session.evaluate`): no time passes and the state does
not change.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core import props as jp
from autopilot.core.states import BETA, PHI, THETA, P, Q, R
from autopilot.plant import FT_TO_M

#: the order of :func:`accelerations`
ACCEL_NAMES = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")
_ACCEL_PROPS = (jp.UDOT_FT_SEC2, jp.VDOT_FT_SEC2, jp.WDOT_FT_SEC2, jp.PDOT_RAD_SEC2,
                jp.QDOT_RAD_SEC2, jp.RDOT_RAD_SEC2)


def accelerations(plant) -> np.ndarray:
    """JSBSim's body accelerations at the plant's current state.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant

    Returns
    -------
    numpy.ndarray, shape (6,)
        [udot, vdot, wdot] (m/s^2): body-frame time derivatives of the ground-relative
        body velocity components (JSBSim accelerations/udot-ft_sec2 etc.), and [pdot,
        qdot, rdot] (rad/s^2).  Order: ``ACCEL_NAMES``.
    """
    plant.session.evaluate()
    a = np.array([plant.get(n) for n in _ACCEL_PROPS])
    a[:3] *= FT_TO_M
    return a


def state_derivative(plant) -> np.ndarray:
    """x_dot of the paper's 12-state vector at the plant's current state, from JSBSim.

    vt_dot, alpha_dot, beta_dot follow from the air-relative body velocity
    (u_a, v_a, w_a) and its derivative udot_a = udot + omega x w_b for a steady NED
    wind w (the kinematics of vt, alpha, beta, Stevens-Lewis sec. 2.4); phi_dot,
    theta_dot, psi_dot from the Euler kinematic equations; p, q, r dots are JSBSim's;
    xN_dot, yE_dot, h_dot are JSBSim's NED ground velocity.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant

    Returns
    -------
    numpy.ndarray, shape (12,)
    """
    acc = accelerations(plant)
    x = plant.state()
    ua, va, wa = (plant.get(n) * FT_TO_M for n in (jp.U_AERO_FPS, jp.V_AERO_FPS,
                                                    jp.W_AERO_FPS))
    u, v, w = (plant.get(n) * FT_TO_M for n in (jp.U_FPS, jp.V_FPS, jp.W_FPS))
    omega = x[[P, Q, R]]
    wind_b = np.array([u - ua, v - va, w - wa])  # body-axis wind, m/s
    uad, vad, wad = acc[:3] + np.cross(omega, wind_b)
    vt = math.sqrt(ua * ua + va * va + wa * wa)
    vt_dot = (ua * uad + va * vad + wa * wad) / vt
    alpha_dot = (ua * wad - wa * uad) / (ua * ua + wa * wa)
    beta_dot = (vt * vad - va * vt_dot) / (vt * vt * math.cos(x[BETA]))
    phi, theta = x[PHI], x[THETA]
    p, q, r = omega
    sphi, cphi = math.sin(phi), math.cos(phi)
    phi_dot = p + math.tan(theta) * (q * sphi + r * cphi)
    theta_dot = q * cphi - r * sphi
    psi_dot = (q * sphi + r * cphi) / math.cos(theta)
    vn, ve, vd = (plant.get(n) * FT_TO_M for n in (jp.V_NORTH_FPS, jp.V_EAST_FPS,
                                                    jp.V_DOWN_FPS))
    return np.array([vt_dot, alpha_dot, beta_dot, phi_dot, theta_dot, psi_dot,
                     acc[3], acc[4], acc[5], vn, ve, -vd])
