"""The engine test stand (real JSBSim), its tables, its lag fit and its cache."""

import math
import shutil
from pathlib import Path

import jsbsim
import numpy as np
import pytest
from stand_cache import propulsion_of, recipe

from autopilot.aircraft.propulsion import tables as cache
from autopilot.aircraft.propulsion.entry import cache_files, load_propulsion, locate
from autopilot.aircraft.propulsion.props import PROP_PROPELLER_RPM
from autopilot.aircraft.propulsion.stand import (
    MIXTURE_P_REF_PSF,
    fill_dead,
    fit_first_order,
    mixture,
)
from autopilot.aircraft.propulsion.xml import read_propulsion
from autopilot.core import cache as core_cache
from autopilot.core import props as jp
from autopilot.core.errors import AutopilotError

ROOT = Path(jsbsim.get_default_root_dir())
FT = 0.3048
#: where the stand's c172p table is checked against long settles: grid points from
#: sea level to 6000 m, 10 to 80 m/s (near the windmilling kink at low throttle), throttle
#: 0.2 to 1
LONG_SETTLE_POINTS = [(h, u, t) for h in (0.0, 2000.0, 4000.0, 6000.0)
                      for u in (10.0, 30.0, 45.0, 60.0, 80.0) for t in (0.2, 0.5, 0.8, 1.0)]


def _long_settles(points) -> list[float]:
    """JSBSim's c172p propeller rpm at (h m, axial m/s, throttle), each settled long.

    The airframe frozen at zero alpha and beta (FGPropagate and FGAccelerations off),
    mixture min(1, P / P_SL) (the stand's default gain of 1), JSBSim's own 1/120 s step:
    3 s first (the manifold-pressure lag starts the rpm slowly), then 0.5 s blocks
    until one changes the rpm by less than 0.005.  Independent of the stand's faster
    settle (its steady-state guess, 1/30 s steps, 0.02 rpm per 0.25 s).
    """
    jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.FATAL))
    fdm = jsbsim.FGFDMExec(str(ROOT))
    fdm.set_debug_level(0)
    assert fdm.load_model("c172p")
    fdm[jp.IC_H_SL_FT] = 1000.0 / FT
    fdm[jp.IC_VT_FPS] = 45.0 / FT
    fdm.run_ic()
    fdm[jp.PROP_MAGNETO_CMD] = 3
    fdm[jp.PROP_SET_RUNNING] = -1
    fdm.run()
    fdm[jp.SIM_PROPAGATE_ENABLED] = 0
    fdm[jp.SIM_ACCELERATIONS_ENABLED] = 0
    fdm[jp.PROP_FUEL_FREEZE] = 1
    rpm = fdm.get_property_manager().get_node(PROP_PROPELLER_RPM)
    out = []
    for h_m, u_mps, thtl in points:
        fdm[jp.IC_H_SL_FT] = h_m / FT
        fdm[jp.IC_U_FPS] = u_mps / FT
        fdm[jp.IC_V_FPS] = 0.0
        fdm[jp.IC_W_FPS] = 0.0
        fdm.run_ic()
        fdm[jp.FCS_MIXTURE_CMD_NORM] = min(1.0, fdm[jp.ATM_P_PSF] / MIXTURE_P_REF_PSF)
        fdm[jp.FCS_THROTTLE_CMD_NORM] = thtl
        for _ in range(360):
            fdm.run()
        last = rpm.get_double_value()
        for _ in range(100):
            for _ in range(60):
                fdm.run()
            now = rpm.get_double_value()
            if abs(now - last) < 0.005:
                break
            last = now
        assert now > 0.0, (h_m, u_mps, thtl)      # the engine kept running
        out.append(now)
    return out


def test_c172p_rpm_equals_long_settles_in_jsbsim():
    """The stand's table at 80 of its grid points against JSBSim settled long there."""
    table = propulsion_of("c172p").tables.engines[0]
    live = _long_settles(LONG_SETTLE_POINTS)
    diffs = []
    for (h_m, u_mps, thtl), rpm in zip(LONG_SETTLE_POINTS, live, strict=True):
        i, j = list(table.h_m).index(h_m), list(table.speed).index(u_mps)
        k = int(np.argmin(np.abs(table.thtl - thtl)))
        assert table.thtl[k] == pytest.approx(thtl)
        diffs.append(abs(table.rpm[i, j, k] - rpm))
    diffs = np.array(diffs)
    assert np.median(diffs) <= 0.02            # measured 0.006 rpm
    assert diffs.max() <= 1.5                  # measured 0.27 rpm (2000 m, 10 m/s, 0.8)


def test_tables_are_complete_and_say_how_they_were_made():
    prop = propulsion_of("c172p")
    meta = prop.tables.meta
    assert meta["points"] == 7 * 21 * 21 and meta["jsbsim"] == jsbsim.__version__
    assert meta["mixture"] == "pistons: mixture = min(1, 1.0 P/P_SL), P_SL = 2117 psf"
    assert meta["seconds"] > 0.0 and meta["steps"] > meta["points"]
    table = prop.tables.engines[0]
    assert table.speed_axis == "axial_mps" and table.pitch_deg is None
    assert np.all(np.isfinite(table.rpm)) and table.rpm.shape == (7, 21, 21)
    # more throttle, more rpm at cruise (1000 m, 45 m/s)
    assert np.all(np.diff(table.rpm[1, 9]) > 0.0)
    c182 = propulsion_of("c182").tables.engines[0]
    assert c182.pitch_deg is not None and c182.pitch_deg.max() == pytest.approx(31.8)
    jet = propulsion_of("737").tables
    assert [t.speed_axis for t in jet.engines] == ["mach", "mach"]
    assert np.array_equal(jet.engines[0].thrust_n, jet.engines[1].thrust_n)


def test_points_where_the_engine_cannot_run_are_outside_the_envelope_and_filled():
    prop = propulsion_of("J3Cub")
    meta = prop.tables.meta
    assert 0 < meta["dead"] <= 60                  # measured 31
    for h_m, speed, thtl in meta["dead_points"]:
        assert thtl <= 0.05 or speed <= 15.0, (h_m, speed, thtl)
    assert np.all(np.isfinite(prop.tables.engines[0].rpm))


def test_lag_of_the_c172p_near_the_measured_figure():
    """docs/jsbsim-c172p.md: t63 ~ 1.5 s, a first-order fit 1.2-1.3 s (the lag model: 1.3)."""
    table = propulsion_of("c172p").tables.engines[0]
    assert 1.2 <= table.tau_down_s <= table.tau_up_s <= 1.7   # measured 1.36, 1.44


def test_fit_first_order_recovers_a_time_constant():
    t = np.arange(0.0, 12.0, 1.0 / 120.0)
    # the last sample is taken as settled: exp(-12 / 1.3) = 1e-4 of the step is not yet
    assert fit_first_order(t, 300.0 + 500.0 * (1.0 - np.exp(-t / 1.3))) == pytest.approx(
        1.3, rel=1e-3)
    assert math.isnan(fit_first_order(t, np.full_like(t, 7.0)))
    ramp = np.minimum(t / 0.8, 1.0)               # a rate-limited spool: tau ~ ramp / 2
    assert 0.3 <= fit_first_order(t, ramp) <= 0.5


def test_fill_dead_takes_the_nearest_value_along_the_throttle():
    v = np.arange(2 * 2 * 4, dtype=float).reshape(2, 2, 4)
    v[0, 0, :2] = np.nan
    v[1, 1, :] = np.nan
    out = fill_dead(v)
    assert list(out[0, 0]) == [2.0, 2.0, 2.0, 3.0]
    assert list(out[1, 1]) == list(v[1, 0])            # a whole line: from the next axis
    assert np.isnan(v[0, 0, 0])                        # the input is not changed


def test_mixture_law():
    assert mixture(1.0, 0, 0.7) == 0.7 and mixture(1.0, 0, 1.3) == 1.0
    assert mixture(None, 0, 0.7) == 1.0 and mixture((1.0, 1.145), 1, 0.7) == pytest.approx(
        0.8015)
    assert MIXTURE_P_REF_PSF == 2117.0


def test_cache_is_used_and_measuring_again_replaces_it(tmp_path):
    # a cache of its own: the session's may hold this aircraft under other recipes
    # (whichever tests ran before in this process)
    root = str(tmp_path / "stand-cache")
    first = load_propulsion("t6texan2", cache_root=root)
    again = load_propulsion("t6texan2", cache_root=root)
    assert again.tables.meta == first.tables.meta            # read back, not measured
    files = list(core_cache.folder("propulsion", root).glob("t6texan2_tables_*.npz"))
    assert len(files) == 1
    fresh = load_propulsion("t6texan2", use_cache=False, cache_root=root)
    assert fresh.tables.meta["seconds"] != first.tables.meta["seconds"]
    assert np.array_equal(fresh.tables.engines[0].thrust_n, first.tables.engines[0].thrust_n)
    files[0].write_bytes(b"not an npz")
    assert cache.load(files[0]) is None


def test_cache_key_follows_the_files_the_recipe_and_the_environment(tmp_path, monkeypatch):
    folder = tmp_path / "c172p"
    shutil.copytree(ROOT / "aircraft" / "c172p", folder)
    spec = read_propulsion(*locate(folder))
    rec = recipe("c172p").to_dict()
    key = cache.cache_key(cache_files(spec), rec, "1.3.3")
    own = folder / "Engines"
    own.mkdir()
    (own / "eng_io320.xml").write_text((ROOT / "engine" / "eng_io320.xml").read_text()
                                       .replace("160.0", "150.0"))
    spec2 = read_propulsion(*locate(folder))
    assert spec2.engines[0].file == own / "eng_io320.xml"
    assert cache.cache_key(cache_files(spec2), rec, "1.3.3") != key
    assert cache.cache_key(cache_files(spec), dict(rec, tol_rpm=1.0), "1.3.3") != key
    assert cache.cache_key(cache_files(spec), rec, "1.3.4") != key
    monkeypatch.setenv(core_cache.ENV, str(tmp_path / "mine"))
    assert cache.cache_path("c172p", key).parent == tmp_path / "mine" / "propulsion"
    monkeypatch.delenv(core_cache.ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_path("c172p", key) == (tmp_path / "xdg" / "autopilot" / "propulsion"
                                              / f"c172p_tables_{key}.npz")


def test_an_unknown_aircraft_names_the_closest():
    with pytest.raises(AutopilotError, match="aircraft 'c172': not a folder and not a model "
                       "of the jsbsim wheel; closest: ") as info:
        locate("c172")
    assert {"c172p", "c172r", "c172x"} <= set(str(info.value).split(": ")[-1].split(", "))
