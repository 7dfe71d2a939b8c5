"""Headless mission runs: real JSBSim c172p, real INL-MPC, real OSQP.

Each mission flies ONCE per test session (module-scoped fixtures); the tests assert the
missions issue's criteria from the flight log it leaves. The criteria are floors a
straightforward implementation beat, not goals.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from autopilot.flight import fly
from autopilot.flightlog import read_log
from autopilot.mission import load_mission

pytestmark = pytest.mark.slow

MISSIONS = Path(__file__).resolve().parent.parent / "missions"
G_MPS2 = 9.80665  # standard gravity (missions issue, turn criterion)


class Flown:
    """One flown mission: its log columns, summary and mission."""

    def __init__(self, name, out_dir):
        self.mission = load_mission(MISSIONS / f"{name}.yaml")
        self.result = fly(self.mission, out_dir)
        self.dir = Path(out_dir)
        self.log = read_log(self.dir / "flight.csv")
        self.summary = json.loads((self.dir / "summary.json").read_text())

    def __getitem__(self, col):
        return self.log[col]

    @property
    def t(self):
        return self.log["t_s"]


def _fly(tmp_path_factory, name):
    return Flown(name, tmp_path_factory.mktemp(name) / "run")


@pytest.fixture(scope="module")
def climb(tmp_path_factory):
    return _fly(tmp_path_factory, "climb")


@pytest.fixture(scope="module")
def heading(tmp_path_factory):
    return _fly(tmp_path_factory, "heading")


@pytest.fixture(scope="module")
def turn(tmp_path_factory):
    return _fly(tmp_path_factory, "turn")


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    return _fly(tmp_path_factory, "tour")


def _wrap_deg(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def _first_time_in_band_for_good(t, err, tol):
    """Earliest t after which |err| <= tol holds to the end (inf if never)."""
    outside = np.nonzero(np.abs(err) > tol)[0]
    if outside.size == 0:
        return float(t[0])
    k = outside[-1] + 1
    return float(t[k]) if k < t.size else math.inf


# -- the climb ---------------------------------------------------------------------------

def test_climb_runs_the_whole_300_s(climb):
    assert climb.result.status == "complete"
    assert climb.t[0] == 0.0 and climb.t[-1] == pytest.approx(299.5)
    assert climb.summary["complete"] is True


def test_climb_reaches_1500_m_within_120_s_and_holds_3_m(climb):
    h = climb["h_m"]
    reached = np.nonzero(h >= 1500.0)[0]
    assert reached.size, f"never reached 1500 m (max {h.max():.2f} m)"
    t_reach = climb.t[reached[0]]
    assert t_reach <= 120.0
    late = climb.t >= t_reach + 30.0
    assert np.max(np.abs(h[late] - 1500.0)) <= 3.0


def test_climb_overshoot_at_most_5_m(climb):
    assert np.max(climb["h_m"]) - 1500.0 <= 5.0
    assert climb.summary["legs"][0]["states"]["h_m"]["overshoot"] <= 5.0


def test_climb_holds_speed_sideslip_bank_heading(climb):
    assert np.max(np.abs(climb["vt_mps"] - 45.0)) <= 1.5
    assert np.max(np.abs(climb["beta_deg"])) <= 0.5
    assert np.max(np.abs(climb["phi_deg"])) <= 2.0
    assert np.max(np.abs(_wrap_deg(climb["psi_deg"] - 0.0))) <= 1.0


# -- the heading change ------------------------------------------------------------------

def test_heading_within_1_deg_of_90_by_30_s_to_the_end(heading):
    err = _wrap_deg(heading["psi_deg"] - 90.0)
    assert _first_time_in_band_for_good(heading.t, err, 1.0) <= 30.0
    assert heading.t[-1] == pytest.approx(119.5)


def test_heading_overshoot_at_most_2_deg(heading):
    err = _wrap_deg(heading["psi_deg"] - 90.0)
    assert np.max(err) <= 2.0


def test_heading_holds_altitude_speed_sideslip(heading):
    assert np.max(np.abs(heading["h_m"] - 1000.0)) <= 10.0
    assert np.max(np.abs(heading["vt_mps"] - 45.0)) <= 1.0
    assert np.max(np.abs(heading["beta_deg"])) <= 1.0


# -- the coordinated turn ----------------------------------------------------------------

def test_turn_bank_within_1_deg_of_15_by_15_s_to_the_end(turn):
    assert _first_time_in_band_for_good(turn.t, turn["phi_deg"] - 15.0, 1.0) <= 15.0
    assert turn.t[-1] == pytest.approx(149.5)


def test_turn_holds_altitude_speed_sideslip(turn):
    assert np.max(np.abs(turn["h_m"] - 1000.0)) <= 3.0
    assert np.max(np.abs(turn["vt_mps"] - 45.0)) <= 1.0
    assert np.max(np.abs(turn["beta_deg"])) <= 0.5


def _fit_circle(x, y):
    """Least-squares circle (Kasa): x^2 + y^2 + D x + E y + F = 0."""
    a = np.column_stack([x, y, np.ones_like(x)])
    b = -(x ** 2 + y ** 2)
    (d, e, f), *_ = np.linalg.lstsq(a, b, rcond=None)
    xc, yc = -d / 2.0, -e / 2.0
    return xc, yc, math.sqrt(xc ** 2 + yc ** 2 - f)


def test_turn_is_more_than_a_full_circle_of_the_right_radius(turn):
    t_settle = _first_time_in_band_for_good(turn.t, turn["phi_deg"] - 15.0, 1.0)
    after = turn.t >= t_settle
    xn, ye = turn["xN_m"][after], turn["yE_m"][after]
    _, _, radius = _fit_circle(xn, ye)
    v = float(np.mean(turn["vt_mps"][after]))
    expected = v ** 2 / (G_MPS2 * math.tan(math.radians(15.0)))
    assert abs(radius - expected) / expected <= 0.05, (radius, expected)
    heading_turned = np.sum(np.abs(np.diff(np.unwrap(np.radians(turn["psi_deg"])))))
    assert math.degrees(heading_turned) > 360.0


# -- on all three paper maneuvers --------------------------------------------------------

@pytest.fixture(params=["climb", "heading", "turn"])
def paper_flight(request):
    return request.getfixturevalue(request.param)


def test_no_fallbacks_and_iterations_within_max_iter(paper_flight):
    f = paper_flight
    assert np.all(f["fallback"] == 0)
    assert np.max(f["mpc_iters"]) <= f.mission.settings.max_iter
    assert np.min(f["mpc_iters"]) >= 1
    assert set(f["qp_status"]) == {"solved"}


def test_inputs_inside_bounds_and_rate_bounds(paper_flight):
    f = paper_flight
    s = f.mission.settings
    u = np.column_stack([f[c] for c in ("thtl", "de_deg", "da_deg", "dr_deg")])
    assert np.all(u >= s.u_min - 1e-6) and np.all(u <= s.u_max + 1e-6)
    u_with_trim = np.vstack([f.summary["trim_controls"], u])
    rate = np.diff(u_with_trim, axis=0) / s.dt_s
    assert np.all(rate >= s.udot_min - 1e-6) and np.all(rate <= s.udot_max + 1e-6)
    assert f.summary["legs"][0]["bound_violations_total"] == 0


# -- the tour ----------------------------------------------------------------------------

def test_tour_every_leg_settles_and_legs_switch_in_order(tour):
    legs = tour.summary["legs"]
    assert [leg["name"] for leg in legs] == ["climb", "heading-change", "coordinated-turn",
                                             "level-off"]
    assert all(leg["settled"] is True and leg["ended_by"] == "settled" for leg in legs)
    assert tour.summary["status"] == "complete"
    seen = tour["leg"]
    assert np.all(np.diff(seen) >= 0)
    assert sorted(set(seen.astype(int))) == [0, 1, 2, 3]
    for a, b in zip(legs, legs[1:], strict=False):
        assert b["t_start_s"] == pytest.approx(a["t_end_s"])
