"""Plant-only loading (a mission's ``plant:`` section) on the real JSBSim c172p.

The payload is mass at the CG, the CG shift moves the CG along body x (positive
forward) without adding mass; the plant still trims and holds its trim. Default
figures: docs/jsbsim-c172p.md, "Loading" (1880 lb = 852.75 kg, CG 42.117 in).
"""

import math

import numpy as np
import pytest

from autopilot.core.errors import AutopilotError
from autopilot.core.states import DE, VT, H
from autopilot.mission import parse_mission
from autopilot.plant import JSBSimPlant

IN_PER_M = 1.0 / 0.0254


@pytest.fixture(scope="module")
def nominal():
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    return plant.mass_properties(), plant.trim_controls()


def _loaded(payload_kg=0.0, cg_x_m=0.0):
    plant = JSBSimPlant()  # fresh: no fuel burnt by an earlier flight
    x = plant.reset(h_m=1000.0, vt_mps=45.0, payload_kg=payload_kg, cg_x_m=cg_x_m)
    return plant, x


def test_default_loading_is_the_aircraft_files(nominal):
    props, _ = nominal
    assert props["mass_kg"] == pytest.approx(852.75, abs=0.05)
    assert props["cg_in"][0] == pytest.approx(42.117, abs=0.005)


@pytest.mark.parametrize("payload_kg", [120.0, -60.0])
def test_payload_adds_mass_at_the_cg(nominal, payload_kg):
    props0, u0 = nominal
    plant, x = _loaded(payload_kg=payload_kg)
    props = plant.mass_properties()
    assert props["mass_kg"] - props0["mass_kg"] == pytest.approx(payload_kg, abs=0.01)
    assert np.allclose(props["cg_in"], props0["cg_in"], atol=0.01)
    assert props["iyy_kg_m2"] == pytest.approx(props0["iyy_kg_m2"], rel=1e-4)
    # trimmed, heavier needs more lift: more alpha, more nose-up elevator (smaller S-L de)
    u = plant.trim_controls()
    assert np.sign(u0[DE] - u[DE]) == np.sign(payload_kg)
    plant.apply(u)
    x1 = plant.advance(20.0)
    assert abs(x1[H] - x[H]) < 1.0 and abs(x1[VT] - x[VT]) < 0.05


@pytest.mark.parametrize("cg_x_m", [0.13, -0.13])
def test_cg_shift_moves_the_cg_along_body_x(nominal, cg_x_m):
    props0, u0 = nominal
    plant, x = _loaded(cg_x_m=cg_x_m)
    props = plant.mass_properties()
    # structural x points aft: a forward (+) shift lowers cg-x-in
    shift_in = props0["cg_in"][0] - props["cg_in"][0]
    assert shift_in == pytest.approx(cg_x_m * IN_PER_M, abs=0.01)
    assert props["mass_kg"] == pytest.approx(props0["mass_kg"], abs=0.01)
    assert props["cg_in"][2] == pytest.approx(props0["cg_in"][2], abs=0.01)
    # a forward CG needs more nose-up elevator to trim (smaller S-L de), aft less
    u = plant.trim_controls()
    assert np.sign(u0[DE] - u[DE]) == np.sign(cg_x_m)
    assert abs(u[DE] - u0[DE]) > 1.0
    plant.apply(u)
    x1 = plant.advance(20.0)
    assert abs(x1[H] - x[H]) < 1.0 and abs(x1[VT] - x[VT]) < 0.05


def test_loading_and_shift_combine_and_a_reset_unloads(nominal):
    props0, u0 = nominal
    plant, _ = _loaded(payload_kg=100.0, cg_x_m=-0.05)
    props = plant.mass_properties()
    assert props["mass_kg"] - props0["mass_kg"] == pytest.approx(100.0, abs=0.01)
    assert props["cg_in"][0] - props0["cg_in"][0] == pytest.approx(0.05 * IN_PER_M, abs=0.01)
    plant.reset(h_m=1000.0, vt_mps=45.0)
    back = plant.mass_properties()
    assert back["mass_kg"] == pytest.approx(props0["mass_kg"], abs=0.05)  # a little fuel
    assert back["cg_in"][0] == pytest.approx(props0["cg_in"][0], abs=0.01)


@pytest.mark.parametrize("kwargs, text", [
    ({"payload_kg": 300.0}, "payload_kg = 300: allowed -80 to 235 kg"),
    ({"cg_x_m": -0.5}, "cg_x_m = -0.5: allowed -0.13 to 0.18 m"),
])
def test_out_of_range_loading_is_refused(kwargs, text):
    with pytest.raises(AutopilotError, match=text):
        JSBSimPlant().reset(**kwargs)


def test_mission_plant_section_reaches_reset():
    doc = {"mission": "m", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "plant": {"payload_kg": 50, "cg_x_m": 0.02},
           "legs": [{"name": "a", "setpoints": {"h_m": 1000}, "q": {"h_m": 1},
                     "end": {"duration_s": 10}}]}
    m = parse_mission(doc)
    kw = m.plant_kwargs()
    assert kw["payload_kg"] == 50.0 and kw["cg_x_m"] == 0.02 and kw["h_m"] == 1000.0
    plant = JSBSimPlant()
    plant.reset(**kw)
    assert plant.mass_properties()["mass_kg"] == pytest.approx(902.75, abs=0.05)
    assert not math.isnan(plant.trim_controls()[DE])


def test_the_first_state_in_a_crosswind_is_the_trimmed_one():
    """reset() in a steady crosswind returns the air-relative trim, not stale outputs.

    Found by a campaign: a 9.7 m/s wind across the heading read beta -12.5 deg and vt
    44.9 m/s at t = 0 for a plant trimmed at 43.3 m/s, 0 deg sideslip.
    """
    plant = JSBSimPlant()
    x = plant.reset(h_m=1618.8, vt_mps=43.32, psi_deg=274.7, wind_ned_mps=(-9.67, -1.32, 0.0))
    assert x[VT] == pytest.approx(43.32, abs=0.01)
    assert math.degrees(x[2]) == pytest.approx(0.0, abs=0.05)  # beta
    plant.apply(plant.trim_controls())
    x1 = plant.advance(1.0)
    assert x1[VT] == pytest.approx(43.32, abs=0.05) and abs(math.degrees(x1[2])) < 0.1
