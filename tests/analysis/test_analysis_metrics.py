"""Every leg's control effort and rates count its first step (``analysis.metrics``).

A real two-leg flight (level at 45 m/s, then a speed-up to 50 m/s): each leg's
``control_effort`` is sum |du| over its rows with the first du taken from the row
before the leg (the last row of the leg before; the trim's controls for the first
leg), and ``max_abs_rate`` is max |du| / dT over the same steps, both by hand from
``flight.csv`` (to its cells' 9 digits).  The speed-up's first step moves the
throttle, so a leg whose first step were dropped would be seen.
"""

import copy

import numpy as np
import pytest
from flown import Flown

from autopilot.mission import parse_mission
from autopilot.record.columns import INPUT_COLUMNS

MISSION = {"mission": "two-legs", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "hold", "setpoints": {"vt_mps": 45, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": 10}},
                    {"name": "faster", "setpoints": {"vt_mps": 50, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": 20}}]}


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    base = tmp_path_factory.mktemp("metrics")
    return Flown(parse_mission(copy.deepcopy(MISSION), "two-legs"), base / "run", plots=False)


def _steps(flown, leg):
    """du of each of the leg's rows, from the row before it (the trim before row 0)."""
    u = np.column_stack([flown.log[c] for c in INPUT_COLUMNS])
    rows = np.flatnonzero(flown.log["leg"] == leg)
    before = u[rows[0] - 1] if rows[0] > 0 else np.asarray(flown.summary["trim_controls"])
    return np.diff(np.vstack([before, u[rows]]), axis=0)


@pytest.mark.parametrize("leg", [0, 1])
def test_each_legs_effort_and_rates_count_its_first_step(flown, leg):
    du = _steps(flown, leg)
    dt = flown.mission.settings.dt_s
    rec = flown.summary["legs"][leg]
    for j, col in enumerate(INPUT_COLUMNS):
        assert rec["control_effort"][col] == pytest.approx(np.sum(np.abs(du[:, j])),
                                                           rel=1e-6, abs=1e-8), col
        assert rec["max_abs_rate"][col] == pytest.approx(np.max(np.abs(du[:, j])) / dt,
                                                         rel=1e-6, abs=1e-8), col


def test_the_second_legs_first_step_is_a_real_part_of_its_effort(flown):
    """The step onto the new speed opens the throttle at once: that one du is a
    measurable share of the leg's throttle effort (measured: the 0.1 a rate
    limit allows in a step, of 1.14 over the leg)."""
    du = _steps(flown, 1)
    effort = flown.summary["legs"][1]["control_effort"]["thtl"]
    assert abs(du[0, 0]) > 0.02 * effort
    assert effort - np.sum(np.abs(du[1:, 0])) == pytest.approx(abs(du[0, 0]), rel=1e-5)
