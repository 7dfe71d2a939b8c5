"""Finding an aircraft: a wheel name, a folder of the user's own, JSBSim's search rules."""

import shutil

import pytest
from aircraft_live import new_fdm

from autopilot.aircraft import load, locate, wheel_aircraft
from autopilot.aircraft.definition import read_definition
from autopilot.aircraft.locate import closest, wheel_root
from autopilot.core.errors import AutopilotError


def test_wheel_names():
    names = wheel_aircraft()
    assert {"c172p", "c182", "pa28", "J3Cub", "t6texan2", "737"} <= set(names)
    f = locate("737")
    assert f.in_wheel and f.main == wheel_root() / "aircraft" / "737" / "737.xml"


def test_an_unknown_name_gives_the_closest_ones_in_one_line():
    with pytest.raises(AutopilotError) as e:
        locate("c127p")
    msg = str(e.value)
    assert "\n" not in msg and "'c127p'" in msg
    assert "closest: c172p" in msg or "c172p" in msg.split("closest:")[1]
    assert closest("C182", wheel_aircraft())[0] == "c182"          # case-insensitive
    with pytest.raises(AutopilotError, match="closest: .*737"):
        locate("738")


def test_a_folder_of_the_users_own_loads_and_matches_the_wheel_model(tmp_path):
    src = wheel_root() / "aircraft" / "c172p"
    mine = tmp_path / "mycessna"
    mine.mkdir()
    shutil.copy(src / "c172p.xml", mine / "mycessna.xml")
    by_folder = load(mine)
    by_file = load(mine / "mycessna.xml")
    wheel = load("c172p")
    assert not by_folder.files.in_wheel and by_folder.name == "mycessna"
    assert by_file.files.main == by_folder.files.main
    # the same definition gives the same model
    assert by_folder.mass.weight_lbs == wheel.mass.weight_lbs
    assert list(by_folder.aero.values) == list(wheel.aero.values)
    # and JSBSim flies it from that folder the same way
    fdm = new_fdm(tmp_path)
    assert fdm.load_model("mycessna")


def test_folders_without_a_model_are_refused(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(AutopilotError, match="empty.xml does not exist"):
        locate(tmp_path / "empty")
    with pytest.raises(AutopilotError, match="no such folder"):
        locate(tmp_path / "nowhere" / "x")
    with pytest.raises(AutopilotError, match="no such file"):
        locate(tmp_path / "x.xml")


def test_systems_and_engines_are_looked_for_as_jsbsim_does():
    """J3Cub keeps its systems in Systems/ and its engine and propeller in Engines/
    (file names with blanks); the c172p's engine is the wheel's."""
    j3 = locate("J3Cub")
    d = read_definition(j3)
    assert j3.directory / "Systems" / "Conventional Controls.xml" in d.read_files
    assert j3.engine_file("Continental A-65-8") == j3.directory / "Engines" / \
        "Continental A-65-8.xml"
    c = locate("c172p")
    assert c.engine_file("eng_io320") == wheel_root() / "engine" / "eng_io320.xml"
    assert c.engine_file("no-such-engine") is None
    assert c.system_file("no-such-system") is None


def test_an_aerodynamics_include_is_read(tmp_path):
    """``<aerodynamics file=...>`` in the aircraft folder completes the section."""
    src = (wheel_root() / "aircraft" / "c172p" / "c172p.xml").read_text()
    start, end = src.index("<aerodynamics>"), src.index("</aerodynamics>")
    aero = src[start:end + len("</aerodynamics>")]
    d = tmp_path / "split"
    d.mkdir()
    (d / "split.xml").write_text(src[:start] + '<aerodynamics file="aero"/>' +
                                 src[end + len("</aerodynamics>"):])
    (d / "aero.xml").write_text('<?xml version="1.0"?>\n' + aero)
    ac = load(d)
    assert d / "aero.xml" in ac.definition.read_files
    assert list(ac.aero.values) == list(load("c172p").aero.values)
