"""The course weight fades near a circle's centre (``RouteCost``, no flight).

On a circle the course error's weight is multiplied by (r / (0.5 R))^2 inside half
the radius, where the circle's direction is undefined at the centre, and by 1 from
there out and on every line.  The fade reaches the QP's weights (``outputs``) and the
line search's cost (``cost``); the cross-track weight never fades.
"""

import numpy as np
import pytest

from autopilot.control.mpc.pathcost import COURSE_FADE_RADIUS, RouteCost
from autopilot.core.states import PSI, VT, XN, YE
from autopilot.guidance.path import Path
from autopilot.guidance.primitives import Arc, Line

R = 600.0
#: distances from the centre, as fractions of R, and the fade each must get
FRACTIONS = np.array([0.0, 0.05, 0.1, 0.25, 0.4, 0.5, 0.75, 1.0, 1.5])


def _fade(frac):
    return np.minimum(1.0, frac / COURSE_FADE_RADIUS) ** 2


def _states(frac, psi=0.3):
    X = np.zeros((len(frac), 13))
    X[:, VT] = 45.0
    X[:, PSI] = psi
    X[:, XN] = 1000.0 + R * np.asarray(frac) * np.cos(0.7)      # about (1000, -200)
    X[:, YE] = -200.0 + R * np.asarray(frac) * np.sin(0.7)
    return X


def _circle_cost(X, w_stage=None):
    path = Path((Arc([1000.0, -200.0], R, 1),), None)
    return RouteCost(path, np.zeros(2), X[-1], [1.0, 2.0], [10.0, 0.087], 0.5,
                     w_stage=w_stage)


def test_the_fade_is_the_square_of_the_distance_over_half_the_radius():
    X = _states(FRACTIONS)
    rc = _circle_cost(X)
    _, _, fade, _ = rc.errors(X, jac=False)
    assert np.allclose(fade, _fade(FRACTIONS), rtol=1e-9, atol=1e-12)
    assert fade[2] == pytest.approx(0.04)          # a tenth of R: (0.1 / 0.5)^2
    assert np.all(fade[FRACTIONS >= COURSE_FADE_RADIUS] == 1.0)


def test_the_faded_weight_reaches_the_qp_and_the_line_search():
    X = _states(FRACTIONS)
    rc = _circle_cost(X)
    _, _, W = rc.outputs(X, X)
    assert np.allclose(W[:, 0], rc.w[0])                       # cross-track: never faded
    assert np.allclose(W[:, 1], rc.w[1] * _fade(FRACTIONS), rtol=1e-12)
    E, _, _, _ = rc.errors(X, jac=False)
    by_hand = np.sum(rc.w[0] * E[:, 0] ** 2 + rc.w[1] * _fade(FRACTIONS) * E[:, 1] ** 2)
    assert rc.cost(X) == pytest.approx(by_hand, rel=1e-12)
    # near the centre the course error is large (the circle's direction swings) and
    # its weight small: without the fade it would be the larger term
    near = FRACTIONS < 0.2
    assert np.sum(rc.w[1] * E[near, 1] ** 2) > 5.0 * np.sum(rc.w[1] * _fade(FRACTIONS[near])
                                                          * E[near, 1] ** 2)


def test_a_stage_factor_multiplies_the_faded_weight():
    X = _states(FRACTIONS)
    stage = np.linspace(1.0, 3.0, len(FRACTIONS))
    rc = _circle_cost(X, w_stage=stage)
    _, _, W = rc.outputs(X, X)
    assert np.allclose(W[:, 1], rc.w[1] * _fade(FRACTIONS) * stage, rtol=1e-12)


def test_a_line_never_fades():
    line = Line([0.0, 0.0], [4000.0, 0.0])
    X = _states(FRACTIONS)
    X[:, XN] = np.linspace(100.0, 3000.0, len(FRACTIONS))
    X[:, YE] = np.linspace(-5.0, 5.0, len(FRACTIONS))
    rc = RouteCost(Path((line,), line), np.zeros(2), X[0], [1.0, 2.0], [10.0, 0.087], 0.5)
    _, _, fade, _ = rc.errors(X, jac=False)
    assert np.all(fade == 1.0)
