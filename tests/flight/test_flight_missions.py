"""Headless mission runs: real JSBSim c172p, real INL-MPC, real OSQP.

Each mission flies ONCE per test session (module-scoped fixtures); the tests assert the
missions' criteria from the flight log it leaves. The criteria are floors a
straightforward implementation beat, not goals.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from flown import Flown

from autopilot.analysis.settling import settled_from
from autopilot.core.states import wrap_180
from autopilot.flight import controller_for
from autopilot.mission import load_mission

pytestmark = pytest.mark.slow

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
G_MPS2 = 9.80665  # standard gravity (the turn criterion)


class PlanRecorder:
    """The controller, and every step's QP plan before the final clip to the bounds."""

    def __init__(self, inner):
        self.inner = inner
        self.steps = []   # (u_prev, plan (hp, 4)) per step

    def __getattr__(self, name):   # the rest of the Controller contract: the inner's
        return getattr(self.inner, name)

    def step(self, x, u_prev, target):
        u, diag = self.inner.step(x, u_prev, target)
        self.steps.append((np.array(u_prev, dtype=float), diag.u_plan))
        return u, diag


def _fly(tmp_path_factory, name):
    """The shipped mission ``name`` flown once, the QP's plans recorded (``.plans``)."""
    mission = load_mission(MISSIONS / f"{name}.yaml")
    plans = PlanRecorder(controller_for(mission))
    flown = Flown(mission, tmp_path_factory.mktemp(name) / "run", controller=plans)
    flown.plans = plans
    return flown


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


# -- the climb ---------------------------------------------------------------------------

def test_climb_runs_the_whole_300_s(climb):
    assert climb.result.status == "complete"
    assert climb.t[0] == 0.0 and climb.t[-1] == pytest.approx(299.5)
    assert climb.summary["complete"] is True


# Floors about 2x the measured figures (measured: docs/results.md's table), so that a
# real regression in controller quality fails here.

def test_climb_reaches_1500_m_within_90_s_and_holds_15_cm(climb):
    h = climb["h_m"]
    reached = np.nonzero(h >= 1500.0)[0]
    assert reached.size, f"never reached 1500 m (max {h.max():.2f} m)"
    t_reach = climb.t[reached[0]]
    assert t_reach <= 90.0                                     # measured 79.5 s
    late = climb.t >= t_reach + 30.0
    assert np.max(np.abs(h[late] - 1500.0)) <= 0.15            # measured 0.07 m


def test_climb_overshoot_at_most_4_m(climb):
    assert np.max(climb["h_m"]) - 1500.0 <= 4.0                # measured 2.07 m
    assert climb.summary["legs"][0]["states"]["h_m"]["overshoot"] <= 4.0


def test_climb_holds_speed_sideslip_bank_heading(climb):
    assert np.max(np.abs(climb["vt_mps"] - 45.0)) <= 1.4       # measured 0.70 m/s
    assert np.max(np.abs(climb["beta_deg"])) <= 0.07           # 0.033 deg
    assert np.max(np.abs(climb["phi_deg"])) <= 0.4             # 0.20 deg
    assert np.max(np.abs(wrap_180(climb["psi_deg"] - 0.0))) <= 0.12   # 0.059 deg


# -- the heading change ------------------------------------------------------------------

def test_heading_within_1_deg_of_90_by_20_s_to_the_end(heading):
    err = wrap_180(heading["psi_deg"] - 90.0)
    assert settled_from(heading.t, err, 1.0) <= 20.0   # measured 15.5 s
    assert heading.t[-1] == pytest.approx(119.5)


def test_heading_overshoot_at_most_2_deg(heading):
    err = wrap_180(heading["psi_deg"] - 90.0)
    assert np.max(err) <= 2.0                                   # measured 1.20 deg


def test_heading_holds_altitude_speed_sideslip(heading):
    assert np.max(np.abs(heading["h_m"] - 1000.0)) <= 6.0      # measured 2.82 m
    assert np.max(np.abs(heading["vt_mps"] - 45.0)) <= 0.2     # 0.09 m/s
    assert np.max(np.abs(heading["beta_deg"])) <= 0.15         # 0.07 deg


# -- the coordinated turn ----------------------------------------------------------------

def test_turn_bank_within_1_deg_of_15_by_6_s_to_the_end(turn):
    assert settled_from(turn.t, turn["phi_deg"] - 15.0, 1.0) <= 6.0  # 3.0 s
    assert turn.t[-1] == pytest.approx(149.5)


def test_turn_holds_altitude_speed_sideslip(turn):
    assert np.max(np.abs(turn["h_m"] - 1000.0)) <= 0.4         # measured 0.19 m
    assert np.max(np.abs(turn["vt_mps"] - 45.0)) <= 0.1        # 0.05 m/s
    assert np.max(np.abs(turn["beta_deg"])) <= 0.15            # 0.06 deg


def _fit_circle(x, y):
    """Least-squares circle (Kasa): x^2 + y^2 + D x + E y + F = 0."""
    a = np.column_stack([x, y, np.ones_like(x)])
    b = -(x ** 2 + y ** 2)
    (d, e, f), *_ = np.linalg.lstsq(a, b, rcond=None)
    xc, yc = -d / 2.0, -e / 2.0
    return xc, yc, math.sqrt(xc ** 2 + yc ** 2 - f)


def test_turn_is_more_than_a_full_circle_of_the_right_radius(turn):
    t_settle = settled_from(turn.t, turn["phi_deg"] - 15.0, 1.0)
    after = turn.t >= t_settle
    xn, ye = turn["xN_m"][after], turn["yE_m"][after]
    _, _, radius = _fit_circle(xn, ye)
    v = float(np.mean(turn["vt_mps"][after]))
    expected = v ** 2 / (G_MPS2 * math.tan(math.radians(15.0)))
    assert abs(radius - expected) / expected <= 0.025, (radius, expected)  # +1.3 %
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


def test_the_qp_plans_honour_the_bounds_and_rates(paper_flight):
    """Every step's whole plan, before the controller clips what it applies: a wrong
    box or rate row in the QP shows here (the applied controls are clipped anyway)."""
    f = paper_flight
    s = f.mission.settings
    rng, dt = s.u_max - s.u_min, s.dt_s
    assert len(f.plans.steps) == len(f.t)
    worst_box = worst_rate = 0.0
    for u_prev, plan in f.plans.steps:
        assert plan is not None
        u0 = np.clip(u_prev, s.u_min, s.u_max)
        du = np.diff(np.vstack([u0, plan]), axis=0) / dt
        worst_box = max(worst_box, np.max((plan - s.u_max) / rng),
                        np.max((s.u_min - plan) / rng))
        worst_rate = max(worst_rate, np.max((du - s.udot_max) / (s.udot_max - s.udot_min)),
                         np.max((s.udot_min - du) / (s.udot_max - s.udot_min)))
    assert worst_box <= 1e-4 and worst_rate <= 1e-4, (worst_box, worst_rate)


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
    # measured 78.0, 15.5, 3.5, 2.5 s after each leg starts
    for leg, floor in zip(legs, (100.0, 25.0, 7.0, 5.0), strict=True):
        assert leg["settled_at_s"] <= floor, (leg["name"], leg["settled_at_s"])
    assert tour.summary["status"] == "complete"
    seen = tour["leg"]
    assert np.all(np.diff(seen) >= 0)
    assert sorted(set(seen.astype(int))) == [0, 1, 2, 3]
    for a, b in zip(legs, legs[1:], strict=False):
        assert b["t_start_s"] == pytest.approx(a["t_end_s"])
