"""A user's own aircraft through the commands: ``aircraft:`` and --aircraft.

Broken aircraft folders next to a mission file, an aircraft that does not exist, set
points outside an aircraft's envelope and a trim it cannot reach: each is one line on
stderr, exit code 2, and nothing written.  A folder laid out like the wheel's (a copy
of the c182 under another name) flies.
"""

import json
import re
import shutil
from pathlib import Path

import pytest
import test_aircraft_bad as bad

from autopilot.aircraft.locate import wheel_root
from autopilot.apps import cli

WHEEL = wheel_root() / "aircraft"
ENGINES = wheel_root() / "engine"


def _mission(folder: Path, aircraft: str, h=1000, vt=45, **leg) -> Path:
    sp = {"vt_mps": vt, "h_m": h, **leg}
    text = "\n".join([
        "mission: user-aircraft",
        f"aircraft: {aircraft}",
        f"initial: {{h_m: {h}, vt_mps: {vt}, psi_deg: 0}}",
        "legs:",
        "  - name: level",
        "    setpoints: {" + ", ".join(f"{k}: {v}" for k, v in sp.items()) + "}",
        "    end: {duration_s: 20}"]) + "\n"
    path = folder / "mission.yaml"
    path.write_text(text)
    return path


def _one_line_exit_2(capsys, argv, *words):
    assert cli.main(argv) == 2
    # one error line (a cold cache's compile or first-use notice may come before it: a
    # command says it before the silent compile and trims, and the trim it then fails
    # is the plant's; a plain progress line off a terminal likewise)
    err = "\n".join(ln for ln in capsys.readouterr().err.strip().splitlines()
                    if not ln.startswith(("autopilot: compiling", "autopilot: first use",
                                          "autopilot: [")))
    assert "\n" not in err and err.startswith("autopilot: error:"), err
    for w in words:
        assert w in err, (w, err)
    return err


#: eight ways to break a copy of the c172p: (name, edit of the main file's text)
BREAKS = {
    "unknown-operator": lambda t: t.replace("<product>", "<produkt>", 1).replace(
        "</product>", "</produkt>", 1),
    "table-shape": lambda t: t.replace(bad.CDWBH_ROW, "0.0000	0.0052	0.0168	0.0251", 1),
    "breakpoints": lambda t: t.replace("0.0175	0.0099	0.0248", "-0.0524	0.0099	0.0248", 1),
    "unknown-property": lambda t: t.replace("<property>aero/qbar-psf</property>",
                                            "<property>aero/qbar-pfs</property>", 1),
    "malformed-xml": lambda t: t.replace("</metrics>", "", 1),
    "missing-include": lambda t: t.replace("<flight_control", '<system file="no-such"/>\n'
                                           "    <flight_control", 1),
    "unknown-unit": lambda t: t.replace('unit="FT2"', 'unit="FURLONG2"', 1),
    "no-metrics": lambda t: t[:t.index("<metrics>")] + t[t.index("</metrics>") + 10:],
}


@pytest.mark.parametrize("name", sorted(BREAKS))
def test_a_broken_aircraft_folder_is_one_line_exit_2_nothing_written(name, tmp_path,
                                                                      capsys):
    text = BREAKS[name](bad.C172)
    assert text != bad.C172, name                      # the edit applies
    bad._write(tmp_path, text)
    mission = _mission(tmp_path, "broken")
    out = tmp_path / "run"
    _one_line_exit_2(capsys, ["fly", str(mission), "--out", str(out)], "aircraft",
                     "broken")
    assert not out.exists()
    _one_line_exit_2(capsys, ["check", str(mission)], "broken")


def test_an_aircraft_that_does_not_exist_names_the_closest(tmp_path, capsys):
    mission = _mission(tmp_path, "c172")
    err = _one_line_exit_2(capsys, ["check", str(mission)], "c172p")
    assert "closest" in err
    for argv in (["fly", "missions/climb.yaml", "--aircraft", "c183", "--out",
                  str(tmp_path / "fly")],
                 ["duel", "missions/climb.yaml", "--aircraft", "c183", "--out",
                  str(tmp_path / "duel")],
                 ["compare", "--aircraft", "c183", "--out", str(tmp_path / "cmp")],
                 ["bench", "--aircraft", "c183", "--quick", "--out", str(tmp_path / "b")],
                 ["campaign", "campaigns/heading-dispersed.yaml", "--aircraft", "c183",
                  "--out", str(tmp_path / "camp")],
                 ["check", "--aircraft", "c183"]):
        _one_line_exit_2(capsys, argv, "c183", "c182")
        assert not any(p.name in ("fly", "duel", "cmp", "b", "camp")
                       for p in tmp_path.iterdir()), argv


def test_set_points_outside_the_aircraft_envelope(tmp_path, capsys):
    # the paper's climb (45 m/s) is below the 737's least set point speed
    _one_line_exit_2(capsys, ["fly", "missions/climb.yaml", "--aircraft", "737", "--out",
                              str(tmp_path / "x")], "vt_mps", "the 737's envelope")
    assert not (tmp_path / "x").exists()
    mission = _mission(tmp_path, "pa28", h=2500, vt=45)    # above the pa28's ceiling
    _one_line_exit_2(capsys, ["check", str(mission)], "h_m", "1290")


def test_a_trim_the_aircraft_cannot_reach(tmp_path, capsys):
    # inside the pa28's envelope, but level flight at 1250 m and 30 m/s needs more
    # than full throttle: JSBSim's trim fails when the flight starts
    mission = _mission(tmp_path, "pa28", h=1250, vt=31)
    out = tmp_path / "run"
    err = _one_line_exit_2(capsys, ["fly", str(mission), "--out", str(out)], "trim")
    assert "pa28" in err or "1250" in err
    assert not (out / "flight.csv").exists()


def test_a_folder_laid_out_like_the_wheel_flies(tmp_path, capsys):
    """A user's aircraft: the c182's definition in a folder of its own under another
    name, its engine and propeller in the folder's Engines/, named by a path relative
    to the mission file."""
    mine = tmp_path / "aircraft" / "myplane"
    (mine / "Engines").mkdir(parents=True)
    shutil.copy(WHEEL / "c182" / "c182.xml", mine / "myplane.xml")
    text = (mine / "myplane.xml").read_text()
    for name in set(re.findall(r'<(?:engine|thruster) file="([^"]+)"', text)):
        shutil.copy(ENGINES / f"{name}.xml", mine / "Engines" / f"{name}.xml")
    mission = _mission(tmp_path, "aircraft/myplane", h=1000, vt=50, psi_deg=20)
    out = tmp_path / "run"
    assert cli.main(["fly", str(mission), "--out", str(out), "--quiet", "--no-plots"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["aircraft"] == "myplane" and summary["status"] == "complete"
