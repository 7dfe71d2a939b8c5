"""The baselines: the PID autopilot, JSBSim's c172ap runner and the duel.

Unit tests of the PID's signs, bounds, rate bounds and anti-windup (no JSBSim), then one
short two-leg mission flown for real (JSBSim, OSQP) by every duel controller.
"""

import json
import math

import c172p_facts as facts
import numpy as np
import pytest

from autopilot.apps.duel import CONTROLLERS, parse_controllers, run_duel
from autopilot.control.baselines.pid import PIDAutopilot, PIDGains, climb_rate_mps
from autopilot.control.mpc import MPCSettings, Target
from autopilot.core import bounds as limits
from autopilot.core.errors import AutopilotError
from autopilot.core.states import DA, DE, DR, NX, STATE_INDEX, THETA, THTL, VT, H
from autopilot.mission import load_mission

# c172p trim at 45 m/s, 1000 m (docs/jsbsim-c172p.md, Initial condition, engine, trim;
# theta = alpha = 2.085 deg)
U_TRIM = np.array([0.636, 1.84, -0.7, 0.0])


def trim_state(**over):
    x = np.zeros(NX)
    x[VT], x[H] = 45.0, 1000.0
    x[STATE_INDEX["alpha"]] = x[THETA] = math.radians(2.085)
    for k, v in over.items():
        x[STATE_INDEX[k]] = v
    return x


def target(**sp_q):
    """target(psi=(rad, q), h=(m, q), ...)."""
    x_sp, q = trim_state(), np.zeros(NX)
    for k, (v, w) in sp_q.items():
        x_sp[STATE_INDEX[k]], q[STATE_INDEX[k]] = v, w
    return Target(x_sp=x_sp, q=q)


def run_steps(pid, x, tgt, n, u0=U_TRIM):
    u = np.array(u0, dtype=float)
    out = []
    for _ in range(n):
        u, diag = pid.step(x, u, tgt)
        out.append(u.copy())
    return np.array(out), diag


def test_heading_error_to_the_right_banks_right():
    pid = PIDAutopilot(MPCSettings())
    tgt = target(vt=(45.0, 10), h=(1000.0, 10), psi=(math.radians(30.0), 1))
    us, diag = run_steps(pid, trim_state(), tgt, 4)
    # heading error +30 deg -> positive (right) bank command, S-L da < 0 rolls right
    assert pid.last["mode_lat"] == "heading"
    assert pid.last["phi_cmd_deg"] > 20.0
    assert np.all(np.diff(np.r_[U_TRIM[DA], us[:, DA]]) < 0)
    assert diag.qp_status == "pid" and diag.iterations == 0
    # and to the left: the mirror image
    pid.reset()
    tgt = target(vt=(45.0, 10), h=(1000.0, 10), psi=(math.radians(-30.0), 1))
    us, _ = run_steps(pid, trim_state(), tgt, 4)
    assert pid.last["phi_cmd_deg"] < -20.0
    assert np.all(np.diff(np.r_[U_TRIM[DA], us[:, DA]]) > 0)


def test_heading_wraps_through_north():
    pid = PIDAutopilot(MPCSettings())
    # at psi 350 deg, a set point of 10 deg is 20 deg to the right, not 340 to the left
    tgt = target(psi=(math.radians(10.0), 1))
    pid.step(trim_state(psi=math.radians(350.0)), U_TRIM, tgt)
    assert pid.last["phi_cmd_deg"] > 0


def test_bank_hold_and_other_signs():
    pid = PIDAutopilot(MPCSettings())
    # phi weighted without psi -> bank hold at x_sp[phi]
    u, _ = pid.step(trim_state(), U_TRIM, target(phi=(math.radians(15.0), 1)))
    assert pid.last["mode_lat"] == "bank" and pid.last["phi_cmd_deg"] == pytest.approx(15.0)
    assert u[DA] < U_TRIM[DA]
    # below the altitude set point -> climb command -> nose-up elevator (S-L de < 0)
    pid.reset()
    u, _ = pid.step(trim_state(), U_TRIM, target(h=(1100.0, 10)))
    assert pid.last["hdot_cmd_mps"] > 0 and u[DE] < U_TRIM[DE]
    # too slow -> more throttle
    pid.reset()
    u, _ = pid.step(trim_state(vt=40.0), U_TRIM, target(vt=(45.0, 10)))
    assert u[THTL] > U_TRIM[THTL]
    # positive sideslip (nose left of the path) -> rudder to yaw right (S-L dr < 0)
    pid.reset()
    u, _ = pid.step(trim_state(beta=math.radians(3.0)), U_TRIM, target(beta=(0.0, 1)))
    assert u[DR] < U_TRIM[DR]
    # no vt weight -> the throttle is held
    pid.reset()
    u, _ = pid.step(trim_state(vt=40.0), U_TRIM, target(h=(1000.0, 10)))
    assert u[THTL] == U_TRIM[THTL]


def test_climb_rate_from_the_state():
    # level at alpha = theta: no climb; pitched up 5 deg over alpha: vt sin(5 deg)
    assert climb_rate_mps(trim_state()) == pytest.approx(0.0, abs=1e-12)
    x = trim_state(theta=math.radians(2.085 + 5.0))
    assert climb_rate_mps(x) == pytest.approx(45.0 * math.sin(math.radians(5.0)), rel=1e-9)


def test_outputs_respect_bounds_and_rate_bounds():
    from autopilot.model.envelope import limits_for

    s = MPCSettings.for_aircraft(limits_for("c172p"))   # the paper's within the c172p's
    assert s.u_min[2] == pytest.approx(-facts.AILERON_DEG_PER_CMD_POS, abs=1e-4)
    pid = PIDAutopilot(s)
    rng = np.random.default_rng(8)
    u = U_TRIM.copy()
    lo_hit = hi_hit = np.zeros(4, dtype=bool)
    for k in range(400):
        if k % 50 == 0:  # a new, large random error, held for 25 s
            tgt = target(vt=(rng.uniform(30, 65), 10), h=(rng.uniform(0, 3000), 10),
                         psi=(rng.uniform(-math.pi, math.pi), 1), beta=(0.0, 1))
            x = trim_state(vt=rng.uniform(30, 65), h=rng.uniform(500, 2000),
                           phi=rng.uniform(-0.8, 0.8), psi=rng.uniform(0, 2 * math.pi),
                           beta=rng.uniform(-0.2, 0.2), p=rng.uniform(-0.5, 0.5),
                           q=rng.uniform(-0.5, 0.5), r=rng.uniform(-0.5, 0.5),
                           theta=rng.uniform(-0.6, 0.6))  # pitch errors to reach de bounds
        u_new, _ = pid.step(x, u, tgt)
        assert np.all(u_new >= s.u_min - 1e-12) and np.all(u_new <= s.u_max + 1e-12)
        assert np.all(np.abs(u_new - u) <= limits.UDOT_MAX * s.dt_s + 1e-12)
        lo_hit = lo_hit | (u_new <= s.u_min + 1e-9)
        hi_hit = hi_hit | (u_new >= s.u_max - 1e-9)
        u = u_new
    # the random errors were large enough to drive every surface to a bound
    assert np.all(lo_hit[1:] | hi_hit[1:]) and hi_hit[THTL]


def test_leg_bound_overrides_are_respected():
    pid = PIDAutopilot(MPCSettings())
    tgt = target(psi=(math.radians(90.0), 1))
    tgt.u_min = facts.U_MIN.copy()
    tgt.u_min[DA] = -3.0
    tgt.udot_max = limits.UDOT_MAX / 2
    tgt.udot_min = -tgt.udot_max
    us, _ = run_steps(pid, trim_state(), tgt, 30)
    assert us[:, DA].min() == pytest.approx(-3.0)
    assert np.max(np.abs(np.diff(us[:, DA]))) <= 0.5 + 1e-12


def test_anti_windup_throttle_turns_back_at_once():
    pid = PIDAutopilot(MPCSettings())
    slow = trim_state(vt=35.0)
    us, _ = run_steps(pid, slow, target(vt=(45.0, 10)), 120)  # 60 s at full throttle
    assert us[-1, THTL] == 1.0
    # now too fast: without anti-windup the integral (60 s x 10 m/s) would hold it at 1
    u, _ = pid.step(trim_state(vt=47.0), us[-1], target(vt=(45.0, 10)))
    assert u[THTL] < 1.0


def test_gains_file_loads_and_bad_gains_are_rejected(tmp_path):
    g = PIDGains.load()
    assert all(math.isfinite(v) and v > 0 for v in g.to_dict().values())
    bad = tmp_path / "g.yaml"
    bad.write_text("gains: {kp_elevator: 1.0}\n")
    with pytest.raises(AutopilotError, match="unknown gain 'kp_elevator'"):
        PIDGains.load(bad)
    bad.write_text("gains: {da_per_phi: .nan}\n")
    with pytest.raises(AutopilotError, match="finite"):
        PIDGains.load(bad)


def test_parse_controllers():
    assert parse_controllers("pid, lmpc") == ("lmpc", "pid")
    with pytest.raises(AutopilotError, match="allowed"):
        parse_controllers("pid,apollo")


SHORT_MISSION = """\
mission: duel-short
description: "test: +30 deg heading change, then a 15 deg bank"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
sensors: ideal   # the gains' limit cycle, not the sensors' noise (which flips du too)
controller: {bank_limit_deg: 0}   # the PID banks to 30 deg: no soft bank bound to judge
legs:
  - name: heading-30
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 30, h_m: 1000}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 35, settled: {tolerances: {psi_deg: 3}, for_s: 5}}
  - name: bank-15
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1000}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 25, settled: {tolerances: {phi_deg: 3}, for_s: 5}}
"""


@pytest.fixture(scope="module")
def duel(tmp_path_factory):
    d = tmp_path_factory.mktemp("duel")
    path = d / "short.yaml"
    path.write_text(SHORT_MISSION)
    mission = load_mission(path)
    return run_duel(mission, d / "out"), d / "out"


@pytest.mark.slow
def test_every_controller_completes_and_every_figure_is_finite(duel):
    result, out = duel
    on_disk = json.loads((out / "duel.json").read_text())
    assert list(on_disk["rows"]) == list(CONTROLLERS)
    assert (out / "duel.png").stat().st_size > 10_000
    for name, row in on_disk["rows"].items():
        assert "error" not in row, (name, row)
        assert row["completed"] is True and row["why"] == "", (name, row["why"])
        assert row["settled_legs"] == "2/2", name
        figures = [row["time_to_settle_s"], row["max_abs_dvt_mps"],
                   row["max_abs_dh_lateral_m"], row["max_abs_beta_deg"],
                   row["surface_effort_deg"], row["bound_violations_total"],
                   *row["overshoot"].values(), *row["control_effort"].values()]
        assert {"psi_deg", "phi_deg"} <= set(row["overshoot"]), name
        assert all(isinstance(v, (int, float)) and math.isfinite(v) for v in figures), (
            name, figures)
        assert name in result["table"]
    # the PID stays inside the paper's bounds and rates in a real flight
    assert on_disk["rows"]["pid"]["bound_violations_total"] == 0
    # c172ap has no autothrottle: level legs fly the c172x trim throttle, fixed
    thr = on_disk["rows"]["jsbsim-ap"]["throttle_per_leg"]
    assert thr["heading-30"] == thr["bank-15"] and 0.5 < thr["heading-30"] < 0.8


@pytest.mark.slow
def test_bank_legs_hold_the_bank(duel):
    """pid's bank hold and c172ap's advanced heading set point both hold 15 deg."""
    from autopilot.record.log import read_log

    _, out = duel
    for name in ("pid", "jsbsim-ap"):
        d = read_log(out / name / "flight.csv")
        last = (d["leg"] == 1) & (d["t_s"] >= d["t_s"][-1] - 10.0)
        assert np.mean(d["phi_deg"][last]) == pytest.approx(15.0, abs=1.5), name
        # and the heading leg ended near 30 deg
        head = (d["leg"] == 0) & (d["t_s"] >= 30.0) & (d["t_s"] < 35.0)
        assert np.all(np.abs(d["psi_deg"][head] - 30.0) < 3.0), name


def _flip_fraction(u_deg, min_step_deg=0.01):
    """Share of consecutive control steps whose du changes sign (both |du| > min)."""
    du = np.diff(u_deg)
    big = np.abs(du) > min_step_deg
    flips = (du[1:] * du[:-1] < 0) & big[1:] & big[:-1]
    return float(np.sum(flips)) / max(du.size - 1, 1)


def test_pid_does_not_chatter_on_a_short_flight(tmp_path):
    """The 0.5 s rate-loop limit cycle (de 1.32/2.32 deg every step) must not come back.

    With the old gains de flipped direction on 72-83 % and da on 94-99 % of the steps
    of the paper missions, and the surfaces moved 470-1150 deg per mission.
    """
    from autopilot.flight import fly
    from autopilot.record.log import read_log

    path = tmp_path / "short.yaml"
    path.write_text(SHORT_MISSION)
    mission = load_mission(path)
    res = fly(mission, tmp_path / "pid", controller=PIDAutopilot(mission.settings),
              plots=False)
    assert res.status == "complete"
    d = read_log(tmp_path / "pid" / "flight.csv")
    for col in ("de_deg", "da_deg", "dr_deg"):
        assert _flip_fraction(d[col]) < 0.2, col
    # sum |du| over 60 s: a +30 deg heading change and a 15 deg bank need tens of
    # degrees of surface motion, not hundreds
    effort = sum(float(np.sum(np.abs(np.diff(d[c])))) for c in ("de_deg", "da_deg", "dr_deg"))
    assert effort < 60.0
    # and no pitch-rate limit cycle: q stays small once the heading leg has settled
    late = (d["leg"] == 0) & (d["t_s"] >= 25.0)
    assert np.max(np.abs(d["q_dps"][late])) < 0.5


def test_shipped_gains_pass_the_discrete_pole_gate():
    """The analytic check of tools/tune_pid.py: stable, no fast alternating poles."""
    import importlib.util
    from pathlib import Path

    tool = Path(__file__).resolve().parents[2] / "tools" / "tune_pid.py"
    spec = importlib.util.spec_from_file_location("tune_pid", tool)
    tune_pid = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tune_pid)
    m = tune_pid.gate(PIDGains.load())
    assert m["ok"], m
    # the previous gains (pitch-attitude gain 4, unfiltered rate damping) are the
    # chatter: a real pole far outside the unit circle on the negative axis
    old = PIDGains(de_per_theta=4.0, de_per_q_dps=1.0, da_per_p_dps=0.2751,
                   rate_filter_tau_s=0.0)
    poles = tune_pid.closed_loop_poles(old)
    worst = poles[np.argmax(np.abs(poles))]
    assert abs(worst) > 2.0 and worst.real < 0
    assert not tune_pid.gate(old)["ok"]
