"""The QP of SPEC sections 3-4 in OSQP's form: condensed (the paper's) or sparse.

Both forms solve the same problem.  Decision variables are corrections to the
reference plan ``U_ref`` (the plan the trajectory was linearized along), scaled by
each input's bound range, so the warm start is zero and throttle (0..1) and
surfaces (degrees) weigh alike:

    Uc = Uc_ref + S delta

State bounds are soft, with one slack per bounded state ``b`` in units of its
typical deviation and the penalty ``w_q s_b^2 + w_l s_b`` (``slack_weight``,
``slack_linear_weight``):

    (X_k,b - x_min_b) / x_typ_b + s_b >= 0,   (X_k,b - x_max_b) / x_typ_b - s_b <= 0.

The linear term makes the penalty exact: while the bound can be held, the slack is 0
and the plan is that of the hard-bounded QP, as long as w_l exceeds the bound's
multipliers (measured <= 2.5 in all, e.g. <= 0.25 per stage of a bank limit).  It
is also the multiplier of ``s_b >= 0`` whenever the bound holds, so it sets the
range of the QP's duals: with w_l = 1e4 against row multipliers of 0.01..0.2, ADMM
could not tell the active bound rows from noise, OSQP's polishing guessed wrong and
a QP took thousands of iterations (issue 16); w_l = 100 keeps the penalty exact
with 40x margin and the duals within four decades.

* condensed: z = [delta, s]; the states are eliminated through X = X_ref + Hu T S delta
  (eq. 34-40).  Dense, (hc*m + nb) variables, cost growing as hp^2..hp^3.
* sparse: z = [xi, delta, s] with xi^k = (x^k - X_ref^k) / x_typ the scaled state
  corrections, tied by xi^(k+1) = At~ xi^k + Bt~ delta_(T k) as equality rows.
  Banded, cost growing linearly in hp.

Each form keeps the sparsity pattern of P and A fixed for its shape, so one OSQP
instance is set up once and then updated in place (values only).
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from autopilot.mpc import kernels
from autopilot.mpc.osqp_form import (  # noqa: F401 - OSQP_DEFAULT_RHO, _is_kkt_point and
    OSQP_DEFAULT_RHO,  # _solve_once are read from here by tests and users
    _is_kkt_point,
    _OSQPForm,
    _ScreenedStateRows,
    _solve_once,
)


def control_horizon_map(hp, hc):
    """T of eq. 37-40 as an index map: plan stage k uses free block min(k, hc-1)."""
    return np.minimum(np.arange(hp), hc - 1)


def rate_matrix(hc, m):
    """E of SPEC sec. 3 over the control horizon: (hc*m, hc*m), I on, -I below the diagonal."""
    nc = hc * m
    return np.eye(nc) - np.eye(nc, k=-m)


@dataclass
class StageData:
    """Everything a QP form needs from one linearization (SI / radians).

    ``At, Bt``: (hp, n, n), (hp, n, m) discrete stage matrices.  ``X_ref``: (hp, n),
    x^1..x^hp, the linear prediction under ``U_ref`` (hp, m).  ``qt``: (n,) eq. 41
    weights (0 for unweighted states); ``rt``: (m,) eq. 32 weights.  ``ib``: indices
    of bounded states.  ``w_stage``: (hp,) factors on ``qt`` per stage (a terminal
    cost; ``MPCSettings.terminal_weight``), or None for the paper's equal stages.
    ``C_out, e_out, w_out``: a route leg's path outputs (``autopilot.mpc.pathcost``):
    (hp, no, n) Jacobians of the outputs of x^1..x^hp, (hp, no) their linearized
    values at X_ref and (hp, no) their weights; the cost adds
    sum_k sum_o w_out (e_out + C_out (x^k - X_ref^k))^2.  None: no outputs.
    """

    At: np.ndarray
    Bt: np.ndarray
    X_ref: np.ndarray
    U_ref: np.ndarray
    u0: np.ndarray
    x_sp: np.ndarray
    qt: np.ndarray
    rt: np.ndarray
    x_typ: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    udot_min: np.ndarray
    udot_max: np.ndarray
    x_min: np.ndarray
    x_max: np.ndarray
    ib: np.ndarray
    dt: float
    w_stage: np.ndarray | None = None   # (hp,) factors on qt per stage; None: all 1
    C_out: np.ndarray | None = None     # (hp, no, n) output Jacobians (a route leg's path)
    e_out: np.ndarray | None = None     # (hp, no) outputs at X_ref
    w_out: np.ndarray | None = None     # (hp, no) their weights


@dataclass
class QPResult:
    """A solved QP: the new plan, its linear prediction, and bookkeeping."""

    U: np.ndarray | None          # (hp, m) new plan, None when not solved
    X_lin: np.ndarray | None      # (hp, n) linear prediction x^1..x^hp under U
    cost: float
    slack_max: float
    status: str
    iters: int
    t_build_ms: float
    t_solve_ms: float

    @classmethod
    def failed(cls, status, iters, t0, t1, t2):
        """No usable solution: the status and the timings (perf_counter stamps)."""
        return cls(None, None, float("nan"), 0.0, status, iters,
                   (t1 - t0) * 1e3, (t2 - t1) * 1e3)


class _Pattern:
    """A sparse matrix with a fixed pattern given as blocks of (row, col) triplets.

    Values are supplied per update as one concatenated vector in the order the
    blocks were added; they are permuted into CSC order once per update.
    """

    def __init__(self, shape):
        self.shape = shape
        self._rows, self._cols = [], []

    def add(self, rows, cols):
        self._rows.append(np.asarray(rows, dtype=np.int64).ravel())
        self._cols.append(np.asarray(cols, dtype=np.int64).ravel())

    def add_dense(self, r0, c0, nr, nc):
        """A dense nr x nc block at (r0, c0); its values come row-major."""
        rr, cc = np.meshgrid(np.arange(nr), np.arange(nc), indexing="ij")
        self.add(r0 + rr, c0 + cc)

    def freeze(self):
        rows = np.concatenate(self._rows) if self._rows else np.zeros(0, np.int64)
        cols = np.concatenate(self._cols) if self._cols else np.zeros(0, np.int64)
        self.rows, self.cols = rows, cols   # in the order the values come
        self.order = np.lexsort((rows, cols))
        self.indices = rows[self.order]
        self.indptr = np.concatenate(([0], np.cumsum(np.bincount(cols, minlength=self.shape[1]))))
        self.nnz = len(rows)
        if len(np.unique(cols * self.shape[0] + rows)) != self.nnz:
            raise ValueError("QP pattern has duplicate entries")

    def data(self, values):
        return np.asarray(values, dtype=float)[self.order]

    def csc(self, values):
        return sp.csc_matrix((self.data(values), self.indices, self.indptr), shape=self.shape)

    def dense(self, values):
        """The matrix as a dense array (values in the order added)."""
        M = np.zeros(self.shape)
        M[self.rows, self.cols] = values
        return M



def _tile(v, reps):
    """np.tile for a 1-D v, without its Python-level overhead (4 us a call, here 1)."""
    return (np.ones((reps, 1)) * v).ravel()


def _stage_weights(d: StageData, w, hp):
    """Per-state weights w stacked over the hp stages, times the stage factors."""
    factors = np.ones(hp) if d.w_stage is None else np.asarray(d.w_stage, dtype=float)
    return (factors[:, None] * w).ravel()


def input_scale(u_min, u_max):
    """Each input's bound range, the unit of its decision variable; 1 for a fixed input.

    A leg may fix an input (u_min = u_max, e.g. throttle at idle for a glide): its
    range is 0, and scaling by it would make 0/0 box rows and an all-zero column.
    """
    rng = np.asarray(u_max, dtype=float) - np.asarray(u_min, dtype=float)
    return np.where(rng > 1e-9, rng, 1.0)


def _input_rows(d: StageData, hc, S):
    """Bounds of the box and rate rows (in delta), shared by both forms.

    Rows the others imply are left out (their bound set to +-inf), which does not
    change the feasible set: a box bound that the rate bounds cannot reach from u^0
    by stage k (u^0 + (k+1) udot_max dT <= u_max, ties included), and the rate rows
    of an input whose box is narrower than one rate step.  Keeping them made the QP
    degenerate exactly where it is common: a throttle ramping from idle at its rate
    limit reaches full throttle exactly at a stage (1.0 = 10 x 0.2 x 0.5), two active
    rows then fix one input, and OSQP's polishing fails on the singular KKT system
    (a descent at idle took up to 8000 OSQP iterations per QP; issue 16).
    """
    f64 = np.ascontiguousarray
    return kernels.input_rows(f64(d.U_ref[:hc].reshape(-1)), f64(d.u0, dtype=float),
                              f64(d.u_min, dtype=float), f64(d.u_max, dtype=float),
                              f64(d.udot_min * d.dt), f64(d.udot_max * d.dt), f64(S))


class _QPForm(_OSQPForm):
    """What both QP forms share: shape, bounded states, slack weight, row screening.

    Parameters
    ----------
    hp, hc, n, m : int
        Prediction horizon, control horizon, states, inputs.
    ib : array of int
        The bounded states (one slack each).
    osqp_settings : dict
        Passed to ``OSQP.setup``.
    slack_weight : float
        w_q of the slack penalty w_q s^2 + w_l s.
    slack_linear : float
        w_l of the slack penalty (see the module docstring).
    eps_refine : float
        The finest tolerance of the refinement (see ``_OSQPForm._solve``).
    screen_margin : float
        See ``_ScreenedStateRows``.
    out_states : sequence of int, optional
        The states a route leg's path outputs depend on (``StageData.C_out``'s nonzero
        columns): the sparse form keeps their per-stage blocks in P's pattern.  None:
        a QP without outputs.
    """

    def __init__(self, hp, hc, n, m, ib, osqp_settings, slack_weight, eps_refine=1e-5,
                 screen_margin=3.0, slack_linear=100.0, out_states=None):
        ib = np.asarray(ib, dtype=np.int64)
        self.out_states = None if out_states is None else np.asarray(out_states, np.int64)
        super().__init__(dict(osqp_settings), eps_refine)
        self.screen = _ScreenedStateRows(screen_margin)
        self.ib = ib
        self.hp, self.hc, self.n, self.m, self.nb = hp, hc, n, m, len(ib)
        # One slack per bounded state, and one even when none is bounded: a slack's
        # row s >= 0 is always active at s = 0, so the active set is never empty; with
        # an empty one OSQP 1.x prints "Polishing not needed" to stdout whatever
        # `verbose` says (osqp/osqp issue 785).
        self.ns = max(self.nb, 1)
        self.w_s = slack_weight
        self.w_l = slack_linear
        self.nc = hc * m
        self._E = rate_matrix(hc, m)  # constant for the shape
        #: the slack (bounded state) of each state-bound row, rows ordered (stage, b)
        self._slack_of_row = np.tile(np.arange(len(ib)), hp)

    def solve(self, d: "StageData") -> "QPResult":
        """Condense one linearization into the QP, solve it, and map the answer back.

        Parameters
        ----------
        d : StageData
            The stage matrices, reference plan and prediction, weights and bounds.

        Returns
        -------
        QPResult
            The new plan and its linear prediction, or ``U = None`` when OSQP did not
            return a usable solution.
        """
        raise NotImplementedError


class _RowSet(_OSQPForm):
    """One OSQP instance of the condensed QP holding some of its state-bound rows.

    ``pairs`` are (j, side) with j the index of a bounded state (in ``ib``) and side
    0 for its lower, 1 for its upper bound; the instance has the box and rate rows,
    the hp rows of each pair (one per stage) and the nb slack rows, in that order.
    """

    dense_polish = True

    def __init__(self, form, pairs, osqp_settings, eps_refine):
        super().__init__(osqp_settings, eps_refine)
        hp, hc, m, nc, ns = form.hp, form.hc, form.m, form.nc, form.ns
        self.pairs = tuple(pairs)
        self.P = form.P
        self.A = _Pattern((2 * nc + hp * len(self.pairs) + ns, form.nz))
        self.A.add(np.arange(nc), np.arange(nc))
        self.A.add(nc + form._er, form._ec)
        r = 2 * nc
        for j, _side in self.pairs:
            self.A.add_dense(r, 0, hp, nc)
            self.A.add(r + np.arange(hp), np.full(hp, nc + j))
            r += hp
        self.A.add(r + np.arange(ns), nc + np.arange(ns))
        self.A.freeze()
        self.n_rows = self.A.shape[0]
        self.nz = form.nz
        self._shift_idx = np.concatenate(
            [self._stage_shift(hc, m, 0), self._stage_shift(hc, m, nc)]
            + [self._stage_shift(hp, 1, 2 * nc + k * hp) for k in range(len(self.pairs))]
            + [r + np.arange(ns)])
        #: the control step this instance last solved in (stale duals are dropped)
        self.last_step = -2


class CondensedQP(_QPForm):
    """The paper's condensed QP (eq. 34-40): variables [delta (hc*m), s (nb)].

    The state-bound rows are dense (each is a row of Hu: hp * nc entries per bound)
    and, with the paper's wide bounds, almost never bind; yet every OSQP iteration
    and every KKT factorization pays for all of them.  So the QP is handed to OSQP
    with only the rows of the (state, side) pairs near their bound: one instance per
    set of pairs, set up once and cached (``_RowSet``).  A pair is near when some
    stage of the reference prediction is within ``screen_margin`` typical deviations
    of the bound; after the solve every left-out row is checked at the solution, and
    if one is violated its pair is added and the QP solved again.  A solution that
    satisfies the rows left out is optimal for the whole QP, so the answer is the
    full QP's.  A bank limit in a turn thus costs hp rows, not 2 hp nb (issue 16).
    """

    #: cached row-set instances at most (each holds an OSQP workspace)
    MAX_ROW_SETS = 16

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        hp, nb, ns, nc = self.hp, self.nb, self.ns, self.nc
        self.nz = nc + ns
        self.n_rows = 2 * nc + 2 * hp * nb + ns      # the whole QP's rows
        self.P = _Pattern((self.nz, self.nz))
        iu, ju = np.triu_indices(nc)
        self.P.add(iu, ju)
        self.P.add(nc + np.arange(ns), nc + np.arange(ns))
        self.P.freeze()
        self._triu_flat = iu * nc + ju
        self._slack_P = np.full(ns, 2.0 * self.w_s)
        # constant pieces of A's values and the row bounds (read only)
        self._ones_nc, self._ones_ns = np.ones(nc), np.ones(ns)
        self._zeros_ns, self._inf_ns = np.zeros(ns), np.full(ns, np.inf)
        self._slack_sign = (np.ones(hp), -np.ones(hp))       # lower rows +s, upper -s
        self._inf_hp = (np.full(hp, -np.inf), np.full(hp, np.inf))
        er, ec = np.nonzero(self._E)
        self._er, self._ec, self._E_vals = er, ec, self._E[er, ec]
        self._tmap = control_horizon_map(hp, self.hc)
        self._sets: dict[tuple, _RowSet] = {}
        self._dropped_fixes = 0   # polish fixes of the instances dropped from the cache
        self._rate_key, self._rate = None, None
        self._step = 0
        #: pairs whose rows came within the margin at the last solution: carried over
        #: as part of the next QP's guess (the active-set guess of the last QP)
        self._hot: set = set()
        self.A = _Pattern((self.n_rows, self.nz))   # for reporting the full size only
        self.A.nnz = 2 * nc + len(er) + 2 * hp * nb * (nc + 1) + ns

    @property
    def dense_polish_fixes(self) -> int:
        """Failed OSQP polishes the dense active-set step corrected, over every solve."""
        return self._dropped_fixes + sum(inst.polish_fixes for inst in self._sets.values())

    def _rate_terms(self, rt_stack, S):
        """E S, (E S)' R and 2 (E S)' R (E S): fixed while the weights and bounds are."""
        key = (rt_stack.tobytes(), S.tobytes())
        if self._rate_key != key:
            Esc = self._E * S
            EtR = Esc.T * rt_stack
            self._rate_key, self._rate = key, (Esc, EtR, 2.0 * (EtR @ Esc))
        return self._rate

    def _instance(self, pairs) -> _RowSet:
        """The cached instance for a set of pairs (set up at its first solve)."""
        key = tuple(sorted(pairs))
        inst = self._sets.get(key)
        if inst is None:
            if len(self._sets) >= self.MAX_ROW_SETS:  # drop the least recently used
                old = min(self._sets, key=lambda k: self._sets[k].last_step)
                self._dropped_fixes += self._sets.pop(old).polish_fixes
            inst = _RowSet(self, key, self.settings, self.eps_refine)
            self._sets[key] = inst
        if inst.last_step < self._step - 1:
            inst.forget()   # its duals belong to another flight phase
        inst.last_step = self._step
        return inst

    def shift(self):
        """A new control step: shift the duals of the instances in use one stage."""
        self._step += 1
        for inst in self._sets.values():
            if inst.last_step == self._step - 1:
                inst.shift()

    def forget(self):
        """Reset every instance's iterate (see ``_OSQPForm.forget``)."""
        self._hot = set()
        for inst in self._sets.values():
            inst.forget()

    def solve(self, d: StageData) -> QPResult:
        """The condensed form of ``_QPForm.solve``: states eliminated, dense in delta."""
        t0 = time.perf_counter()
        hp, hc, m, nb, nc = self.hp, self.hc, self.m, self.nb, self.nc
        S_m = input_scale(d.u_min, d.u_max)
        S = _tile(S_m, hc)
        # G[k]: x^(k+1) per unit delta (eq. A.2 with T of eq. 37-40 folded in, scaled)
        G = kernels.stage_response(np.ascontiguousarray(d.At, dtype=float),
                                   np.ascontiguousarray(d.Bt * S_m, dtype=float), hc)
        iq = np.flatnonzero(d.qt > 0)
        Gq = G[:, iq, :].reshape(hp * len(iq), nc)
        e0 = (d.X_ref[:, iq] - d.x_sp[iq]).reshape(-1)
        qt_stack = _stage_weights(d, d.qt[iq], hp)
        rt_stack = _tile(d.rt, hc)
        du0, box_l, box_u, rate_l, rate_u = _input_rows(d, hc, S)
        Esc, EtR, EtRE2 = self._rate_terms(rt_stack, S)
        GtQ2 = Gq.T * (2.0 * qt_stack)
        H2 = GtQ2 @ Gq
        H2 += EtRE2                                   # OSQP's P = 2 H (eq. 34-36)
        q = np.empty(self.nz)
        q[:nc] = GtQ2 @ e0 + EtR @ (2.0 * du0)
        if d.C_out is not None:                       # the path outputs: Gy' W Gy
            Gy = np.einsum("kon,knc->koc", d.C_out, G).reshape(-1, nc)
            GyW2 = Gy.T * (2.0 * d.w_out.reshape(-1))
            H2 += GyW2 @ Gy
            q[:nc] += GyW2 @ d.e_out.reshape(-1)
        q[nc:] = self.w_l
        Pvals = np.concatenate([H2.ravel().take(self._triu_flat), self._slack_P])
        pairs = []
        if nb:
            typ_b = d.x_typ[d.ib]
            # Gb[j]: the hp rows of bounded state j (stage k: x^(k+1)_b / typ_b vs delta)
            Gb = np.ascontiguousarray((G[:, d.ib, :] / typ_b[:, None]).transpose(1, 0, 2))
            xb = d.X_ref[:, d.ib].T / typ_b[:, None]              # (nb, hp)
            lo_b = (d.x_min[d.ib] / typ_b)[:, None] - xb           # rows lo: Gb z + s >= lo
            hi_b = (d.x_max[d.ib] / typ_b)[:, None] - xb           # rows hi: Gb z - s <= hi
            margin = self.screen.margin
            pairs = [(int(j), 0) for j in np.flatnonzero(np.any(lo_b > -margin, axis=1))]
            pairs += [(int(j), 1) for j in np.flatnonzero(np.any(hi_b < margin, axis=1))]
            pairs += [pr for pr in self._hot if pr not in pairs]
        t1 = time.perf_counter()
        z, status, iters = None, "", 0
        for _ in range(2 * nb + 1):
            inst = self._instance(pairs)
            Avals = [self._ones_nc, self._E_vals]
            lo_rows, hi_rows = [box_l, rate_l], [box_u, rate_u]
            for j, side in inst.pairs:
                Avals += [Gb[j].ravel(), self._slack_sign[side]]
                lo_rows.append(self._inf_hp[0] if side else lo_b[j])
                hi_rows.append(hi_b[j] if side else self._inf_hp[1])
            Avals.append(self._ones_ns)
            lo_rows.append(self._zeros_ns)
            hi_rows.append(self._inf_ns)
            z, status, it = inst._solve(Pvals, q, np.concatenate(Avals),
                                        np.concatenate(lo_rows), np.concatenate(hi_rows),
                                        np.zeros(self.nz))
            iters += it
            if z is None or not nb:
                break
            v = Gb @ z[:nc]                                        # (nb, hp)
            sl = z[nc:, None]
            tol = 1e-6
            bad = [(int(j), 0) for j in np.flatnonzero(np.any(v + sl < lo_b - tol, axis=1))
                   if (int(j), 0) not in inst.pairs]
            bad += [(int(j), 1) for j in np.flatnonzero(np.any(v - sl > hi_b + tol, axis=1))
                    if (int(j), 1) not in inst.pairs]
            if not bad:
                margin = self.screen.margin
                near_lo = np.flatnonzero(np.any(v + sl - lo_b < margin, axis=1))
                near_hi = np.flatnonzero(np.any(hi_b - v + sl < margin, axis=1))
                self._hot = {(int(j), 0) for j in near_lo} | {(int(j), 1) for j in near_hi}
                break
            pairs = list(inst.pairs) + bad
        t2 = time.perf_counter()
        if z is None:
            return QPResult.failed(status, iters, t0, t1, t2)
        delta = z[:nc]
        e = e0 + Gq @ delta
        du = du0 + Esc @ delta
        cost = float(e @ (qt_stack * e) + du @ (rt_stack * du))
        if d.C_out is not None:
            ey = d.e_out.reshape(-1) + Gy @ delta
            cost += float(ey @ (d.w_out.reshape(-1) * ey))
        dU = (S * delta).reshape(hc, m)[self._tmap]
        X_lin = d.X_ref + (G.reshape(hp * self.n, nc) @ delta).reshape(hp, self.n)
        return QPResult(d.U_ref + dU, X_lin, cost, float(np.max(z[nc:], initial=0.0)),
                        status, iters, (t1 - t0) * 1e3, (t2 - t1) * 1e3)


class SparseQP(_QPForm):
    """The same QP with the scaled state corrections as variables: [xi, delta, s]."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        hp, hc, n, m, nb, ns, nc = self.hp, self.hc, self.n, self.m, self.nb, self.ns, self.nc
        nxi = hp * n
        self.nxi, self.nz = nxi, nxi + nc + ns
        cu, cs = nxi, nxi + nc
        self._tmap = tmap = control_horizon_map(hp, hc)
        E = self._E
        # P: diagonal on xi (zeros kept for unweighted states), E'RE band, slack diag.
        self.P = _Pattern((self.nz, self.nz))
        self.P.add(np.arange(nxi), np.arange(nxi))
        band = np.triu((np.abs(E.T) @ np.abs(E)) > 0)
        bi, bj = np.nonzero(band)
        self._bi, self._bj = bi, bj
        self.P.add(cu + bi, cu + bj)
        self.P.add(cs + np.arange(ns), cs + np.arange(ns))
        if self.out_states is not None:
            # a path's output cost couples the states it depends on within a stage:
            # the upper triangle of each stage's block on them (the diagonal is there)
            J = self.out_states
            self._oi, self._oj = np.triu_indices(len(J), 1)
            kk = np.repeat(np.arange(hp), len(self._oi))
            self.P.add(kk * n + np.tile(J[self._oi], hp), kk * n + np.tile(J[self._oj], hp))
        self.P.freeze()
        # A rows: dynamics (nxi), box (nc), rate (nc), state lo/hi (2 hp nb), slack (ns).
        n_rows = nxi + 2 * nc + 2 * hp * nb + ns
        self.n_rows = n_rows
        self.A = _Pattern((n_rows, self.nz))
        self.A.add(np.arange(nxi), np.arange(nxi))                    # -xi^(k+1)
        for k in range(1, hp):                                         # At~ xi^k
            self.A.add_dense(k * n, (k - 1) * n, n, n)
        for k in range(hp):                                            # Bt~ delta_(T k)
            self.A.add_dense(k * n, cu + tmap[k] * m, n, m)
        r = nxi
        self.A.add(r + np.arange(nc), cu + np.arange(nc))
        er, ec = np.nonzero(E)
        self._E_vals = E[er, ec]
        self.A.add(r + nc + er, cu + ec)
        r += 2 * nc
        kk, bb = np.meshgrid(np.arange(hp), np.arange(nb), indexing="ij")
        rows = (kk * nb + bb).ravel()
        xi_cols = (kk * n + self.ib[bb]).ravel()
        for r_side, sign_rows in ((r, rows), (r + hp * nb, rows)):
            self.A.add(r_side + sign_rows, xi_cols)
            self.A.add(r_side + sign_rows, cs + bb.ravel())
        self.A.add(r + 2 * hp * nb + np.arange(ns), cs + np.arange(ns))
        self.A.freeze()
        self._shift_idx = np.concatenate([
            self._stage_shift(hp, n, 0), self._stage_shift(hc, m, nxi),
            self._stage_shift(hc, m, nxi + nc), self._stage_shift(hp, nb, r),
            self._stage_shift(hp, nb, r + hp * nb), r + 2 * hp * nb + np.arange(ns)])

    def solve(self, d: StageData) -> QPResult:
        """The sparse form of ``_QPForm.solve``: scaled state corrections as variables."""
        t0 = time.perf_counter()
        hp, hc, n, m, nb, nc, nxi = self.hp, self.hc, self.n, self.m, self.nb, self.nc, self.nxi
        ns = self.ns
        S_m = input_scale(d.u_min, d.u_max)
        S = np.tile(S_m, hc)
        typ = d.x_typ
        At_s = d.At[1:] * typ[None, None, :] / typ[None, :, None]
        Bt_s = d.Bt * S_m[None, None, :] / typ[None, :, None]
        du0, box_l, box_u, rate_l, rate_u = _input_rows(d, hc, S)
        Esc = self._E * S
        rt_stack = np.tile(d.rt, hc)
        EtRE2 = 2.0 * (Esc.T * rt_stack) @ Esc
        qt_t = _stage_weights(d, d.qt * typ**2, hp)
        e0 = (d.X_ref - d.x_sp).reshape(-1)
        Pvals = [2.0 * qt_t, EtRE2[self._bi, self._bj], np.full(ns, 2.0 * self.w_s)]
        q = np.empty(self.nz)
        q[:nxi] = 2.0 * _stage_weights(d, d.qt * typ, hp) * e0
        if self.out_states is not None:
            self._output_terms(d, typ, Pvals, q)
        Pvals = np.concatenate(Pvals)
        q[nxi:nxi + nc] = 2.0 * (Esc.T * rt_stack) @ du0
        q[nxi + nc:] = self.w_l
        if nb:
            typ_b = typ[d.ib]
            xb = (d.X_ref[:, d.ib] / typ_b).reshape(-1)
            lo_b = np.tile(d.x_min[d.ib] / typ_b, hp) - xb
            hi_b = np.tile(d.x_max[d.ib] / typ_b, hp) - xb
        else:
            lo_b = hi_b = np.zeros(0)
        ones_s = np.ones(hp * nb)
        Avals = np.concatenate([-np.ones(nxi), At_s.ravel(), Bt_s.ravel(), np.ones(nc),
                                self._E_vals, ones_s, ones_s, ones_s, -ones_s, np.ones(ns)])
        inf = np.full(hp * nb, np.inf)
        zeros = np.zeros(nxi)
        l = np.concatenate([zeros, box_l, rate_l, lo_b, -inf, np.zeros(ns)])
        u = np.concatenate([zeros, box_u, rate_u, inf, hi_b, np.full(ns, np.inf)])
        t1 = time.perf_counter()
        if nb:
            xi_idx = np.repeat(np.arange(hp), nb) * n + self.ib[self._slack_of_row]
            s_idx = nxi + nc + self._slack_of_row

            def row_values(z):
                return np.concatenate([z[xi_idx] + z[s_idx], z[xi_idx] - z[s_idx]])

            z, status, iters = self.screen.solve(self, Pvals, q, Avals, l, u, nxi + 2 * nc,
                                                 2 * hp * nb, row_values, np.zeros(self.nz))
        else:
            z, status, iters = self._solve(Pvals, q, Avals, l, u, np.zeros(self.nz))
        t2 = time.perf_counter()
        if z is None:
            return QPResult.failed(status, iters, t0, t1, t2)
        xi, delta = z[:nxi], z[nxi:nxi + nc]
        dX = xi.reshape(hp, n) * typ
        e = e0 + dX.reshape(-1)
        du = du0 + Esc @ delta
        cost = float(e @ (_stage_weights(d, d.qt, hp) * e) + du @ (rt_stack * du))
        if d.C_out is not None:
            ey = d.e_out + np.einsum("kon,kn->ko", d.C_out, dX)
            cost += float(np.sum(d.w_out * ey * ey))
        dU = (S * delta).reshape(hc, m)[self._tmap]
        return QPResult(d.U_ref + dU, d.X_ref + dX, cost, float(np.max(z[nxi + nc:], initial=0.0)),
                        status, iters, (t1 - t0) * 1e3, (t2 - t1) * 1e3)

    def _output_terms(self, d: StageData, typ, Pvals: list, q) -> None:
        """A path's output cost in the scaled states: C' W C into each stage's block
        on ``out_states`` (diagonal added to ``Pvals[0]``, the upper triangle appended)
        and 2 C' W e_out into q."""
        hp, n, J = self.hp, self.n, self.out_states
        if d.C_out is None:                     # the pattern's entries, kept as zeros
            Pvals.append(np.zeros(hp * len(self._oi)))
            return
        Ct = d.C_out[:, :, J] * typ[J]                                    # (hp, no, nJ)
        M2 = 2.0 * np.einsum("koi,ko,koj->kij", Ct, d.w_out, Ct)           # (hp, nJ, nJ)
        diag = (np.arange(hp)[:, None] * n + J[None, :]).ravel()
        Pvals[0] = Pvals[0].copy()
        Pvals[0][diag] += M2[:, np.arange(len(J)), np.arange(len(J))].ravel()
        Pvals.append(M2[:, self._oi, self._oj].ravel())
        q[diag] += 2.0 * np.einsum("koi,ko,ko->ki", Ct, d.w_out, d.e_out).ravel()


FORMS = {"condensed": CondensedQP, "sparse": SparseQP}
