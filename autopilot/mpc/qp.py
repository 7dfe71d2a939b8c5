"""The condensed QP of SPEC sections 3-4 in OSQP's form, with a fixed sparsity pattern.

Decision variables are corrections to a reference plan, scaled by each input's
bound range, plus one slack per bounded state (in units of that state's typical
deviation):

    Uc = Uc_ref + S delta,       z = [delta (hc*m), s (nb)]

so that the warm start is delta = 0 and the Hessian is not dominated by the
units of the inputs (throttle 0..1 against surfaces in degrees).  The state
bounds are soft (rows scaled by the typical deviation):

    (X_k,b - x_min_b) / x_typ_b + s_b >= 0,   (X_k,b - x_max_b) / x_typ_b - s_b <= 0,
    s_b >= 0, with cost  w_s (s_b^2 + s_b).

The rows' and the Hessian's sparsity pattern depend only on (hp, hc, m, number of
bounded states), so one OSQP instance is set up per shape and updated in place.
"""

import numpy as np
import osqp
import scipy.sparse as sp


def control_horizon_map(hp, hc, m):
    """T of eq. 37-40 as an index map: plan stage k uses free block min(k, hc-1)."""
    return np.minimum(np.arange(hp), hc - 1)


def rate_matrix(hc, m):
    """E of SPEC sec. 3 restricted to the control horizon: (hc*m, hc*m) bidiagonal."""
    nc = hc * m
    return np.eye(nc) - np.eye(nc, k=-m)


class CondensedQP:
    """One OSQP problem for a fixed shape, rebuilt numerically each iteration.

    Parameters
    ----------
    hp, hc, m : int
        Prediction horizon, control horizon, number of inputs.
    nb : int
        Number of bounded states (rows of soft state constraints per stage x 2).
    osqp_settings : dict
        Passed to ``OSQP.setup``.
    """

    def __init__(self, hp, hc, m, nb, osqp_settings):
        self.hp, self.hc, self.m, self.nb = hp, hc, m, nb
        self.nc = hc * m
        self.nz = self.nc + nb
        nc, nz = self.nc, self.nz
        # Row blocks: box (nc), rate (nc), state lower (hp*nb), state upper (hp*nb),
        # slack >= 0 (nb).
        self.n_rows = 2 * nc + 2 * hp * nb + nb
        mask = np.zeros((self.n_rows, nz), dtype=bool)
        mask[:nc, :nc] = np.eye(nc, dtype=bool)
        mask[nc:2 * nc, :nc] = rate_matrix(hc, m) != 0
        r0 = 2 * nc
        if nb:
            mask[r0:r0 + 2 * hp * nb, :nc] = True
            stage_slack = np.tile(np.eye(nb, dtype=bool), (hp, 1))
            mask[r0:r0 + hp * nb, nc:] = stage_slack
            mask[r0 + hp * nb:r0 + 2 * hp * nb, nc:] = stage_slack
            mask[r0 + 2 * hp * nb:, nc:] = np.eye(nb, dtype=bool)
        self._a_mask_f = mask.flatten(order="F")
        self._p_mask_f = np.triu(np.ones((nz, nz), dtype=bool)).flatten(order="F")
        self.A = np.zeros((self.n_rows, nz))
        self.A[:nc, :nc] = np.eye(nc)
        self.A[nc:2 * nc, :nc] = rate_matrix(hc, m)
        if nb:
            self.A[r0:r0 + hp * nb, nc:] = np.tile(np.eye(nb), (hp, 1))
            self.A[r0 + hp * nb:r0 + 2 * hp * nb, nc:] = -np.tile(np.eye(nb), (hp, 1))
            self.A[r0 + 2 * hp * nb:, nc:] = np.eye(nb)
        self._mask = mask
        self.settings = dict(osqp_settings)
        self.solver = None
        self.y = None

    @staticmethod
    def _csc(data, mask_f, shape):
        """CSC matrix of the pattern ``mask_f`` (column-major flat) holding ``data``.

        Built from the pattern directly so explicit zeros stay stored: OSQP's
        in-place updates need the pattern fixed at setup.
        """
        mask = mask_f.reshape(shape, order="F")
        indptr = np.concatenate(([0], np.cumsum(mask.sum(axis=0))))
        indices = np.nonzero(mask.T)[1]  # row indices, column by column
        return sp.csc_matrix((data, indices, indptr), shape=shape)

    def solve(self, Phess, q, A_state, l, u, warm_x=None):
        """Solve min 1/2 z'Pz + q'z s.t. l <= A z <= u; A's state rows given.

        Parameters
        ----------
        Phess : (nz, nz) array
            Full symmetric Hessian (only its upper triangle is passed to OSQP).
        q : (nz,) array
        A_state : (2*hp*nb, nc) array
            The dense state-constraint rows (lower block then upper block).
        l, u : (n_rows,) arrays
        warm_x : (nz,) array or None

        Returns
        -------
        z : (nz,) array or None
            Solution, or None when OSQP did not return "solved".
        status : str
        iters : int
        """
        nc, nb, hp = self.nc, self.nb, self.hp
        if nb:
            self.A[2 * nc:2 * nc + 2 * hp * nb, :nc] = A_state
        Px = Phess.flatten(order="F")[self._p_mask_f]
        Ax = self.A.flatten(order="F")[self._a_mask_f]
        if self.solver is None:
            P_csc = self._csc(Px, self._p_mask_f, (self.nz, self.nz))
            A_csc = self._csc(Ax, self._a_mask_f, self.A.shape)
            self.solver = osqp.OSQP()
            self.solver.setup(P_csc, q, A_csc, l, u, **self.settings)
        else:
            self.solver.update(Px=Px, Ax=Ax, q=q, l=l, u=u)
        if warm_x is not None:
            self.solver.warm_start(x=warm_x, y=self.y)
        try:
            res = self.solver.solve(raise_error=False)
        except Exception as exc:  # OSQP raising on a bad problem: a fallback, not a crash
            return None, f"error: {exc}", 0
        status = str(res.info.status)
        iters = int(res.info.iter)
        if status != "solved" or res.x is None or not np.all(np.isfinite(res.x)):
            self.y = None
            return None, status, iters
        self.y = res.y.copy()
        return res.x.copy(), status, iters
