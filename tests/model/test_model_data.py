"""The constants the c172p's model is built with, against a live JSBSim after run_ic().

What the rigid body reads from the model's constant array (mass, gravity, the
Stevens-Lewis inertia coefficients c1..c9) and the metrics the model reports, from
JSBSim's own mass balance and metrics; the coefficients held to their definition (the
rotational equations solved with the inertia tensor).  docs/jsbsim-c172p.md ("Mass")
states the figures checked at the end.
"""

import numpy as np
import pytest
from aircraft_live import new_fdm

from autopilot.core.props import INERTIA_WEIGHT_LBS
from autopilot.core.units import KG_PER_LB, KGM2_PER_SLUGFT2, M_PER_FT
from autopilot.model import ModelOptions, model_for
from autopilot.model.dynamics import BODY_FIELDS

M2_PER_FT2 = M_PER_FT * M_PER_FT


@pytest.fixture(scope="module")
def jsbsim_c172p():
    fdm = new_fdm()
    assert fdm.load_model("c172p")
    fdm.run_ic()
    return fdm


@pytest.fixture(scope="module")
def model():
    return model_for("c172p")


def _body(model) -> dict:
    """The body constants as the compiled rigid body reads them from K."""
    return {name: float(model.K[model.b_base + k]) for k, name in enumerate(BODY_FIELDS)}


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # get_J's np.matrix
def test_mass_inertia_and_metrics_are_jsbsims(model, jsbsim_c172p):
    fdm = jsbsim_c172p
    body = _body(model)
    # the weight's mass (JSBSim's own mass-slugs divides by its 32.174049 ft/s^2,
    # 1.4e-8 from the pound's definition)
    assert body["mass"] == pytest.approx(fdm[INERTIA_WEIGHT_LBS] * KG_PER_LB, rel=1e-12)
    assert body["mass"] == model.data.mass
    assert body["g"] == ModelOptions().g_mps2
    J = np.asarray(fdm.get_mass_balance().get_J()) * KGM2_PER_SLUGFT2
    assert model.data.Jx == pytest.approx(J[0, 0], rel=1e-12)
    assert model.data.Jy == pytest.approx(J[1, 1], rel=1e-12)
    assert model.data.Jz == pytest.approx(J[2, 2], rel=1e-12)
    assert model.data.Jxz == pytest.approx(-J[0, 2], rel=1e-12)   # S-L sign: -J13
    assert model.data.S == pytest.approx(fdm["metrics/Sw-sqft"] * M2_PER_FT2, rel=1e-12)
    assert model.data.b == pytest.approx(fdm["metrics/bw-ft"] * M_PER_FT, rel=1e-12)
    assert model.data.cbar == pytest.approx(fdm["metrics/cbarw-ft"] * M_PER_FT, rel=1e-12)


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")
def test_the_inertia_coefficients_solve_eulers_equations(model, jsbsim_c172p):
    """c1..c9 in K give J w' = M - w x J w with JSBSim's tensor (Jxy, Jyz left out:
    the symmetric-aircraft form of S-L eq. 2.4-6 the model uses)."""
    body = _body(model)
    c = [body[f"c{k}"] for k in range(1, 10)]
    J = np.asarray(jsbsim_c172p.get_mass_balance().get_J()) * KGM2_PER_SLUGFT2
    J[0, 1] = J[1, 0] = J[1, 2] = J[2, 1] = 0.0
    rng = np.random.default_rng(5)
    for _ in range(20):
        p, q, r = w = rng.normal(0.0, 0.5, 3)
        L, M, N = moment = rng.normal(0.0, 2000.0, 3)
        ref = np.linalg.solve(J, moment - np.cross(w, J @ w))
        pd = (c[0] * r + c[1] * p) * q + c[2] * L + c[3] * N
        qd = c[4] * p * r - c[5] * (p * p - r * r) + c[6] * M
        rd = (c[7] * p - c[1] * r) * q + c[3] * L + c[8] * N
        np.testing.assert_allclose([pd, qd, rd], ref, rtol=1e-10, atol=1e-12)


def test_the_documented_figures(model):
    """docs/jsbsim-c172p.md: 1880 lb = 852.75 kg, S 16.165 m^2, b 10.912 m, cbar
    1.494 m; Jx 2066.9, Jy 1876.8, Jz 3424.2, Jxz 22.6 kg m^2."""
    d = model.data
    assert d.mass == pytest.approx(852.75, abs=0.01)
    assert (d.S, d.b, d.cbar) == pytest.approx((16.165, 10.912, 1.494), abs=1e-3)
    assert (d.Jx, d.Jy, d.Jz, d.Jxz) == pytest.approx((2066.9, 1876.8, 3424.2, 22.6),
                                                      abs=0.1)
