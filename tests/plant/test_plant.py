"""Tests of autopilot.plant.JSBSimPlant against real JSBSim (no mocks).

Expected figures are the measurements in docs/jsbsim-c172p.md ("Initial condition,
engine, trim", "Signs") unless said otherwise.
"""

import math
import socket

import c172p_facts as facts
import numpy as np
import pytest

from autopilot.apps.compare.probe import accelerations, state_derivative
from autopilot.core import props as jp
from autopilot.core.errors import AutopilotError, PlantHealthError
from autopilot.core.states import (
    ALPHA,
    BETA,
    DA,
    DE,
    DR,
    PHI,
    PSI,
    THTL,
    VT,
    XN,
    YE,
    H,
    P,
    Q,
    R,
    wrap_pi,
)
from autopilot.plant import JSBSimPlant


@pytest.fixture(scope="module")
def plant():
    """One plant shared by the tests (a reset costs ~5 ms, building one ~5 ms)."""
    return JSBSimPlant()


@pytest.fixture(scope="module")
def trim45(plant):
    """The 45 m/s, 1000 m trim: (x, u)."""
    x = plant.reset(h_m=1000.0, vt_mps=45.0)
    return x, plant.trim_controls()


def test_trim_matches_reference_with_mixture_at_one():
    # docs/jsbsim-c172p.md's trim table was measured with the mixture held at 1.
    rich = JSBSimPlant(lean_mixture=False)
    x = rich.reset(h_m=1000.0, vt_mps=45.0)
    u = rich.trim_controls()
    assert u[THTL] == pytest.approx(0.636, abs=0.01)
    assert u[DE] == pytest.approx(1.84, abs=0.1)
    assert math.degrees(x[ALPHA]) == pytest.approx(2.08, abs=0.05)


def test_trim_leaned_mixture(trim45):
    # Leaned for best power (mixture = min(1, 1.14 P/2117): 1 at 1000 m) the IO-320
    # trims as with a rich mixture (measured here: 0.6355); on c172x's leaner rule
    # (gain 1: mixture 0.887 at 1000 m) it gives a little less power, so the trim needs
    # more throttle (0.6532)
    x, u = trim45
    assert u[THTL] == pytest.approx(0.6355, abs=0.003)
    lean = JSBSimPlant(configuration={"mixture_gain": 1.0})
    lean.reset()
    assert lean.trim_controls()[THTL] == pytest.approx(0.6532, abs=0.003)
    assert u[DE] == pytest.approx(1.84, abs=0.1)
    assert math.degrees(x[ALPHA]) == pytest.approx(2.08, abs=0.05)
    assert x[VT] == pytest.approx(45.0, abs=1e-3)
    assert x[H] == pytest.approx(1000.0, abs=0.01)
    assert x[XN] == 0.0 and x[YE] == 0.0


def test_trim_holds_for_30_s_and_heading_0_flies_north(plant):
    x0 = plant.reset(h_m=1000.0, vt_mps=45.0, psi_deg=0.0)
    u = plant.trim_controls()
    plant.apply(u)
    x1 = plant.advance(30.0)
    assert abs(x1[H] - x0[H]) < 2.0
    assert abs(x1[VT] - x0[VT]) < 0.2
    assert plant.t_s == pytest.approx(30.0, abs=1e-6)
    # heading 0: +xN at about 45 m/s ground speed, no sideways drift
    assert x1[XN] == pytest.approx(30 * 45.0, rel=0.01)
    assert abs(x1[YE]) < 5.0
    assert abs(wrap_pi(x1[PSI] - x0[PSI])) < math.radians(1.0)
    assert 0.0 <= x1[PSI] < 2 * math.pi


def test_heading_90_flies_east(plant):
    plant.reset(psi_deg=90.0)
    x = plant.advance(10.0)
    assert x[YE] == pytest.approx(450.0, rel=0.02)
    assert abs(x[XN]) < 5.0
    assert x[PSI] == pytest.approx(math.pi / 2, abs=math.radians(1.0))


def test_h_follows_a_climb(plant):
    x0 = plant.reset(gamma_deg=3.0)
    x = plant.advance(10.0)
    # 45 m/s * sin(3 deg) * 10 s = 23.6 m
    assert x[H] - x0[H] == pytest.approx(23.6, abs=2.0)


@pytest.mark.parametrize("index, values", [
    (DE, ["min", -12.0, -0.5, 0.5, 12.0, "max"]),
    (DA, ["min", -7.0, -0.5, 0.5, 7.0, "max"]),
    (DR, ["min", -8.0, -0.5, 0.5, 8.0, "max"]),
])
def test_deflections_read_back(plant, trim45, index, values):
    plant.reset()
    u0 = plant.trim_controls()
    ends = {"min": plant.u_min[index], "max": plant.u_max[index]}   # the FCS's range
    assert ends["min"] == pytest.approx(facts.PHYSICAL_U_MIN[index], abs=1e-4)
    assert ends["max"] == pytest.approx(facts.PHYSICAL_U_MAX[index], abs=1e-4)
    for value in (ends.get(v, v) for v in values):
        u = u0.copy()
        u[index] = value
        assert plant.apply(u) == ()
        plant.advance(plant.dt_s)  # c172p has no actuator lag: one step reaches it
        got = plant.controls()
        assert got[index] == pytest.approx(value, abs=0.05)
        assert got[THTL] == pytest.approx(u0[THTL], abs=1e-9)


def test_command_past_the_range_is_clipped_and_reported(plant):
    plant.reset()
    clipped = plant.apply([1.3, 40.0, -40.0, 30.0])
    assert clipped == ("thtl", "de", "da", "dr")
    assert plant.last_clipped == clipped
    plant.advance(plant.dt_s)
    np.testing.assert_allclose(plant.controls(), [1.0, facts.ELEVATOR_DEG_PER_CMD_POS,
                                                  -facts.AILERON_DEG_PER_CMD_POS,
                                                  facts.RUDDER_DEG_PER_CMD], atol=0.05)
    assert plant.apply([0.5, -40.0, 40.0, -30.0]) == ("de", "da", "dr")
    plant.advance(plant.dt_s)
    np.testing.assert_allclose(plant.controls()[1:], [-facts.ELEVATOR_DEG_PER_CMD_NEG,
                                                      facts.AILERON_DEG_PER_CMD_NEG,
                                                      -facts.RUDDER_DEG_PER_CMD], atol=0.05)


@pytest.mark.parametrize("index, rate", [(DE, Q), (DA, P), (DR, R)])
def test_stevens_lewis_signs(plant, index, rate):
    # S-L: +de nose down (q < 0), +da left roll (p < 0), +dr nose left (r < 0)
    plant.reset()
    u = plant.trim_controls()
    u[index] += 2.0
    x = plant.advance(0.5, u)
    assert x[rate] < -0.01


def test_turbulence_reproducible_from_seed(plant):
    def fly(seed):
        fresh = JSBSimPlant()  # one seeded turbulent flight per plant (see reset docs)
        fresh.reset(turbulence_severity=3, seed=seed)
        return fresh.advance(5.0)

    a, b, c = fly(7), fly(7), fly(8)
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a - c)) > 1e-3
    plant.reset()
    calm = plant.advance(5.0)
    assert abs(a[P] - calm[P]) + abs(a[Q] - calm[Q]) > 1e-3


@pytest.mark.parametrize("wind", [(0.0, 5.0, 0.0), (-5.0, 3.0, 0.0), (10.0, 0.0, 0.0)])
def test_reset_in_steady_wind_is_trimmed_and_drifts_with_the_air(plant, wind):
    """The aircraft starts trimmed in the wind (air-relative state of the still-air
    trim, ground velocity shifted by the wind): airspeed, height and heading hold while
    the track drifts with the air. Switching the wind on as a step instead swung the
    airspeed 41..50 m/s and the height +38 m over 10 s (measured)."""
    plant.reset(psi_deg=0.0, wind_ned_mps=wind)
    assert plant.get(jp.WIND_NORTH_FPS) * 0.3048 == pytest.approx(wind[0], abs=1e-9)
    assert plant.get(jp.WIND_EAST_FPS) * 0.3048 == pytest.approx(wind[1], abs=1e-9)
    xs = np.array([plant.advance(0.5) for _ in range(20)])
    assert np.abs(xs[:, VT] - 45.0).max() < 0.05
    assert np.abs(xs[:, H] - 1000.0).max() < 0.2
    assert abs(math.degrees(wrap_pi(xs[-1, PSI]))) < 0.1
    assert xs[-1, YE] == pytest.approx(10.0 * wind[1], abs=0.5)        # drifts east
    assert xs[-1, XN] == pytest.approx(10.0 * (45.0 + wind[0]), abs=1.0)


def test_untrimmable_condition_raises_autopilot_error(plant):
    with pytest.raises(AutopilotError, match=r"cannot trim c172p at vt = 15\.0 m/s, h = 1000 m"):
        plant.reset(vt_mps=15.0)


def test_ground_contact_raises_health_error(plant):
    plant.reset(h_m=60.0)
    u = plant.trim_controls()
    u[DE] += 8.0  # nose down
    with pytest.raises(PlantHealthError) as info:
        plant.advance(30.0, u)
    assert info.value.cause == "ground"
    assert plant.get(jp.H_AGL_FT) * 0.3048 < 10.0


def test_set_state_round_trip_and_derivative(plant):
    plant.reset()
    plant.advance(2.0)
    t_before = plant.t_s
    x = np.array([50.0, 0.05, 0.03, 0.3, 0.1, 1.0, 0.05, -0.1, 0.08, 120.0, -340.0, 1500.0])
    got = plant.set_state(x, [0.8, 1.0, -2.0, 3.0], settle_s=3.0)
    np.testing.assert_allclose(got, x, atol=1e-7)
    assert plant.t_s == pytest.approx(t_before, abs=1e-9)
    # the engine settled at the new throttle (trim rpm is 1966)
    assert plant.get(jp.PROP_ENGINE_RPM) > 2200.0
    acc = accelerations(plant)
    xdot = state_derivative(plant)
    # reading the derivatives moves neither the state nor the clock
    np.testing.assert_allclose(plant.state(), x, atol=1e-7)
    assert plant.t_s == pytest.approx(t_before, abs=1e-9)
    assert xdot[P] == acc[3] and xdot[Q] == acc[4] and xdot[R] == acc[5]
    # JSBSim's own alpha-dot agrees with the one computed from udot, wdot
    assert xdot[ALPHA] == pytest.approx(plant.get(jp.ALPHADOT_RAD_SEC), abs=1e-6)
    # one JSBSim step moves the state as the derivative says (first-order accuracy)
    x1 = plant.advance(plant.dt_s)
    fd = (x1 - x) / plant.dt_s
    fd[PSI] = wrap_pi(x1[PSI] - x[PSI]) / plant.dt_s
    np.testing.assert_allclose(fd, xdot, atol=0.01)


def test_csv_log_and_flightgear_udp(tmp_path):
    plant = JSBSimPlant(run_dir=tmp_path)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(2.0)
    try:
        port = sock.getsockname()[1]
        csv_path = plant.enable_csv_log(tmp_path / "flight.csv")
        plant.enable_flightgear(host="127.0.0.1", port=port, rate_hz=60)
        plant.reset()
        plant.advance(1.0)
        packet, _ = sock.recvfrom(65536)
    finally:
        sock.close()
    assert len(packet) > 100  # FGNetFDM is several hundred bytes
    del plant
    lines = csv_path.read_text().splitlines()
    header = lines[0].split(",")  # listed properties appear as /fdm/jsbsim/<name>
    assert "/fdm/jsbsim/" + jp.VT_FPS in header
    assert "/fdm/jsbsim/" + jp.FCS_ELEVATOR_POS_DEG in header
    assert len(lines) >= 1 + 120  # 1 s at 120 Hz


def test_reset_after_set_state_is_a_fresh_straight_trim():
    """set_state leaves sideslip, bank and rates in JSBSim's initial condition; a
    reset afterwards must still trim straight and level, as on a fresh plant."""
    fresh = JSBSimPlant()
    x_fresh = fresh.reset(h_m=1000.0, vt_mps=35.0)
    plant = JSBSimPlant()
    x = plant.reset(h_m=1000.0, vt_mps=45.0)
    odd = x.copy()
    odd[BETA], odd[PHI], odd[P], odd[R] = np.radians(8.0), np.radians(-30.0), 0.2, -0.1
    plant.set_state(odd, plant.trim_controls(), settle_s=1.0)
    x_again = plant.reset(h_m=1000.0, vt_mps=35.0)
    assert abs(np.degrees(x_again[BETA])) < 0.05
    assert abs(np.degrees(x_again[PHI])) < 0.5
    np.testing.assert_allclose(plant.trim_controls(), fresh.trim_controls(), atol=1e-3)
    np.testing.assert_allclose(x_again[:9], x_fresh[:9], atol=1e-4)


def test_set_state_settles_the_engine_without_burning_fuel():
    plant = JSBSimPlant()
    x = plant.reset(h_m=1000.0, vt_mps=45.0)
    fuel0 = plant.get(jp.PROP_TOTAL_FUEL_LBS)
    for _ in range(5):
        plant.set_state(x, plant.trim_controls(), settle_s=3.0)
    assert plant.get(jp.PROP_TOTAL_FUEL_LBS) == fuel0
    assert plant.get(jp.PROP_FUEL_FREEZE) == 0  # the flight itself still burns fuel
    plant.advance(10.0)
    assert plant.get(jp.PROP_TOTAL_FUEL_LBS) < fuel0
