"""A classical cascaded autopilot (the ``pid`` baseline).

The structure is the one general-aviation and airliner autopilots fly today:

* **autothrottle**: airspeed error -> throttle (PI);
* **pitch**: altitude error -> climb-rate command (P, clipped) -> pitch-attitude
  command (PI on the climb-rate error, clipped) -> elevator (P on pitch error with
  filtered pitch-rate damping, plus a turn compensation 1/cos(phi) - 1);
* **roll**: heading error -> bank command (P, clipped at ``phi_max_deg``) or a bank
  set point directly -> aileron (PI on bank error with filtered roll-rate damping);
* **yaw**: turn coordinator / yaw damper on the rudder: sideslip -> rudder (PI) and
  yaw rate minus the coordinated-turn yaw rate g sin(phi) cos(theta) / vt -> rudder.

It runs at the same control period as the MPC (``settings.dt_s``, 0.5 s by default),
because the flight runner calls every controller once per dT and the plant holds u over
dT: there is no faster inner loop to hide in.  Every output is rate-limited to
``udot * dt`` from the previous control and clipped to the same input bounds as the MPC
(``autopilot.core.bounds`` U_MIN/U_MAX, UDOT_MIN/UDOT_MAX, or the leg's overrides).
Integrators use conditional integration (anti-windup): an integrator step is undone when
the output it feeds was limited (by a bound or a rate) in the direction it pushes.

Discrete-time design.  At dT = 0.5 s the c172p's roll subsidence (time constant
about 0.18 s at 45 m/s) and its short period (about 5.9 rad/s, damping 0.6) are over
within one hold: a body rate sampled at the next step is, to first order, a static
gain times the surface held over the last one (about 3.9 deg/s of roll rate per deg
of aileron).  Rate feedback ``k * p`` then closes a loop with a pole near
``-k * 3.9`` on the negative real axis of the z-plane: above ``k`` of about 0.26
it alternates sign every step and grows until the 1 deg-per-step rate limit turns it
into a limit cycle.  So the body-rate feedbacks (p, q, r) go through a first-order
low-pass filter with time constant ``rate_filter_tau_s`` (backward Euler, unit DC
gain, gain ``a / (2 - a)`` at the Nyquist frequency, ``a = dT / (tau + dT)``), and
the damping gains are kept inside the range where the closed loop of the
controller's own linear model, discretized with an exact ZOH at dT, has no
oscillatory poles near z = -1 (``closed_loop_poles`` in ``tools/tune_pid.py``).

Engagement is bumpless: at the first step after :meth:`PIDAutopilot.reset` every
integrator is synchronised so that the output equals ``u_prev`` (the trim controls the
flight starts with), the pitch reference is the pitch attitude at engagement and the
rate filters start at the measured body rates.

Signs (``autopilot.core.states``, Stevens-Lewis): +de noses down, +da rolls left, +dr yaws
left.  So a bank error to the right (phi < phi_cmd) gives da < 0 and a nose-up pitch
error gives de < 0.

Gains are in user units (degrees, m, m/s) with the units in their names, loaded from
``autopilot/control/baselines/pid_gains.yaml`` which ``tools/tune_pid.py`` writes.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np
import yaml

from autopilot.control.mpc.settings import MPCSettings
from autopilot.core.contracts import Controller, StepDiagnostics, Target
from autopilot.core.errors import AutopilotError
from autopilot.core.states import (
    ALPHA,
    BETA,
    DA,
    DE,
    DR,
    PHI,
    PSI,
    THETA,
    THTL,
    VT,
    XN,
    YE,
    H,
    P,
    Q,
    R,
    wrap_pi,
)
from autopilot.core.units import G0_MPS2
from autopilot.estimation.wind import ExternalWind, WindEstimator, air_velocity_ne
from autopilot.guidance.l1 import L1Guidance, L1Settings

#: the tuned gains (written by tools/tune_pid.py)
DEFAULT_GAINS_FILE = Path(__file__).resolve().with_name("pid_gains.yaml")



@dataclass
class PIDGains:
    """Gains and limits of :class:`PIDAutopilot`, in user units (names carry them).

    Attributes
    ----------
    thtl_per_mps : float
        Throttle per m/s of airspeed error (proportional).
    thtl_per_m : float
        Throttle per m/s*s of integrated airspeed error (integral), 1/m.
    hdot_per_h_per_s : float
        Climb-rate command per m of altitude error, 1/s.
    hdot_max_mps : float
        Climb/descent-rate command limit, m/s.
    theta_deg_per_hdot_mps : float
        Pitch command per m/s of climb-rate error, deg/(m/s) (proportional).
    theta_deg_per_m : float
        Pitch command per m of integrated climb-rate error, deg/m (integral).
    theta_max_dev_deg : float
        Pitch command limit around the pitch attitude at engagement, deg.
    de_per_theta : float
        Elevator deg per deg of pitch error (pitch above command -> +de, nose down).
    de_per_q_dps : float
        Elevator deg per deg/s of pitch rate (damping).
    de_turn_deg : float
        Up elevator added per unit of (1/cos(phi) - 1), deg (turn compensation).
    phi_per_psi : float
        Bank command deg per deg of heading error.
    phi_max_deg : float
        Bank command limit in heading hold, deg.
    da_per_phi : float
        Aileron deg per deg of bank error (phi above command -> +da, left roll).
    da_per_phi_s : float
        Aileron deg per deg*s of integrated bank error (integral), 1/s.
    da_per_p_dps : float
        Aileron deg per deg/s of roll rate (damping).
    dr_per_beta : float
        Rudder deg per deg of sideslip error (beta above set point -> -dr, nose right).
    dr_per_beta_s : float
        Rudder deg per deg*s of integrated sideslip error (integral), 1/s.
    dr_per_r_dps : float
        Rudder deg per deg/s of yaw rate beyond the coordinated-turn rate (yaw damper).
    rate_filter_tau_s : float
        Time constant of the first-order low-pass filter on the body rates p, q, r
        before their damping gains, s (0: no filter).
    l1_period_s, l1_damping : float
        The L1 law's period and damping on route legs (:mod:`autopilot.guidance.l1`).
        ArduPlane's default period is 20 s for airframes whose roll loop is fast; this
        one's is slow (the paper's 2 deg/s aileron rate at dT 0.5 s), and in the 10 m/s
        crosswind of missions/routes/out-and-back.yaml the loop is unstable at 20, 21
        and 23 s (banks past 100 deg), stable at 25 s (``python tools/route_figures.py
        --missions out-and-back --controllers pid --l1-period 23``): 30 s keeps a
        margin.
    """

    thtl_per_mps: float = 0.05
    thtl_per_m: float = 0.005
    hdot_per_h_per_s: float = 0.1
    hdot_max_mps: float = 4.0
    theta_deg_per_hdot_mps: float = 0.6
    theta_deg_per_m: float = 0.1
    theta_max_dev_deg: float = 12.0
    de_per_theta: float = 1.0
    de_per_q_dps: float = 0.1
    de_turn_deg: float = 5.0
    phi_per_psi: float = 1.0
    phi_max_deg: float = 30.0
    da_per_phi: float = 0.3
    da_per_phi_s: float = 0.05
    da_per_p_dps: float = 0.05
    dr_per_beta: float = 0.5
    dr_per_beta_s: float = 0.1
    dr_per_r_dps: float = 0.3
    rate_filter_tau_s: float = 0.5
    l1_period_s: float = 30.0
    l1_damping: float = 0.75

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The gain names, in declaration order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_dict(cls, data: dict, shown: str = "<gains>") -> PIDGains:
        """Build gains from a mapping, rejecting unknown or non-finite entries.

        Raises
        ------
        autopilot.core.errors.AutopilotError
            Naming ``shown``, the key and what is allowed.
        """
        if not isinstance(data, dict):
            raise AutopilotError(f"{shown}: 'gains' must be a mapping of gain name to "
                                 f"number; allowed names: {', '.join(cls.names())}")
        out = {}
        for k, v in data.items():
            if k not in cls.names():
                raise AutopilotError(f"{shown}: unknown gain {k!r}; allowed: "
                                     f"{', '.join(cls.names())}")
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise AutopilotError(f"{shown}: gain {k!r} = {v!r}; allowed: a finite number")
            out[k] = float(v)
        return cls(**out)

    @classmethod
    def load(cls, path=DEFAULT_GAINS_FILE) -> PIDGains:
        """Read the ``gains:`` mapping of a gains file (``pid_gains.yaml``)."""
        path = Path(path)
        try:
            data = yaml.safe_load(path.read_text())
        except OSError as exc:
            raise AutopilotError(f"{path}: cannot read PID gains ({exc.strerror}); "
                                 "run tools/tune_pid.py to write them") from None
        if not isinstance(data, dict) or "gains" not in data:
            raise AutopilotError(f"{path}: no 'gains' mapping; allowed: the file "
                                 "tools/tune_pid.py writes")
        return cls.from_dict(data["gains"], shown=str(path))

    def to_dict(self) -> dict:
        """Gain name -> value."""
        return asdict(self)


def climb_rate_mps(x) -> float:
    """Rate of climb h_dot from the 12-state vector (still air), m/s.

    Stevens-Lewis eq. 2.3-? navigation equation: h_dot = u sin(theta) - v sin(phi)
    cos(theta) - w cos(phi) cos(theta) with (u, v, w) = vt (cos a cos b, sin b, sin a cos b).
    """
    vt, a, b, phi, th = x[VT], x[ALPHA], x[BETA], x[PHI], x[THETA]
    u = vt * math.cos(a) * math.cos(b)
    v = vt * math.sin(b)
    w = vt * math.sin(a) * math.cos(b)
    return (u * math.sin(th) - v * math.sin(phi) * math.cos(th)
            - w * math.cos(phi) * math.cos(th))


def _limit(box, j, raw: float) -> tuple[float, float]:
    """Clip control ``j`` into ``box = (lo, hi)``; the value and the excess (> 0:
    wanted more than allowed)."""
    lo, hi = box
    val = float(min(max(raw, lo[j]), hi[j]))
    return val, raw - val


class PIDAutopilot(Controller):
    """Classical cascaded autopilot: a :class:`autopilot.core.contracts.Controller`.

    It solves no QP, has no prediction model, and is not told of faults (the
    contract's defaults).

    Parameters
    ----------
    settings : MPCSettings, optional
        Only ``dt_s`` and the input bounds ``u_min, u_max, udot_min, udot_max`` are used
        (the MPC's defaults: the paper's bounds and rates).
    gains : PIDGains, optional
        Default: :meth:`PIDGains.load` of ``autopilot/control/baselines/pid_gains.yaml``.

    Attributes
    ----------
    last : dict
        The inner commands of the last step (``hdot_cmd_mps``, ``theta_cmd_deg``,
        ``phi_cmd_deg``, ``mode_lat``) and which outputs were limited.

    Notes
    -----
    What it holds is decided by the target: a ``path`` (a route leg) -> ArduPlane's L1
    law on the leg's track or circle gives the bank command (:mod:`autopilot.guidance.l1`,
    the ground velocity from its own wind estimate,
    :class:`autopilot.estimation.wind.WindEstimator`);
    else by the Q weights: ``q[psi] > 0`` -> heading hold;
    else ``q[phi] > 0`` -> bank hold at ``x_sp[phi]``; else wings level.  ``q[vt] > 0`` ->
    airspeed by throttle, else the throttle is held.  ``q[h] > 0`` -> altitude hold, else
    zero climb rate.  The rudder always drives beta to ``x_sp[beta]`` (0 if unweighted).
    """

    name = "pid"

    def __init__(self, settings: MPCSettings | None = None, gains: PIDGains | None = None):
        self.s = settings if settings is not None else MPCSettings()
        self.g = gains if gains is not None else PIDGains.load()
        self.last: dict = {}
        self.wind = WindEstimator(self.s.dt_s, self.s.wind_filter_s)
        self.l1 = L1Guidance(self.s.dt_s, L1Settings(period_s=self.g.l1_period_s,
                                                     damping=self.g.l1_damping))
        self.reset()

    @property
    def wind_ne_mps(self) -> np.ndarray:
        """The wind (north, east), m/s, of the L1 law's ground velocity: its own
        estimate, or after :meth:`use_estimated_wind` the estimate's."""
        return self.wind.ne_mps

    def use_estimated_wind(self) -> None:
        """Steer by the estimate's wind (:meth:`set_wind`) from now on, not its own."""
        self.wind = ExternalWind()

    def set_wind(self, wind_ned_mps) -> None:
        """The estimate's wind (north, east, down): the L1 law's after
        :meth:`use_estimated_wind`, else not used (it estimates its own)."""
        if isinstance(self.wind, ExternalWind):
            self.wind.feed(np.asarray(wind_ned_mps, dtype=float).reshape(-1)[:2])

    def reset(self) -> None:
        """Forget the integrators; the next step engages bumplessly at ``u_prev``."""
        self.wind.reset()
        self.l1.reset()
        self._engaged = False
        self._i_thtl = 0.0      # throttle (absolute, includes trim)
        self._i_theta = 0.0     # rad, pitch-command offset from theta_ref
        self._i_da = 0.0        # deg (absolute, includes trim)
        self._i_dr = 0.0        # deg (absolute, includes trim)
        self._theta_ref = 0.0   # rad
        self._de_ref = 0.0      # deg
        self._pqr_f = np.zeros(3)  # rad/s, filtered body rates p, q, r

    #: names of :meth:`controller_state`'s entries, in order
    STATE_NAMES = ("i_thtl", "i_theta_rad", "i_da_deg", "i_dr_deg", "p_f_rps", "q_f_rps",
                   "r_f_rps")

    def controller_state(self) -> np.ndarray:
        """The dynamic state: integrators and rate filters, in :data:`STATE_NAMES` order.

        With :meth:`set_controller_state` it lets an analysis treat one :meth:`step`
        as the map (x_k, c_k) -> (u_k, c_k+1).
        """
        return np.array([self._i_thtl, self._i_theta, self._i_da, self._i_dr,
                         *self._pqr_f])

    def set_controller_state(self, c) -> None:
        """Set the state :meth:`controller_state` returns (of an engaged controller)."""
        c = np.asarray(c, dtype=float)
        self._i_thtl, self._i_theta, self._i_da, self._i_dr = (float(v) for v in c[:4])
        self._pqr_f = c[4:7].copy()

    def _engage(self, x, u_prev) -> None:
        self._i_thtl = float(u_prev[THTL])
        self._i_theta = 0.0
        self._i_da = float(u_prev[DA])
        self._i_dr = float(u_prev[DR])
        self._theta_ref = float(x[THETA])
        self._de_ref = float(u_prev[DE])
        self._pqr_f = np.array([x[P], x[Q], x[R]], dtype=float)
        self._engaged = True

    def _bank_limits_deg(self, target: Target) -> tuple[float, float]:
        """The bank command's limits: the gains' own, or the target's bank bound if
        tighter (the same bounds as the MPC's: a mission's default bank limit)."""
        phi_hi, phi_lo = self.g.phi_max_deg, -self.g.phi_max_deg
        if target.x_max is not None and math.isfinite(target.x_max[PHI]):
            phi_hi = min(phi_hi, math.degrees(float(target.x_max[PHI])))
        if target.x_min is not None and math.isfinite(target.x_min[PHI]):
            phi_lo = max(phi_lo, math.degrees(float(target.x_min[PHI])))
        return phi_lo, phi_hi

    def _bank_command(self, x, target: Target) -> tuple[float, str]:
        """The bank command (deg) and the lateral mode: the L1 law on a route leg
        (:mod:`autopilot.guidance.l1`), heading hold, a bank set point or wings level."""
        q, sp = target.q, target.x_sp
        if target.path is not None:
            v_ne = air_velocity_ne(x) + self.wind.ne_mps
            phi = self.l1.bank_rad(target.path, x[[XN, YE]], v_ne, float(x[THETA]))
            phi_lo, phi_hi = self._bank_limits_deg(target)
            return min(max(math.degrees(phi), phi_lo), phi_hi), "route (L1)"
        if q[PSI] > 0:
            e_psi = math.degrees(wrap_pi(float(sp[PSI] - x[PSI])))
            phi_lo, phi_hi = self._bank_limits_deg(target)
            return min(max(self.g.phi_per_psi * e_psi, phi_lo), phi_hi), "heading"
        if q[PHI] > 0:
            return math.degrees(float(sp[PHI])), "bank"
        return 0.0, "wings-level"

    def _rate_box(self, u_prev, target: Target) -> tuple[np.ndarray, np.ndarray]:
        """The box ``[lo, hi]`` this step's controls may take: the input bounds (the
        target's overrides, else the settings') intersected with the rate bounds
        around ``u_prev``."""
        dt = float(self.s.dt_s)
        u_min = self.s.u_min if target.u_min is None else target.u_min
        u_max = self.s.u_max if target.u_max is None else target.u_max
        ud_min = self.s.udot_min if target.udot_min is None else target.udot_min
        ud_max = self.s.udot_max if target.udot_max is None else target.udot_max
        lo = np.maximum(u_min, u_prev + ud_min * dt)
        hi = np.minimum(u_max, u_prev + ud_max * dt)
        lo = np.minimum(lo, hi)  # u_prev outside the bounds: move toward them at max rate
        return lo, hi

    def _filter_rates(self, x) -> tuple[float, float, float]:
        """Advance the first-order low-pass on the body rates (unit DC gain, backward
        Euler) by one step; the filtered p, q, r, rad/s."""
        dt = float(self.s.dt_s)
        a_f = dt / (max(self.g.rate_filter_tau_s, 0.0) + dt)
        self._pqr_f = self._pqr_f + a_f * (np.array([x[P], x[Q], x[R]]) - self._pqr_f)
        p_f, q_f, r_f = (float(v) for v in self._pqr_f)
        return p_f, q_f, r_f

    def _throttle(self, x, u_prev, target: Target, box) -> tuple[float, bool | None]:
        """Airspeed -> throttle (PI), or the throttle held when airspeed is unweighted;
        the throttle and whether it was limited (None: held)."""
        g, dt = self.g, float(self.s.dt_s)
        q, sp = target.q, target.x_sp
        if not q[VT] > 0:
            return float(min(max(u_prev[THTL], box[0][THTL]), box[1][THTL])), None
        e_v = float(sp[VT] - x[VT])
        d_i = g.thtl_per_m * e_v * dt
        raw = self._i_thtl + d_i + g.thtl_per_mps * e_v
        thtl, excess = _limit(box, THTL, raw)
        if excess * d_i > 0:   # anti-windup: the limit stops the direction it pushes
            d_i = 0.0
        self._i_thtl += d_i
        return thtl, excess != 0

    def _elevator(self, x, target: Target, box, q_f: float) -> tuple[float, bool, dict]:
        """Altitude -> climb rate -> pitch -> elevator; the elevator, whether it was
        limited and the inner commands (``hdot_cmd_mps``, ``hdot_mps``,
        ``theta_cmd_deg``)."""
        g, dt = self.g, float(self.s.dt_s)
        q, sp = target.q, target.x_sp
        hdot = climb_rate_mps(x)
        if q[H] > 0:
            hdot_cmd = g.hdot_per_h_per_s * float(sp[H] - x[H])
            hdot_cmd = min(max(hdot_cmd, -g.hdot_max_mps), g.hdot_max_mps)
        else:
            hdot_cmd = 0.0
        e_hd = hdot_cmd - hdot
        th_lim = math.radians(g.theta_max_dev_deg)
        d_ith = math.radians(g.theta_deg_per_m) * e_hd * dt
        th_off_raw = self._i_theta + d_ith + math.radians(g.theta_deg_per_hdot_mps) * e_hd
        th_off = min(max(th_off_raw, -th_lim), th_lim)
        theta_cmd = self._theta_ref + th_off
        turn = 1.0 / max(math.cos(float(x[PHI])), 0.5) - 1.0
        raw = (self._de_ref + g.de_per_theta * math.degrees(float(x[THETA]) - theta_cmd)
               + g.de_per_q_dps * math.degrees(q_f) - g.de_turn_deg * turn)
        de, excess = _limit(box, DE, raw)
        # more pitch command needs less de: the elevator limit stops the pitch integrator
        # when it is limited on the side the integrator pushes toward
        if (th_off_raw - th_off) * d_ith > 0 or (-excess) * d_ith > 0:
            d_ith = 0.0
        self._i_theta += d_ith
        inner = {"hdot_cmd_mps": hdot_cmd, "hdot_mps": hdot,
                 "theta_cmd_deg": math.degrees(theta_cmd)}
        return de, excess != 0, inner

    def _aileron(self, x, box, phi_cmd_deg: float, p_f: float) -> tuple[float, bool]:
        """Bank error -> aileron (PI with roll-rate damping); the aileron and whether
        it was limited."""
        g, dt = self.g, float(self.s.dt_s)
        e_phi = math.degrees(float(x[PHI])) - phi_cmd_deg   # > 0: banked too far right -> +da
        d_ia = g.da_per_phi_s * e_phi * dt
        raw = self._i_da + d_ia + g.da_per_phi * e_phi + g.da_per_p_dps * math.degrees(p_f)
        da, excess = _limit(box, DA, raw)
        if excess * d_ia > 0:
            d_ia = 0.0
        self._i_da += d_ia
        return da, excess != 0

    def _rudder(self, x, target: Target, box, r_f: float) -> tuple[float, bool]:
        """Turn coordinator / yaw damper: sideslip and the yaw rate beyond the
        coordinated-turn rate -> rudder; the rudder and whether it was limited."""
        g, dt = self.g, float(self.s.dt_s)
        q, sp = target.q, target.x_sp
        phi = float(x[PHI])
        beta_sp = float(sp[BETA]) if q[BETA] > 0 else 0.0
        e_beta = math.degrees(float(x[BETA]) - beta_sp)  # > 0: nose left of path -> -dr
        r_turn = G0_MPS2 * math.sin(phi) * math.cos(float(x[THETA])) / max(float(x[VT]), 1.0)
        d_ir = -g.dr_per_beta_s * e_beta * dt
        raw = (self._i_dr + d_ir - g.dr_per_beta * e_beta
               + g.dr_per_r_dps * math.degrees(r_f - r_turn))
        dr, excess = _limit(box, DR, raw)
        if excess * d_ir > 0:
            d_ir = 0.0
        self._i_dr += d_ir
        return dr, excess != 0

    def step(self, x, u_prev, target: Target):
        """One control step: the controls to hold over the next dT.

        Parameters
        ----------
        x : (12,) array
            Plant state (SI, radians).
        u_prev : (4,) array
            The controls held over the last dT (rate limits are taken from it).
        target : autopilot.control.mpc.Target

        Returns
        -------
        u : (4,) array
            [thtl, de_deg, da_deg, dr_deg], inside the bounds and the rate bounds.
        diag : StepDiagnostics
            ``iterations`` 0, ``qp_status`` ``"pid"``, ``t_total_ms``.
        """
        t0 = time.perf_counter()
        x = np.asarray(x, dtype=float)
        u_prev = np.asarray(u_prev, dtype=float)
        if not self._engaged:
            self._engage(x, u_prev)
        self.wind.update(x)
        box = self._rate_box(u_prev, target)
        u = u_prev.copy()
        limited = {}
        p_f, q_f, r_f = self._filter_rates(x)
        u[THTL], thtl_limited = self._throttle(x, u_prev, target, box)
        if thtl_limited is not None:
            limited["thtl"] = thtl_limited
        u[DE], limited["de"], inner = self._elevator(x, target, box, q_f)
        phi_cmd_deg, mode_lat = self._bank_command(x, target)
        u[DA], limited["da"] = self._aileron(x, box, phi_cmd_deg, p_f)
        u[DR], limited["dr"] = self._rudder(x, target, box, r_f)
        self.last = {**inner, "phi_cmd_deg": phi_cmd_deg, "mode_lat": mode_lat,
                     "limited": limited}
        diag = StepDiagnostics(iterations=0, qp_status="pid",
                               t_total_ms=(time.perf_counter() - t0) * 1e3)
        return u, diag

__all__ = ["DEFAULT_GAINS_FILE", "PIDAutopilot", "PIDGains", "climb_rate_mps"]
