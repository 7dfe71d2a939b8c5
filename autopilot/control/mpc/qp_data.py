"""What goes into a QP form of :mod:`autopilot.control.mpc.qp` and what comes out of it.

:class:`StageData` is one linearization (the stage matrices, the reference plan and
its prediction, the weights and the bounds), :class:`QPResult` a solved QP.  The
pieces both forms build alike are here too: the control-horizon map T and the rate
matrix E of eq. 37-40, each input's scale (its bound range), the rows of the input
box and rate bounds in the scaled corrections, and the state weights stacked over
the stages.
"""

from dataclasses import dataclass

import numpy as np

from autopilot.control.mpc import kernels


def control_horizon_map(hp, hc):
    """T of eq. 37-40 as an index map: plan stage k uses free block min(k, hc-1)."""
    return np.minimum(np.arange(hp), hc - 1)


def rate_matrix(hc, m):
    """E (the paper's eqs. 17-25) over the control horizon: (hc*m, hc*m), I on, -I below
    the diagonal."""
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
    ``C_out, e_out, w_out``: a route leg's path outputs (``autopilot.control.mpc.pathcost``):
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


def tile_1d(v, reps):
    """np.tile for a 1-D v, without its Python-level overhead (4 us a call, here 1)."""
    return (np.ones((reps, 1)) * v).ravel()


def stage_weights(d: StageData, w, hp):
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


def input_row_bounds(d: StageData, hc, S):
    """Bounds of the box and rate rows (in delta), shared by both forms.

    Rows the others imply are left out (their bound set to +-inf), which does not
    change the feasible set: a box bound that the rate bounds cannot reach from u^0
    by stage k (u^0 + (k+1) udot_max dT <= u_max, ties included), and the rate rows
    of an input whose box is narrower than one rate step.  Keeping them made the QP
    degenerate exactly where it is common: a throttle ramping from idle at its rate
    limit reaches full throttle exactly at a stage (1.0 = 10 x 0.2 x 0.5), two active
    rows then fix one input, and OSQP's polishing fails on the singular KKT system
    (a descent at idle took up to 8000 OSQP iterations per QP).
    """
    f64 = np.ascontiguousarray
    return kernels.input_rows(f64(d.U_ref[:hc].reshape(-1)), f64(d.u0, dtype=float),
                              f64(d.u_min, dtype=float), f64(d.u_max, dtype=float),
                              f64(d.udot_min * d.dt), f64(d.udot_max * d.dt), f64(S))
