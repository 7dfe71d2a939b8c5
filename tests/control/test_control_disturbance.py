"""The disturbance observer's estimate is held within ``D_MAX`` (no flight).

A disturbance past those bounds is a model the aircraft no longer resembles, not a
loading: however large the innovations, every entry of ``d`` stays within its bound,
reaches it exactly when pushed past it, and comes back from it when the innovations
turn round.
"""

import math

import numpy as np
import pytest

from autopilot.core.states import NX, Q
from autopilot.estimation.disturbance import (
    D_MAX,
    DISTURBED,
    ND,
    DisturbanceObserver,
    disturbance_matrix,
)

DT = 0.5


def _innovation_for(d_step):
    """The one-period innovation a step ``d_step`` of the disturbances explains
    (dT on the disturbed rows: ``update``'s default Gamma)."""
    return disturbance_matrix(NX) @ np.asarray(d_step, dtype=float) * DT


def test_a_huge_innovation_drives_every_entry_to_its_bound_and_no_further():
    obs = DisturbanceObserver(DT, 5.0)
    push = 1e4 * D_MAX                       # ten thousand times each bound, per period
    for _ in range(5):
        assert obs.update(_innovation_for(push))
    assert np.array_equal(obs.d, D_MAX)
    for _ in range(5):
        obs.update(_innovation_for(-push))
    assert np.array_equal(obs.d, -D_MAX)


def test_one_entry_pushed_past_its_bound_leaves_the_others_free():
    obs = DisturbanceObserver(DT, 5.0)
    step = np.zeros(ND)
    k = DISTURBED.index(Q)                   # the pitch-rate row
    step[k] = 1e3 * D_MAX[k]
    step[0] = 0.1                            # vt: a tenth of a m/s^2, well inside 3
    for _ in range(40):
        obs.update(_innovation_for(step))
    assert obs.d[k] == D_MAX[k]
    # vt: a fraction g = 1 - exp(-dT / tau) of the step each period, uncut
    gain = 1.0 - math.exp(-DT / 5.0)
    assert obs.d[0] == pytest.approx(40 * gain * 0.1, rel=1e-9)
    assert np.all(np.abs(obs.d) <= D_MAX)

