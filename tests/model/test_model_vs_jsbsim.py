"""The model against the real JSBSim c172p: trim, linear modes, accelerations."""

import math

import numpy as np
import pytest

from autopilot.apps.compare.derivatives import derivative_stats, plant_derivatives, sample_states
from autopilot.apps.compare.modes import jsbsim_modes
from autopilot.model import AircraftModel, model_for
from autopilot.plant import JSBSimPlant


@pytest.fixture(scope="module")
def model():
    return model_for("c172p")


@pytest.fixture(scope="module")
def plant_trim():
    plant = JSBSimPlant()
    x = plant.reset(h_m=1000.0, vt_mps=45.0)
    return plant, x, plant.trim_controls()


def test_trim_matches_jsbsim(model, plant_trim):
    _, xp, up = plant_trim
    x, u = model.trim(vt_mps=45.0, h_m=1000.0)
    assert abs(u[0] - up[0]) < 0.02
    assert abs(u[1] - up[1]) < 0.3
    assert abs(math.degrees(x[1] - xp[1])) < 0.2
    # and against docs/jsbsim-c172p.md's published JSBSim trim (mixture-independent parts)
    assert abs(u[1] - 1.84) < 0.3 and abs(math.degrees(x[1]) - 2.08) < 0.2


def _jsbsim_modes(plant):
    # the compare module's FGLinearization at a fresh 45 m/s trim, 8-state submatrix
    return jsbsim_modes(plant, 45.0)["eigenvalues"]


def test_modes_match_jsbsim_linearization(model, plant_trim):
    plant, _, _ = plant_trim
    lam_j = _jsbsim_modes(plant)
    x, u = model.trim(vt_mps=45.0, h_m=1000.0)
    md = model.modes(x, u)
    for name in ("short_period", "phugoid", "dutch_roll", "roll"):
        ours = md[name]
        theirs = lam_j[np.argmin(np.abs(lam_j - ours))]
        assert abs(abs(ours) - abs(theirs)) < 0.10 * abs(theirs), (name, ours, theirs)
        assert np.sign(ours.real) == np.sign(theirs.real), name
    spiral_j = lam_j[np.argmin(np.abs(lam_j - md["spiral"]))]
    assert abs(md["spiral"].real - spiral_j.real) < 0.01
    # the docs/jsbsim-c172p.md figures for the same condition
    assert abs(md["short_period"] - (-3.61 + 4.68j)) < 0.1 * abs(-3.61 + 4.68j)
    assert abs(md["roll"].real + 5.73) < 0.573


def test_accelerations_match_jsbsim_over_envelope(model):
    X, U = sample_states(200, seed=3)
    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    A_plant, _ = plant_derivatives(plant, X, U)
    stats = derivative_stats(model, X, U, A_plant)["accelerations"]
    for c in ("udot_mps2", "vdot_mps2", "wdot_mps2"):
        assert stats[c]["median"] < 0.1 and stats[c]["p95"] < 0.5, (c, stats[c])
    for c in ("pdot_radps2", "qdot_radps2", "rdot_radps2"):
        assert stats[c]["median"] < 0.02 and stats[c]["p95"] < 0.1, (c, stats[c])
    # the guards are not vacuous: dropping the alpha-dot terms breaks the pitch guard
    no_adot = derivative_stats(AircraftModel("c172p", alpha_dot=False), X, U,
                                   A_plant)["accelerations"]
    assert no_adot["qdot_radps2"]["median"] > 0.02
