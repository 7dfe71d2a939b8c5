"""The exact answer of a small QP from ADMM's active-set guess (a dense primal-dual step).

OSQP's ADMM identifies the active constraints long before it converges; its
polishing then solves the KKT system of that guess.  When the guess is wrong (a row
on the edge of activity, a multiplier of the wrong sign) the polish fails and the
refinement runs ADMM to a tighter tolerance, which with a soft state bound active
took up to 2400 iterations (``missions/envelope/turn-30.yaml``).  For the
condensed QP (73 variables) a few corrections of the guess are cheaper: solve the KKT
system of the guessed active set densely, then release the row whose multiplier has
the most wrong sign or add the row the solution violates most, one a round, until
the point is certified (feasible, every multiplier of its bound's sign:
``osqp_form.is_kkt_point``).  That is an active-set method (Nocedal and Wright, Numerical
Optimization, ch. 16) started from ADMM's guess instead of a feasible point; each
round is one dense solve of (n + active rows)^2, ~30-60 us here.

The QP is OSQP's: min 1/2 z'P z + q'z s.t. l <= A z <= u, with multipliers y of
the sign convention P z + q + A'y = 0 (y > 0 at u, y < 0 at l).
"""

import numpy as np

#: corrections of the active set tried before giving up (then OSQP refines)
MAX_ROUNDS = 12


def guess(Az, y, l, u):
    """OSQP's polishing guess: lower- and upper-active rows from an ADMM iterate."""
    eq = np.isfinite(l) & np.isfinite(u) & (u - l <= 1e-12 * np.maximum(1.0, np.abs(u)))
    lower = eq | (np.isfinite(l) & (Az - l < -y))
    upper = ~lower & np.isfinite(u) & (u - Az < y)
    return lower, upper, eq


def solve_active(P, q, A, l, u, lower, upper):
    """z, y of the QP with the rows ``lower`` held at l and ``upper`` at u, or None."""
    act = np.flatnonzero(lower | upper)
    n, k = len(q), len(act)
    K = np.zeros((n + k, n + k))
    K[:n, :n] = P
    Aa = A[act]
    K[:n, n:] = Aa.T
    K[n:, :n] = Aa
    rhs = np.concatenate([-q, np.where(upper[act], u[act], l[act])])
    try:
        sol = np.linalg.solve(K, rhs)
    except np.linalg.LinAlgError:   # a degenerate active set: two rows fix one input
        return None
    if not np.all(np.isfinite(sol)):
        return None
    y = np.zeros(len(l))
    y[act] = sol[n:]
    return sol[:n], y


def polish(P, q, A, l, u, z0, y0, certified, tol=1e-6):
    """The QP's optimum from an ADMM iterate (z0, y0), or None if not found quickly.

    Parameters
    ----------
    P : (n, n) array
        The full symmetric Hessian.
    q : (n,) array
    A : (m, n) array
    l, u : (m,) arrays
        Row bounds (+-inf for none).
    z0, y0 : arrays
        The iterate the active set is guessed from.
    certified : callable
        ``certified(Az, y, l, u)``: whether (z, y) is an optimum (``osqp_form.is_kkt_point``).

    Returns
    -------
    (z, y) or None
    """
    lower, upper, eq = guess(A @ z0, y0, l, u)
    for _ in range(MAX_ROUNDS):
        out = solve_active(P, q, A, l, u, lower, upper)
        if out is None:
            return None
        z, y = out
        Az = A @ z
        if certified(Az, y, l, u):
            return z, y
        # One change a round, the worst first: a multiplier of the wrong sign is
        # released, else the most violated row is added.  (Changing every row at
        # once, as the textbook method does, made the KKT matrix singular at the
        # degenerate corners these QPs have: two rows fixing one input.)
        scale = np.maximum(1.0, np.abs(Az))
        y_tol = 1e-9 * max(1.0, float(np.max(np.abs(y), initial=0.0)))
        wrong = np.where(~eq & lower, y, 0.0) - np.where(upper, y, 0.0)   # > 0: wrong
        free = ~(lower | upper)
        viol_lo = np.where(free, (l - Az) / scale, 0.0)
        viol_hi = np.where(free, (Az - u) / scale, 0.0)
        i = int(np.argmax(wrong))
        if wrong[i] > y_tol:
            lower[i] = upper[i] = False
            continue
        j_lo, j_hi = int(np.argmax(viol_lo)), int(np.argmax(viol_hi))
        if max(viol_lo[j_lo], viol_hi[j_hi]) <= tol:
            return None   # feasible with the right signs only within a tolerance
        if viol_lo[j_lo] >= viol_hi[j_hi]:
            lower[j_lo] = True
        else:
            upper[j_hi] = True
    return None
