"""The compiled propulsion kernel: the hand-written c172p model to the last bit, FGTable
semantics, the packed layout, stopped engines and the effect switches.

No JSBSim run here: the c172p comparison feeds the kernel the committed rpm table of
``autopilot/model/c172.yaml`` (the hand-written model's own) and compares with
``autopilot.model.forces`` at the 200 seeded states of tests/data/model_reference.npz.
"""

from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from autopilot.aircraft.propulsion import locate
from autopilot.aircraft.propulsion_kernel import (
    propulsion,
    propulsion_batch,
    table1,
    table1s,
    table2,
)
from autopilot.aircraft.propulsion_layout import (
    N_OUT,
    OUT_OMEGA,
    OUT_POWER_W,
    OUT_THRUST_N,
    OUT_V_IND_MPS,
    PropulsionOptions,
    pack,
    set_running,
)
from autopilot.aircraft.propulsion_tables import EngineTable
from autopilot.aircraft.propulsion_xml import read_propulsion
from autopilot.model import C172Model, forces
from autopilot.model.atmosphere import atmosphere
from autopilot.model.c172 import load_data
from autopilot.model.layout import K_ENGINE

REF = np.load(Path(__file__).parent / "data" / "model_reference.npz")
RAW = load_data()
CG = RAW["airframe"]["cg_m"]["value"]
#: what the hand-written model leaves out: rotational inflow and tip-Mach tables
AS_HAND_WRITTEN = PropulsionOptions(rotation_inflow=False, tip_mach=False)


def _c172_table():
    en = RAW["engine"]
    return EngineTable("axial_mps", np.array(en["h_m"]), np.array(en["u_mps"]),
                       np.array(en["thtl"]), rpm=np.array(en["rpm"]))


def _spec(name):
    return read_propulsion(*locate(name))


C172 = _spec("c172p")


def _run(P, x, thtl, n=1, base=0):
    rho, _, _, a = atmosphere(x[11])
    out = np.zeros((n, N_OUT))
    return np.array(propulsion(P, base, x, thtl, rho, a, out)), out


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b) / np.maximum(1.0, np.abs(b))))


def test_c172p_equals_the_hand_written_propulsion_to_round_off():
    P = pack(C172.engines, [_c172_table()], CG, AS_HAND_WRITTEN)
    model = C172Model(propwash=False)     # the propwash would move aero terms too
    k_off = model.K.copy()
    k_off[K_ENGINE] = 0.0
    worst = {"prop": 0.0, "fm": 0.0}
    for x, u in zip(REF["X"], REF["U"], strict=True):
        rho, _, _, _ = atmosphere(x[11])
        got, out = _run(P, x, u[0])
        ub = x[0] * np.cos(x[1]) * np.cos(x[2])
        omega, thrust, power, v_ind = forces.propulsion(model.K, model.I, u[0], ub, x[11], rho)
        e = out[0]
        worst["prop"] = max(worst["prop"], _rel([e[OUT_OMEGA], e[OUT_THRUST_N],
                                                 e[OUT_POWER_W], e[OUT_V_IND_MPS]],
                                                [omega, thrust, power, v_ind]))
        # the propeller's share of forces_moments: engine on minus engine off
        on = np.array(forces.forces_moments(model.K, model.I, x, *u, rho))
        off = np.array(forces.forces_moments(k_off, model.I, x, *u, rho))
        d = on - off
        ref = [d[0], d[1], d[2], d[6], d[7], d[8], d[12], 0.0, 0.0]
        worst["fm"] = max(worst["fm"], _rel(got, ref))
    assert worst["prop"] <= 1e-15           # measured 0: bit-identical
    assert worst["fm"] <= 1e-12             # measured 2.6e-13 (the subtraction's rounding)


def test_stopped_engines_give_no_thrust_torque_or_angular_momentum():
    P = pack(C172.engines, [_c172_table()], CG)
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
    P = pack(C172.engines, [_c172_table()], CG)
    K = np.concatenate([np.random.default_rng(3).normal(size=57), P])
    for x, u in zip(REF["X"][:10], REF["U"][:10], strict=True):
        alone, out_a = _run(P, x, u[0])
        inside, out_k = _run(K, x, u[0], base=57)
        assert np.array_equal(alone, inside) and np.array_equal(out_a, out_k)


def test_batch_equals_points():
    P = pack(C172.engines, [_c172_table()], CG)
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
    K = np.concatenate([ct.rows, ct.cols, ct.data.ravel()])
    nr, nc = len(ct.rows), len(ct.cols)
    ref = RegularGridInterpolator((ct.rows, ct.cols), ct.data)
    rng = np.random.default_rng(7)
    for J, pitch in zip(rng.uniform(-0.5, 3.5, 200), rng.uniform(10, 40, 200), strict=True):
        clamped = (min(max(J, ct.rows[0]), ct.rows[-1]), min(max(pitch, ct.cols[0]),
                                                              ct.cols[-1]))
        got = table2(K, 0, nr, nc, J, pitch)
        assert got == pytest.approx(float(ref(clamped)), rel=1e-12, abs=1e-15)
    one = C172.engines[0].thruster.propeller.c_thrust
    n = len(one.rows)
    slopes = np.diff(one.data) / np.diff(one.rows)
    K1 = np.concatenate([one.rows, one.data, slopes])   # the packed 1-D layout
    assert table1s(K1, 0, n, -1.0) == one.data[0]        # clamped, no extrapolation
    assert table1s(K1, 0, n, 99.0) == one.data[-1]
    assert table1s(K1, 0, n, 0.05) == pytest.approx(0.073)
    assert table1s(K1, 0, n, 1.15) == pytest.approx(0.5 * (0.013 - 0.006))
    for x in np.linspace(-0.5, 5.5, 301):                 # slopes = FGTable's division
        assert table1s(K1, 0, n, x) == pytest.approx(table1(K1, 0, n, n, x), rel=1e-14,
                                                     abs=1e-16)


@pytest.mark.parametrize("switch", ["prop_torque", "gyroscopic", "p_factor", "thrust_offset",
                                    "rotation_inflow", "tip_mach"])
def test_each_switch_changes_the_result(switch):
    x = np.array([55.0, 0.08, 0.06, 0, 0, 0, 0.2, 0.3, -0.2, 0, 0, 1000.0])
    on, _ = _run(pack(C172.engines, [_c172_table()], CG), x, 1.0)
    off, _ = _run(pack(C172.engines, [_c172_table()], CG,
                       PropulsionOptions(**{switch: False})), x, 1.0)
    assert not np.allclose(on, off, rtol=1e-9, atol=0.0)


def test_the_kernel_source_reads_the_current_layout():
    """A layout change must touch the kernel's file, or numba's cache keeps old code."""
    from autopilot.aircraft import propulsion_kernel, propulsion_layout

    assert propulsion_kernel.LAYOUT_READ == propulsion_layout.LAYOUT_VERSION
    P = pack(C172.engines, [_c172_table()], CG)
    assert P[0] == 1.0 and P[1] == propulsion_layout.LAYOUT_VERSION


def test_pack_refuses_mismatched_tables():
    with pytest.raises(ValueError, match="1 engines but 2 tables"):
        pack(C172.engines, [_c172_table()] * 2, CG)
    with pytest.raises(ValueError, match="shape"):
        EngineTable("axial_mps", np.array([0.0, 1.0]), np.array([0.0, 1.0]),
                    np.array([0.0, 1.0]), rpm=np.zeros((2, 2, 3)))
    with pytest.raises(ValueError, match="speed_axis"):
        EngineTable("knots", np.array([0.0, 1.0]), np.array([0.0, 1.0]),
                    np.array([0.0, 1.0]), rpm=np.zeros((2, 2, 2)))
