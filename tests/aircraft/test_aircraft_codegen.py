"""The generated, compiled aero function: its values, its layout and its cache."""

import os
import shutil
from pathlib import Path

import numba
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
    state_vector,
)

from autopilot.aircraft import load
from autopilot.aircraft.aero.evaluate import definitions, forces_moments, state_inputs
from autopilot.aircraft.codegen import cache
from autopilot.aircraft.codegen.source import generate
from autopilot.aircraft.locate import wheel_root
from autopilot.core import cache as core_cache
from autopilot.core.props import (
    FCS_AILERON_CMD_NORM,
    FCS_ELEVATOR_CMD_NORM,
    FCS_RUDDER_CMD_NORM,
)
from autopilot.core.units import N_PER_LBF, NM_PER_LBFFT
from autopilot.model.atmosphere import atmosphere

SHIPPED = ["c172p", "c182", "pa28", "J3Cub", "t6texan2", "737"]


def _states(n, seed, vt=(25.0, 140.0), h=(0.0, 3000.0)):
    rng = np.random.default_rng(seed)
    X = np.zeros((n, 12))
    X[:, 0] = rng.uniform(*vt, n)
    X[:, 1:3] = rng.uniform(-0.1, 0.2, (n, 2))
    X[:, 3:6] = rng.uniform(-0.6, 0.6, (n, 3))
    X[:, 6:9] = rng.uniform(-0.4, 0.4, (n, 3))
    X[:, 11] = rng.uniform(*h, n)
    U = np.column_stack([rng.uniform(0, 1, n), rng.uniform(-30, 30, (n, 3))])
    return X, U


@pytest.mark.parametrize("name", SHIPPED)
def test_compiled_equals_the_numpy_evaluator(name, aero_cache):  # noqa: F811
    """At random states, near the ground too (the ground-effect shortcut) and with
    controls past the physical ranges (the inverse maps continue, the FCS clips)."""
    ac = load(name)
    c = ac.compile()
    for X, U in (_states(100, 1), _states(100, 2, h=(0.0, 40.0))):
        for x, u in zip(X, U, strict=True):
            atm = atmosphere(x[11])
            prop = np.linspace(1.0, 9.0, max(1, c.n_prop))
            r = np.array(c.forces_moments(c.K, x, u, atm, prop))
            ref = forces_moments(ac.aero, x, u, atm, prop)
            assert np.max(np.abs(r - ref)) <= 1e-12 * np.max(np.abs(ref)), (x, u)


def test_every_definition_of_the_compiled_code(aero_cache):  # noqa: F811
    ac = load("737")
    c = ac.compile()
    x, u = _states(1, 3)
    x, u = x[0], u[0]
    atm = atmosphere(x[11])
    n = len(ac.aero.defs)
    d0, d1 = c.definitions(c.K, x, u, atm, np.zeros(2), np.zeros(n), np.zeros(n))
    env = state_inputs(ac.aero, x, atm)
    env.update(ac.aero.commands_from_u(u))
    env.update({"prop:" + p: np.zeros(1) for p in ac.aero.propulsion})
    env = definitions(ac.aero, env)
    for k, key in enumerate(ac.aero.defs):
        v0 = float(np.ravel(env["def:" + key])[0])
        assert d0[k] == pytest.approx(v0, rel=1e-12, abs=1e-12)
        if ac.aero.splitter.has(key):
            assert d1[k] == pytest.approx(float(np.ravel(env["d1:" + key])[0]), rel=1e-12)


#: (h m, vt m/s) of the live c172p states: slow and fast, low and high
LIVE_POINTS = ((300.0, 30.0), (1000.0, 45.0), (2000.0, 55.0), (3000.0, 40.0), (1500.0, 62.0))
#: commands added to the kicked trim (elevator, aileron, rudder; normalized)
LIVE_KICKS = ((0.0, 0.0, 0.0), (0.3, -0.4, 0.5), (-0.4, 0.6, -0.7))


def test_generated_c172p_equals_jsbsim_across_the_envelope(aero_cache):  # noqa: F811
    """The compiled c172p, fed only the state, the controls (JSBSim's commands through
    the inverse maps), JSBSim's air, its propeller's induced velocity and alpha-dot,
    gives JSBSim's own ``forces/fb{x,y,z}-aero-lbs`` and ``moments/{l,m,n}-aero-lbsft``
    at 15 frozen live states: five trims from 30 to 62 m/s and 300 to 3000 m (alpha
    -1..6.4 deg, beta 1.2..2.2 deg, rates from the kick), each with three sets of
    surfaces (elevator -14..+14 deg, aileron and rudder +-11 deg).  Flaps up, above
    ground effect.  Measured: 3.9e-16 (forces) and 8.7e-15 (moments) of the largest."""
    ac = load("c172p")
    c, m = ac.compile(), ac.aero
    surfaces = (FCS_ELEVATOR_CMD_NORM, FCS_AILERON_CMD_NORM, FCS_RUDDER_CMD_NORM)
    seen = []
    for h_m, vt_mps in LIVE_POINTS:
        fdm = live_state("c172p", h_m, vt_mps, frozen=gear_of(ac))
        trim = [fdm[n] for n in surfaces]
        for kick in LIVE_KICKS:
            for name, v, dv in zip(surfaces, trim, kick, strict=True):
                fdm[name] = float(np.clip(v + dv, -1.0, 1.0))
            for _ in range(40):          # the frozen airframe: surfaces and alpha-dot settle
                fdm.run()
            x = state_vector(fdm)
            u = ac.commands_to_u({n: fdm[n] for n in m.commands})
            prop = np.array([fdm[n] for n in m.propulsion])
            adot = alpha_dot(fdm)
            r = np.array(c.forces_moments(c.K, x, u, atmosphere_si(fdm), prop))
            force = (r[0:3] + r[3:6] * adot) / N_PER_LBF
            moment = (r[6:9] + r[9:12] * adot) / NM_PER_LBFFT
            f_js = np.array([fdm[n] for n in FORCES])
            m_js = np.array([fdm[n] for n in MOMENTS])
            assert np.max(np.abs(force - f_js)) <= 1e-12 * np.max(np.abs(f_js)), (x, u)
            assert np.max(np.abs(moment - m_js)) <= 1e-12 * np.max(np.abs(m_js)), (x, u)
            seen.append(np.concatenate([x[1:3], u[1:]]))
    # the states differ: the comparison is not one state 15 times
    spread = np.ptp(np.array(seen), axis=0)
    assert spread[0] > np.radians(5.0) and np.all(spread[2:] > 15.0)


def test_atm_as_a_tuple_or_an_array(aero_cache):  # noqa: F811
    c = load("c172p").compile()
    x, u = _states(1, 5)
    atm = atmosphere(x[0][11])
    a = c.forces_moments(c.K, x[0], u[0], atm, np.zeros(1))
    b = c.forces_moments(c.K, x[0], u[0], np.array(atm), np.zeros(1))
    assert a == b


def test_the_source_is_deterministic_and_cached_by_key(aero_cache):  # noqa: F811
    ac = load("c172p")
    s1, k1 = generate(ac.aero, "t")
    s2, k2 = generate(load("c172p").aero, "t")
    assert s1 == s2 and np.array_equal(k1, k2)
    c = ac.compile()
    assert c.path.parent == aero_cache / "aircraft"
    assert c.path.name == f"c172p_aero_{cache.cache_key(ac)}.py"
    mtime = os.stat(c.path).st_mtime_ns
    again = load("c172p").compile()
    assert again.path == c.path and os.stat(c.path).st_mtime_ns == mtime


def test_the_key_changes_with_definition_configuration_translator_and_numba(
        tmp_path, monkeypatch):
    base = load("c172p")
    key = cache.cache_key(base)
    assert cache.cache_key(load("c172p", configuration={"flaps_deg": 10})) != key
    mine = tmp_path / "c172p"
    mine.mkdir()
    text = (wheel_root() / "aircraft" / "c172p" / "c172p.xml").read_text()
    (mine / "c172p.xml").write_text(text)
    assert cache.cache_key(load(mine)) == key               # same bytes, same key
    (mine / "c172p.xml").write_text(text.replace("<value>0.027</value>",
                                                 "<value>0.028</value>", 1))
    assert cache.cache_key(load(mine)) != key
    monkeypatch.setattr(numba, "__version__", "0.0.0")
    assert cache.cache_key(base) != key
    monkeypatch.undo()
    copy = tmp_path / "autopilot"
    shutil.copytree(Path(cache.__file__).parents[2], copy,
                    ignore=shutil.ignore_patterns("__pycache__"))
    assert cache.cache_key(base, copy) == key                # the same sources
    kernels = copy / "aircraft" / "codegen" / "kernels.py"   # what the module calls
    kernels.write_text(kernels.read_text() + "#\n")
    assert cache.cache_key(base, copy) != key


def test_the_cache_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv(core_cache.ENV, str(tmp_path / "elsewhere"))
    assert core_cache.folder("aircraft") == tmp_path / "elsewhere" / "aircraft"
    monkeypatch.delenv(core_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert core_cache.folder("aircraft") == tmp_path / "xdg" / "autopilot" / "aircraft"


def test_an_aircraft_without_its_fcs_is_not_compiled():
    with pytest.raises(Exception, match="fcs=False cannot be compiled"):
        load("f16", fcs=False).compile()
