"""INL-MPC: the iteration of the paper's Table 1 (SPEC section 5).

Each control step:

1. the first candidate plan is the previous plan shifted by one stage (or u^0 held);
2. roll the nonlinear model out under the plan (RK4 with sub-steps);
3. linearize along that trajectory at (x^k, u^(k+1)) and discretize exactly (ZOH);
4. condense into a QP over the control horizon and solve it with OSQP;
5. repeat from 2 with the new plan until the plan moves less than ``tol`` or
   ``max_iter`` iterations are used; apply the plan's first control.
"""

import time

import numpy as np

from autopilot.mpc.linearize import (
    affine_terms,
    discretize,
    free_response,
    input_response,
    rk4_rollout,
)
from autopilot.mpc.qp import CondensedQP, control_horizon_map, rate_matrix
from autopilot.mpc.settings import MPCSettings, StepDiagnostics
from autopilot.mpc.target import Target
from autopilot.states import NU, PSI, wrap_pi


def _ms(t0, t1):
    return (t1 - t0) * 1e3


class INLMPC:
    """Iterative nonlinear MPC on iteratively linearized trajectories.

    Parameters
    ----------
    model : object
        The prediction model: ``model.f(x, u)`` on a single point and on batches,
        and ``model.jacobians(X, U) -> (A, B)`` on batches (``C172Model``).
    settings : MPCSettings, optional
        Defaults are the paper's.

    Notes
    -----
    ``step`` never raises for a numerical failure: when no QP of the step returns
    "solved", it applies the previous plan's next control (clipped to the bounds and
    rate bounds) and flags ``fallback`` in the diagnostics.
    """

    def __init__(self, model, settings: MPCSettings | None = None):
        self.model = model
        self.s = settings if settings is not None else MPCSettings()
        self.s.validate()
        self._f1 = getattr(model, "f_single", model.f)
        self._qp = {}
        self.plan = None  # (hp, NU): the last applied plan, u^1 .. u^hp

    def reset(self):
        """Forget the previous plan and OSQP's warm start (a new flight)."""
        self.plan = None
        self._qp = {}

    # ------------------------------------------------------------------ bounds
    def _bounds(self, target: Target):
        s = self.s
        pick = lambda over, default: default if over is None else np.asarray(over, float)  # noqa: E731
        return (pick(target.u_min, s.u_min), pick(target.u_max, s.u_max),
                pick(target.udot_min, s.udot_min), pick(target.udot_max, s.udot_max),
                pick(target.x_min, s.x_min), pick(target.x_max, s.x_max))

    def initial_plan(self, u0, u_min, u_max):
        """Candidate plan of iteration 1: the previous plan shifted, or u^0 held."""
        hp = self.s.hp
        if self.s.initial_plan == "shift" and self.plan is not None and len(self.plan) == hp:
            U = np.vstack([self.plan[1:], self.plan[-1:]])
        else:
            U = np.tile(u0, (hp, 1))
        return np.clip(U, u_min, u_max)

    # ------------------------------------------------------------------ step
    def step(self, x0, u_prev, target: Target):
        """One control step.

        Parameters
        ----------
        x0 : (12,) array
            Current state (SI, radians; psi in any branch).
        u_prev : (4,) array
            The control applied now (u^0), [thtl, de_deg, da_deg, dr_deg].
        target : Target
            Set point, weights, typical deviations and bound overrides.

        Returns
        -------
        u : (4,) array
            The control to apply for the next dT.
        diag : StepDiagnostics
        """
        t_start = time.perf_counter()
        s = self.s
        hp, hc, m, dt = s.hp, s.hc, NU, s.dt_s
        diag = StepDiagnostics()
        x0 = np.asarray(x0, dtype=float).copy()
        u_min, u_max, ud_min, ud_max, x_min, x_max = self._bounds(target)
        u0 = np.clip(np.asarray(u_prev, dtype=float), u_min, u_max)
        u_range = np.maximum(u_max - u_min, 1e-9)

        # Heading: move the set point to the branch nearest the current heading
        # (SPEC sec. 4), so the linear-in-psi error term turns the short way.
        x_sp = target.x_sp.copy()
        x_sp[PSI] = x0[PSI] + wrap_pi(x_sp[PSI] - x0[PSI])

        # Eq. 41 weights, fixed for the whole step from the current state x^0.
        x_typ = s.x_typ if target.x_typ is None else target.x_typ
        iq = np.flatnonzero(target.q > 0)
        qt = target.q[iq] * dt / np.maximum(np.abs(x0[iq] - x_sp[iq]), x_typ[iq]) ** 2
        rt = target.r * dt**-1  # eq. 32

        ib = np.flatnonzero(np.isfinite(x_min) | np.isfinite(x_max))
        nb = len(ib)
        key = (hp, hc, nb)
        if key not in self._qp:
            self._qp[key] = CondensedQP(hp, hc, m, nb, dict(
                verbose=False, eps_abs=s.osqp_eps_abs, eps_rel=s.osqp_eps_rel,
                max_iter=s.osqp_max_iter, polishing=s.osqp_polish, warm_starting=True))
        qp = self._qp[key]

        tmap = control_horizon_map(hp, hc, m)
        E = rate_matrix(hc, m)
        S = np.tile(u_range, hc)
        rt_stack = np.tile(rt, hc)
        Esc = E * S  # E S (scale columns)

        # Constant parts of the constraint bounds.
        nc = hc * m
        r0_vec = np.zeros(nc)
        r0_vec[:m] = -u0  # U_0 of SPEC sec. 3
        rate_lo = np.tile(ud_min * dt, hc)
        rate_hi = np.tile(ud_max * dt, hc)

        U = self.initial_plan(u0, u_min, u_max)
        best = None
        for it in range(s.max_iter):
            t0 = time.perf_counter()
            X = rk4_rollout(self._f1, x0, U, dt, s.substeps)
            t1 = time.perf_counter()
            Xk = X[:-1]
            A, B = self.model.jacobians(Xk, U)
            D = affine_terms(self.model.f, A, B, Xk, U)
            At, Bt, Gt = discretize(A, B, dt)
            t2 = time.perf_counter()

            W = free_response(At, Gt, D, x0)             # P x0 + Hg D, (hp, n)
            Hu = input_response(At, Bt)                  # (hp, hp, n, m)
            Hc = Hu[:, :hc].copy()                       # Hu T: stages past hc
            Hc[:, hc - 1] += Hu[:, hc:].sum(axis=1)      # repeat the last free block
            Uc_ref = U[:hc].reshape(-1)
            U_ref_plan = U[tmap]                         # T Uc_ref as a plan
            X_ref = W + np.einsum("ijnm,jm->in", Hu, U_ref_plan)  # linear prediction

            # Cost: states with q > 0.
            Gq = Hc[:, :, iq, :].transpose(0, 2, 1, 3).reshape(hp * len(iq), nc) * S
            e0 = (X_ref[:, iq] - x_sp[iq]).reshape(-1)
            qt_stack = np.tile(qt, hp)
            GtQ = Gq.T * qt_stack
            du0 = E @ Uc_ref + r0_vec
            H = GtQ @ Gq + (Esc.T * rt_stack) @ Esc
            g = 2.0 * (GtQ @ e0 + (Esc.T * rt_stack) @ du0)

            nz = nc + nb
            Phess = np.zeros((nz, nz))
            Phess[:nc, :nc] = 2.0 * H
            q = np.zeros(nz)
            q[:nc] = g
            if nb:
                Phess[nc:, nc:] = 2.0 * s.slack_weight * np.eye(nb)
                q[nc:] = s.slack_weight
                typ_b = x_typ[ib]
                Gb = Hc[:, :, ib, :].transpose(0, 2, 1, 3).reshape(hp * nb, nc) * S
                Gb = Gb / np.tile(typ_b, hp)[:, None]
                xb = (X_ref[:, ib] / typ_b).reshape(-1)
                lo_b = np.tile(x_min[ib] / typ_b, hp) - xb
                hi_b = np.tile(x_max[ib] / typ_b, hp) - xb
                A_state = np.vstack([Gb, Gb])
            else:
                A_state = np.zeros((0, nc))
                lo_b = hi_b = np.zeros(0)
            l_vec = np.concatenate([
                (np.tile(u_min, hc) - Uc_ref) / S,
                (rate_lo - du0) / S,
                lo_b, np.full(hp * nb, -np.inf), np.zeros(nb)])
            u_vec = np.concatenate([
                (np.tile(u_max, hc) - Uc_ref) / S,
                (rate_hi - du0) / S,
                np.full(hp * nb, np.inf), hi_b, np.full(nb, np.inf)])
            t3 = time.perf_counter()

            warm = np.zeros(nz)
            z, status, qp_iters = qp.solve(Phess, q, A_state, l_vec, u_vec, warm_x=warm)
            t4 = time.perf_counter()
            diag.t_rollout_ms += _ms(t0, t1)
            diag.t_linearize_ms += _ms(t1, t2)
            diag.t_condense_ms += _ms(t2, t3)
            diag.t_qp_ms += _ms(t3, t4)
            diag.qp_status = status
            diag.qp_iter = qp_iters
            diag.qp_iter_total += qp_iters
            diag.iterations = it + 1
            if z is None:
                break
            delta = z[:nc]
            Uc_new = Uc_ref + S * delta
            U_new = Uc_new.reshape(hc, m)[tmap]
            norm = float(np.max(np.abs(U_new - U) / u_range))
            diag.norms.append(norm)
            e = e0 + Gq @ delta
            du = du0 + Esc @ delta
            cost = float(e @ (qt_stack * e) + du @ (rt_stack * du))
            X_lin = X_ref + np.einsum("ijnm,jm->in", Hu, (S * delta).reshape(hc, m)[tmap])
            best = (U_new, cost, X_lin, float(np.max(z[nc:], initial=0.0)))
            U = U_new
            if norm <= s.tol:
                break

        if best is None:
            diag.fallback = True
            u = self._fallback(u0, u_min, u_max, ud_min, ud_max)
            self.plan = np.tile(u, (hp, 1)) if self.plan is None else np.vstack(
                [self.plan[1:], self.plan[-1:]])
        else:
            U_best, diag.cost, X_lin, diag.slack_max = best
            # The plan honours the hard bounds up to OSQP's tolerance; clip the
            # residue so the applied control is inside them exactly.
            u = np.clip(U_best[0], u_min, u_max)
            u = np.clip(u, u0 + ud_min * dt, u0 + ud_max * dt)
            self.plan = U_best
            diag.x_pred = np.vstack([x0, X_lin])
            diag.u_plan = U_best.copy()
        diag.t_total_ms = _ms(t_start, time.perf_counter())
        return u, diag

    def _fallback(self, u0, u_min, u_max, ud_min, ud_max):
        dt = self.s.dt_s
        u = self.plan[1] if self.plan is not None and len(self.plan) > 1 else u0
        u = np.clip(u, u_min, u_max)
        return np.clip(u, np.maximum(u0 + ud_min * dt, u_min), np.minimum(u0 + ud_max * dt, u_max))


