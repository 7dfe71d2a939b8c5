"""c172.yaml agrees with the installed jsbsim wheel (XML part exactly, engine table and
inertia against a live JSBSim)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import yaml

from autopilot.model.c172 import DATA_FILE

TOOL = Path(__file__).resolve().parent.parent / "tools" / "extract_c172_data.py"


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("extract_c172_data", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def committed():
    return yaml.safe_load(DATA_FILE.read_text())


def test_xml_data_matches_wheel(tool, committed):
    fresh = tool.extract_xml_data()
    for section in ("airframe", "aero", "propeller"):
        assert fresh[section] == committed[section], section
    # spot values from docs/jsbsim-c172p.md (measured there)
    af = committed["airframe"]
    assert af["mass_kg"]["value"] == pytest.approx(852.75, abs=0.01)
    assert af["S_m2"]["value"] == pytest.approx(16.165, abs=0.001)
    assert committed["aero"]["Cmadot"]["value"] == -7.27


def test_every_entry_cites_a_source(committed):
    for section, entries in committed.items():
        if section == "engine":
            assert "measured" in entries["source"]
            continue
        for name, e in entries.items():
            assert e.get("source"), f"{section}.{name}"


def test_inertia_matches_jsbsim_mass_balance(committed):
    import jsbsim

    jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.FATAL))
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.load_model("c172p")
    fdm.run_ic()
    J = np.asarray(fdm.get_mass_balance().get_J()) * 14.593902937 * 0.3048 ** 2
    af = committed["airframe"]
    assert af["Jx_kgm2"]["value"] == pytest.approx(J[0, 0], rel=2e-3)
    assert af["Jy_kgm2"]["value"] == pytest.approx(J[1, 1], rel=2e-3)
    assert af["Jz_kgm2"]["value"] == pytest.approx(J[2, 2], rel=2e-3)
    assert af["Jxz_kgm2"]["value"] == pytest.approx(-J[0, 2], rel=0.05)   # get_J: -Jxz


def test_engine_table_matches_live_jsbsim(tool, committed):
    en = committed["engine"]
    # re-measure a small sub-grid (same procedure as the tool) and compare
    h = [en["h_m"][2], en["h_m"][6]]
    u = [en["u_mps"][7]]
    t = [en["thtl"][4], en["thtl"][13], en["thtl"][20]]
    live = tool.measure_engine_rpm(t, u, h)["rpm"]
    for a, ia in enumerate((2, 6)):
        for c, ic in enumerate((4, 13, 20)):
            assert live[a][0][c] == pytest.approx(en["rpm"][ia][7][ic], abs=2.0)
