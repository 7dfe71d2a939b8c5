"""Engines and thrusters read from the jsbsim wheel's XML, and the files refused.

Expected numbers are the wheel's own files (aircraft/<name>/<name>.xml, engine/*.xml,
aircraft/J3Cub/Engines/*.xml), converted as JSBSim converts them.
"""

import math
import shutil
from pathlib import Path

import jsbsim
import numpy as np
import pytest

from autopilot.aircraft.propulsion.entry import locate
from autopilot.aircraft.propulsion.xml import read_propulsion, resolve_engine_file
from autopilot.aircraft.xml.tables import read_table_data
from autopilot.aircraft.xml.tree import read as read_xml
from autopilot.core.errors import AutopilotError
from autopilot.core.units import KGM2_PER_SLUGFT2_PROPELLER

ROOT = Path(jsbsim.get_default_root_dir())
ENGINE_DIR = ROOT / "engine"


def spec_of(name):
    return read_propulsion(*locate(name))


def test_c172p_piston_and_fixed_pitch_propeller():
    (eng,) = spec_of("c172p").engines
    assert eng.kind == "piston" and eng.name == "IO320" and eng.file.name == "eng_io320.xml"
    thr = eng.thruster
    assert thr.kind == "propeller" and thr.file.name == "prop_75in2f.xml"
    assert thr.location_in == (-37.7, 0.0, 26.6)
    np.testing.assert_allclose(thr.location_m, (-0.95758, 0.0, 0.67564), rtol=1e-12)
    assert thr.transform == (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -0.0, 0.0, 1.0)
    prop = thr.propeller
    assert prop.diameter_m == pytest.approx(1.905, rel=1e-12)           # 75 in
    assert prop.ixx_kgm2 == pytest.approx(1.67 * KGM2_PER_SLUGFT2_PROPELLER, rel=1e-12)
    assert (prop.sense, prop.sense_multiplier, prop.p_factor_in) == (1.0, 1.0, 5.0)
    assert not prop.variable_pitch and prop.min_pitch_deg == 22.0
    assert prop.c_thrust.ndim == 1 and prop.c_thrust.y[0] == 0.073        # CT(J = 0)
    assert prop.c_thrust.y[list(prop.c_thrust.x).index(1.2)] == -0.006
    assert prop.ct_mach is not None and prop.cp_mach is not None


def test_constant_speed_propellers_of_c182_and_pa28_have_2d_tables():
    for name, pitch, rpm in (("c182", (17.0, 31.8), (900.0, 2400.0)),
                             ("pa28", (11.0, 27.0), (700.0, 2700.0))):
        prop = spec_of(name).engines[0].thruster.propeller
        assert (prop.min_pitch_deg, prop.max_pitch_deg) == pitch
        assert (prop.min_rpm, prop.max_rpm) == rpm and prop.constant_speed
        assert prop.variable_pitch and prop.c_thrust.ndim == 2 and prop.c_power.ndim == 2
        assert prop.c_thrust.v.shape == (len(prop.c_thrust.rows), len(prop.c_thrust.cols))


def test_j3cub_engine_from_its_own_folder_and_version_flips_the_angular_momentum():
    (eng,) = spec_of("J3Cub").engines
    assert eng.file == ROOT / "aircraft" / "J3Cub" / "Engines" / "Continental A-65-8.xml"
    prop = eng.thruster.propeller
    assert eng.thruster.file.name == "CM7445 MCCauley.xml"
    assert prop.sense == 1.0 and prop.sense_multiplier == -1.0      # version="1.01" > 1
    assert prop.p_factor_in == 0.0                                     # no <p_factor>


def test_turbines_of_t6texan2_and_737_drive_direct_thrusters():
    (t6,) = spec_of("t6texan2").engines
    assert (t6.kind, t6.thruster.kind, t6.thruster.propeller) == ("turbine", "direct", None)
    left, right = spec_of("737").engines
    assert left.file.name == right.file.name == "CFM56.xml"
    assert left.thruster.location_in == (540.0, -193.0, -40.0)
    assert right.thruster.location_in == (540.0, 193.0, -40.0)


def test_every_wheel_aircraft_reads_or_is_refused_in_one_line():
    kinds, refused = set(), []
    for folder in sorted((ROOT / "aircraft").iterdir()):
        xml = folder / f"{folder.name}.xml"
        if not xml.is_file():
            continue
        try:
            for eng in read_propulsion(xml, ENGINE_DIR).engines:
                kinds.add((eng.kind, eng.thruster.kind))
        except AutopilotError as exc:
            assert "\n" not in str(exc) and "not modelled" in str(exc), str(exc)
            refused.append(folder.name)
    assert {("piston", "propeller"), ("turbine", "direct"), ("turboprop", "propeller"),
            ("turbine", "propeller"), ("electric", "direct")} <= kinds
    assert sorted(refused) == ["F450", "J246", "X15", "ah1s", "x24b"]   # rockets, rotors


def test_thruster_orientation_is_fgforce_transform(tmp_path):
    xml = _aircraft(tmp_path, thruster='<thruster file="direct"><location unit="IN">'
                    "<x>1</x><y>2</y><z>3</z></location><orient unit=\"DEG\"><roll>0</roll>"
                    "<pitch>5</pitch><yaw>-3</yaw></orient></thruster>",
                    engine='<engine file="CFM56">')
    thr = read_propulsion(xml, ENGINE_DIR).engines[0].thruster
    mt = np.array(thr.transform).reshape(3, 3)
    p, y = math.radians(5.0), math.radians(-3.0)
    # the thrust axis (first column): pitched up 5 deg (body z up is negative), yawed -3
    np.testing.assert_allclose(mt[:, 0], [math.cos(p) * math.cos(y),
                                          math.cos(p) * math.sin(y), -math.sin(p)])
    np.testing.assert_allclose(mt @ mt.T, np.eye(3), atol=1e-15)
    assert thr.orient_rad == pytest.approx((0.0, p, y))


def test_aircraft_engines_folder_comes_before_the_root_engine_folder(tmp_path):
    xml = _aircraft(tmp_path)
    own = tmp_path / "testac" / "Engines"
    own.mkdir()
    text = (ENGINE_DIR / "eng_io320.xml").read_text().replace('name="IO320"',
                                                               'name="own copy"')
    (own / "eng_io320.xml").write_text(text)
    assert read_propulsion(xml, ENGINE_DIR).engines[0].name == "own copy"
    (own / "eng_io320.xml").unlink()
    assert read_propulsion(xml, ENGINE_DIR).engines[0].name == "IO320"
    node = read_xml(xml)
    with pytest.raises(AutopilotError, match="no nosuch.xml in"):
        resolve_engine_file("nosuch", node, xml.parent, ENGINE_DIR)


# -------------------------------------------------------------------------- bad files
C172_THRUSTER = ('<thruster file="prop_75in2f"><location unit="IN"><x>-37.7</x><y>0</y>'
                 "<z>26.6</z></location><sense>1</sense><p_factor>5</p_factor></thruster>")


def _aircraft(tmp_path, engine='<engine file="eng_io320">', thruster=C172_THRUSTER,
              extra=""):
    """An aircraft folder whose main file holds only a propulsion section."""
    folder = tmp_path / "testac"
    folder.mkdir(exist_ok=True)
    xml = folder / "testac.xml"
    xml.write_text('<?xml version="1.0"?>\n<fdm_config name="testac">\n <propulsion>\n'
                   f"  {engine}\n   {thruster}\n  </engine>\n{extra} </propulsion>\n"
                   "</fdm_config>\n")
    return xml


def _prop_file(tmp_path, mutate):
    """An aircraft using a copy of the c172p's propeller changed by ``mutate``."""
    xml = _aircraft(tmp_path, thruster=C172_THRUSTER.replace("prop_75in2f", "myprop"))
    own = tmp_path / "testac" / "Engines"
    own.mkdir(exist_ok=True)
    (own / "myprop.xml").write_text(mutate((ENGINE_DIR / "prop_75in2f.xml").read_text()))
    return xml


def _one_line_error(xml):
    with pytest.raises(AutopilotError) as info:
        read_propulsion(xml, ENGINE_DIR)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


def test_missing_thruster(tmp_path):
    msg = _one_line_error(_aircraft(tmp_path, thruster=""))
    assert "testac.xml:4: <engine>: has no <thruster>" in msg


def test_unknown_engine_type(tmp_path):
    xml = _aircraft(tmp_path, engine='<engine file="weird">')
    own = tmp_path / "testac" / "Engines"
    own.mkdir()
    (own / "weird.xml").write_text('<?xml version="1.0"?>\n<steam_engine name="x"/>\n')
    msg = _one_line_error(xml)
    assert "weird.xml:2: <steam_engine" in msg and "unknown engine type" in msg
    assert "allowed: piston_engine, turbine_engine, turboprop_engine, electric_engine" in msg


def test_unknown_and_unmodelled_thruster_types(tmp_path):
    msg = _one_line_error(_aircraft(tmp_path, thruster=C172_THRUSTER.replace(
        "prop_75in2f", "SRB_nozzle")))
    assert "SRB_nozzle.xml" in msg and "thruster type <nozzle> is not modelled" in msg


def test_a_2d_thrust_table_on_a_fixed_pitch_propeller(tmp_path):
    def two_d(text):
        head, rest = text.split('<table name="C_THRUST"', 1)
        body, tail = rest.split("</table>", 1)
        return (head + '<table name="C_THRUST" type="internal"><tableData>\n 10 20\n'
                " 0.0 0.07 0.08\n 1.0 0.02 0.03\n </tableData>\n </table>" + tail)
    msg = _one_line_error(_prop_file(tmp_path, two_d))
    assert 'myprop.xml' in msg and '<table name="C_THRUST">: is 2-D; allowed: 1-D' in msg


def test_a_ragged_row_and_keys_not_increasing(tmp_path):
    ragged = _prop_file(tmp_path, lambda t: t.replace("0.2   0.072", "0.2   0.072  9"))
    assert ("myprop.xml:41: <tableData>: line 44: 3 numbers, neither a 1-D table row (2)"
            in _one_line_error(ragged))
    shutil.rmtree(tmp_path / "testac")
    backwards = _prop_file(tmp_path, lambda t: t.replace("0.1   0.073", "-1   0.073"))
    assert "row breakpoints do not increase: 0 then -1" in _one_line_error(backwards)


def test_a_missing_power_table_a_word_in_a_table_and_a_bad_unit(tmp_path):
    def drop_power(text):
        head, rest = text.split('<table name="C_POWER"', 1)
        return head + rest.split("</table>", 1)[1]
    assert 'has no <table name="C_POWER">' in _one_line_error(_prop_file(tmp_path, drop_power))
    shutil.rmtree(tmp_path / "testac")
    word = _prop_file(tmp_path, lambda t: t.replace("0.1   0.073", "0.1   abc"))
    msg = _one_line_error(word)
    assert ("myprop.xml:41: <tableData>: illegal character in table data line 43: "
            "'0.1   abc'; allowed: numbers separated by blanks") in msg
    shutil.rmtree(tmp_path / "testac")
    unit = _prop_file(tmp_path, lambda t: t.replace('<diameter unit="IN">',
                                                    '<diameter unit="PARSEC">'))
    assert ("<diameter>: unit 'PARSEC' cannot be converted to FT; allowed: CM, FT, IN, KM, M"
            in _one_line_error(unit))


def test_missing_engine_file_broken_xml_and_negative_p_factor(tmp_path):
    msg = _one_line_error(_aircraft(tmp_path, engine='<engine file="nosuch_engine">'))
    assert 'file="nosuch_engine": no nosuch_engine.xml in' in msg
    bad = _aircraft(tmp_path, thruster=C172_THRUSTER.replace("<p_factor>5", "<p_factor>-5"))
    assert "<p_factor>: -5; allowed: >= 0" in _one_line_error(bad)
    broken = tmp_path / "testac" / "testac.xml"
    broken.write_text("<fdm_config>\n <propulsion>\n <engine>\n</fdm_config>\n")
    assert ("testac.xml:4: XML: mismatched tag (column 3); allowed: well-formed XML"
            in _one_line_error(broken))


def test_read_table_matches_fgtable_dimension_rules(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text("<table name='T'><tableData>\n  1 2 3\n 0 10 20 30\n 1 11 21 31\n"
                    "</tableData></table>")
    tab = read_table_data(read_xml(path))
    assert tab.ndim == 2 and list(tab.cols) == [1, 2, 3] and list(tab.rows) == [0, 1]
    assert tab.v[1, 2] == 31.0
    path.write_text("<table name='T'><tableData>\n 0 1\n 1 3\n</tableData></table>")
    tab = read_table_data(read_xml(path))
    assert tab.ndim == 1 and list(tab.y) == [1.0, 3.0]
