"""The dense active-set correction of a failed polish (autopilot.control.mpc.activeset).

Random strictly convex QPs with box and general rows, solved tightly by OSQP as the
reference; the correction starts from a wrong guess and must land on the optimum, or
give up (None), never return an uncertified point.
"""

import numpy as np
import osqp
import pytest
import scipy.sparse as sp

from autopilot.control.mpc import activeset
from autopilot.control.mpc.osqp_form import is_kkt_point


def random_qp(seed, n=8, m_general=6):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    P = M @ M.T + 0.5 * np.eye(n)
    q = 3.0 * rng.normal(size=n)
    A = np.vstack([np.eye(n), rng.normal(size=(m_general, n))])
    l = np.concatenate([np.full(n, -0.5), np.full(m_general, -np.inf)])
    u = np.concatenate([np.full(n, 0.5), rng.uniform(0.1, 1.0, m_general)])
    return P, q, A, l, u


def reference(P, q, A, l, u):
    s = osqp.OSQP()
    s.setup(sp.csc_matrix(np.triu(P)), q, sp.csc_matrix(A), l, u, verbose=False,
            eps_abs=1e-11, eps_rel=1e-11, max_iter=200000, polishing=True)
    res = s.solve(raise_error=False)
    assert str(res.info.status) == "solved"
    return res.x, res.y


@pytest.mark.parametrize("seed", range(6))
def test_a_wrong_guess_is_corrected_to_the_optimum(seed):
    P, q, A, l, u = random_qp(seed)
    z_ref, y_ref = reference(P, q, A, l, u)
    active = np.abs(y_ref) > 1e-8
    assert active.sum() >= 2          # the bounds bind: a guess can be wrong
    # the iterate of a coarse ADMM: the optimum's neighbourhood, one active row's
    # multiplier lost and one inactive row made to look active
    rng = np.random.default_rng(100 + seed)
    z0 = z_ref + 0.05 * rng.normal(size=len(z_ref))
    y0 = y_ref.copy()
    y0[np.flatnonzero(active)[0]] = 0.0
    inactive = np.flatnonzero(~active & np.isfinite(u))
    y0[inactive[0]] = 1.0
    out = activeset.polish(P, q, A, l, u, z0, y0, is_kkt_point)
    assert out is not None
    z, y = out
    assert np.max(np.abs(z - z_ref)) < 1e-7
    assert np.max(np.abs(y - y_ref)) < 1e-6 * max(1.0, np.max(np.abs(y_ref)))
    assert is_kkt_point(A @ z, y, l, u)


def test_a_degenerate_active_set_gives_up_or_certifies():
    """Two identical rows both binding (as a box row and a rate row fixing one input):
    the KKT matrix of that guess is singular; the answer is None or a certified point."""
    P, q, A, l, u = random_qp(3)
    A = np.vstack([A, A[:1]])                      # row 0 twice
    l, u = np.append(l, l[0]), np.append(u, u[0])
    z_ref, y_ref = reference(P, q, A, l, u)
    y0 = y_ref.copy()
    y0[0] = y0[-1] = -1.0 if z_ref[0] < 0 else 1.0   # both copies guessed active
    out = activeset.polish(P, q, A, l, u, z_ref, y0, is_kkt_point)
    if out is not None:
        z, y = out
        assert is_kkt_point(A @ z, y, l, u)
        assert np.max(np.abs(z - z_ref)) < 1e-6


def test_the_guess_is_osqps_rule_and_ignores_infinite_bounds():
    Az = np.array([0.0, 1.0, 0.5, 2.0])
    y = np.array([-0.1, 0.2, 0.0, 0.0])
    l = np.array([0.0, -np.inf, 0.0, 2.0])
    u = np.array([np.inf, 1.0, 1.0, 2.0])      # row 3 an equality, row 0 one-sided
    lower, upper, eq = activeset.guess(Az, y, l, u)
    assert eq.tolist() == [False, False, False, True]
    assert lower.tolist() == [True, False, False, True]
    assert upper.tolist() == [False, True, False, False]
