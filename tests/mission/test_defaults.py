"""The defaults a mission written with set points only flies with.

The default bank limit (``sequencer.bank_limit``), the default weights of set points
without one (``DEFAULT_Q``), the throttle's least-thrust floor, and the paper's
settings as ``MPCSettings.paper()``.
"""

import math

import numpy as np
import pytest
import yaml

from autopilot.control.mpc.settings import DEFAULT_Q, MPCSettings
from autopilot.core.states import PHI, STATE_INDEX
from autopilot.mission import parse_mission
from autopilot.mission.targets import bank_limit, make_target
from autopilot.model import model_for

DOC = """
mission: m
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: change
    setpoints: {vt_mps: 45, psi_deg: 90, h_m: 1000}
    end: {duration_s: 60}
  - name: turn
    setpoints: {vt_mps: 45, phi_deg: 30, h_m: 1000}
    q: {phi_deg: 5}
    end: {duration_s: 60}
"""


def _mission(text=DOC, **controller):
    doc = yaml.safe_load(text)
    if controller:
        doc["controller"] = controller
    return parse_mission(doc, "m.yaml")


def _phi_bound(mission, leg):
    t = make_target(mission.legs[leg], np.zeros(12), mission.settings)
    lo = -np.inf if t.x_min is None else t.x_min[PHI]
    hi = np.inf if t.x_max is None else t.x_max[PHI]
    return math.degrees(lo), math.degrees(hi)


def test_a_heading_change_gets_the_25_deg_bank_limit_and_a_bank_leg_its_own_plus_5():
    m = _mission()
    assert _phi_bound(m, 0) == pytest.approx((-25.0, 25.0))
    assert _phi_bound(m, 1) == pytest.approx((-35.0, 35.0))   # |30| + 5


def test_the_bank_limit_yields_to_a_missions_own_bound_and_switches_off():
    own = DOC.replace("    end: {duration_s: 60}\n  - name: turn",
                      "    bounds: {states: {phi_deg: [-40, 40]}}\n"
                      "    end: {duration_s: 60}\n  - name: turn", 1)
    assert _phi_bound(_mission(own), 0) == pytest.approx((-40.0, 40.0))
    off = _mission(bank_limit_deg=0)
    assert bank_limit(off.legs[0], off.settings) is None
    assert _phi_bound(off, 0) == (-math.inf, math.inf)
    assert _phi_bound(_mission(bank_limit_deg=20), 0) == pytest.approx((-20.0, 20.0))


def test_set_points_without_a_weight_get_the_default_ones():
    m = _mission()
    # beta is held by default (coordinated flight), with its default weight
    assert m.legs[0].q == {n: DEFAULT_Q[n] for n in ("vt", "beta", "psi", "h")}
    # a partial q: the given weight kept, the others defaulted
    assert m.legs[1].q == {"vt": DEFAULT_Q["vt"], "beta": DEFAULT_Q["beta"], "phi": 5.0,
                           "h": DEFAULT_Q["h"]}
    t = make_target(m.legs[0], np.zeros(12), m.settings)
    assert t.q[STATE_INDEX["psi"]] == DEFAULT_Q["psi"]
    assert t.q[STATE_INDEX["beta"]] == DEFAULT_Q["beta"] and t.q[STATE_INDEX["phi"]] == 0.0


def test_the_least_thrust_throttle_is_where_the_windmilling_propeller_drags_most():
    model = model_for("c172p")
    assert model.least_thrust_throttle(45.0, 1000.0) == 0.0   # thrust rises from idle
    at55 = model.least_thrust_throttle(55.0, 1000.0)
    assert 0.1 <= at55 <= 0.25                                # measured 0.16
    x = np.zeros(12)
    x[0], x[11] = 55.0, 1000.0
    thrust = [model.propulsion(x, np.array([t, 0.0, 0.0, 0.0]))["thrust_n"]
              for t in (0.0, at55, min(at55 + 0.1, 1.0))]
    assert thrust[1] < thrust[0] and thrust[1] < thrust[2]


def test_the_paper_settings_differ_from_the_defaults_only_where_documented():
    paper, default = MPCSettings.paper(), MPCSettings()
    differ = {f for f in MPCSettings.field_names()
              if not np.array_equal(np.asarray(getattr(paper, f)),
                                    np.asarray(getattr(default, f)))}
    assert differ == {"tol", "x_typ", "r_default", "bank_limit_deg", "throttle_floor",
                      "air_data_gain", "speed_guard_mps", "offset_free"}
    assert paper.tol == 0.01 and paper.bank_limit_deg == 0 and paper.air_data_gain == 1
    assert default.offset_free and not paper.offset_free   # offset-free by default
    assert paper.x_typ[STATE_INDEX["h"]] == 100.0 and paper.x_typ[STATE_INDEX["vt"]] == 5.0
    assert np.all(paper.r_default == 0.1)


def test_a_leg_that_changes_speed_gets_a_soft_bound_past_its_set_point():
    """speed_guard_mps: the plan may not overshoot the new speed (first-mission.yaml's
    descent that speeds up overshot by 0.73 m/s without it)."""
    from autopilot.control.mpc.settings import MPCSettings
    from autopilot.mission import Sequencer

    doc = {"mission": "g", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "hold", "setpoints": {"vt_mps": 45.5}, "end": {"duration_s": 1}},
                    {"name": "faster", "setpoints": {"vt_mps": 50}, "end": {"duration_s": 1}},
                    {"name": "slower", "setpoints": {"vt_mps": 40}, "end": {"duration_s": 1}}]}
    m = parse_mission(doc, "g.yaml")
    seq, x = Sequencer(m), np.zeros(12)
    x[STATE_INDEX["vt"]], x[STATE_INDEX["h"]] = 45.0, 1000.0
    vt = STATE_INDEX["vt"]
    hold = seq.update(0.0, x) and seq.target
    # no guard for 0.5 m/s: the bound in force, the c172p's Vno at 1000 m (its soft
    # bound at the leg's altitudes, docs/aircraft.md "Speed limits"), under the mission's
    top = m.legs[0].speed_cap_mps
    assert top == 69.0 < m.settings.x_max[vt]
    assert hold.guard == () and hold.x_max[vt] == top
    seq.update(1.0, x)
    fast = seq.target
    assert fast.guard == (vt,) and fast.x_max[vt] == pytest.approx(50.2)
    assert fast.x_min[vt] == m.settings.x_min[vt]
    seq.update(2.0, x)                                   # 50 -> 40: from the set point
    slow = seq.target
    assert slow.x_min[vt] == pytest.approx(39.8) and slow.x_max[vt] == top
    assert MPCSettings.paper().speed_guard_mps == 0.0
