"""The axis systems JSBSim allows, forces at the CG and a shifted reference point.

No wheel model uses anything but DRAG/SIDE/LIFT and body moments, so these cases are
c172p variants written here and flown by JSBSim itself: the same functions declared
in wind axes as X/Y/Z, in body axes (X/Y/Z, AXIAL/SIDE/NORMAL), in stability axes,
moments in stability and wind axes, a function applied at the CG, and an
``aero_ref_pt_shift_x``.  For each, the translated force and moment about the CG
equal JSBSim's at a live state.
"""

import numpy as np
import pytest
from aircraft_live import (
    FORCES,
    MOMENTS,
    alpha_dot,
    gear_of,
    inputs_of,
    live_state,
    state_vector,
)

from autopilot.aircraft import load
from autopilot.aircraft.aero.evaluate import forces_from
from autopilot.aircraft.locate import wheel_root

C172 = (wheel_root() / "aircraft" / "c172p" / "c172p.xml").read_text()


def _axes(text, names, frame=None, moments_frame=None):
    for old, new in zip(("DRAG", "SIDE", "LIFT"), names, strict=True):
        attr = f' frame="{frame}"' if frame else ""
        text = text.replace(f'<axis name="{old}">', f'<axis name="{new}"{attr}>', 1)
    if moments_frame:
        for m in ("ROLL", "PITCH", "YAW"):
            text = text.replace(f'<axis name="{m}">',
                                f'<axis name="{m}" frame="{moments_frame}">', 1)
    return text


SHIFT = """<aero_ref_pt_shift_x>
            <function>
                <product>
                    <value>0.3</value>
                    <property>aero/alpha-rad</property>
                </product>
            </function>
        </aero_ref_pt_shift_x>
"""

VARIANTS = {
    "xyz_wind": lambda t: _axes(t, ("X", "Y", "Z"), "WIND"),
    "xyz_body": lambda t: _axes(t, ("X", "Y", "Z")),
    "axial_normal": lambda t: _axes(t, ("AXIAL", "SIDE", "NORMAL")),
    "stability": lambda t: _axes(t, ("X", "Y", "Z"), "STABILITY"),
    "moments_stability": lambda t: _axes(t, ("DRAG", "SIDE", "LIFT"), None, "STABILITY"),
    "moments_wind": lambda t: _axes(t, ("DRAG", "SIDE", "LIFT"), None, "WIND"),
    "at_cg": lambda t: t.replace('<function name="aero/coefficient/CYb">',
                                 '<function name="aero/coefficient/CYb" apply_at_cg="true">',
                                 1),
    "rp_shift": lambda t: t.replace("<aerodynamics>\n", "<aerodynamics>\n" + SHIFT, 1),
}


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_axis_systems_against_jsbsim(variant, tmp_path):
    name = f"c172{variant.replace('_', '')}"
    d = tmp_path / name
    d.mkdir()
    text = VARIANTS[variant](C172)
    assert text != C172
    (d / f"{name}.xml").write_text(text)
    ac = load(d)
    fdm = live_state(name, 1000, 45, frozen=gear_of(ac), aircraft_dir=tmp_path)
    x = state_vector(fdm)
    f, m, _ = forces_from(ac.aero, inputs_of(ac.aero, fdm), alpha_dot(fdm), x[1], x[2])
    f_js = np.array([fdm[n] for n in FORCES])
    m_js = np.array([fdm[n] for n in MOMENTS])
    f = np.array([v[0] for v in f])
    m = np.array([v[0] for v in m])
    assert np.max(np.abs(f - f_js)) <= 1e-9 * np.max(np.abs(f_js)), (f, f_js)
    assert np.max(np.abs(m - m_js)) <= 1e-9 * np.max(np.abs(m_js)), (m, m_js)
    expected = {"xyz_wind": "WIND", "xyz_body": "BODY", "axial_normal": "AXIAL_NORMAL",
                "stability": "STABILITY"}.get(variant, "WIND")
    assert ac.aero.force_frame == expected
