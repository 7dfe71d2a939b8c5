"""Metrics, mass, CG and inertia of the default loading against JSBSim after run_ic().

JSBSim's ``FGMassBalance`` adds to the base inertia the parallel-axis terms of the
empty mass, the point masses and the tanks about the total CG, and the point masses'
and tanks' own inertias; the translator must give the same numbers (to rounding)
for every aircraft, with the shapes (``<form>``), drain locations and negated
products of inertia each model uses.
"""

import numpy as np
import pytest
from aircraft_live import new_fdm

from autopilot.aircraft.aero import vocabulary as voc
from autopilot.aircraft.aircraft import aircraft_constants
from autopilot.aircraft.definition import read_definition
from autopilot.aircraft.locate import locate
from autopilot.aircraft.mass import read_mass
from autopilot.aircraft.metrics import read_metrics
from autopilot.core.props import (
    INERTIA_CG_X_IN,
    INERTIA_CG_Y_IN,
    INERTIA_CG_Z_IN,
    INERTIA_IYY_SLUGS_FT2,
    INERTIA_WEIGHT_LBS,
)
from autopilot.core.units import KGM2_PER_SLUGFT2

#: every wheel model JSBSim 1.3.3 loads and that is not lighter than air
AIRCRAFT = ["c172p", "c182", "pa28", "J3Cub", "t6texan2", "737", "A320", "f16", "c310",
            "F80C", "Camel", "787-8", "A4", "B17", "B747", "Boeing314", "C130",
            "Concorde", "DHC6", "F4N", "L410", "MD11", "OV10", "SGS", "Short_S23",
            "Shuttle", "T37", "T38", "X15", "XB-70", "ah1s", "c172r", "c172x", "f15",
            "f22", "global5000", "minisgs", "p51d", "paraglider", "pc7", "pogo-jsbsim",
            "sgs126", "sgs233", "wrightFlyer1903", "x24b"]
INERTIA = (voc.INERTIA_IXX_SLUGS_FT2, INERTIA_IYY_SLUGS_FT2, voc.INERTIA_IZZ_SLUGS_FT2,
           voc.INERTIA_IXY_SLUGS_FT2, voc.INERTIA_IXZ_SLUGS_FT2, voc.INERTIA_IYZ_SLUGS_FT2)


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # get_J's np.matrix
@pytest.mark.parametrize("name", AIRCRAFT)
def test_mass_cg_inertia_and_metrics_equal_jsbsim(name):
    d = read_definition(locate(name))
    mass = read_mass(d.mass_balance, d.propulsion)
    metrics = read_metrics(d.metrics)
    fdm = new_fdm()
    assert fdm.load_model(name)
    fdm.run_ic()
    assert mass.weight_lbs == pytest.approx(fdm[INERTIA_WEIGHT_LBS], rel=1e-12)
    cg = (fdm[INERTIA_CG_X_IN], fdm[INERTIA_CG_Y_IN], fdm[INERTIA_CG_Z_IN])
    assert np.allclose(mass.cg_in, cg, rtol=0, atol=1e-10)
    J = np.asarray(fdm.get_mass_balance().get_J())
    assert np.allclose(mass.J_slugft2, J, rtol=1e-12, atol=1e-9 * np.abs(J).max())
    # the published inertia/* properties: the tensor's diagonal, -J12, +J13, -J23
    # (JSBSim's FGMassBalance.h getters)
    consts = aircraft_constants(metrics, mass)
    for prop in INERTIA:
        assert consts[prop] == pytest.approx(fdm[prop], rel=1e-12, abs=1e-9), prop
    for prop, value in metrics.properties().items():
        assert value == pytest.approx(fdm[prop], rel=1e-12, abs=1e-12), prop


def test_si_views_and_stevens_lewis_signs():
    """c172p: 1880 lb = 852.75 kg (docs/jsbsim-c172p.md, Mass); Jxz in the
    Stevens-Lewis sign is minus the tensor's (1,3) entry, +22.6 kg m^2."""
    d = read_definition(locate("c172p"))
    mass = read_mass(d.mass_balance, d.propulsion)
    assert mass.mass_kg == pytest.approx(852.7536556, abs=1e-6)
    J = mass.inertia_kgm2()
    assert J["Jxz"] == pytest.approx(-mass.J_slugft2[0, 2] * KGM2_PER_SLUGFT2)
    assert J["Jxz"] == pytest.approx(22.6, abs=0.1)
    assert J["Jx"] == pytest.approx(2066.9, abs=0.2)
    assert J["Jy"] == pytest.approx(1876.8, abs=0.2)
    assert J["Jz"] == pytest.approx(3424.2, abs=0.2)
    # the pilot's seat 14 in left of the centreline gives small Jxy, Jyz
    assert abs(J["Jxy"]) > 1.0 and abs(J["Jyz"]) > 1.0
    m = read_metrics(d.metrics)
    assert m.S_m2 == pytest.approx(16.16512896)
    assert m.b_m == pytest.approx(10.91184)
    assert m.cbar_m == pytest.approx(1.49352)


def test_the_empty_mass_parallel_axis_term_is_there():
    """Without the empty mass's parallel-axis term (the empty mass taken at the CG)
    the c172p's Jx would be 2065.44 kg m^2, against JSBSim's 2066.9."""
    d = read_definition(locate("c172p"))
    J = read_mass(d.mass_balance, d.propulsion).inertia_kgm2()
    assert J["Jx"] - 2065.4407224911215 > 1.0
