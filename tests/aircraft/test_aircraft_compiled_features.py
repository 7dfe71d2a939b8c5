"""The compiled aircraft on an aircraft with each feature the shipped ones lack.

The shipped aircraft have no aero reference-point shift, no tank with a drain
location and no 2-D table whose row key is a frozen configuration, so their tests
never reach those paths.  Here each is compiled on an aircraft that has it and held
to JSBSim's own forces and moments at a live frozen state (``aircraft_live``):

* the Concorde's ``<aero_ref_pt_shift_x>`` (its centre of pressure moves aft with
  Mach), and the shift's effect on the moments computed by hand;
* the c172p with a drain location on its left tank (a copy in a folder of its own):
  the tank's centre 100/185 of the way from the drain to the tank's location
  (JSBSim ``FGTank::GetXYZ``), so the CG, the inertia and the aero moment arm move;
* the c172p at 12 deg of flaps (its tables folded on a flap column between two
  breakpoints) and a copy whose side-force table has the flaps as its *row* key, at
  10 deg (a third of the way from 0 to 30 deg).
"""

import shutil

import numpy as np
import pytest
from aircraft_live import (
    FORCES,
    MOMENTS,
    aero_cache,  # noqa: F401 - a fixture
    alpha_dot,
    atmosphere_si,
    gear_of,
    live_state,
    new_fdm,
    state_vector,
)

from autopilot.aircraft import load
from autopilot.aircraft.aero.evaluate import forces_moments
from autopilot.aircraft.aero.ir import const
from autopilot.aircraft.locate import wheel_root
from autopilot.core.props import INERTIA_CG_X_IN, INERTIA_CG_Y_IN, INERTIA_CG_Z_IN
from autopilot.core.units import N_PER_LBF, NM_PER_LBFFT

FT_M = 0.3048
FLAP_CMD = "fcs/flap-cmd-norm"


def _held_to_jsbsim(ac, fdm):
    """The compiled function at JSBSim's frozen state equals the numpy evaluator
    (1e-12) and JSBSim's aero force and moment about the CG (1e-7 of the largest);
    returns the compiled 13-tuple."""
    m, c = ac.aero, ac.compile()
    x = state_vector(fdm)
    u = ac.commands_to_u({n: fdm[n] for n in m.commands})
    prop = np.array([fdm[n] for n in m.propulsion] or [0.0])
    atm, adot = atmosphere_si(fdm), alpha_dot(fdm)
    r = np.array(c.forces_moments(c.K, x, u, atm, prop))
    ref = forces_moments(m, x, u, atm, prop)
    assert np.max(np.abs(r - ref)) <= 1e-12 * np.max(np.abs(ref)), (r, ref)
    force = (r[0:3] + r[3:6] * adot) / N_PER_LBF
    moment = (r[6:9] + r[9:12] * adot) / NM_PER_LBFFT
    f_js = np.array([fdm[n] for n in FORCES])
    m_js = np.array([fdm[n] for n in MOMENTS])
    assert np.max(np.abs(force - f_js)) <= 1e-7 * np.max(np.abs(f_js)), (force, f_js)
    assert np.max(np.abs(moment - m_js)) <= 1e-7 * np.max(np.abs(m_js)), (moment, m_js)
    return r


def _copy_c172p(folder, edit):
    """The wheel's c172p as a user's aircraft ``folder.name``, its XML passed through
    ``edit`` (text -> text, which must change it)."""
    src = wheel_root() / "aircraft" / "c172p"
    folder.mkdir(parents=True)
    text = (src / "c172p.xml").read_text(encoding="utf-8")
    new = edit(text)
    assert new != text
    (folder / f"{folder.name}.xml").write_text(new, encoding="utf-8")
    for sub in ("Engines", "Systems"):
        if (src / sub).is_dir():
            shutil.copytree(src / sub, folder / sub)
    return folder


# -- the aero reference point shift ----------------------------------------------------

def test_the_concorde_reference_point_shift_is_compiled_with_jsbsims_sign(aero_cache):  # noqa: F811
    """At Mach 0.46 the Concorde's shift table gives its first value, 0.55 of the
    90.75 ft chord: the reference point 49.9 ft aft, past the CG (48.6 ft ahead of
    it), so the lift's pitching moment changes sign with the shift's sign."""
    ac = load("Concorde")
    fdm = live_state("Concorde", 3000, 150, frozen=gear_of(ac))
    assert fdm["velocities/mach"] < 0.5
    r = _held_to_jsbsim(ac, fdm)
    # by hand: M_cg = M_rp + r x F with r_x = x_rp - shift (aft positive), so the
    # shift adds shift * Fz to the pitching moment and -shift * Fy to the yawing one
    shift_ft = 0.55 * 90.75
    m = ac.aero
    x = state_vector(fdm)
    u = ac.commands_to_u({n: fdm[n] for n in m.commands})
    prop = np.array([fdm[n] for n in m.propulsion] or [0.0])
    atm = atmosphere_si(fdm)
    from dataclasses import replace

    unshifted = forces_moments(replace(m, rp_shift_ft=const(0.0)), x, u, atm, prop)
    assert np.allclose(unshifted[:6], r[:6], rtol=1e-14, atol=0.0)     # same forces
    shift_m = shift_ft * FT_M
    for part in (0, 1):                    # the adot-free part and the adot part
        fy, fz = r[3 * part + 1], r[3 * part + 2]
        dl, dm, dn = r[6 + 3 * part: 9 + 3 * part] - unshifted[6 + 3 * part: 9 + 3 * part]
        scale = max(abs(fz), abs(fy)) * shift_m
        assert dl == pytest.approx(0.0, abs=1e-12 * scale)
        assert dm == pytest.approx(shift_m * fz, rel=1e-9, abs=1e-12 * scale)
        assert dn == pytest.approx(-shift_m * fy, rel=1e-9, abs=1e-12 * scale)
    assert abs(r[2]) > 1e5          # the lift is there: the moment change is not 0 x 0


# -- a tank with a drain location ------------------------------------------------------

DRAIN = "<drain_location unit=\"IN\"> <x> 20 </x> <y> -60 </y> <z> 90 </z> </drain_location>"


def _with_drain(text):
    first = text.index("<tank type=\"FUEL\">")
    cut = text.index("</location>", first) + len("</location>")
    return text[:cut] + "\n            " + DRAIN + text[cut:]


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # get_J's np.matrix
def test_a_tank_with_a_drain_location_gives_jsbsims_cg_inertia_and_forces(
        tmp_path, aero_cache):  # noqa: F811
    """The left tank (100 of 185 lbs) drains at (20, -60, 90) in: its centre is
    drain + 100/185 (location - drain), which moves the CG (0.88 in forward, 1.27 in
    right, 0.75 in up of where the tank's location alone puts it) and with it the
    moment arm of every aero force."""
    folder = _copy_c172p(tmp_path / "drained", _with_drain)
    ac = load(folder)
    plain = load("c172p")
    tank = ac.mass.tanks[0]
    frac = 100.0 / 185.0
    expect = [d + frac * (loc - d) for d, loc in zip((20.0, -60.0, 90.0),
                                                     (56.0, -112.0, 59.4), strict=True)]
    assert np.allclose(tank.location_in, expect, rtol=0.0, atol=1e-12)
    # the CG moves by the tank's weight times its centre's move over the total weight
    moved = (np.array(expect) - (56.0, -112.0, 59.4)) * 100.0 / ac.mass.weight_lbs
    assert np.allclose(np.array(ac.mass.cg_in) - plain.mass.cg_in, moved, atol=1e-9)
    assert np.allclose(moved, (-0.88, 1.27, 0.75), atol=0.005)
    fdm = new_fdm(tmp_path)
    assert fdm.load_model("drained")
    fdm.run_ic()
    cg = (fdm[INERTIA_CG_X_IN], fdm[INERTIA_CG_Y_IN], fdm[INERTIA_CG_Z_IN])
    assert np.allclose(ac.mass.cg_in, cg, rtol=0.0, atol=1e-10)
    J = np.asarray(fdm.get_mass_balance().get_J())
    assert np.allclose(ac.mass.J_slugft2, J, rtol=1e-12, atol=1e-9 * np.abs(J).max())
    live = live_state("drained", 1000, 45, frozen=gear_of(ac), aircraft_dir=tmp_path)
    _held_to_jsbsim(ac, live)


# -- 2-D tables folded on a configuration ----------------------------------------------

def _flaps_as_rows(text):
    """The side-force table with the flaps as its row key and beta as its column."""
    old = text[text.index("<independentVar lookup=\"row\">aero/beta-rad"):]
    old = old[:old.index("</tableData>") + len("</tableData>")]
    new = ("<independentVar lookup=\"row\">fcs/flap-pos-deg</independentVar>\n"
           "<independentVar lookup=\"column\">aero/beta-rad</independentVar>\n"
           "<tableData>\n        -0.3490  0.0000  0.3490\n"
           "    0.0000  0.1370  0.0000  -0.1370\n"
           "   30.0000  0.1060  0.0000  -0.1060\n</tableData>")
    return text.replace(old, new)


def _flaps_live(ac, name, aircraft_dir=None):
    """JSBSim with its flaps run to the configuration's (5 s of frames, the airframe
    frozen: the flaps move at most 10 deg in 2 s)."""
    frozen = dict(gear_of(ac), **{FLAP_CMD: ac.frozen[FLAP_CMD]})
    fdm = live_state(name, 1000, 45, frozen=frozen, aircraft_dir=aircraft_dir,
                     frozen_frames=600)
    return fdm


def test_tables_folded_on_a_flap_column_between_breakpoints_are_jsbsims(aero_cache):  # noqa: F811
    """12 deg: a fifth of the way from the 10 deg column to the 20 deg one (not half
    way, where weights swapped would give the same value)."""
    ac = load("c172p", configuration={"flaps_deg": 12.0})
    fdm = _flaps_live(ac, "c172p")
    assert fdm["fcs/flap-pos-deg"] == pytest.approx(12.0, abs=1e-9)
    _held_to_jsbsim(ac, fdm)


def test_a_table_folded_on_a_flap_row_is_jsbsims(tmp_path, aero_cache):  # noqa: F811
    """The row fraction 1/3 weighs the 0 deg row 2/3 and the 30 deg row 1/3: the
    side force's coefficient at 10 deg is (2 x 0.137 + 0.106) / 3 per 0.349 rad."""
    folder = _copy_c172p(tmp_path / "flaprows", _flaps_as_rows)
    ac = load(folder, configuration={"flaps_deg": 10.0})
    fdm = _flaps_live(ac, "flaprows", aircraft_dir=tmp_path)
    assert fdm["fcs/flap-pos-deg"] == pytest.approx(10.0, abs=1e-9)
    assert abs(fdm["aero/beta-rad"]) > 0.01          # a side force to weigh
    _held_to_jsbsim(ac, fdm)
    # the translated table is the 1-D table of beta at 10 deg
    beta = -0.2
    folded = [t for t in _tables(ac) if t.ndim == 1 and len(t.x) == 3
              and np.allclose(t.x, [-0.349, 0.0, 0.349])]
    want = (2.0 * 0.137 + 0.106) / 3.0 * beta / -0.349
    assert any(np.interp(beta, t.x, t.y) == pytest.approx(want, rel=1e-12) for t in folded)


def _tables(ac):
    from autopilot.aircraft.aero.ir import Lookup, walk

    out = []
    for e in list(ac.aero.values.values()) + list(ac.aero.defs.values()):
        for n in walk(e):
            if isinstance(n, Lookup):
                out.append(n.table)
    return out
