"""Compiled loops of the linearization and condensing (numba, cached like the model's).

These are the sequential parts of a step on tiny arrays: stepping the linear
prediction stage by stage, building the condensed input response row block by row
block, and the box/rate rows of the inputs.  In numpy each is a Python loop over the
stages or tens of calls on vectors of 13..68 entries, where the per-call overhead
(1-3 us) is most of the cost; compiled they cost a few microseconds.  The batched,
BLAS-sized work (the matrix exponentials, the condensed Hessian) stays in numpy.
Measured in issue 13's note (``autopilot bench``, profile part).

Shapes follow ``autopilot.mpc.linearize``: hp stages, n states, m inputs.
"""

import numpy as np

from autopilot.model.jit import jit


@jit
def affine_terms(F, A, B, X, U):
    """d^k = f^k - A^k x^k - B^k u^(k+1) for every stage (SPEC sec. 2), (hp, n)."""
    hp, n, m = B.shape
    D = np.empty((hp, n))
    for k in range(hp):
        for i in range(n):
            acc = F[k, i]
            for j in range(n):
                acc -= A[k, i, j] * X[k, j]
            for j in range(m):
                acc -= B[k, i, j] * U[k, j]
            D[k, i] = acc
    return D


@jit
def free_response(At, Gt, D, x0, Bt, U, with_input):
    """x^(k+1) = At^k x^k + Gt^k d^k (+ Bt^k u^(k+1)), stepped from x0: (hp, n)."""
    hp, n, m = Bt.shape
    W = np.empty((hp, n))
    w = x0.copy()
    c = np.empty(n)
    for k in range(hp):
        for i in range(n):
            acc = 0.0
            for j in range(n):
                acc += At[k, i, j] * w[j] + Gt[k, i, j] * D[k, j]
            if with_input:
                for j in range(m):
                    acc += Bt[k, i, j] * U[k, j]
            c[i] = acc
        w[:] = c
        W[k] = c
    return W


@jit
def stage_response(At, Bt, hc):
    """The condensed input response G (hp, n, hc*m): x^(k+1) per unit of Uc.

    Column block j of row block k is the response of x^(k+1) to the control-horizon
    input j (eq. A.2 with T of eq. 37-40 folded in): Hu block (k, j) for j < hc - 1,
    and the sum of the blocks j >= hc - 1 for the last one, since every stage from
    hc - 1 on holds the last free input.  Both follow one recursion,
    G^k = At^k G^(k-1) + Bt^k in block min(k, hc - 1), where G^(k-1) is nonzero only
    in its first min(k, hc) blocks; exact zeros of At (the position columns) are
    skipped.
    """
    hp, n, m = Bt.shape
    G = np.zeros((hp, n, hc * m))
    for r in range(n):
        for c in range(m):
            G[0, r, c] = Bt[0, r, c]
    for k in range(1, hp):
        w = min(k, hc) * m
        for r in range(n):
            for j in range(n):
                a = At[k, r, j]
                if a != 0.0:
                    for c in range(w):
                        G[k, r, c] += a * G[k - 1, j, c]
        b = min(k, hc - 1) * m
        for r in range(n):
            for c in range(m):
                G[k, r, b + c] += Bt[k, r, c]
    return G


@jit
def input_rows(Uc_ref, u0, u_min, u_max, rate_min, rate_max, S):
    """du0 and the box and rate row bounds in delta (see ``qp._input_rows``).

    ``Uc_ref`` (hc*m,) the reference plan over the control horizon; ``rate_min``,
    ``rate_max`` (m,) the rate bounds times dT; ``S`` (hc*m,) the input scale.
    Returns (du0, box_l, box_u, rate_l, rate_u), each (hc*m,).
    """
    nc = Uc_ref.shape[0]
    m = u0.shape[0]
    du0 = np.empty(nc)
    box_l, box_u = np.empty(nc), np.empty(nc)
    rate_l, rate_u = np.empty(nc), np.empty(nc)
    for idx in range(nc):
        i = idx % m
        stage = idx // m
        prev = u0[i] if stage == 0 else Uc_ref[idx - m]
        du0[idx] = Uc_ref[idx] - prev
        lo, hi = u_min[i], u_max[i]
        tie = 1e-9 * max(1.0, abs(hi - lo))
        # a box bound the rate bounds cannot reach from u^0 by this stage is implied
        reach_hi = u0[i] + (stage + 1) * rate_max[i]
        reach_lo = u0[i] + (stage + 1) * rate_min[i]
        box_u[idx] = np.inf if reach_hi <= hi + tie else (hi - Uc_ref[idx]) / S[idx]
        box_l[idx] = -np.inf if reach_lo >= lo - tie else (lo - Uc_ref[idx]) / S[idx]
        # rates of an input whose box is narrower than one rate step are implied
        # (but the first stage's, from u^0)
        narrow = (hi - lo <= rate_max[i] + 1e-12) and (lo - hi >= rate_min[i] - 1e-12)
        if narrow and stage > 0:
            rate_l[idx], rate_u[idx] = -np.inf, np.inf
        else:
            rate_l[idx] = (rate_min[i] - du0[idx]) / S[idx]
            rate_u[idx] = (rate_max[i] - du0[idx]) / S[idx]
    return du0, box_l, box_u, rate_l, rate_u


@jit
def balance(M):
    """Osborne's balancing of a nonnegative matrix by powers of 2 (LAPACK gebal's rule).

    Returns d (n,) such that the off-diagonal row and column sums of D^-1 M D are
    within a factor 2 of each other wherever both are nonzero; rows or columns that
    are zero off the diagonal keep d = 1.  Powers of 2 make the similarity exact in
    floating point.
    """
    n = M.shape[0]
    d = np.ones(n)
    for _ in range(20):
        converged = True
        for i in range(n):
            c = 0.0
            r = 0.0
            for j in range(n):
                if j != i:
                    c += M[j, i] * d[i] / d[j]
                    r += M[i, j] * d[j] / d[i]
            if c == 0.0 or r == 0.0:
                continue
            total = c + r
            f = 1.0
            while c < r / 2.0:
                f *= 2.0
                c *= 2.0
                r /= 2.0
            while c >= r * 2.0:
                f /= 2.0
                c /= 2.0
                r *= 2.0
            if c + r < 0.95 * total:
                d[i] *= f
                converged = False
        if converged:
            break
    return d
