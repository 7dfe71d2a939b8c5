"""OSQP's life cycle under the QP forms of :mod:`autopilot.control.mpc.qp`: set up once,
updated in place, warm-started, polished and certified; lazy state-bound rows.

Split from ``qp.py`` (the file had grown past 800 lines); the arithmetic is
unchanged.  ``OSQPForm`` is the base of both QP forms (``qp._QPForm``) and of the
condensed form's row sets; ``is_kkt_point`` certifies a polished answer;
``ScreenedStateRows`` hands OSQP only the state-bound rows near their bound;
``Pattern`` is a matrix of fixed sparsity whose values are updated in place.
"""

import signal

import numpy as np
import osqp
import scipy.sparse as sp

from autopilot.control.mpc import activeset

#: OSQP's default ADMM step size rho (osqp_set_default_settings; OSQP 1.x docs)
OSQP_DEFAULT_RHO = 0.1

#: block SIGINT around OSQP's solve where the platform can (POSIX)
_BLOCK_SIGINT = hasattr(signal, "pthread_sigmask")


def solve_once(solver):
    """One OSQP solve that cannot swallow a Ctrl-C.

    OSQP installs its own SIGINT handler while it iterates: a Ctrl-C then either
    ends the solve with status OSQP_SIGINT or, arriving after its last check, is lost
    (found as a flaky interrupted-flight test: the flight flew on to the end). So
    SIGINT is blocked during the solve and delivered to Python right after it, and an
    OSQP_SIGINT status is raised as KeyboardInterrupt as well.
    """
    if _BLOCK_SIGINT:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        res = solver.solve(raise_error=False)
    finally:
        if _BLOCK_SIGINT:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
    if int(res.info.status_val) == int(osqp.SolverStatus.OSQP_SIGINT):
        raise KeyboardInterrupt
    return res


class OSQPForm:
    """Shared OSQP life cycle: set up once, update values in place, warm start."""

    #: whether a failed polish is first corrected densely (``autopilot.control.mpc.activeset``):
    #: for the condensed QP's few variables, not the sparse form's hundreds
    dense_polish = False

    def __init__(self, osqp_settings, eps_refine=1e-5):
        self.settings = dict(osqp_settings)
        self.eps_refine = eps_refine
        self.solver = None
        self.y = None
        self._shift_idx = None  # row permutation that moves the duals one stage on
        self._fresh = False  # forget() was called: reset rho and duals at the next solve
        self._rho_moved = False  # a solve since the last reset adapted rho
        self._A_now = None  # A with this QP's values (certifying a polish), data replaced
        self.polish_fixes = 0  # failed polishes the dense active-set step corrected

    def forget(self):
        """Start the next solve as a freshly set-up solver would: iterate, duals and rho.

        The set-up (pattern, scaling, factorization) is kept; only what a solve
        leaves behind is reset, so a solver set up ahead of time (``INLMPC.prepare``)
        gives the same first solution as one set up on the spot.
        """
        self.y = None
        self._fresh = self.solver is not None

    def shift(self):
        """Move the stored duals one stage along the horizon (a new control step).

        The previous step's plan is shifted by one stage to start the new step, so
        the multipliers of its constraints are shifted the same way; the last stage
        keeps its own.  Within a step (Table 1's iterations) duals are reused as
        they are.
        """
        if self.y is not None and self._shift_idx is not None:
            self.y = self.y[self._shift_idx]

    @staticmethod
    def _stage_shift(n_blocks, block, offset):
        """Indices taking block k+1 to block k (last block kept) for rows at offset."""
        src = np.minimum(np.arange(n_blocks) + 1, n_blocks - 1)
        return (offset + src[:, None] * block + np.arange(block)[None, :]).ravel()

    def _polish_densely(self, Pvals, q, Avals, l, u, res):
        """OSQP's polish failed: correct its active-set guess densely (or None)."""
        P = self.P.dense(Pvals)
        P += np.triu(P, 1).T                      # the pattern holds the upper triangle
        return activeset.polish(P, q, self.A.dense(Avals), l, u, res.x, res.y, is_kkt_point)

    def _run(self):
        """One OSQP solve, noting whether it adapted rho."""
        res = solve_once(self.solver)
        if int(res.info.rho_updates) > 0:
            self._rho_moved = True
        return res

    def _solve(self, Pvals, q, Avals, l, u, x_warm):
        """Solve with OSQP: coarse ADMM plus polishing, refined only when needed.

        ADMM converges slowly on the condensed Hessian (cond ~ 1e7 with the paper's
        weights: an aileron step moves the bank, weighted at 5 deg, far more than
        the throttle moves speed or height), but it identifies the active set long
        before it converges.  So the solve runs to ``eps_abs/eps_rel`` (coarse) with
        OSQP's polishing, which solves the KKT system of the guessed active set
        exactly; the polished answer is accepted only if it is a certified optimum
        (``is_kkt_point``: feasible, and every multiplier of the sign of the bound
        it holds), since at a coarse tolerance a wrongly guessed active set can pass
        OSQP's own residual test.  Otherwise the same solver continues from its
        iterate with a tolerance ten times finer, polishing again, down to
        ``eps_refine`` (warm-started, no re-setup), then returns to the coarse
        settings.  A degenerate active set (e.g. the throttle ramping from 0 to 1 at
        its rate limit reaches 1 exactly at a stage boundary: two active rows fix
        one input) defeats polishing; the refined ADMM iterate is then the answer
        (measured within 3e-6 of each input's range of an eps 1e-8 solve).
        Returns (z, status, iters).
        """
        if not (np.all(np.isfinite(Pvals)) and np.all(np.isfinite(q))
                and np.all(np.isfinite(Avals)) and not np.any(np.isnan(l))
                and not np.any(np.isnan(u))):
            return None, "invalid QP data: non-finite values", 0
        iters = 0
        usable = ("solved", "solved inaccurate")
        try:
            self._load(Pvals, q, Avals, l, u)
            self.solver.warm_start(x=x_warm, y=self.y)
            res = self._run()
            iters = int(res.info.iter)
            polishing = bool(self.settings.get("polishing"))
            if polishing and not self._polished(res, l, u):
                exact = (self._polish_densely(Pvals, q, Avals, l, u, res)
                         if self.dense_polish and res.x is not None else None)
                if exact is not None:
                    self.polish_fixes += 1
                    self.y = exact[1]
                    return exact[0], "solved", iters
                # Tighten step by step from the current iterate, polishing each time,
                # until a polish succeeds (or the finest tolerance is reached).  The
                # coarse answer is kept in case the refinement does not end solved.
                coarse = (str(res.info.status), res.x.copy(), res.y.copy()) \
                    if res.x is not None else None
                eps = self.settings["eps_abs"]
                try:
                    while eps > self.eps_refine:
                        eps = max(eps * 0.1, self.eps_refine)
                        self.solver.update_settings(eps_abs=eps, eps_rel=eps)
                        res = self._run()
                        iters += int(res.info.iter)
                        if self._polished(res, l, u):
                            break
                finally:
                    self.solver.update_settings(eps_abs=self.settings["eps_abs"],
                                                eps_rel=self.settings["eps_rel"])
                if str(res.info.status) not in usable and coarse and coarse[0] in usable:
                    status, x, y = coarse
                    self.y = y
                    return x, status + " (coarse)", iters
        except Exception as exc:  # a numerical failure is a fallback, never a crash
            self.y = None
            self._rho_moved = True
            return None, f"error: {type(exc).__name__}: {exc}", iters
        return self._answer(res, iters, usable)

    def _load(self, Pvals, q, Avals, l, u):
        """Hand this QP's values to OSQP: set it up at the first solve, else update it
        in place (and reset rho, and the duals after ``forget``)."""
        Ax = self.A.data(Avals)   # CSC order: for OSQP and for the polish's check
        if self._A_now is None:
            self._A_now = sp.csc_matrix((Ax, self.A.indices, self.A.indptr),
                                        shape=self.A.shape)
        else:
            self._A_now.data = Ax
        if self.solver is None:
            solver = osqp.OSQP()
            solver.setup(self.P.csc(Pvals), q, self.A.csc(Avals), l, u, **self.settings)
            self.solver = solver  # only once set up: a failed setup is retried next time
        else:
            self.solver.update(Px=self.P.data(Pvals), Ax=Ax, q=q, l=l, u=u)
            # Every QP starts from the configured rho: OSQP keeps the rho it
            # adapted to in the last solve (a refinement can leave it far off),
            # and a stale rho cost the descent at idle up to 2000 more iterations.
            # Resetting it refactors the KKT matrix (66 us of a 0.5 ms QP), so it
            # is done only when some solve since the last reset moved it.
            if self._rho_moved or self._fresh:
                self.solver.update_settings(rho=self.settings.get("rho", OSQP_DEFAULT_RHO))
                self._rho_moved = False
        if self._fresh:  # as at set-up: zero duals
            self._fresh = False
            self.y = np.zeros(len(l))

    def _polished(self, res, l, u) -> bool:
        """Whether OSQP's polish succeeded and its answer is a certified optimum."""
        return (int(res.info.status_polish) == 1 and res.x is not None
                and is_kkt_point(self._A_now @ res.x, res.y, l, u))

    def _answer(self, res, iters, usable):
        """(z, status, iters) of a finished solve; z None unless OSQP's status is usable
        and its answer finite (the duals are kept for the next warm start)."""
        status = str(res.info.status)
        # "solved inaccurate": the iteration limit came first but the residuals meet
        # ten times the tolerance (1e-4 at the finest); a usable plan, reported as such.
        if status not in usable or res.x is None or not np.all(np.isfinite(res.x)):
            self.y = None
            return None, status, iters
        self.y = res.y.copy()
        return res.x.copy(), status, iters


class Pattern:
    """A sparse matrix with a fixed pattern given as blocks of (row, col) triplets.

    Values are supplied per update as one concatenated vector in the order the
    blocks were added; they are permuted into CSC order once per update.
    """

    def __init__(self, shape):
        self.shape = shape
        self._rows, self._cols = [], []

    def add(self, rows, cols):
        """A block of entries at the given rows and columns (any shape, raveled)."""
        self._rows.append(np.asarray(rows, dtype=np.int64).ravel())
        self._cols.append(np.asarray(cols, dtype=np.int64).ravel())

    def add_dense(self, r0, c0, nr, nc):
        """A dense nr x nc block at (r0, c0); its values come row-major."""
        rr, cc = np.meshgrid(np.arange(nr), np.arange(nc), indexing="ij")
        self.add(r0 + rr, c0 + cc)

    def freeze(self):
        """Fix the pattern: the CSC order of the entries; duplicates are refused."""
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
        """The values (in the order the blocks were added) in CSC order."""
        return np.asarray(values, dtype=float)[self.order]

    def csc(self, values):
        """The matrix with these values (in the order added), as scipy CSC."""
        return sp.csc_matrix((self.data(values), self.indices, self.indptr), shape=self.shape)

    def dense(self, values):
        """The matrix as a dense array (values in the order added)."""
        M = np.zeros(self.shape)
        M[self.rows, self.cols] = values
        return M


def is_kkt_point(Az, y, l, u, tol=1e-6):
    """Whether OSQP's (z, y) is a certified optimum of its QP (given P z + q + A'y = 0).

    Polishing solves the stationarity equations of the active set it guessed
    exactly; the point is then optimal if it is primal feasible and every multiplier
    has the sign of the bound its row holds (y > 0 only at u, y < 0 only at l).
    ``Az`` is A z; tolerances are relative to the row values.
    """
    if Az is None or y is None:
        return False
    slack = tol * np.maximum(1.0, np.abs(Az))
    if np.any(Az < l - slack) or np.any(Az > u + slack):
        return False
    y_tol = 1e-9 * max(1.0, float(np.max(np.abs(y), initial=0.0)))
    return not (np.any((y > y_tol) & (Az < u - slack))
                or np.any((y < -y_tol) & (Az > l + slack)))


class ScreenedStateRows:
    """Lazy soft state-bound rows: only rows near their bound are handed to OSQP.

    The dense state-bound rows almost never bind (vt 10..76 m/s, h 0..4000 m), yet
    they slow ADMM by an order of magnitude.  A row whose reference prediction is
    more than ``margin`` typical deviations inside its bound is relaxed to +-inf
    (OSQP then treats it as loose); after the solve every relaxed row is checked at
    the solution, and any that is violated is switched back on and the QP solved
    again.  A solution of the relaxed QP that satisfies every relaxed row is optimal
    for the full QP, so the answer is the full QP's.
    """

    def __init__(self, margin, max_rounds=4):
        self.margin = margin
        self.max_rounds = max_rounds

    def near(self, lo, hi):
        """Rows whose bound is within the margin of the reference (row value 0)."""
        return (lo > -self.margin) | (hi < self.margin)

    @staticmethod
    def violated(v, lo, hi):
        """Rows whose value at a solution breaks their bound."""
        return (v < lo - 1e-6) | (v > hi + 1e-6)

    def solve(self, form, Pvals, q, Avals, l, u, r0, n_rows, row_values, z_warm,
              keep=None, iters0=0):
        """``row_values(z)`` gives A[r0:r0+n_rows] @ z; returns (z, status, iters)."""
        lo, hi = l[r0:r0 + n_rows], u[r0:r0 + n_rows]
        # At the warm start (z = 0) the row value is 0: lo <= 0 <= hi when feasible.
        keep = self.near(lo, hi) if keep is None else keep
        total = iters0
        for _ in range(self.max_rounds):
            l2, u2 = l.copy(), u.copy()
            l2[r0:r0 + n_rows] = np.where(keep, lo, -np.inf)
            u2[r0:r0 + n_rows] = np.where(keep, hi, np.inf)
            z, status, iters = form._solve(Pvals, q, Avals, l2, u2, z_warm)
            total += iters
            if z is None:
                return z, status, total
            bad = ~keep & self.violated(row_values(z), lo, hi)
            if not bad.any():
                return z, status, total
            keep |= bad
        z, status, iters = form._solve(Pvals, q, Avals, l, u, z_warm)
        return z, status, total + iters
