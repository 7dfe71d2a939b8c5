"""The compiled propulsion kernel: its definition (FGPropeller's equations) on the
c172p and the J3Cub, FGTable semantics, the packed layout, stopped engines and the
effect switches.

No JSBSim run here (tests/aircraft/test_propulsion_vs_jsbsim.py compares with JSBSim): the
kernel is fed a synthetic rpm grid, linear in altitude, axial speed and throttle, so
its trilinear lookup is exact and the rpm at any state is known in closed form; the
kernel's force, moment, angular momentum and per-engine outputs are compared with
the propeller's equations written out in numpy at the 200 seeded states of
tests/data/model_reference.npz (across and a little past the envelope).
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from autopilot.aircraft import load
from autopilot.aircraft.propulsion.entry import locate
from autopilot.aircraft.propulsion.kernel import (
    propulsion,
    propulsion_batch,
    table1,
    table1s,
    table2,
)
from autopilot.aircraft.propulsion.layout import (
    N_OUT,
    OUT_CT,
    OUT_J,
    OUT_OMEGA,
    OUT_POWER_W,
    OUT_PROP_RPM,
    OUT_THRUST_N,
    OUT_TORQUE_NM,
    OUT_V_IND_MPS,
    PropulsionOptions,
    pack,
    set_running,
)
from autopilot.aircraft.propulsion.tables import EngineTable
from autopilot.aircraft.propulsion.xml import read_propulsion
from autopilot.model.atmosphere import atmosphere

REF = np.load(Path(__file__).parent.parent / "data" / "model_reference.npz")
IN_M = 0.0254
#: the synthetic grid's axes: altitude (m), axial air speed (m/s), throttle
GRID = (np.arange(0.0, 5001.0, 1000.0), np.arange(0.0, 101.0, 10.0),
        np.round(np.arange(0.0, 1.01, 0.1), 2))


def _linear_rpm(h_m, u_mps, thtl):
    """The synthetic steady rpm: 500 + 2300 thtl + 6 u - 0.03 h (3320 at full
    throttle, 68 m/s, sea level: tip Mach ~0.98, past the CT_MACH / CP_MACH knee)."""
    return 500.0 + 2300.0 * thtl + 6.0 * u_mps - 0.03 * h_m


def _linear_table():
    h, u, t = GRID
    rpm = _linear_rpm(h[:, None, None], u[None, :, None], t[None, None, :])
    return EngineTable("axial_mps", h, u, t, rpm=rpm)


def _spec(name):
    return read_propulsion(*locate(name))


C172 = _spec("c172p")
CG = load("c172p").mass.cg_m


def _run(P, x, thtl, n=1, base=0):
    rho, _, _, a = atmosphere(x[11])
    out = np.zeros((n, N_OUT))
    return np.array(propulsion(P, base, x, thtl, rho, a, out)), out


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b) / np.maximum(1.0, np.abs(b))))


def _fgpropeller(engine, cg_m, x, thtl):
    """One propeller engine as FGPropeller computes it, in numpy (the definition).

    Returns the 9 totals of ``propulsion`` and (omega, thrust, power, v_induced, CT, J,
    torque, prop rpm).
    """
    thr, pr = engine.thruster, engine.thruster.propeller
    rho, _, _, a = atmosphere(x[11])
    vt, alpha, beta = x[0], x[1], x[2]
    pqr = x[6:9]
    # the thruster's location: structural (x aft, y right, z up, in) -> body from the CG
    loc = np.array(thr.location_in) * IN_M - np.array(cg_m)
    r_t = np.array([-loc[0], loc[1], -loc[2]])
    v_cg = vt * np.array([math.cos(alpha) * math.cos(beta), math.sin(beta),
                          math.sin(alpha) * math.cos(beta)])
    T = np.array(thr.transform).reshape(3, 3)     # thruster axes -> body axes
    lu, lv, lw = T.T @ (v_cg + np.cross(pqr, r_t))  # FGPropeller: vH + AeroPQR x r
    rpm = _linear_rpm(x[11], lu, thtl)
    n, d = rpm / 60.0, pr.diameter_m
    J = lu / (n * d)
    tip_mach = math.hypot(math.pi * n * d, lu) / a
    ct = (np.interp(J, pr.c_thrust.x, pr.c_thrust.y) * pr.ct_factor
          * np.interp(tip_mach, pr.ct_mach.x, pr.ct_mach.y))
    cp = (np.interp(J, pr.c_power.x, pr.c_power.y) * pr.cp_factor
          * np.interp(tip_mach, pr.cp_mach.x, pr.cp_mach.y))
    thrust = ct * rho * n ** 2 * d ** 4
    power = cp * rho * n ** 3 * d ** 5
    # momentum theory: T = 2 rho A v_i (u + v_i)
    v_ind = -0.5 * lu + math.sqrt(0.25 * lu * lu + thrust / (2.0 * rho * math.pi * d * d / 4))
    # P-factor: the acting point moves sense p_factor x inflow angle (in) along the
    # tangential air velocity: structural y by its w share, z by its v share
    tang = math.hypot(lv, lw)
    shift = pr.sense * pr.p_factor_in * IN_M * math.atan2(tang, lu + v_ind) / tang
    r_act = r_t + np.array([0.0, shift * lw, -shift * lv])
    omega = 2.0 * math.pi * n
    force = T[:, 0] * thrust
    torque = -pr.sense * power / omega
    moment = np.cross(r_act, force) + T[:, 0] * torque
    h = -pr.sense * pr.sense_multiplier * pr.ixx_kgm2 * omega * T[:, 0]
    return (np.concatenate([force, moment, h]),
            np.array([omega, thrust, power, v_ind, ct, J, torque, rpm]))


@pytest.mark.parametrize("name", ["c172p", "J3Cub"])
def test_the_kernel_is_fgpropellers_equations(name):
    """Every effect on (rotation inflow, tip Mach, P-factor, torque, h); the J3Cub's
    propeller file (version 1.01) flips the angular momentum's sense."""
    engine = _spec(name).engines[0]
    cg = load(name).mass.cg_m
    P = pack((engine,), [_linear_table()], cg)
    worst = {"totals": 0.0, "outputs": 0.0}
    machs = []
    for x, u in zip(REF["X"], REF["U"], strict=True):
        got, out = _run(P, x, u[0])
        ref, per = _fgpropeller(engine, cg, x, u[0])
        e = out[0]
        worst["totals"] = max(worst["totals"], _rel(got, ref))
        worst["outputs"] = max(worst["outputs"], _rel(
            [e[OUT_OMEGA], e[OUT_THRUST_N], e[OUT_POWER_W], e[OUT_V_IND_MPS], e[OUT_CT],
             e[OUT_J], e[OUT_TORQUE_NM], e[OUT_PROP_RPM]], per))
        # the blade tip's speed of rotation (omega D / 2) in Mach
        machs.append(0.5 * per[0] * engine.thruster.propeller.diameter_m
                     / atmosphere(x[11])[3])
    assert worst["totals"] <= 1e-12 and worst["outputs"] <= 1e-12, worst  # measured 2.4e-14
    assert max(machs) > 0.9          # the tip-Mach tables are in play (measured 0.95)


def test_stopped_engines_give_no_thrust_torque_or_angular_momentum():
    P = pack(C172.engines, [_linear_table()], CG)
    stopped = set_running(P, False)
    for x, u in zip(REF["X"][:20], REF["U"][:20], strict=True):
        running, _ = _run(P, x, u[0])
        assert abs(running[0]) > 10.0 and abs(running[6]) > 10.0
        got, out = _run(stopped, x, u[0])
        assert np.all(got == 0.0) and out[0, OUT_THRUST_N] == 0.0
    assert np.array_equal(set_running(stopped, True), P)
    with pytest.raises(ValueError, match="2 values for 1 engines"):
        set_running(P, [True, False])


def _constant_table(rpm=None, thrust=None, axis="axial_mps"):
    axes = (np.array([0.0, 5000.0]), np.array([0.0, 100.0]), np.array([0.0, 1.0]))
    full = np.full((2, 2, 2), rpm if rpm is not None else thrust)
    return EngineTable(axis, *axes, rpm=full if rpm is not None else None,
                       thrust_n=full if thrust is not None else None)


def test_737_one_engine_out_yaws_toward_the_dead_engine():
    b737 = _spec("737")
    cg = (25.0, 0.0, -1.0)                 # m, structural
    tables = [_constant_table(thrust=50e3, axis="mach")] * 2
    P = pack(b737.engines, tables, cg)
    x = np.zeros(12)
    x[0], x[11] = 130.0, 3000.0
    both, out = _run(P, x, 0.6, n=2)
    assert both[0] == pytest.approx(100e3) and abs(both[5]) < 1e-9 and abs(both[3]) < 1e-9
    arm_z = -(-40.0 * 0.0254 - cg[2])      # body z of the thrust line, m (below the CG)
    assert both[4] == pytest.approx(100e3 * arm_z)
    left_out, _ = _run(set_running(P, [False, True]), x, 0.6, n=2)
    # the right engine (y = +193 in) alone pushes the nose left: N = -y T
    assert left_out[5] == pytest.approx(-193.0 * 0.0254 * 50e3)


def test_angular_momentum_follows_sense_and_the_propeller_version():
    x = np.zeros(12)
    x[0], x[11] = 40.0, 1000.0
    c172, _ = _run(pack(C172.engines, [_constant_table(rpm=2000.0)], CG), x, 0.5)
    omega = 2 * np.pi * 2000.0 / 60.0
    ixx = C172.engines[0].thruster.propeller.ixx_kgm2
    assert c172[6] == pytest.approx(-ixx * omega)       # S-L h = -sense Ixx omega x_b
    cub = _spec("J3Cub")                                # version 1.01: JSBSim flips it
    j3, _ = _run(pack(cub.engines, [_constant_table(rpm=2000.0)], CG), x, 0.5)
    assert j3[6] == pytest.approx(+cub.engines[0].thruster.propeller.ixx_kgm2 * omega)


def test_block_appended_to_a_model_array_reads_the_same():
    P = pack(C172.engines, [_linear_table()], CG)
    K = np.concatenate([np.random.default_rng(3).normal(size=57), P])
    for x, u in zip(REF["X"][:10], REF["U"][:10], strict=True):
        alone, out_a = _run(P, x, u[0])
        inside, out_k = _run(K, x, u[0], base=57)
        assert np.array_equal(alone, inside) and np.array_equal(out_a, out_k)


def test_batch_equals_points():
    P = pack(C172.engines, [_linear_table()], CG)
    X, U = REF["X"][:30], REF["U"][:30]
    rho = np.array([atmosphere(h)[0] for h in X[:, 11]])
    a = np.array([atmosphere(h)[3] for h in X[:, 11]])
    totals, per = propulsion_batch(P, 0, X, U[:, 0].copy(), rho, a, 1)
    for k in range(30):
        got, out = _run(P, X[k], U[k, 0])
        assert np.array_equal(totals[k], got) and np.array_equal(per[k], out)


def test_tables_follow_fgtable():
    prop = _spec("c182").engines[0].thruster.propeller
    ct = prop.c_thrust
    K = np.concatenate([ct.rows, ct.cols, ct.v.ravel()])
    nr, nc = len(ct.rows), len(ct.cols)
    ref = RegularGridInterpolator((ct.rows, ct.cols), ct.v)
    rng = np.random.default_rng(7)
    for J, pitch in zip(rng.uniform(-0.5, 3.5, 200), rng.uniform(10, 40, 200), strict=True):
        clamped = (min(max(J, ct.rows[0]), ct.rows[-1]), min(max(pitch, ct.cols[0]),
                                                              ct.cols[-1]))
        got = table2(K, 0, nr, nc, J, pitch)
        assert got == pytest.approx(float(ref(clamped)), rel=1e-12, abs=1e-15)
    one = C172.engines[0].thruster.propeller.c_thrust
    n = len(one.x)
    slopes = np.diff(one.y) / np.diff(one.x)
    K1 = np.concatenate([one.x, one.y, slopes])         # the packed 1-D layout
    assert table1s(K1, 0, n, -1.0) == one.y[0]           # clamped, no extrapolation
    assert table1s(K1, 0, n, 99.0) == one.y[-1]
    assert table1s(K1, 0, n, 0.05) == pytest.approx(0.073)
    assert table1s(K1, 0, n, 1.15) == pytest.approx(0.5 * (0.013 - 0.006))
    for x in np.linspace(-0.5, 5.5, 301):                 # slopes = FGTable's division
        assert table1s(K1, 0, n, x) == pytest.approx(table1(K1, 0, n, n, x), rel=1e-14,
                                                     abs=1e-16)


@pytest.mark.parametrize("switch", ["prop_torque", "gyroscopic", "p_factor", "thrust_offset",
                                    "rotation_inflow", "tip_mach"])
def test_each_switch_changes_the_result(switch):
    x = np.array([55.0, 0.08, 0.06, 0, 0, 0, 0.2, 0.3, -0.2, 0, 0, 1000.0])
    on, _ = _run(pack(C172.engines, [_linear_table()], CG), x, 1.0)
    off, _ = _run(pack(C172.engines, [_linear_table()], CG,
                       PropulsionOptions(**{switch: False})), x, 1.0)
    assert not np.allclose(on, off, rtol=1e-9, atol=0.0)


def test_the_kernel_source_reads_the_current_layout():
    """A layout change must touch the kernel's file, or numba's cache keeps old code."""
    from autopilot.aircraft.propulsion import kernel as propulsion_kernel
    from autopilot.aircraft.propulsion import layout as propulsion_layout

    assert propulsion_kernel.LAYOUT_READ == propulsion_layout.LAYOUT_VERSION
    P = pack(C172.engines, [_linear_table()], CG)
    assert P[0] == 1.0 and P[1] == propulsion_layout.LAYOUT_VERSION


def test_pack_refuses_mismatched_tables():
    with pytest.raises(ValueError, match="1 engines but 2 tables"):
        pack(C172.engines, [_linear_table()] * 2, CG)
    with pytest.raises(ValueError, match="shape"):
        EngineTable("axial_mps", np.array([0.0, 1.0]), np.array([0.0, 1.0]),
                    np.array([0.0, 1.0]), rpm=np.zeros((2, 2, 3)))
    with pytest.raises(ValueError, match="speed_axis"):
        EngineTable("knots", np.array([0.0, 1.0]), np.array([0.0, 1.0]),
                    np.array([0.0, 1.0]), rpm=np.zeros((2, 2, 2)))
