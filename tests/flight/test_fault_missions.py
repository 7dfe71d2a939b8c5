"""The shipped fault missions (missions/faults/), flown with real JSBSim, INL-MPC, OSQP.

Each mission flies ONCE per test session (module fixtures); the tests assert the
fault floors (docs/faults.md) from the flight log and the summary it leaves.  The
sensor and solver faults are compared with the same flight without the fault (the
mission with its ``faults:`` list emptied, flown once).  Where the c172p cannot meet
a floor the best achieved replaces it, and the comment says why (docs/faults.md).
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from flown import Flown

from autopilot.analysis.settling import settled_from
from autopilot.core.states import wrap_180
from autopilot.mission import load_mission
from autopilot.mission.targets import BEST_GLIDE_RATIO, BEST_GLIDE_VT_MPS, JAM_BANK_LIMIT_DEG

pytestmark = pytest.mark.slow

FAULTS = Path(__file__).resolve().parents[2] / "missions" / "faults"
#: the c172p's CLmax angle of attack, 0.28 rad (docs/jsbsim-c172p.md, Aerodynamics,
#: the CLwbh table), and the margin below it the glide must keep
ALPHA_CLMAX_DEG = math.degrees(0.28)
STALL_MARGIN_DEG = 4.0


def _fly(tmp_path_factory, name, strip_faults=False):
    mission = load_mission(FAULTS / f"{name}.yaml")
    if strip_faults:
        mission = dataclasses.replace(mission, faults=())
    tag = name + ("-fault-free" if strip_faults else "")
    return Flown(mission, tmp_path_factory.mktemp(tag) / "run", plots=False)


@pytest.fixture(scope="module")
def engine(tmp_path_factory):
    return _fly(tmp_path_factory, "engine-out")


@pytest.fixture(scope="module")
def aileron(tmp_path_factory):
    return _fly(tmp_path_factory, "aileron-jam")


@pytest.fixture(scope="module")
def rudder(tmp_path_factory):
    return _fly(tmp_path_factory, "rudder-jam")


@pytest.fixture(scope="module")
def fault_free(tmp_path_factory):
    """vt-nan.yaml without its fault: the flight psi-freeze and solver share too."""
    return _fly(tmp_path_factory, "vt-nan", strip_faults=True)


@pytest.fixture(scope="module")
def vt_nan(tmp_path_factory):
    return _fly(tmp_path_factory, "vt-nan")


@pytest.fixture(scope="module")
def psi_freeze(tmp_path_factory):
    return _fly(tmp_path_factory, "psi-freeze")


@pytest.fixture(scope="module")
def solver(tmp_path_factory):
    return _fly(tmp_path_factory, "solver")


# -- engine out at 1500 m ------------------------------------------------------------------

def test_engine_failure_is_no_health_stop_and_every_step_is_logged(engine):
    assert engine.result.status == "complete" and engine.result.exit_code == 0
    assert engine.t[-1] == pytest.approx(159.5)
    t_fail = engine.mission.faults[0].at_s
    assert set(engine["fault"][engine.t < t_fail]) == {""}
    assert set(engine["fault"][engine.t >= t_fail]) == {"engine"}


def test_engine_failure_events_and_the_glide_target(engine):
    (start,), (told,), (target,) = (engine.events(k) for k in ("start", "announce",
                                                                "target"))
    assert start["t_s"] == 10.0 and told["t_s"] == 11.0 and target["t_s"] == 11.0
    assert told["reaction"] == ("model without engine thrust; throttle fixed at 0; "
                                "disturbances learnt again")
    glide = engine.summary["glide"]
    assert glide["from_s"] == 11.0 and glide["vt_mps"] == BEST_GLIDE_VT_MPS
    assert engine.summary["legs"][0]["target"] == "leg, then glide from 11 s"
    told_rows = engine.t >= 11.0
    assert np.all(engine["thtl"][told_rows] == 0.0)


def test_engine_out_glides_wings_level_on_the_heading(engine):
    after = engine.t >= engine.mission.faults[0].at_s
    psi_told = engine.summary["glide"]["psi_deg"]
    # floors about 2x the measured figures (python tools/fault_figures.py: 0.80 deg,
    # 0.31 deg, 0.004 m/s); the mission's floors are 5 deg, 3 deg and 3 m/s
    assert np.max(np.abs(engine["phi_deg"][after])) <= 1.7
    assert np.max(np.abs(wrap_180(engine["psi_deg"][after] - psi_told))) <= 0.6
    late = engine.t >= engine.mission.faults[0].at_s + 20.0
    assert np.max(np.abs(engine["vt_mps"][late] - BEST_GLIDE_VT_MPS)) <= 0.008
    assert np.max(engine["alpha_deg"][after]) <= ALPHA_CLMAX_DEG - STALL_MARGIN_DEG
    assert engine.summary["fallbacks"]["total"] == 0


def test_engine_out_glide_ratio_within_1_percent_of_the_c172ps(engine):
    glide = engine.t >= engine.mission.faults[0].at_s + 30.0  # after the transition
    xn, ye, h = (engine[c][glide] for c in ("xN_m", "yE_m", "h_m"))
    ratio = np.sum(np.hypot(np.diff(xn), np.diff(ye))) / (h[0] - h[-1])
    # measured -0.08 % (tools/fault_figures.py); the mission's floor is 10 %
    assert abs(ratio - BEST_GLIDE_RATIO) <= 0.01 * BEST_GLIDE_RATIO, ratio
    assert h[0] - h[-1] > 400.0  # it glided, it did not hold altitude


def test_engine_out_log_table_and_plots_score_the_glide(engine):
    """After the announcement (11 s) the log's set points are the glide's: vt 42 m/s,
    the heading held, the altitude free (blank).  The leg table scored the glide
    against 1500 m once (``h_m 589.09/-549.58``)."""
    import matplotlib.pyplot as plt

    from autopilot.analysis.criteria import judge
    from autopilot.apps.cli import results_table
    from autopilot.plots.run import load_run, run_figures

    told = engine.t >= 11.0
    assert np.all(engine["h_sp_m"][~told] == 1500.0) and np.all(np.isnan(engine["h_sp_m"][told]))
    assert np.all(engine["vt_sp_mps"][told] == BEST_GLIDE_VT_MPS)
    leg = engine.summary["legs"][0]
    assert leg["scored_from_s"] == 11.0 and leg["left_free"] == {"h_m": 11.0}
    assert set(leg["states"]) == {"vt_mps", "beta_deg", "phi_deg", "psi_deg"}
    vt = leg["states"]["vt_mps"]
    # measured: settled 2 s after the glide began, steady error -0.004 m/s, overshoot 0.37
    assert vt["setpoint"] == BEST_GLIDE_VT_MPS and abs(vt["steady_state_error"]) < 0.02
    line = results_table(engine.summary).splitlines()[2]
    assert "h_m free from 11 s" in line and "589" not in line
    checks = judge(engine.mission, engine.log).checks
    assert not any(c.what.startswith(("level", "climb")) for c in checks)  # h is free
    speed = next(c for c in checks if c.what == "speed overshoot")
    assert speed.measured < 0.75  # the 45 -> 42 m/s change of the glide target
    data, summary = load_run(engine.dir)
    figs = run_figures(data, summary)
    try:
        ax_h, ax_vt = figs["altitude_airspeed.png"].axes
        sp = [ln for ln in ax_h.get_lines() if ln.get_label().startswith("set point")]
        assert np.all(np.isnan(sp[0].get_ydata()[told]))
        sp = [ln for ln in ax_vt.get_lines() if ln.get_label().startswith("set point")]
        assert np.all(sp[0].get_ydata()[told] == BEST_GLIDE_VT_MPS)
    finally:
        for fig in figs.values():
            plt.close(fig)


# -- aileron jammed at +3 deg 5 s before a 90 deg heading change ---------------------------

def test_aileron_jam_is_logged_and_announced(aileron):
    jam = aileron.t >= 5.0
    assert np.all(aileron["da_deg"][jam] == 3.0)  # the surface, where it is stuck
    assert set(aileron["fault"][jam]) == {"jam:da_deg=3"}
    (told,) = aileron.events("announce")
    assert told["t_s"] == 6.0 and told["reaction"].startswith("da fixed at 3 in the plan")


def test_aileron_jam_heading_change_within_2_deg_by_60_s(aileron):
    leg = aileron.summary["legs"][1]
    sel = aileron.t >= leg["t_start_s"]
    err = wrap_180(aileron["psi_deg"][sel] - 90.0)
    # measured 33 s, 17.2 deg, 7.1 m (tools/fault_figures.py); floors: 90 s, 35, 30
    assert settled_from(aileron.t[sel], err, 2.0) - leg["t_start_s"] <= 60.0
    assert np.max(np.abs(aileron["phi_deg"])) <= 30.0
    assert np.max(np.abs(aileron["h_m"] - 1000.0)) <= 30.0
    assert aileron.summary["fallbacks"]["total"] == 0


def test_aileron_jam_rolls_with_the_rudders_sideslip(aileron):
    """The jam's trim (python tools/jam_trim.py): straight flight with da at +3 needs
    about -9 deg of rudder and -9.4 deg of sideslip; that is what flies it."""
    late = aileron.t >= aileron.t[-1] - 10.0
    assert np.mean(aileron["dr_deg"][late]) == pytest.approx(-9.1, abs=1.0)
    assert np.mean(aileron["beta_deg"][late]) == pytest.approx(-9.4, abs=1.0)


# -- rudder jammed at +5 deg, a 90 deg heading change -------------------------------------

def test_rudder_jam_heading_change_within_2_deg_by_60_s(rudder):
    leg = rudder.summary["legs"][1]
    sel = rudder.t >= leg["t_start_s"]
    err = wrap_180(rudder["psi_deg"][sel] - 90.0)
    # measured 46.5 s (tools/fault_figures.py); floor: 60 s
    assert settled_from(rudder.t[sel], err, 2.0) - leg["t_start_s"] <= 60.0
    assert np.all(rudder["dr_deg"][rudder.t >= 5.0] == 5.0)
    assert rudder.summary["fallbacks"]["total"] == 0


def test_rudder_jam_sideslip(rudder):
    """The mission's floor, |beta| <= 6 deg: measured 5.74.

    The jam alone leaves 5.2 deg of sideslip in straight flight and 5.7 deg in a
    steady right turn at the jam's 15 deg bank limit (model trims, python
    tools/jam_trim.py).  Free, the sideslip peaked at 6.4..6.7 deg (the roll into the
    turn without a rudder); the jam reaction bounds it at 5.2 + 0.5 deg
    (``autopilot.mission.targets.jam_sideslip_limit_deg``) and the turn takes the bank that
    holds that.
    """
    assert np.max(np.abs(rudder["beta_deg"])) <= 6.0
    assert np.max(np.abs(rudder["phi_deg"][rudder.t >= 6.0])) <= JAM_BANK_LIMIT_DEG + 0.5


# -- sensor faults: the same flight as without them ---------------------------------------

def _compare(flown, reference):
    assert flown.t.size == reference.t.size
    dh = np.max(np.abs(flown["h_m"] - reference["h_m"]))
    dpsi = np.max(np.abs(wrap_180(flown["psi_deg"] - reference["psi_deg"])))
    return dh, dpsi


def test_the_sensor_and_solver_missions_differ_only_in_their_fault():
    def flight(name):
        doc = yaml.safe_load((FAULTS / f"{name}.yaml").read_text())
        return {k: v for k, v in doc.items() if k not in ("mission", "description",
                                                          "faults")}
    assert flight("vt-nan") == flight("psi-freeze") == flight("solver")


def test_vt_nan_flies_on_the_prediction_as_without_the_fault(vt_nan, fault_free):
    dh, dpsi = _compare(vt_nan, fault_free)
    # measured 0.021 m and 0.0088 deg (tools/fault_figures.py); floors: 10 m, 3 deg
    assert dh <= 0.045 and dpsi <= 0.018
    flagged = vt_nan.t[vt_nan["sensor"] == "vt:nan"]
    np.testing.assert_allclose(flagged, np.arange(14.0, 19.0, 0.5))  # exactly the fault
    assert set(vt_nan["sensor"][(vt_nan.t < 14.0) | (vt_nan.t >= 19.0)]) == {""}
    assert vt_nan.summary["fallbacks"]["total"] == 0  # no fallback storm
    whats = [e["what"] for e in vt_nan.events("estimator")]
    assert whats[0] == "vt: nan; flown on the model's prediction"
    assert whats[1].startswith("vt: last flagged step (nan; 10 steps from 14 s)")


def test_psi_freeze_flies_on_the_prediction_as_without_the_fault(psi_freeze, fault_free):
    dh, dpsi = _compare(psi_freeze, fault_free)
    # measured 0.0026 m and 0.024 deg (tools/fault_figures.py); floors: 10 m, 3 deg
    assert dh <= 0.0055 and dpsi <= 0.05
    during = (psi_freeze.t >= 14.0) & (psi_freeze.t < 19.0)
    assert np.ptp(psi_freeze["psi_deg"][during]) > 20.0  # rolling out meanwhile
    flags = psi_freeze["sensor"]
    assert np.all(flags[(psi_freeze.t >= 14.5) & (psi_freeze.t < 19.0)] != "")
    assert set(flags[~during]) == {""}  # no flag outside the fault
    assert psi_freeze.summary["fallbacks"]["total"] == 0


def test_psi_freeze_matters_without_the_estimators_checks(tmp_path, fault_free):
    """The same flight with ``sensor_checks: false``: the frozen heading (63 deg while
    the aircraft rolls out onto 90) keeps the bank on, and the heading overshoots."""
    mission = load_mission(FAULTS / "psi-freeze.yaml",
                           controller_overrides={"sensor_checks": False})
    unchecked = Flown(mission, tmp_path / "run")
    _, dpsi = _compare(unchecked, fault_free)
    assert dpsi > 5.0
    assert np.max(unchecked["psi_deg"]) > 95.0


# -- the solver fails for 3 s -------------------------------------------------------------

def test_solver_fault_flags_fallbacks_on_its_steps_only(solver):
    during = (solver.t >= 14.0) & (solver.t < 17.0)
    assert np.all(solver["fallback"][during] == 1)
    assert np.all(solver["fallback"][~during] == 0)
    assert all(s.startswith("solver fault (injected)") for s in solver["qp_status"][during])
    assert solver.summary["fallbacks"] == {"total": 6, "during_solver_faults": 6,
                                           "outside_solver_faults": 0, "share": 0.05,
                                           "longest_run": 6}
    # the fault's last 3 steps are the safe attitude hold's (autopilot.flight.safehold)
    held = np.array([s.endswith("; safe attitude hold") for s in solver["qp_status"]])
    assert np.array_equal(solver.t[held], [15.5, 16.0, 16.5])
    # 6 in a row on 5 % of the steps: the most the verdict lets pass
    assert solver.result.status == "complete" and solver.summary["flown_as_asked"]


def test_solver_fault_back_to_normal_tracking_within_10_s(solver, fault_free):
    later = solver.t >= 17.0 + 10.0
    # measured 0.020 m and 0.073 deg (tools/fault_figures.py; the fault's last 3 steps
    # held wings level: 0.012 m and 0.0045 deg when the plan was replayed through all
    # 6); floors: 1 m, 0.5 deg
    assert np.max(np.abs(solver["h_m"][later] - fault_free["h_m"][later])) <= 0.025
    assert np.max(np.abs(wrap_180(solver["psi_deg"][later]
                                   - fault_free["psi_deg"][later]))) <= 0.09
    assert set(solver["qp_status"][solver.t >= 17.0]) == {"solved"}
