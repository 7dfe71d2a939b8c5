"""Rollout, linearization along a trajectory, exact ZOH discretization, stacking.

SPEC section 2 (paper Sec. 3, eqs. 14-16 and A.1-A.3).  Shapes: hp stages,
n states, m inputs.  ``X`` holds x^0 .. x^hp (hp+1 rows); ``U`` holds
u^1 .. u^hp, where u^(k+1) acts on interval k (from x^k to x^(k+1)).
"""

import numpy as np


def rk4_rollout(f, x0, U, dt, substeps, F_out=None):
    """Integrate ``x' = f(x, u)`` with RK4 under a piecewise-constant plan.

    The generic rollout for a model without its own compiled ``rollout``
    (``C172Model.rollout`` is the same arithmetic, compiled).

    Parameters
    ----------
    f : callable
        ``f(x, u) -> x_dot`` on a single point (1-D arrays); called
        ``4 * substeps * len(U)`` times, sequentially.
    x0 : (n,) array
        Initial state.
    U : (hp, m) array
        Plan; row k is held over interval k.
    dt : float
        Interval length, s.
    substeps : int
        RK4 steps per interval (h = dt / substeps).
    F_out : (hp, n) array, optional
        Filled with f(x^k, u^(k+1)), the first RK4 stage of each interval: the
        linearization's affine term needs exactly these (SPEC sec. 2).

    Returns
    -------
    X : (hp+1, n) array
        x^0 .. x^hp.
    """
    hp = len(U)
    X = np.empty((hp + 1, len(x0)))
    X[0] = x0
    h = dt / substeps
    x = np.asarray(x0, dtype=float)
    for k in range(hp):
        u = U[k]
        for j in range(substeps):
            k1 = np.asarray(f(x, u), dtype=float)
            if j == 0 and F_out is not None:
                F_out[k] = k1
            k2 = np.asarray(f(x + 0.5 * h * k1, u), dtype=float)
            k3 = np.asarray(f(x + 0.5 * h * k2, u), dtype=float)
            k4 = np.asarray(f(x + h * k3, u), dtype=float)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        X[k + 1] = x
    return X


def affine_terms(f_batch, A, B, X, U, F=None):
    """d^k = f(x^k, u^(k+1)) - A^k x^k - B^k u^(k+1) for all stages (SPEC sec. 2).

    ``F``, when given, holds f(x^k, u^(k+1)) already (from the rollout).
    """
    if F is None:
        F = f_batch(X, U)
    return F - np.einsum("kij,kj->ki", A, X) - np.einsum("kij,kj->ki", B, U)


#: Taylor degree of the scaled ZOH series; with ||A h||_1 <= 1/2 the truncation is
#: below (1/2)^(K+1) / (K+1)! ~ 2e-14 for K = 12.
_ZOH_TAYLOR_DEGREE = 12


def discretize(A, B, dt):
    """Exact zero-order-hold discretization of every stage at once (eqs. 14-15).

    At = expm(A dt) and Gt = integral_0^dt expm(A s) ds are the top blocks of
    expm([[A, I], [0, 0]] dt) (SPEC sec. 2); Bt = Gt B.  They are computed for all
    stages together by scaling and squaring on the n x n blocks: a Taylor series of
    Gt(h) for h = dt / 2^s small enough that ||A h||_1 <= 1/2, then s doublings
    Gt(2h) = (I + At(h)) Gt(h), At(2h) = At(h)^2.  This is the same matrix
    exponential as the augmented form (a test checks it against scipy's expm to
    1e-12), but batched numpy matmuls over the stages make it ~100x faster than
    scipy.linalg.expm on a stack of 2n x 2n matrices.

    Parameters
    ----------
    A : (hp, n, n) array
    B : (hp, n, m) array
    dt : float

    Returns
    -------
    At : (hp, n, n) array
    Bt : (hp, n, m) array
    Gt : (hp, n, n) array
    """
    A = np.asarray(A, dtype=float)
    hp, n, _ = A.shape
    norm = float(np.max(np.abs(A).sum(axis=1))) * dt  # max 1-norm over the stages
    s = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    h = dt / 2.0**s
    Ah = A * h
    eye = np.eye(n)
    K = _ZOH_TAYLOR_DEGREE
    # Horner: Sigma = sum_{k=0..K} (A h)^k / (k+1)!, so Gt(h) = h Sigma, At(h) = I + A h Sigma.
    inv_fact = 1.0 / np.cumprod(np.arange(1, K + 2, dtype=float))  # 1/1!, 1/2!, ..., 1/(K+1)!
    Sig = np.broadcast_to(eye * inv_fact[K], (hp, n, n)).copy()
    for k in range(K - 1, -1, -1):
        Sig = Ah @ Sig
        Sig += eye * inv_fact[k]
    Gt = Sig * h
    At = eye + Ah @ Sig
    for _ in range(s):
        Gt = Gt + At @ Gt
        At = At @ At
    Bt = Gt @ B
    return At, Bt, Gt


def discretize_reference(A, B, dt):
    """Eqs. 14-15 by the definition: scipy's expm of [[A, I], [0, 0]] dt, stage by stage."""
    from scipy.linalg import expm  # only the reference needs it (and it costs 0.16 s)

    hp, n, _ = A.shape
    At, Gt = np.empty_like(A), np.empty_like(A)
    for k in range(hp):
        M = np.zeros((2 * n, 2 * n))
        M[:n, :n] = A[k] * dt
        M[:n, n:] = np.eye(n) * dt
        E = expm(M)
        At[k], Gt[k] = E[:n, :n], E[:n, n:]
    return At, Gt @ B, Gt


def free_response(At, Gt, D, x0, Bt=None, U=None):
    """P x0 + Hg D (+ Hu U) without forming P, Hg or Hu: stepping the stages.

    With ``Bt`` and ``U`` it is the whole linear prediction of eq. 16 under the plan
    U; without, the response to U = 0.  Returns the (hp, n) stack x^1 .. x^hp.
    """
    hp, n, _ = At.shape
    W = np.empty((hp, n))
    c = np.einsum("kij,kj->ki", Gt, D)
    if Bt is not None:
        c += np.einsum("kij,kj->ki", Bt, U)
    w = x0
    for k in range(hp):
        w = At[k] @ w + c[k]
        W[k] = w
    return W


def input_response(At, Bt):
    """Hu as a block array: ``Hu[i, j]`` is the (n, m) block mapping u^(j+1) to x^(i+1).

    Hu block (i, j), j <= i: At^i .. At^(j+1) Bt^j; zero above the diagonal
    (eq. A.2).  Built row by row, each row one batched product over its blocks.

    Returns
    -------
    Hu : (hp, hp, n, m) array
    """
    hp, n, m = Bt.shape
    Hu = np.zeros((hp, hp, n, m))
    Hu[0, 0] = Bt[0]
    for i in range(1, hp):
        Hu[i, :i] = At[i] @ Hu[i - 1, :i]
        Hu[i, i] = Bt[i]
    return Hu


def prediction_matrices(At, Bt, Gt):
    """The paper's stacked prediction matrices X = P x0 + Hu U + Hg D (eq. 16, A.1-A.3).

    Returns
    -------
    P : (hp*n, n) array
    Hu : (hp*n, hp*m) array
    Hg : (hp*n, hp*n) array
    """
    hp, n, m = Bt.shape
    P = np.empty((hp, n, n))
    acc = np.eye(n)
    for k in range(hp):
        acc = At[k] @ acc
        P[k] = acc
    Hu = input_response(At, Bt)
    Hg = input_response(At, Gt)
    return (P.reshape(hp * n, n),
            Hu.transpose(0, 2, 1, 3).reshape(hp * n, hp * m),
            Hg.transpose(0, 2, 1, 3).reshape(hp * n, hp * n))
