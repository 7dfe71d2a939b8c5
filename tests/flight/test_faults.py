"""Faults in the mission file and on the schedule: parsing, timing, reactions, events.

Real parts throughout: the mission loader, JSBSim's c172p (JSBSimPlant), INL-MPC and the
PID baseline.  The floors of the shipped fault missions are in test_fault_missions.py.
"""

import math

import numpy as np
import pytest
import yaml
from flown import without_progress

from autopilot.apps.cli import main
from autopilot.apps.duel import make_named_controller
from autopilot.control.mpc.settings import DEFAULT_Q
from autopilot.core.contracts import FaultKind, FaultPhase, FaultReaction, StepDiagnostics
from autopilot.core.events import Events
from autopilot.core.states import BETA, DA, DE, DR, PHI, PSI, STATE_INDEX, THTL, VT, H
from autopilot.flight import Flight, controller_for, fly
from autopilot.flight.faults import FaultSchedule, FlagEpisodes
from autopilot.mission import load_mission, parse_mission
from autopilot.mission.targets import (
    BEST_GLIDE_VT_MPS,
    JAM_BANK_LIMIT_DEG,
    JAM_SIDESLIP_MIN_DEG,
    JAM_SURFACE_RATE_DPS,
    glide_target,
    jam_target,
)
from autopilot.plant import JSBSimPlant
from autopilot.record.log import FlightLog
from autopilot.sensors.ideal import IdealSensors

BASE = """
mission: m
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 0, h_m: 1000}
    bounds: {states: {phi_deg: [-10, 10]}}
    end: {duration_s: 20}
"""


def _mission(faults, base=BASE, sensors="ideal"):
    """The base mission with these faults, on ideal sensors (the state
    form of a sensor fault acts on the state itself)."""
    doc = yaml.safe_load(base)
    doc["faults"] = faults
    doc.setdefault("sensors", sensors)
    return parse_mission(doc, "m.yaml")


def test_faults_parse_in_user_units_with_their_defaults():
    m = _mission([{"at_s": 1, "kind": "engine"},
                  {"at_s": 2, "kind": "jam", "input": "da_deg", "value": 3, "for_s": 4},
                  {"at_s": 3, "kind": "sensor", "state": "h_m", "mode": "bias",
                   "value": -5, "for_s": 2},
                  {"at_s": 3, "kind": "sensor", "state": "psi_deg", "mode": "freeze"},
                  {"at_s": 4, "kind": "solver", "for_s": 3, }])
    engine, jam, bias, freeze, solver = m.faults
    assert (engine.kind, engine.at_s, engine.for_s, engine.announce_s) == ("engine", 1.0,
                                                                          None, 1.0)
    assert (jam.input, jam.value, jam.end_s, jam.announce_s) == ("da", 3.0, 6.0, 1.0)
    assert (bias.state, bias.mode, bias.value, bias.announce_s) == ("h", "bias", -5.0, None)
    assert freeze.end_s == math.inf and solver.end_s == 7.0
    assert [f.label for f in m.faults] == ["engine", "jam:da_deg=3", "sensor:h_m=bias-5",
                                           "sensor:psi_deg=freeze", "solver"]
    assert jam.to_dict() == {"at_s": 2.0, "kind": "jam", "input": "da_deg", "value": 3.0,
                             "for_s": 4.0, "announce_s": 1.0}
    assert load_mission("missions/climb.yaml").faults == ()


def test_a_jam_may_follow_another_of_the_same_input_once_it_ends():
    m = _mission([{"at_s": 1, "kind": "jam", "input": "dr_deg", "value": 5, "for_s": 2},
                  {"at_s": 3, "kind": "jam", "input": "dr_deg", "value": -5}])
    assert [f.at_s for f in m.faults] == [1.0, 3.0]


def test_check_lists_the_faults(capsys):
    assert main(["check", "missions/faults/aileron-jam.yaml", "missions/climb.yaml"]) == 0
    out = capsys.readouterr().out
    assert ("faults[0]  at 5 s da_deg jams at 3 deg to the end; the controller is told 1 s "
            "later and plans with da_deg fixed there") in out
    assert "  faults      none" in out  # the climb


# -- the schedule on a real plant and controller ----------------------------------------------

def _diag(flags=None):
    return StepDiagnostics(sensor_flags=flags or {})


def test_schedule_rounds_to_control_steps_and_orders_end_start_announce():
    m = _mission([{"at_s": 1.2, "kind": "jam", "input": "da_deg", "value": 3, "for_s": 0.1,
                   "announce_s": 0.6},
                  {"at_s": 2, "kind": "solver", "for_s": 1},
                  {"at_s": 3, "kind": "sensor", "state": "vt_mps", "mode": "nan",
                   "for_s": 1}])
    flight = Flight(m, JSBSimPlant(), controller_for(m), log=None)
    flight.start()
    sched = flight.faults
    seen = {}
    for k in range(10):
        t = 0.5 * k
        flight.truth = flight.plant.state()
        sched.update(t)   # each fault command to the stages subscribed to its kind
        seen[t] = (sched.label(), flight.actuators.jammed, flight.controller.failing,
                   math.isnan(flight.sensors.observe(flight.truth)[VT]))
    assert seen[0.5] == ("", {}, False, False)
    assert seen[1.0] == ("jam:da_deg=3", {DA: 3.0}, False, False)  # 1.2 s -> 1.0 s
    assert seen[1.5][:2] == ("", {})  # 0.1 s lasts one control step
    assert seen[2.0][2] and seen[2.5][2] and not seen[3.0][2]
    assert seen[3.0] == ("sensor:vt_mps=nan", {}, False, True)
    assert not seen[4.0][3]
    times = [(e["t_s"], e["kind"], e["fault"]) for e in flight.events.items]
    # announced 0.6 s -> one step after the start, the end one step after the jam's end
    assert times == [(1.0, "start", 0), (1.5, "end", 0), (1.5, "announce", 0),
                     (2.0, "start", 1), (2.0, "announce", 0), (3.0, "end", 1),
                     (3.0, "start", 2), (4.0, "end", 2)]
    reactions = [e.get("reaction") for e in flight.events.items if e["kind"] == "announce"]
    assert reactions[0].startswith("da fixed at 3 in the plan; disturbances learnt again; "
                                   "sideslip free")
    assert reactions[1] == "da free again; disturbances learnt again"


# -- the command path: each command to the stages subscribed to its kind -------------------

class _Recorder:
    """A stage that subscribes to ``kinds`` and keeps what it is handed."""

    def __init__(self, *kinds):
        self.fault_kinds = frozenset(kinds)
        self.got = []

    def apply_fault(self, cmd, phase, t_s):
        self.got.append((t_s, cmd.kind, cmd.index, phase))
        return FaultReaction(f"{phase}:{cmd.index};")


ALL_KINDS = [{"at_s": 1, "kind": "engine", "announce_s": 0.5},
             {"at_s": 1.5, "kind": "jam", "input": "dr_deg", "value": 5, "for_s": 1,
              "announce_s": 0.5},
             {"at_s": 2, "kind": "sensor", "state": "vt_mps", "mode": "nan", "for_s": 1},
             {"at_s": 2.5, "kind": "solver", "for_s": 0.5}]


def test_a_command_reaches_exactly_the_stages_subscribed_to_its_kind():
    m = _mission(ALL_KINDS)
    sched = FaultSchedule(m.faults, 0.5, Events(), m.limits)
    jam, sensing_and_guard, nobody = (_Recorder(FaultKind.JAM),
                                      _Recorder(FaultKind.SENSOR, FaultKind.SOLVER),
                                      _Recorder())
    for stage in (jam, sensing_and_guard, nobody):
        sched.subscribe(stage)
    for k in range(10):
        sched.update(0.5 * k)
    S, E, A, U = FaultPhase.START, FaultPhase.END, FaultPhase.ANNOUNCE, FaultPhase.UNANNOUNCE
    assert jam.got == [(1.5, FaultKind.JAM, 1, S), (2.0, FaultKind.JAM, 1, A),
                       (2.5, FaultKind.JAM, 1, E), (3.0, FaultKind.JAM, 1, U)]
    assert sensing_and_guard.got == [(2.0, FaultKind.SENSOR, 2, S),
                                     (2.5, FaultKind.SOLVER, 3, S),
                                     (3.0, FaultKind.SENSOR, 2, E),
                                     (3.0, FaultKind.SOLVER, 3, E)]
    assert nobody.got == []
    ev = {(e["t_s"], e["kind"], e["fault"]): e for e in sched.events.items}
    # the engine has no subscriber: its start has no reaction, its announcement is
    # made to nobody; the others' events carry their stages' reactions
    assert "reaction" not in ev[(1.0, "start", 0)]
    assert ev[(1.5, "announce", 0)]["what"] == "engine detected"
    assert ev[(2.0, "announce", 1)] == {"t_s": 2.0, "kind": "announce", "fault": 1,
                                        "what": "jam:dr_deg=5 announced to the controller",
                                        "reaction": "announce:1;"}
    assert ev[(3.0, "announce", 1)]["what"] == "jam:dr_deg=5 over, announced to the controller"
    assert ev[(2.5, "start", 3)]["reaction"] == "start:3;"


def test_the_flights_stages_subscribe_to_the_kinds_they_apply_and_only_those_act():
    m = _mission(ALL_KINDS)
    flight = Flight(m, JSBSimPlant(), controller_for(m), log=None)
    guard, seq, ctl = flight.controller, flight.sequencer, flight.controller.controller
    subs = {k: flight.faults.subscribers(k) for k in FaultKind}
    assert subs == {FaultKind.ENGINE: (flight.plant, guard, seq),
                    FaultKind.JAM: (flight.actuators, guard, seq),
                    FaultKind.SENSOR: (flight.sensing,),
                    FaultKind.SOLVER: (guard,)}
    flight.start()

    def at(t):
        flight.truth = flight.plant.state()
        flight.faults.update(t)
        flight.plant.advance(flight.plant.dt_s)   # one JSBSim step: a stopped engine stops
        return (flight.plant.engine_running(), dict(ctl._fixed), seq.glide is not None,
                flight.actuators.jammed, dict(seq._jams),
                math.isnan(flight.sensors.observe(flight.truth)[VT]), guard.failing)
    quiet = (True, {}, False, {}, {}, False, False)
    assert at(0.5) == quiet
    assert at(1.0) == (False, *quiet[1:])     # the engine stops: the plant alone acts
    told = {THTL: 0.0}
    assert at(1.5) == (False, told, True, {DR: 5.0}, {}, False, False)  # the engine told;
    assert at(2.0) == (False, {**told, DR: 5.0}, True, {DR: 5.0}, {"dr": 5.0}, True, False)
    assert at(2.5) == (False, {**told, DR: 5.0}, True, {}, {"dr": 5.0}, True, True)
    assert at(3.0) == (False, told, True, {}, {}, False, False)

    pid_m = _mission(ALL_KINDS)
    pid = Flight(pid_m, JSBSimPlant(), make_named_controller("pid", pid_m)[0], log=None)
    # not told (no apply_fault): neither the guard nor the targets take announcements
    assert {k: pid.faults.subscribers(k) for k in FaultKind} == {
        FaultKind.ENGINE: (pid.plant,), FaultKind.JAM: (pid.actuators,),
        FaultKind.SENSOR: (pid.sensing,), FaultKind.SOLVER: (pid.controller,)}


def test_an_announced_fault_really_resets_the_disturbance_estimate(tmp_path):
    """Between a jam and its announcement the disturbances absorb the stuck rudder's
    yaw; told, the controller plans with the jam and starts them again from zero (and
    so when the jam's end is announced), not only says so in the event."""
    m = _mission([{"at_s": 2, "kind": "jam", "input": "dr_deg", "value": 5, "for_s": 3,
                   "announce_s": 2}], BASE.replace("duration_s: 20", "duration_s: 8"))
    flight = Flight(m, JSBSimPlant(), controller_for(m), None)
    flight.start()
    flight.log = FlightLog(tmp_path, m)
    d = flight.controller.guard.disturbance   # the guard stage owns the disturbances
    seen = {}
    while (active := flight.sense()) is not None:
        seen[flight.t_s] = np.abs(d.d).max()   # after the announcements due now
        flight.act(active)
        flight.plant.advance(flight.dt_s)
    flight.log.close()
    assert seen[3.5] > 0.02 and seen[6.5] > 0.01    # the jam's yaw and its end's, learnt
    assert seen[4.0] == 0.0 and seen[7.0] == 0.0    # announced at 4 s, its end at 7 s
    assert seen[4.5] > 0.0                           # and learnt again from there
    told = [e["reaction"] for e in flight.events.items if e["kind"] == "announce"]
    assert all(r.endswith("disturbances learnt again") or
               "disturbances learnt again;" in r for r in told) and len(told) == 2


def test_a_controller_without_announce_is_not_told(tmp_path):
    m = load_mission("missions/faults/engine-out.yaml")
    ctl, plant = make_named_controller("pid", m)
    res = fly(m, tmp_path / "run", controller=ctl, plant=plant, plots=False,
              stop_after_s=15.0)
    told = [e for e in res.summary["events"] if e["kind"] == "announce"]
    assert told == [{"t_s": 11.0, "kind": "announce", "fault": 0, "what": "engine detected",
                     "reaction": "not told: the controller has no announce; it flies on "
                                 "as before"}]
    assert res.summary["glide"] is None  # no glide target for a controller not told
    assert res.summary["legs"][0]["target"] == "leg"


def test_a_jam_on_the_jsbsim_autopilots_plant_is_refused_before_flying(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["fly", "missions/faults/rudder-jam.yaml", "--controller", "jsbsim-ap",
               "--out", str(out), "--quiet"])
    err = without_progress(capsys.readouterr().err).strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert ("missions/faults/rudder-jam.yaml: faults[0]: a jam needs a plant whose surfaces "
            "the controller commands") in err[0]
    assert not (out / "flight.csv").exists()


def test_observe_records_each_sensor_episode_first_and_last_step():
    episodes = FlagEpisodes(Events())
    flags = [{}, {"vt": "nan"}, {"vt": "nan", "psi": "frozen"}, {"psi": "jump"}, {}]
    texts = [episodes.observe(0.5 * k, _diag(f)) for k, f in enumerate(flags)]
    assert texts == ["", "vt:nan", "vt:nan;psi:frozen", "psi:jump", ""]
    got = [(e["t_s"], e["what"]) for e in episodes.events.items]
    assert got == [  # in time order; an episode's end is known one step late
        (0.5, "vt: nan; flown on the model's prediction"),
        (1.0, "psi: frozen; flown on the model's prediction"),
        (1.0, "vt: last flagged step (nan; 2 steps from 0.5 s); the measurement is used "
              "again after it"),
        (1.5, "psi: last flagged step (frozen/jump; 2 steps from 1 s); the measurement is "
              "used again after it")]


def test_sensor_faults_corrupt_a_copy_of_the_state():
    sf = IdealSensors()
    x = np.arange(12, dtype=float)
    sf.fail(VT, "nan")
    sf.fail(H, "bias", 2.5)
    sf.fail(PHI, "freeze", x_now=x)
    x2 = x + 1.0
    got = sf.observe(x2)
    assert math.isnan(got[VT]) and got[H] == x2[H] + 2.5 and got[PHI] == x[PHI]
    assert x2[VT] == 1.0  # the truth is not touched
    with pytest.raises(ValueError, match="sensor mode 'stuck'"):
        sf.fail(VT, "stuck")


# -- the reactions -------------------------------------------------------------------------

def test_glide_target_holds_best_glide_wings_level_and_the_heading_altitude_free():
    m = _mission([])
    t = glide_target(m.legs[0], m.settings, math.radians(370.0))
    assert t.x_sp[VT] == BEST_GLIDE_VT_MPS and t.x_sp[PHI] == 0.0 and t.x_sp[BETA] == 0.0
    assert t.x_sp[PSI] == pytest.approx(math.radians(10.0))
    q = {n: t.q[i] for n, i in STATE_INDEX.items() if t.q[i] > 0}
    assert q == {n: DEFAULT_Q[n] for n in ("vt", "beta", "phi", "psi")}  # no h weight
    assert t.x_max[PHI] == pytest.approx(math.radians(10.0))  # the leg's bounds stay


def test_jam_target_frees_the_sideslip_limits_the_bank_and_widens_the_rates():
    m = _mission([])
    leg_target = m.legs and glide_target(m.legs[0], m.settings, 0.0)
    t = jam_target(leg_target, {"dr": 5.0}, m.settings)
    assert t.q[BETA] == 0.0 and t.q[VT] == leg_target.q[VT]
    # the stuck rudder's sideslip: 1.04 x 5 deg (its trim) + 0.5 deg, a soft bound
    assert t.x_max[BETA] == pytest.approx(math.radians(5.7))
    assert t.x_min[BETA] == pytest.approx(-math.radians(5.7))
    small = jam_target(leg_target, {"dr": -1.0}, m.settings)
    assert small.x_max[BETA] == pytest.approx(math.radians(JAM_SIDESLIP_MIN_DEG))
    assert t.udot_max[DA] == JAM_SURFACE_RATE_DPS and t.udot_min[DE] == -JAM_SURFACE_RATE_DPS
    assert t.udot_max[DR] == m.settings.udot_max[DR]  # the jammed one is fixed anyway
    assert t.udot_max[THTL] == m.settings.udot_max[THTL]
    # the leg's own +-10 deg bank bound is tighter than the jam's 15 deg: it stays
    assert JAM_BANK_LIMIT_DEG > 10.0
    assert t.x_max[PHI] == pytest.approx(math.radians(10.0))
    wide = _mission([], BASE.replace("phi_deg: [-10, 10]", "phi_deg: [-40, 40]"))
    t2 = jam_target(glide_target(wide.legs[0], wide.settings, 0.0), {"da": 3.0}, wide.settings)
    assert t2.x_min[PHI] == pytest.approx(-math.radians(JAM_BANK_LIMIT_DEG))
    assert t2.x_max[BETA] > math.radians(10.0)   # an aileron jam: no sideslip bound of its own
    assert jam_target(leg_target, {"thtl": 0.3}, m.settings) is leg_target  # nothing to adapt
