"""The generated, compiled aero function: its values, its layout and its cache."""

import os

import numba
import numpy as np
import pytest
from aircraft_live import aero_cache  # noqa: F401 - a fixture

from autopilot.aircraft import cache, load
from autopilot.aircraft.codegen import generate
from autopilot.aircraft.evaluate import definitions, forces_moments, state_inputs
from autopilot.aircraft.locate import wheel_root
from autopilot.model.atmosphere import atmosphere
from autopilot.model.c172 import C172Model
from autopilot.model.forces import forces_moments as handwritten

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


def test_generated_c172p_equals_the_handwritten_aero(aero_cache):  # noqa: F811
    """The hand-written c172p model with its engine stopped (no thrust, torque or
    propwash) against the generated c172p fed zero induced velocity: the same
    aerodynamics, to rounding (flaps up, above ground effect, the controls within the
    surfaces' ranges: the hand-written model does not clip them)."""
    c = load("c172p").compile()
    hw = C172Model().with_engine(False)
    X, U = _states(200, 4, vt=(30.0, 65.0), h=(200.0, 3000.0))
    U[:, 1:] = np.clip(U[:, 1:], -14.0, 14.0)
    for x, u in zip(X, U, strict=True):
        atm = atmosphere(x[11])
        g = np.array(c.forces_moments(c.K, x, u, atm, np.zeros(1)))
        h = np.array(handwritten(hw.K, hw.I, x, u[0], u[1], u[2], u[3], atm[0]))
        assert np.max(np.abs(g - h)) <= 1e-12 * np.max(np.abs(h))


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
    assert c.path.name == f"c172p_{cache.cache_key(ac)}.py"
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
    extra = tmp_path / "kernels_changed.py"
    extra.write_text("# a changed helper\n")
    sources = cache.translator_sources()
    monkeypatch.setattr(cache, "translator_sources", lambda: [*sources, extra])
    assert cache.cache_key(base) != key
    assert any(p.name == "kernels.py" for p in sources)
    assert any(p.name == "jit.py" for p in sources)


def test_the_cache_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "elsewhere"))
    assert cache.cache_dir() == tmp_path / "elsewhere" / "aircraft"
    monkeypatch.delenv(cache.CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir() == tmp_path / "xdg" / "autopilot" / "aircraft"


def test_an_aircraft_without_its_fcs_is_not_compiled():
    with pytest.raises(Exception, match="fcs=False cannot be compiled"):
        load("f16", fcs=False).compile()
