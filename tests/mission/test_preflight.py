"""Pre-flight checks: speed limits (Vmo/Mmo, Vno), the ceiling, a rollout that diverges.

``autopilot check`` (and ``fly``, through the same loader) refuses in one line, exit
2, a mission the aircraft cannot fly: an airspeed set point past its maximum
operating speed at the leg's altitude (the A320 asked for 380 m/s at 3000 m had been
flown to Mach 1.03), an altitude above its ceiling, RK4 substeps its model's rollout
diverges at (the c310 at 60 m/s had failed every step: its pitch damping, Cmq -80,
is a -19 1/s mode, and RK4 steps of 0.167 s are unstable there).  Each check is fed
a mission that passes and one that fails.
"""

import math

import numpy as np
import pytest
import yaml
from flown import without_progress

from autopilot.aircraft.locate import wheel_aircraft
from autopilot.apps import cli
from autopilot.core.states import STATE_INDEX
from autopilot.mission import load_mission, make_target
from autopilot.model.airspeed import cas_of, mach, tas_of_cas, top_speed
from autopilot.model.envelope import limits_for
from autopilot.model.speedlimits import table


def _mission(tmp_path, aircraft, h, vt, sp_vt=None, sp_h=None, extra="", name="m"):
    text = "\n".join([
        f"mission: {name}", f"aircraft: {aircraft}", extra,
        f"initial: {{h_m: {h}, vt_mps: {vt}, psi_deg: 0}}", "legs:", "  - name: leg",
        f"    setpoints: {{vt_mps: {sp_vt or vt}, psi_deg: 0, h_m: {sp_h or h}}}",
        "    end: {duration_s: 30}"]) + "\n"
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return str(path)


def _refused(capsys, path, *words):
    assert cli.main(["check", path]) == 2
    err = without_progress(capsys.readouterr().err).strip()
    assert "\n" not in err and err.startswith("autopilot: error:"), err
    for w in words:
        assert w in err, (w, err)
    return err


def _accepted(capsys, path, *words):
    assert cli.main(["check", path]) == 0
    out = capsys.readouterr().out
    for w in words:
        assert w in out, (w, out)
    return out


def test_calibrated_airspeed_and_mach_in_the_isa():
    assert cas_of(100.0, 0.0) == pytest.approx(100.0, abs=1e-9)   # sea level: CAS = TAS
    for h in (0.0, 3000.0, 11000.0, 13000.0):
        assert tas_of_cas(cas_of(230.0, h), h) == pytest.approx(230.0, rel=1e-12)
    assert mach(380.0, 3000.0) == pytest.approx(1.1565, abs=1e-4)   # a = 328.6 m/s
    # 350 KCAS is 206.1 m/s true at 3000 m; Mmo 0.82 sets it above the crossover (at
    # 11000 m geometric, 10981 m geopotential, the speed of sound is 295.15 m/s)
    assert top_speed(350.0, 0.82, 3000.0) == (pytest.approx(206.10, abs=0.01), "vmo")
    assert top_speed(350.0, 0.82, 11000.0) == (pytest.approx(0.82 * 295.153, abs=0.01),
                                               "mmo")
    assert top_speed(math.inf, math.inf, 0.0) == (math.inf, "")


def test_the_table_names_wheel_aircraft_with_sources():
    wheel = set(wheel_aircraft())
    for name, e in table().items():
        assert name in wheel, name
        assert e["name"] in ("Vmo", "Vno") and 50 < e["kcas"] < 400 and e["source"], name
        assert e.get("mmo") is None or 0.5 < e["mmo"] < 1.0, name


def test_a320_and_737_at_jet_speeds_are_refused_naming_vmo(tmp_path, capsys):
    err = _refused(capsys, _mission(tmp_path, "A320", 3000, 192, sp_vt=380),
                   "legs[0].setpoints.vt_mps: 380 m/s at 3000 m", "Mach 1.16",
                   "A320's Vmo 350 KCAS", "EASA TCDS", "allowed: up to 206.1 m/s at 3000 m")
    assert "662 KCAS" in err
    _refused(capsys, _mission(tmp_path, "737", 3000, 161, sp_vt=260),
             "260 m/s at 3000 m is 445 KCAS", "737's Vmo 340 KCAS", "A16WE",
             "up to 200.3 m/s at 3000 m")


def test_fly_refuses_it_too_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "run"
    assert cli.main(["fly", _mission(tmp_path, "A320", 3000, 192, sp_vt=380), "--out",
                     str(out)]) == 2
    err = without_progress(capsys.readouterr().err).strip()
    assert "\n" not in err and "A320's Vmo 350 KCAS" in err, err
    assert not (out / "flight.csv").exists()


def test_above_the_crossover_mmo_is_the_limit(tmp_path, capsys):
    # 250 m/s at 11000 m: 268 KCAS (under Vmo) but Mach 0.85
    _refused(capsys, _mission(tmp_path, "A320", 11000, 230, sp_vt=250),
             "Mach 0.85", "A320's Mmo 0.82", "up to 242 m/s at 11000 m")
    # an initial airspeed is held to it too
    _refused(capsys, _mission(tmp_path, "737", 3000, 230), "initial.vt_mps", "Vmo 340")


def test_a_climb_is_checked_at_both_ends(tmp_path, capsys):
    # 240 m/s is Mach 0.81 at 11000 m but 388 KCAS where the leg starts, at 5000 m
    _refused(capsys, _mission(tmp_path, "A320", 5000, 180, sp_vt=240, sp_h=11000),
             "240 m/s at 5000 m", "Vmo 350", "at 5000-11000 m")


def test_their_cruise_is_accepted_and_says_which_limit_applies(tmp_path, capsys):
    _accepted(capsys, _mission(tmp_path, "A320", 3000, 192),
              "speed limit Vmo 350 KCAS, Mmo 0.82, the aircraft's (EASA TCDS",
              "206.1 m/s at 3000 m")
    _accepted(capsys, _mission(tmp_path, "737", 3000, 161), "Vmo 340 KCAS, Mmo 0.82")
    _accepted(capsys, _mission(tmp_path, "A320", 11000, 230, sp_vt=240))


def test_a_mission_limit_tightens_and_is_used(tmp_path, capsys):
    tight = "limits: {vmo_kcas: 330}"
    _accepted(capsys, _mission(tmp_path, "A320", 3000, 192, extra=tight),
              "speed limit Vmo 330 KCAS, Mmo 0.82, the mission's", "194.5 m/s at 3000 m")
    _refused(capsys, _mission(tmp_path, "A320", 3000, 192, sp_vt=200, extra=tight),
             "200 m/s at 3000 m", "A320's Vmo 330 KCAS (the mission's limits: vmo_kcas 330)",
             "up to 194.5 m/s")
    _refused(capsys, _mission(tmp_path, "A320", 11000, 200, sp_vt=225,
                              extra="limits: {mmo: 0.75}"), "Mmo 0.75", "Mach 0.76")


@pytest.mark.parametrize("limits, words", [
    ("{vmo_kcas: 400}", ("limits.vmo_kcas: 400 is out of range", "at most 350 kt",
                         "the aircraft's Vmo (EASA")),
    ("{mmo: -1}", ("limits.mmo: -1 is out of range", "above 0, at most 0.82")),
    ("{mmo: fast}", ("limits.mmo: is the string 'fast'", "a number")),
    ("{vne_kcas: 300}", ("limits.vne_kcas: unknown key", "vmo_kcas, mmo")),
    ("{}", ("limits: is empty", "vmo_kcas and/or mmo")),
    ("300", ("limits: is", "a mapping")),
])
def test_a_bad_limit_is_one_line(tmp_path, capsys, limits, words):
    _refused(capsys, _mission(tmp_path, "A320", 3000, 192, extra=f"limits: {limits}"),
             *words)


def test_a_derived_default_may_be_replaced(tmp_path, capsys):
    lim = limits_for("c310")   # not in the table: the largest level speed as CAS
    assert lim.speed.kind == "derived" and lim.speed.kcas == 181.0
    assert lim.speed.mmo == math.inf                          # a propeller aircraft
    _accepted(capsys, _mission(tmp_path, "c310", 1000, 60, extra="limits: {vmo_kcas: 200}"),
              "Vmo 200 KCAS, the mission's")


def test_the_soft_bounds_respect_the_limit(tmp_path, capsys):
    a320 = limits_for("A320")
    assert a320.notes["vt_bound_max"] == 462.9      # 1.2 x the model's level top speed
    # the mission-wide bound: the fastest the limit allows anywhere (at the crossover)
    assert a320.state_bounds["vt"][1] == a320.envelope["vt"][1] == 254.1
    # each leg's: what it allows at the leg's altitudes (a descent: at its bottom)
    path = _mission(tmp_path, "A320", 8000, 200, sp_h=3000)
    mission = load_mission(path)
    assert mission.legs[0].speed_cap_mps == 206.1
    target = make_target(mission.legs[0], np.zeros(12), mission.settings)
    assert target.x_max[STATE_INDEX["vt"]] == 206.1
    _accepted(capsys, path, "vt_mps 99.6..206.1 (the speed limit at the leg's altitudes)")
    # the c172p's Vno allows more than its model flies level: its bounds are unchanged
    c172p = limits_for("c172p")
    assert c172p.envelope["vt"] == (32.7, 73.7) and c172p.state_bounds["vt"] == (28.9, 84.3)


def test_above_the_ceiling_is_refused_with_the_figure(tmp_path, capsys):
    _refused(capsys, _mission(tmp_path, "A320", 3000, 192, sp_h=15000),
             "legs[0].setpoints.h_m: 15000 m is above the A320's ceiling 13720 m",
             "allowed: 100 to 13720 m")
    _refused(capsys, _mission(tmp_path, "A320", 14000, 200),
             "initial.h_m: 14000 m is above the A320's ceiling 13720 m")
    _accepted(capsys, _mission(tmp_path, "A320", 13000, 200))


def test_substeps_the_rollout_diverges_at_are_refused(tmp_path, capsys):
    lim = limits_for("c310")
    assert lim.substeps == 8 and lim.notes["fastest_mode_per_s"] == pytest.approx(36.0,
                                                                                   abs=0.5)
    assert limits_for("c172p").substeps == 3        # the default: c172p flights unchanged
    _refused(capsys, _mission(tmp_path, "c310", 1000, 60, extra="controller: {substeps: 3}"),
             "controller.substeps: 3 at dt_s 0.5", "c310's prediction diverge",
             "allowed: 8 or more")
    _refused(capsys, _mission(tmp_path, "c310", 1000, 60,
                              extra="controller: {substeps: 8, dt_s: 1.0}"),
             "allowed: 16 or more")
    _accepted(capsys, _mission(tmp_path, "c310", 1000, 60), "RK4 substeps >= 8")


@pytest.mark.slow
def test_the_c310_turns_at_60_mps_without_a_fallback(tmp_path):
    from autopilot.flight import fly
    from autopilot.record.log import read_log

    path = tmp_path / "c310.yaml"
    path.write_text(yaml.safe_dump({
        "mission": "c310-heading", "aircraft": "c310", "sensors": "ideal",
        "initial": {"h_m": 1000, "vt_mps": 60, "psi_deg": 0},
        "legs": [{"name": "turn", "setpoints": {"vt_mps": 60, "psi_deg": 90, "h_m": 1000},
                  "end": {"duration_s": 30}}]}))
    result = fly(load_mission(path), tmp_path / "run", plots=False)
    assert result.status == "complete", result.reason
    log = read_log(tmp_path / "run" / "flight.csv")
    assert int(np.sum(log["fallback"])) == 0
    assert log["psi_deg"][-1] > 60.0               # well into the turn after 30 s
    assert np.max(np.abs(np.asarray(log["h_m"]) - 1000.0)) < 5.0
