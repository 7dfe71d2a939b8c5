"""Route legs flown on JSBSim: short real flights, nothing mocked.

A segment in a 10 m/s crosswind, a 90 deg waypoint turn, a loiter in wind; the
controller's wind estimate against the plant's own wind; the QP's plan (the crab
angle, the turn planned before the waypoint); the L1 baseline on the same segment;
the summary, the table, the plots and ``autopilot check`` of a route.  Floors are
about twice the figures measured when they were written (in the comments)."""

import math

import numpy as np
import pytest
import yaml
from flown import Flown

from autopilot.analysis.routejudge import judge
from autopilot.analysis.routes import cross_track, leg_rows
from autopilot.core import props as jp
from autopilot.core.contracts import CheckedEstimate
from autopilot.core.states import PSI, XN, YE
from autopilot.core.units import FT_PER_M as M_TO_FT
from autopilot.flight import make_controller, make_plant
from autopilot.guidance.primitives import Line
from autopilot.mission import load_mission

#: the controller's own path following is measured on the truth (``sensors: ideal``);
#: the realistic sensors' share is the test of its own below
CROSSWIND = {"mission": "crosswind", "sensors": "ideal",
             "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0,
                         "wind_ned_mps": [0, -10, 0]},
             "legs": [{"name": "north", "goto": {"north_m": 3500, "east_m": 0},
                       "setpoints": {"vt_mps": 45, "h_m": 1000}}]}
TURN = {"mission": "turn", "sensors": "ideal", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
        "legs": [{"name": "north", "goto": {"north_m": 2500, "east_m": 0},
                  "setpoints": {"vt_mps": 45, "h_m": 1000}},
                 {"name": "east", "goto": {"north_m": 2500, "east_m": 2300},
                  "setpoints": {"vt_mps": 45, "h_m": 1000}}]}
LOITER = {"mission": "loiter", "sensors": "ideal",
          "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0,
                      "wind_ned_mps": [4, 4, 0]},
          "legs": [{"name": "in", "goto": {"north_m": 1200, "east_m": 0},
                    "setpoints": {"vt_mps": 45, "h_m": 1000}},
                   {"name": "orbit", "loiter": {"north_m": 1200, "east_m": -500,
                                                "radius_m": 500, "direction": "left"},
                    "setpoints": {"vt_mps": 45, "h_m": 1000}, "end": {"turns": 1.3}}]}


class Recorder:
    """The controller with every step's diagnostics kept (the QP's plan)."""

    def __init__(self, inner):
        self.inner, self.steps = inner, []

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def step(self, x, u, target):
        u_next, diag = self.inner.step(x, u, target)
        self.steps.append((np.array(x.x if isinstance(x, CheckedEstimate) else x), target,
                           diag))
        return u_next, diag


def _fly(doc, tmp_path_factory, controller="inl-mpc"):
    d = tmp_path_factory.mktemp(doc["mission"])
    path = d / "mission.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    mission = load_mission(path)
    if controller == "pid":
        from autopilot.control.baselines.pid import PIDAutopilot

        ctl = PIDAutopilot(mission.settings)
    else:
        ctl = Recorder(make_controller(mission.settings))
    plant = make_plant(run_dir=d / "run" / ".jsbsim")
    flown = Flown(mission, d / "run", controller=ctl, plant=plant, plots=True)
    flown.controller, flown.plant = ctl, plant
    return flown


@pytest.fixture(scope="module")
def crosswind(tmp_path_factory):
    return _fly(CROSSWIND, tmp_path_factory)


@pytest.fixture(scope="module")
def turn(tmp_path_factory):
    return _fly(TURN, tmp_path_factory)


@pytest.fixture(scope="module")
def loiter(tmp_path_factory):
    return _fly(LOITER, tmp_path_factory)


@pytest.fixture(scope="module")
def crosswind_sensed(tmp_path_factory):
    doc = {k: v for k, v in CROSSWIND.items() if k != "sensors"}   # the default
    return _fly({**doc, "mission": "crosswind-sensed"}, tmp_path_factory)


def _check(verdict, prefix, leg=None):
    found = [c for c in verdict.checks if c.what.startswith(prefix) and leg in (None, c.leg)]
    assert found, prefix
    return max(c.measured for c in found)


def test_a_segment_in_a_crosswind_is_held_with_the_crab_angle_planned(crosswind):
    f = crosswind
    v = judge(f.mission, f.log, f.summary["complete"])
    assert v.ok, [str(c) for c in v.failures()]
    assert _check(v, "straight |xtrack|") < 0.25         # measured 0.12 m
    assert _check(v, "straight xtrack RMS") < 0.05       # 0.026 m
    # the QP's plan 60 s in: the predicted ground track along the track (north) while
    # the predicted heading points into the wind (from the east): asin(10/45) = 12.8
    x, target, diag = f.controller.steps[120]
    pred = diag.x_pred
    d = np.diff(pred[:, [XN, YE]], axis=0)
    course = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    assert np.max(np.abs(course)) < 0.01                  # measured 0.0001 deg
    heading = np.degrees(pred[1:, PSI])
    assert np.all(np.abs(heading - 12.84) < 0.01)         # measured within 0.002
    assert target.path is not None and target.q[PSI] == 0.0


def test_a_segment_in_a_crosswind_on_realistic_sensors_meets_the_floors(crosswind_sensed):
    """The same segment on the default sensors (GPS 0.8 m, Gauss-Markov): the route
    floors hold; what is left is the navigation error, not the controller's."""
    f = crosswind_sensed
    assert f.mission.sensors.name == "realistic" and f.mission.settings.offset_free
    v = judge(f.mission, f.log, f.summary["complete"])
    assert v.ok, [str(c) for c in v.failures()]
    assert _check(v, "straight |xtrack|") < 3.0          # measured 1.32 m
    assert f.summary["legs"][0]["reached_at_s"] is not None


def test_the_wind_estimate_is_the_plants_wind(crosswind):
    """The controller estimates the wind from its position change against its air
    data; the test reads the plant's wind to compare (the controller never does)."""
    plant_wind = np.array([crosswind.plant.get(jp.WIND_NORTH_FPS),
                           crosswind.plant.get(jp.WIND_EAST_FPS)]) / M_TO_FT
    assert np.allclose(plant_wind, [0.0, -10.0], atol=1e-6)
    est = crosswind.controller.wind_ne_mps
    assert np.max(np.abs(est - plant_wind)) < 0.005       # measured 0.0009 m/s


def test_a_waypoint_turn_is_planned_before_the_point_and_not_overshot(turn):
    f = turn
    v = judge(f.mission, f.log, f.summary["complete"])
    assert v.ok, [str(c) for c in v.failures()]
    assert _check(v, "turn of 90 deg") < 1.5               # measured 0.76 m
    assert _check(v, "|phi|") < 28.0                       # measured 26.7 (limit 25)
    leg0 = f.summary["legs"][0]
    assert leg0["ended_by"] == "turn"
    turn_rec = leg0["route"]["turn"]
    assert turn_rec["fly_by"] and turn_rec["anticipation_m"] == pytest.approx(
        turn_rec["radius_m"])                              # R tan(45 deg)
    # 6 s before the leg ends the aircraft is still on the first track, and the QP's
    # plan already leaves it to the right, onto the next one
    t_end = leg0["t_end_s"]
    k = int(np.searchsorted(f.t, t_end - 6.0))
    x, target, diag = f.controller.steps[k]
    first = Line([0.0, 0.0], [2500.0, 0.0])
    assert abs(first.xtrack(x[[XN, YE]][None])[0]) < 1.0
    assert first.xtrack(diag.x_pred[-1, [XN, YE]][None])[0] > 20.0   # measured 41 m
    assert f.summary["legs"][1]["cross_track"]["max_abs_m"] < 14.0   # 7.1 m


def test_a_loiter_in_wind_holds_its_radius(loiter):
    f = loiter
    v = judge(f.mission, f.log, f.summary["complete"])
    assert v.ok, [str(c) for c in v.failures()]
    assert _check(v, "loiter |r - R|") < 0.12              # measured 0.055 m
    orbit = f.summary["legs"][1]
    assert orbit["ended_by"] == "turns"
    assert orbit["reached_at_s"] is not None and orbit["reached_at_s"] < 5.0  # joined at 0
    rows = leg_rows(f.log, 1)
    d = np.column_stack([f["xN_m"][rows] - 1200.0, f["yE_m"][rows] + 500.0])
    swept = -np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))   # left: counter-clockwise
    assert math.degrees(np.sum(swept)) == pytest.approx(1.3 * 360.0, abs=12.0)


def test_the_l1_baseline_flies_the_crosswind_segment_less_closely(crosswind, tmp_path_factory):
    pid = _fly(CROSSWIND, tmp_path_factory, controller="pid")
    assert pid.summary["complete"]
    track = Line([0.0, 0.0], [3500.0, 0.0])
    rows = leg_rows(pid.log, 0)
    along = track.along(np.column_stack([pid["xN_m"][rows], pid["yE_m"][rows]]))
    win = rows[(along > 1000) & (along < 3200)]
    e_pid = np.abs(cross_track(track, pid.log, win))
    e_mpc = _check(judge(crosswind.mission, crosswind.log), "straight |xtrack|")
    assert 1.0 < e_pid.max()                                # measured 2.0 m
    assert e_mpc < e_pid.max() / 8                          # measured 0.12 m


def test_what_a_user_sees_of_a_route(turn, capsys):
    from autopilot.apps.check import check_file
    from autopilot.apps.cli import results_table

    leg = turn.summary["legs"][1]
    assert set(leg["cross_track"]) >= {"rms_m", "max_abs_m", "captured_at_s"}
    assert leg["route"]["kind"] == "goto" and leg["route"]["from_ne_m"] == [2500.0, 0.0]
    assert "xtrack rms" in results_table(turn.summary)
    plots = {p.name for p in (turn.dir / "plots").iterdir()}
    assert {"ground_track.png", "cross_track.png"} <= plots
    text = check_file(turn.mission.path)
    assert "route       goto (2500, 2300) m north, east: the track from the goto point " \
           "of leg 1" in text


def _corrupt(log, col, rows, delta=None, value=None):
    out = {k: np.array(v, copy=True) for k, v in log.items()}
    if value is not None:
        out[col][rows] = value
    else:
        out[col][rows] = out[col][rows] + delta
    return out


@pytest.mark.parametrize("what, col, delta, value, failing", [
    ("a 12 m step off the second track", "xN_m", -12.0, None, "straight"),
    ("a steady 3 m off it", "xN_m", -3.0, None, "straight xtrack RMS"),
    ("40 m past the next track in the turn", "xN_m", 40.0, None, "turn of 90 deg"),
    ("a bank of 31 deg", "phi_deg", None, 31.0, "|phi| max"),
    ("1.5 deg of sideslip", "beta_deg", None, 1.5, "|beta| max"),
    ("12 m below the level", "h_m", -12.0, None, "level |h - h_sp|"),
    ("a fallback", "fallback", None, 1.0, "fallbacks"),
])
def test_the_route_judge_fails_a_corrupted_flight(turn, what, col, delta, value, failing):
    log = turn.log
    assert judge(turn.mission, log, True).ok              # the flight as flown passes
    rows = leg_rows(log, 1)
    along = Line([2500.0, 0.0], [2500.0, 2300.0]).along(
        np.column_stack([log["xN_m"][rows], log["yE_m"][rows]]))
    if failing.startswith("turn"):
        rows = rows[(along > 200) & (along < 900)]
    elif failing.startswith("straight") or col in ("phi_deg", "beta_deg", "fallback"):
        rows = rows[(along > 1200) & (along < 1900)][:5 if value is not None else None]
    else:
        rows = rows[5:]                 # (the first row says where the leg is level)
    bad = judge(turn.mission, _corrupt(log, col, rows, delta, value), True)
    assert [c.what for c in bad.failures()] and all(
        c.what.startswith(failing) for c in bad.failures()), what


def test_the_route_judge_fails_a_loiter_off_its_radius_and_an_unfinished_mission(loiter):
    log = loiter.log
    assert judge(loiter.mission, log, True).ok
    rows = leg_rows(log, 1)[-20:]                          # after 360 deg swept
    radial = np.column_stack([log["xN_m"][rows] - 1200.0, log["yE_m"][rows] + 500.0])
    radial /= np.hypot(radial[:, 0], radial[:, 1])[:, None]
    off = _corrupt(_corrupt(log, "xN_m", rows, delta=20.0 * radial[:, 0]), "yE_m", rows,
                   delta=20.0 * radial[:, 1])              # 20 m out; floor in wind: 15
    assert [c.what for c in judge(loiter.mission, off, True).failures()] == [
        "loiter |r - R| max after 360 deg"]
    cut = {k: v[:leg_rows(log, 1)[10]] for k, v in log.items()}   # the loiter cut short
    failed = {c.what for c in judge(loiter.mission, cut, False).failures()}
    assert failed == {"loiter swept 360 deg (0 = yes)", "complete (0 = yes)"}


def test_a_campaign_judges_a_route_run_by_the_route_floors(turn, tmp_path):
    """``criteria: {route: true}``: the route judge's failed checks, 0 to pass; the
    same run with a corrupted log fails, naming the check."""
    import shutil

    from autopilot.apps.campaign.worker import criteria_columns, evaluate_run_dir

    crit = {"route": True, "fallbacks": 0}
    assert "crit.route_floors_failed" in criteria_columns(crit)
    ev = evaluate_run_dir(turn.dir, crit, turn.mission)
    assert ev["figures"]["crit.route_floors_failed"] == 0 and ev["failures"] == []
    bad = tmp_path / "run"
    shutil.copytree(turn.dir, bad, ignore=shutil.ignore_patterns(".jsbsim", "plots"))
    lines = (bad / "flight.csv").read_text().splitlines()
    head = lines[0].split(",")
    i_phi, i_leg = head.index("phi_deg"), head.index("leg")
    row = next(k for k, ln in enumerate(lines[1:], 1) if ln.split(",")[i_leg] == "1")
    cells = lines[row + 60].split(",")
    cells[i_phi] = "40.0"
    lines[row + 60] = ",".join(cells)
    (bad / "flight.csv").write_text("\n".join(lines) + "\n")
    ev = evaluate_run_dir(bad, crit, turn.mission)
    assert ev["figures"]["crit.route_floors_failed"] == 1
    assert any("|phi| max 40.00 > 30" in f for f in ev["failures"])


def test_the_bench_splits_step_time_by_leg_kind():
    from autopilot.apps.bench.measure import leg_kind_figures

    run = {"mpc_ms": np.array([50.0, 2.0, 2.0, 3.0, 3.0, 3.0]),
           "leg": np.array([0, 0, 0, 1, 1, 1]), "route_legs": (1,)}
    k = leg_kind_figures(run)
    assert k["route"]["median"] == 3.0 and k["setpoint"]["median"] == 2.0   # step 0 out
    assert k["median_ratio"] == pytest.approx(1.5)
    assert leg_kind_figures({**run, "route_legs": ()}) is None
    only = leg_kind_figures({**run, "route_legs": (0, 1)})
    assert "setpoint" not in only and "median_ratio" not in only
