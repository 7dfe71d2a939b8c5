"""ArduPlane's L1 guidance: a bank command that follows a track or a circle.

The classical path follower the ``pid`` baseline flies route legs with, written here
from the law and its published figures (ArduPilot ``libraries/AP_L1_Control/
AP_L1_Control.cpp``, after Park, Deyst and How, "A New Nonlinear Guidance Logic
for Trajectory Tracking", AIAA GNC 2004; docs/routes.md, "Route
following"):

* the L1 distance is ``damping * period * Vg / pi`` (defaults period 20 s, damping
  0.75: ``NAVL1_PERIOD``, ``NAVL1_DAMPING``), Vg the ground speed;
* along a track the lateral acceleration is ``4 damping^2 Vg^2 / L1 * sin(eta)``
  with ``eta = eta1 + eta2``: eta2 the angle of the ground velocity to the track,
  eta1 = asin(cross-track / L1) capped at asin(0.7071) (a 45 deg capture), plus a
  cross-track integrator (``NAVL1_XTRACK_I`` 0.02, integrated while |eta1| < 5 deg,
  held within 0.1 rad); eta capped at +-90 deg.  Behind the track's start by more
  than L1 (outside a +-135 deg arc) it flies to the start, and 3 s past its end to
  the end;
* on a circle (a loiter) a PD on the radial error, ``omega = 2 pi / period``,
  ``Kx = omega^2``, ``Kv = 2 damping omega``, plus the centripetal acceleration
  ``V_tangent^2 / max(R / 2, R + e)``, and the same L1 law toward the centre while
  capturing from outside (switching where the two demands cross);
* the bank command is ``cos(theta) atan(a / g)`` (``nav_roll_cd``).

The ground velocity is the air-relative velocity (vt, alpha, beta, attitude) plus
the wind the baseline estimates itself the way INL-MPC does
(:class:`autopilot.estimation.wind.WindEstimator`); ArduPlane takes it from its EKF.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.core.units import G0_MPS2
from autopilot.guidance.path import Path
from autopilot.guidance.primitives import Arc, Line

#: ArduPilot's L1 figures (AP_L1_Control.cpp: PERIOD 20, DAMPING 0.75, XTRACK_I
#: 0.02; the capture's sin(eta1) limit 0.7071, the integrator's 5 deg window and its
#: 0.1 rad clip, eta capped at pi/2, "3 s past B" and the 135 deg arc behind A)
L1_PERIOD_S = 20.0
L1_DAMPING = 0.75
L1_XTRACK_I = 0.02
_SIN_CAPTURE = 0.7071
_XTRACK_I_WINDOW_RAD = math.radians(5.0)
_XTRACK_I_CLIP_RAD = 0.1
_PAST_B_S = 3.0
_BEHIND_A_COS = -0.7071


@dataclass
class L1Settings:
    """The L1 law's tuning (ArduPlane's names and defaults).

    Attributes
    ----------
    period_s : float
        ``NAVL1_PERIOD``: the tracking loop's period.
    damping : float
        ``NAVL1_DAMPING``.
    xtrack_i : float
        ``NAVL1_XTRACK_I``: the cross-track integrator's gain (0: none).
    """

    period_s: float = L1_PERIOD_S
    damping: float = L1_DAMPING
    xtrack_i: float = L1_XTRACK_I


def _cross(a, b) -> float:
    """The 2-D cross product a x b of (north, east) vectors (ArduPilot's ``%``)."""
    return float(a[0] * b[1] - a[1] * b[0])


class L1Guidance:
    """The L1 law on a leg's own track (a :class:`~autopilot.guidance.path.Line`) or circle.

    Parameters
    ----------
    dt_s : float
        The update period (the integrator's step).
    settings : L1Settings, optional
    """

    def __init__(self, dt_s: float, settings: L1Settings | None = None):
        self.dt_s = float(dt_s)
        self.s = settings if settings is not None else L1Settings()
        self.reset()

    def reset(self) -> None:
        """Forget the cross-track integrator and the last decision."""
        self._xtrack_i = 0.0
        self._track = None
        self.last: dict = {}

    def lateral_accel(self, path: Path, p_ne, v_ne) -> float:
        """The lateral acceleration demand, m/s^2 (+ right), on a leg's path.

        Parameters
        ----------
        path : Path
            The leg's path; L1 follows its ``track`` (the leg's segment or circle).
        p_ne : (2,) array
            Position (north, east), m.
        v_ne : (2,) array
            Ground velocity (north, east), m/s.

        Returns
        -------
        float
        """
        track = path.track
        if track is not self._track:        # a new leg: the integrator starts again
            self._xtrack_i, self._track = 0.0, track
        p, v = np.asarray(p_ne, dtype=float), np.asarray(v_ne, dtype=float)
        speed = max(math.hypot(*v), 0.1)
        l1 = self.s.damping * self.s.period_s * speed / math.pi
        if isinstance(track, Arc):
            return self._loiter(track, p, v, speed, l1)
        return self._waypoint(track, p, v, speed, l1)

    def _waypoint(self, track: Line, p, v, speed, l1) -> float:
        k_l1 = 4.0 * self.s.damping ** 2
        ab = track.t
        a_air = p - track.a
        xtrack = _cross(a_air, ab)          # ArduPilot's sign: + left of the track (turn right)
        dist_a = math.hypot(*a_air)
        along = float(a_air @ ab)
        if dist_a > l1 and along / max(dist_a, 1.0) < _BEHIND_A_COS:
            to = -a_air / dist_a            # fly to the track's start
            eta = math.atan2(_cross(v, to), float(v @ to))
        elif along > track.length + speed * _PAST_B_S:
            b_air = p - track.b             # past the end by 3 s: fly back to it
            to = -b_air / max(math.hypot(*b_air), 1e-9)
            eta = math.atan2(_cross(v, to), float(v @ to))
        else:
            eta2 = math.atan2(_cross(v, ab), float(v @ ab))
            eta1 = math.asin(min(max(xtrack / max(l1, 0.1), -_SIN_CAPTURE), _SIN_CAPTURE))
            if self.s.xtrack_i > 0 and abs(eta1) < _XTRACK_I_WINDOW_RAD:
                self._xtrack_i = min(max(self._xtrack_i + eta1 * self.s.xtrack_i * self.dt_s,
                                         -_XTRACK_I_CLIP_RAD), _XTRACK_I_CLIP_RAD)
            eta = eta1 + self._xtrack_i + eta2
        # ArduPilot's signs: eta > 0 asks for a turn to the right, as the demand's
        eta = min(max(eta, -math.pi / 2), math.pi / 2)
        self.last = {"mode": "track", "l1_m": l1, "eta_deg": math.degrees(eta)}
        return k_l1 * speed * speed / l1 * math.sin(eta)

    def _loiter(self, circle: Arc, p, v, speed, l1) -> float:
        s = self.s
        omega = 2.0 * math.pi / s.period_s
        kx, kv = omega * omega, 2.0 * s.damping * omega
        k_l1 = 4.0 * s.damping ** 2
        a_air = p - circle.center
        r = math.hypot(*a_air)
        u = a_air / r if r > 0.1 else v / speed
        xvel_cap = _cross(u, v)             # across the radial line
        lvel_cap = -float(v @ u)            # inbound along it
        eta = min(max(math.atan2(xvel_cap, lvel_cap), -math.pi / 2), math.pi / 2)
        acc_cap = k_l1 * speed * speed / l1 * math.sin(eta)
        err = r - circle.radius             # + outside
        pd = err * kx + (-lvel_cap) * kv
        v_tan = xvel_cap * circle.turn
        if lvel_cap < 0.0 and v_tan < 0.0:  # flying the wrong way: do not turn back
            pd = max(pd, 0.0)
        centripetal = v_tan * v_tan / max(0.5 * circle.radius, circle.radius + err)
        acc_circ = circle.turn * (pd + centripetal)
        capture = err > 0.0 and circle.turn * acc_cap < circle.turn * acc_circ
        self.last = {"mode": "capture" if capture else "circle", "l1_m": l1}
        return acc_cap if capture else acc_circ

    def bank_rad(self, path: Path, p_ne, v_ne, theta_rad: float) -> float:
        """The bank command, rad (+ right): cos(theta) atan(a / g) (``nav_roll_cd``)."""
        a = self.lateral_accel(path, p_ne, v_ne)
        return math.cos(theta_rad) * math.atan(a / G0_MPS2)


__all__ = ["L1Guidance", "L1Settings", "L1_DAMPING", "L1_PERIOD_S", "L1_XTRACK_I"]
