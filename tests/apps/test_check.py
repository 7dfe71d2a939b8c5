"""``autopilot check``: every shipped mission is valid and shown as it will fly; every
broken file gets exactly the line ``autopilot fly`` gives, exit 2."""

from pathlib import Path

import c172p_facts as facts
import pytest
from flown import without_progress

from autopilot.apps.check import describe_mission
from autopilot.apps.cli import main
from autopilot.mission import load_mission

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "missions").rglob("*.yaml"))
BAD = sorted((ROOT / "tests" / "bad_missions").glob("*.yaml"))

CUSTOM = """
mission: custom
initial: {h_m: 1200, vt_mps: 50, psi_deg: 270, turbulence: {severity: 2, seed: 5}}
controller: {hp: 30, hc: 25, engine_lag_s: 0}
bounds:
  inputs: {de_deg: [-40, 40]}
  states: {phi_deg: [-25, 25]}
legs:
  - name: hold
    setpoints: {vt_mps: 50, h_m: 1200, psi_deg: "-30"}
    q: {vt_mps: 10, h_m: 10, psi_deg: 1}
    r: {thtl: 0.2, de_deg: 0.1, da_deg: 0.1, dr_deg: 0.3}
    typical: {h_m: 50}
    bounds: {rates: {de_dps: [-1, 3]}, states: {h_m: [1000, 1400]}}
    end: {duration_s: 10.2}
  - name: settle
    setpoints: {vt_mps: 50, h_m: 1250}
    q: {vt_mps: 10, h_m: 10}
    end: {settled: {tolerances: {h_m: 2}, for_s: 5}, max_s: 60}
"""


def test_every_shipped_mission_is_valid_and_reported(capsys):
    assert len(SHIPPED) >= 8
    assert main(["check", *map(str, SHIPPED)]) == 0
    out = capsys.readouterr().out
    for path in SHIPPED:
        m = load_mission(path)
        assert (f"{path}: valid mission '{m.name}', {len(m.legs)} leg"
                f"{'s' * (len(m.legs) != 1)}, at most {m.longest_s:g} s") in out
    n_legs = sum(len(load_mission(p).legs) for p in SHIPPED)
    assert out.count("\n    ends        ") == n_legs
    assert out.count("\n    inputs      ") == n_legs


def _fly_error(path, tmp_path, capsys) -> str:
    assert main(["fly", str(path), "--out", str(tmp_path / "never"), "--quiet"]) == 2
    return without_progress(capsys.readouterr().err)


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_broken_file_gives_the_same_line_as_fly(path, tmp_path, capsys):
    assert main(["check", str(path)]) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    lines = without_progress(cap.err).splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"autopilot: error: {path}: ")
    assert without_progress(cap.err) == _fly_error(path, tmp_path, capsys)


def test_check_stops_at_the_first_broken_file(capsys):
    climb, bad, turn = ROOT / "missions/climb.yaml", BAD[0], ROOT / "missions/turn.yaml"
    assert main(["check", str(climb), str(bad), str(turn)]) == 2
    cap = capsys.readouterr()
    assert f"{climb}: valid mission 'climb'" in cap.out and str(turn) not in cap.out
    err = without_progress(cap.err)
    assert err.startswith(f"autopilot: error: {bad}: ") and err.count("\n") == 1


def test_unreadable_paths_are_one_line_too(tmp_path, capsys):
    assert main(["check", str(tmp_path / "missing.yaml")]) == 2
    assert without_progress(capsys.readouterr().err) == \
        f"autopilot: error: {tmp_path / 'missing.yaml'}: no such file; allowed: a mission " \
        "YAML file\n"
    assert main(["check"]) == 2
    err = without_progress(capsys.readouterr().err)
    assert "the following arguments are required: MISSION" in err


def test_paper_bounds_meet_the_c172p_range():
    """The paper's aileron -20..20 deg is the c172p's -14.9972..19.9962 in S-L signs."""
    d = describe_mission(load_mission(ROOT / "missions/climb.yaml"))
    (leg,) = d["legs"]
    b = leg["bounds"]
    assert b["inputs"]["da_deg"] == {"min": pytest.approx(-14.9972, abs=1e-4),
                                     "max": pytest.approx(19.9962, abs=1e-4),
                                     "aircraft_limit": ["min", "max"], "leg": False}
    assert b["inputs"]["de_deg"]["min"] == -20.0 and b["inputs"]["de_deg"]["aircraft_limit"] == []
    assert b["inputs"]["thtl"]["aircraft_limit"] == []
    assert b["rates"]["de_dps"] == {"min": -2.0, "max": 2.0, "leg": False}
    assert b["states"]["alpha_deg"]["max"] == pytest.approx(16.0)
    assert set(b["states"]) == {"vt_mps", "alpha_deg", "beta_deg", "h_m"}
    assert leg["setpoints"] == {"vt_mps": 45.0, "beta_deg": 0.0, "phi_deg": 0.0,
                                "psi_deg": 0.0, "h_m": 1500.0}
    assert leg["end"] == {"duration_s": 300.0, "flown_s": 300.0,
                          "settled": {"tolerances": {"h_m": 3.0}, "for_s": 10.0,
                                      "ends_leg": False}}


def test_a_file_with_every_kind_of_override(tmp_path, capsys):
    path = tmp_path / "custom.yaml"
    path.write_text(CUSTOM)
    d = describe_mission(load_mission(path))
    hold, settle = d["legs"]
    assert d["overrides"] == {"hp": 30, "hc": 25, "engine_lag_s": 0.0}
    assert d["controller"]["hp"] == 30 and d["controller"]["dt_s"] == 0.5
    assert hold["setpoints"]["psi_deg"] == {"relative_deg": -30.0}
    assert hold["r"] == {"thtl": 0.2, "de_deg": 0.1, "da_deg": 0.1, "dr_deg": 0.3}
    assert hold["typical"] == pytest.approx({"vt_mps": 2.5, "beta_deg": 1.0, "psi_deg": 5.0,
                                             "h_m": 50.0})   # beta: held by default
    de = hold["bounds"]["inputs"]["de_deg"]  # asked -40..40: the elevator's whole travel
    assert (de["min"], de["max"]) == pytest.approx((-facts.ELEVATOR_DEG_PER_CMD_NEG,
                                                    facts.ELEVATOR_DEG_PER_CMD_POS), abs=1e-4)
    assert de["aircraft_limit"] == ["min", "max"] and de["leg"] is False
    assert hold["bounds"]["rates"]["de_dps"] == {"min": -1.0, "max": 3.0, "leg": True}
    assert hold["bounds"]["states"]["h_m"] == {"min": 1000.0, "max": 1400.0, "leg": True}
    assert hold["bounds"]["states"]["phi_deg"]["max"] == pytest.approx(25.0)
    # the c172p's derived soft bound: 500 m above its ceiling (docs/aircraft.md)
    assert settle["bounds"]["states"]["h_m"] == {"min": 0.0, "max": 6500.0, "leg": False}
    assert settle["bounds"]["rates"]["de_dps"]["max"] == 2.0
    assert hold["end"] == {"duration_s": 10.2, "flown_s": 10.5}  # whole periods of 0.5 s
    assert settle["end"]["max_s"] == 60.0 and settle["end"]["settled"]["ends_leg"] is True

    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"{path}: valid mission 'custom', 2 legs, at most 70.2 s"
    line = {ln.split()[0]: ln for ln in out[1:] if ln.startswith("  ") and
            not ln.startswith("   ")}
    assert "turbulence severity 2, seed 5" in line["initial"]
    assert line["controller"].endswith("set in the file: hp 30, hc 25, engine_lag_s 0")
    assert line["aircraft"].startswith("  aircraft    c172p")
    assert line["sensors"] == "  sensors     realistic, noise seed 0; offset-free on"   # defaults
    assert "    set points  vt_mps 50, beta_deg 0, psi_deg -30 (from the heading at the " \
           "leg's start), h_m 1200" in out
    assert "    ends        after 10.2 s (flown: 10.5 s, whole control periods)" in out
    assert any(ln.startswith("    rates       ") and "de_dps -1..3 (this leg)" in ln
               for ln in out)
    # the c172p's range, -27.9947..22.9957 deg, printed rounded; the dict
    # above keeps the exact values
    assert any("de_deg -27.99..23 (the aircraft's range)" in ln for ln in out)
    assert not any("27.9947" in ln or "22.9957" in ln for ln in out)
    assert "    ends        when settled (h_m within 2 for 5 s), at the latest after 60 s " \
           "(then marked not settled)" in out


CAMPAIGNS = sorted((ROOT / "campaigns").glob("*.yaml"))
BAD_CAMPAIGNS = sorted((ROOT / "tests" / "bad_campaigns").glob("*.yaml"))


def test_every_shipped_campaign_is_valid_and_reported(capsys):
    """Every run drawn and its mission validated, the base mission shown as it flies."""
    assert len(CAMPAIGNS) >= 2
    assert main(["check", *map(str, CAMPAIGNS)]) == 0
    out = capsys.readouterr().out
    from autopilot.apps.campaign.spec import load_campaign

    for path in CAMPAIGNS:
        c = load_campaign(path)
        assert f"campaign {c.name}  ({path})" in out
        assert f"runs {c.runs}, seed {c.seed}, every run's mission valid" in out
        assert f"valid mission '{c.mission.name}'" in out
    assert out.count("\n  dispersions\n") == len(CAMPAIGNS)


@pytest.mark.parametrize("path", BAD_CAMPAIGNS, ids=[p.stem for p in BAD_CAMPAIGNS])
def test_broken_campaign_gives_the_same_line_as_campaign(path, tmp_path, capsys):
    assert main(["check", str(path)]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and without_progress(cap.err).count("\n") == 1
    assert main(["campaign", str(path), "--out", str(tmp_path / "never"), "--quiet"]) == 2
    assert without_progress(capsys.readouterr().err) == without_progress(cap.err)
    assert not (tmp_path / "never").exists()


def test_check_says_which_states_each_leg_holds_and_leaves_free(tmp_path, capsys):
    path = tmp_path / "custom.yaml"
    path.write_text(CUSTOM.replace("setpoints: {vt_mps: 50, h_m: 1250}",
                                   "setpoints: {vt_mps: 50, h_m: 1250, beta_deg: free}"))
    hold, settle = describe_mission(load_mission(path))["legs"]
    assert hold["holds"] == ["vt_mps", "beta_deg", "psi_deg", "h_m"]
    assert hold["by_default"] == ["beta_deg"] and hold["released"] == []
    assert "beta_deg" not in hold["free"] and "phi_deg" in hold["free"]
    assert settle["holds"] == ["vt_mps", "phi_deg", "h_m"]      # no heading: wings level
    assert settle["released"] == ["beta_deg"]
    assert settle["free"][:3] == ["alpha_deg", "beta_deg", "theta_deg"]
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert ("    holds       vt_mps, beta_deg (by default: coordinated flight), psi_deg, "
            "h_m") in out
    free = [ln for ln in out if ln.startswith("    free        ")]
    assert free[0].startswith("    free        alpha_deg within -16..16, phi_deg within "
                              "-25..25, theta_deg")
    assert "beta_deg (set free by this leg) within -15..15" in free[1]
