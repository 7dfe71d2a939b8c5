"""The plant: JSBSim's stock Cessna 172 (c172p), the only code that drives JSBSim.

``C172Plant`` speaks the paper's units at its boundary (``autopilot.states``):
x = [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h] in SI and radians and
u = [thtl, de_deg, da_deg, dr_deg] with Stevens-Lewis signs.  Conversion to JSBSim's
normalized, asymmetric, sign-flipped commands lives here and nowhere else.

Facts about JSBSim used below are from docs/jsbsim-c172p.md (cited as
"docs/jsbsim-c172p.md, <section>") or from the JSBSim aircraft files named in the comments.
"""

from __future__ import annotations

import math
import string
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import jsbsim
import numpy as np

from autopilot import jsbsim_props as jp
from autopilot import limits
from autopilot.errors import AutopilotError, PlantHealthError
from autopilot.faults import SensorFaults
from autopilot.states import (
    ALPHA,
    BETA,
    INPUT_NAMES,
    NU,
    NX,
    PHI,
    PSI,
    THETA,
    VT,
    XN,
    YE,
    H,
    P,
    Q,
    R,
    wrap_2pi,
)

FT_TO_M = 0.3048
M_TO_FT = 1.0 / FT_TO_M
IN_TO_M = 0.0254
KG_TO_LB = 1.0 / 0.45359237

#: the point masses that carry a mission's ``plant:`` loading (docs/jsbsim-c172p.md,
#: "Loading": on c172p [1] front passenger, [2] and [3] rear seats, all 0 lb by
#: default): [1] holds the payload at the CG, [2] and [3] a +-LOADING_DIPOLE_LB pair
#: on either side of the CG that moves it without changing the mass
PAYLOAD_POINTMASS = 1
DIPOLE_POINTMASSES = (2, 3)
#: the dipole's weights, lb: the pair sits +-a from the CG with a = shift * W / (2 * 100)
#: (about 67 in for the largest shift, 0.18 m forward)
LOADING_DIPOLE_LB = 100.0

#: the project's own JSBSim XML (output-directive templates); next to the package
JSBSIM_DATA_DIR = Path(__file__).resolve().parent.parent / "jsbsim_data"
CSV_TEMPLATE = JSBSIM_DATA_DIR / "csv_output.xml.template"
FLIGHTGEAR_TEMPLATE = JSBSIM_DATA_DIR / "flightgear_output.xml.template"

#: below this height above ground the flight is over (issue 2: ground contact < 10 m)
MIN_H_AGL_M = 10.0

#: atmosphere/P-psf at which c172x's automatic mixture control reaches 1.0
#: (JSBSim aircraft/c172x/c172x.xml, system "Mixture control": table 0 -> 0, 2117 -> 1)
MIXTURE_P_REF_PSF = 2117.0

#: the order of ``C172Plant.accelerations()``
ACCEL_NAMES = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")

#: fixed-point passes used to make JSBSim's alpha-dot / beta-dot consistent with the
#: accelerations it computes (JSBSim's FGAuxiliary takes alpha-dot from the previous
#: pass's udot/wdot; docs/jsbsim-c172p.md, Aerodynamics, "alpha-dot").  Five passes converge to
#: < 1e-9 rad/s^2 at 45 m/s.
_EVAL_PASSES = 5


def sl_to_jsbsim_cmd(u) -> np.ndarray:
    """Convert u in Stevens-Lewis degrees to JSBSim's normalized c172p commands.

    Parameters
    ----------
    u : array_like, shape (4,)
        [thtl, de_deg, da_deg, dr_deg], already inside the physical range.

    Returns
    -------
    numpy.ndarray, shape (4,)
        [throttle-cmd-norm, elevator-cmd-norm, aileron-cmd-norm, rudder-cmd-norm].

    Notes
    -----
    docs/jsbsim-c172p.md, Commanding the surfaces / Signs: elevator cmd = de/23 (de >= 0) or de/28;
    aileron cmd = -da/15 (da <= 0) or -da/20 (da > 0); rudder cmd = dr/16, with the
    exact scale factors of autopilot.limits.
    """
    thtl, de, da, dr = (float(v) for v in u)
    de_cmd = de / (limits.ELEVATOR_DEG_PER_CMD_POS if de >= 0.0
                   else limits.ELEVATOR_DEG_PER_CMD_NEG)
    left_ail_deg = -da  # S-L +da (left roll) is a negative JSBSim left-aileron position
    da_cmd = left_ail_deg / (limits.AILERON_DEG_PER_CMD_POS if left_ail_deg >= 0.0
                             else limits.AILERON_DEG_PER_CMD_NEG)
    dr_cmd = dr / limits.RUDDER_DEG_PER_CMD
    return np.array([thtl, de_cmd, da_cmd, dr_cmd])


_POINTMASS_PROPS = (jp.POINTMASS_WEIGHT_LBS, jp.POINTMASS_X_IN, jp.POINTMASS_Y_IN,
                    jp.POINTMASS_Z_IN)


def _fill_template(template: Path, out_path: Path, **fields) -> Path:
    """Write ``template`` with its $fields substituted (XML-attribute-escaped)."""
    text = string.Template(template.read_text()).substitute(
        {k: quoteattr(str(v))[1:-1] for k, v in fields.items()})
    out_path.write_text(text)
    return out_path


class C172Plant:
    """JSBSim's stock c172p as the plant of the closed loop.

    Parameters
    ----------
    aircraft : str, optional
        JSBSim model name under the wheel's ``aircraft/`` directory (default ``"c172p"``;
        a baseline may load ``"c172x"``).  The stock files are loaded from
        ``jsbsim.get_default_root_dir()``, never copied.
    run_dir : str or pathlib.Path, optional
        Where filled-in output directives are written (default: a fresh temporary
        directory).
    lean_mixture : bool, optional
        True (default): the mixture follows P/P_SL as c172x's automatic mixture control
        does (docs/jsbsim-c172p.md, Propulsion).  False: mixture held at 1 (over-rich with height);
        this is how docs/jsbsim-c172p.md's trim table was measured.

    Attributes
    ----------
    last_clipped : tuple of str
        Names (``autopilot.states.INPUT_NAMES``) of the inputs the last ``apply`` clipped.
    dt_s : float
        JSBSim's integration step, seconds (1/120).
    """

    def __init__(self, aircraft: str = "c172p", run_dir=None, lean_mixture: bool = True):
        self.aircraft = aircraft
        self.lean_mixture = bool(lean_mixture)
        self._run_dir = Path(run_dir) if run_dir is not None else Path(
            tempfile.mkdtemp(prefix="autopilot-plant-"))
        self._run_dir.mkdir(parents=True, exist_ok=True)
        self.last_clipped: tuple[str, ...] = ()
        self._u = np.zeros(NU)
        self._u_trim = np.zeros(NU)
        self._jammed: dict[int, float] = {}  # input index -> where it is stuck (S-L)
        self.sensors = SensorFaults()
        self._pos_offset_m = np.zeros(2)
        self._fresh_derivs = False
        self._directives: list[Path] = []
        self._build_fdm()

    def _build_fdm(self) -> None:
        """Build a fresh FGFDMExec with the model, cached nodes and output directives."""
        # docs/jsbsim-c172p.md, Quiet start -- logger at FATAL before FGFDMExec, then debug level 0.
        jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.FATAL))
        self._fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
        self._fdm.set_debug_level(0)
        if not self._fdm.load_model(self.aircraft):
            raise AutopilotError(f"cannot load JSBSim aircraft {self.aircraft!r} from "
                                 f"{jsbsim.get_default_root_dir()}")
        self._pm = self._fdm.get_property_manager()
        self._nodes: dict[str, object] = {}
        self.dt_s = float(self._fdm.get_delta_t())
        for directive in self._directives:
            self._load_output(directive, remember=False)
        self._state_nodes = [self._node(n) for n in (
            jp.VT_FPS, jp.ALPHA_RAD, jp.BETA_RAD, jp.PHI_RAD, jp.THETA_RAD, jp.PSI_RAD,
            jp.P_RAD_SEC, jp.Q_RAD_SEC, jp.R_RAD_SEC, jp.NORTH_FROM_START_FT,
            jp.EAST_FROM_START_FT, jp.H_SL_M)]
        self._cmd_nodes = [self._node(n) for n in (
            jp.FCS_THROTTLE_CMD_NORM, jp.FCS_ELEVATOR_CMD_NORM, jp.FCS_AILERON_CMD_NORM,
            jp.FCS_RUDDER_CMD_NORM)]
        self._trim_nodes = [self._node(n) for n in (
            jp.FCS_PITCH_TRIM_CMD_NORM, jp.FCS_ROLL_TRIM_CMD_NORM, jp.FCS_YAW_TRIM_CMD_NORM)]
        self._pos_nodes = [self._node(n) for n in (
            jp.FCS_THROTTLE_POS_NORM, jp.FCS_ELEVATOR_POS_DEG, jp.FCS_LEFT_AILERON_POS_DEG,
            jp.FCS_RUDDER_POS_DEG)]
        self._accel_nodes = [self._node(n) for n in (
            jp.UDOT_FT_SEC2, jp.VDOT_FT_SEC2, jp.WDOT_FT_SEC2,
            jp.PDOT_RAD_SEC2, jp.QDOT_RAD_SEC2, jp.RDOT_RAD_SEC2)]
        self._n_vt = self._state_nodes[VT]
        self._n_h_agl = self._node(jp.H_AGL_FT)
        self._n_running = self._node(jp.PROP_ENGINE_RUNNING)
        self._n_p_psf = self._node(jp.ATM_P_PSF)
        self._n_mixture = self._node(jp.FCS_MIXTURE_CMD_NORM)
        self._pm_defaults = {
            i: tuple(self.get(jp.pointmass(n, i)) for n in _POINTMASS_PROPS)
            for i in (PAYLOAD_POINTMASS, *DIPOLE_POINTMASSES)}

    # ------------------------------------------------------------------ properties
    def _node(self, name: str):
        """Cached property node for ``name`` (docs/jsbsim-c172p.md, Quiet start, cached nodes)."""
        node = self._nodes.get(name)
        if node is None:
            node = self._pm.get_node(name)
            if node is None:
                raise KeyError(f"JSBSim has no property {name!r} on {self.aircraft}")
            self._nodes[name] = node
        return node

    def get(self, name: str) -> float:
        """Read a JSBSim property (a name from ``autopilot.jsbsim_props``)."""
        return self._node(name).get_double_value()

    def set(self, name: str, value: float) -> None:
        """Write a JSBSim property (a name from ``autopilot.jsbsim_props``)."""
        self._node(name).set_double_value(float(value))

    @property
    def fdm(self):
        """The underlying ``jsbsim.FGFDMExec`` (for tools; the loop must not need it)."""
        return self._fdm

    @property
    def t_s(self) -> float:
        """Simulation time, seconds."""
        return float(self._fdm.get_sim_time())

    # ------------------------------------------------------------------ reset / trim
    def reset(self, h_m: float = 1000.0, vt_mps: float = 45.0, psi_deg: float = 0.0,
              gamma_deg: float = 0.0, wind_ned_mps=(0.0, 0.0, 0.0),
              turbulence_severity: int = 0, seed: int | None = None,
              payload_kg: float = 0.0, cg_x_m: float = 0.0) -> np.ndarray:
        """Start a flight: initial condition, loading, engine running, full trim.

        Parameters
        ----------
        h_m : float
            Altitude above sea level, m (terrain is at 0 m).
        vt_mps : float
            True airspeed, m/s.
        psi_deg : float
            True heading, degrees.
        gamma_deg : float
            Flight-path angle, degrees (positive climbing).
        wind_ned_mps : sequence of 3 float
            Steady wind (north, east, down), m/s, the direction the air moves toward.
            The aircraft starts trimmed relative to the air (``_start_in_wind``).
        turbulence_severity : int
            MIL-spec (Dryden) severity 0..7; 0 is no turbulence.  Off during the trim.
        seed : int or None
            Turbulence random seed; None means 1 (JSBSim's unseeded run equals seed 1,
            docs/jsbsim-c172p.md, Wind and turbulence).  Known limitation: only the first
            turbulent flight of a C172Plant reproduces from its seed; JSBSim's Dryden
            filter state survives run_ic, so use a fresh C172Plant per seeded run.
        payload_kg : float
            Mass added at the default loading's CG, kg (``limits.PAYLOAD_KG``; negative
            lightens the aircraft).  The CG and the inertia about it do not move.
        cg_x_m : float
            CG shift along body x, m, positive forward (``limits.CG_X_M``); the mass
            does not change.  See ``_apply_loading``.  Only the plant is loaded: a
            controller's model keeps its own (nominal) mass.

        Returns
        -------
        numpy.ndarray, shape (12,)
            The trimmed state.  The trimmed controls are ``trim_controls()``.

        Raises
        ------
        autopilot.errors.AutopilotError
            If the bounds are wrong or JSBSim cannot trim at the requested condition.
        """
        severity = int(turbulence_severity)
        if not 0 <= severity <= 7:
            raise AutopilotError(f"turbulence_severity = {turbulence_severity}: allowed 0..7")
        what = f"{self.aircraft} at vt = {vt_mps:.1f} m/s, h = {h_m:.0f} m"
        if h_m < MIN_H_AGL_M:
            raise AutopilotError(f"cannot trim {what}: h must be at least {MIN_H_AGL_M} m")
        fdm = self._fdm
        self._jammed.clear()  # a new flight: no fault of the last one survives
        self.sensors.clear()
        self._set_freeze(False)
        # run_ic overwrites the atmosphere's wind with the IC's wind (measured), and
        # JSBSim's full trim fails with any IC wind (measured, 5 m/s head or cross), so
        # the trim is done in still air; a steady wind is then added by re-starting
        # from the trimmed air-relative state with the ground velocity shifted by the
        # wind (see _start_in_wind): in uniform wind that state is still trimmed.
        self.set(jp.IC_VW_MAG_FPS, 0.0)
        self.set(jp.TURB_TYPE, jp.TURB_TYPE_NONE)  # off for the trim (docs/jsbsim-c172p.md,
        # Wind and turbulence)
        self.set(jp.TURB_MILSPEC_SEVERITY, 0)
        # Straight flight: a set_state before may have left sideslip (ic/v-fps), bank
        # and rates in the initial condition, which ic/vt-fps alone would keep
        # (measured: a 35 m/s reset after an envelope state trimmed at -8 deg beta).
        # Zeroed first: JSBSim turns the heading when beta changes after psi is set.
        # Alpha is left to the trim (zeroing it as well changed what FGLinearization
        # returned after a later trim: phugoid 0.48j instead of 0.275j, measured).
        for n in (jp.IC_BETA_RAD, jp.IC_PHI_RAD, jp.IC_P_RAD_SEC, jp.IC_Q_RAD_SEC,
                  jp.IC_R_RAD_SEC):
            self.set(n, 0.0)
        self.set(jp.IC_H_SL_FT, h_m * M_TO_FT)
        self.set(jp.IC_VT_FPS, vt_mps * M_TO_FT)
        self.set(jp.IC_PSI_TRUE_DEG, psi_deg)
        self.set(jp.IC_GAMMA_DEG, gamma_deg)
        # Neutral commands: the trim moves throttle, pitch trim, aileron and rudder but
        # never elevator-cmd-norm, so a deflection left from the last flight would stay.
        for n in self._cmd_nodes[1:] + self._trim_nodes:
            n.set_double_value(0.0)
        self._cmd_nodes[0].set_double_value(0.5)
        self._restore_loading()
        fdm.run_ic()  # computes the default loading's mass and CG
        self._apply_loading(payload_kg, cg_x_m)  # in force from the run() below
        self._pos_offset_m[:] = 0.0
        # Start the engine, one run(), then trim (docs/jsbsim-c172p.md, Initial condition,
        # engine, trim).
        self.set(jp.PROP_MAGNETO_CMD, 3)
        self.set(jp.PROP_SET_RUNNING, -1)  # note: this also resets the mixture cmd to 1
        self._update_mixture()
        fdm.run()
        self._update_mixture()
        try:
            fdm.do_trim(1)  # full trim; longitudinal-only leaves prop torque unbalanced
        except (jsbsim.TrimFailureError, RuntimeError) as exc:
            raise AutopilotError(f"cannot trim {what}: JSBSim full trim failed ({exc})"
                                 ) from exc
        # Fold the trim tabs into the surface commands: apply() owns the deflection.
        u_trim = self.controls()
        lo, hi = limits.PHYSICAL_U_MIN, limits.PHYSICAL_U_MAX
        if np.any(u_trim < lo - 1e-6) or np.any(u_trim > hi + 1e-6) or not np.all(
                np.isfinite(u_trim)):
            raise AutopilotError(f"cannot trim {what}: the trim needs u = "
                                 f"{np.round(u_trim, 3).tolist()}, outside the physical "
                                 f"range {lo.tolist()}..{hi.tolist()}")
        self.apply(u_trim)
        self._u_trim = self._u.copy()
        if np.any(np.asarray(wind_ned_mps, dtype=float) != 0.0):
            self._start_in_wind(wind_ned_mps)
        # xN, yE count from the trimmed position; the flight's clock starts at 0.
        self._pos_offset_m[:] = 0.0
        self._pos_offset_m[:] = -self.state()[[XN, YE]]
        fdm.set_sim_time(0.0)
        if severity > 0:
            self.set(jp.ATM_RANDOMSEED, 1 if seed is None else int(seed))
            self.set(jp.TURB_TYPE, jp.TURB_TYPE_MILSPEC_DRYDEN)
            self.set(jp.TURB_MILSPEC_SEVERITY, severity)
        self._fresh_derivs = False
        x = self.state()
        self._check_health(x)
        return x

    def _restore_loading(self) -> None:
        """Put the loading point masses back to the aircraft file's values."""
        for i, values in self._pm_defaults.items():
            for name, v in zip(_POINTMASS_PROPS, values, strict=True):
                self.set(jp.pointmass(name, i), v)

    def _apply_loading(self, payload_kg: float, cg_x_m: float) -> None:
        """Load the plant through JSBSim's point masses (docs/jsbsim-c172p.md, "Loading").

        The payload is one point mass at the current (default) CG, so the CG stays and
        its inertia contribution is zero; a negative payload is a negative point mass
        there, standing for removed load.  The CG shift is a pair of +-100 lb point
        masses at the CG height, at x_cg -+ a in JSBSim's structural frame (x aft): it
        adds no mass, moves the CG by 2 * 100 lb * a / W forward and changes Iyy by
        little (measured: -0.8 % at 0.13 m, -1.5 % at 0.18 m).  Call after a
        ``run_ic`` with the default loading; JSBSim uses the masses from the next
        ``run()`` on.
        """
        payload_kg, cg_x_m = float(payload_kg), float(cg_x_m)
        for name, value, (lo, hi), unit in (("payload_kg", payload_kg, limits.PAYLOAD_KG,
                                             "kg"), ("cg_x_m", cg_x_m, limits.CG_X_M, "m")):
            if not (lo <= value <= hi):
                raise AutopilotError(f"{name} = {value:g}: allowed {lo:g} to {hi:g} {unit}")
        if payload_kg == 0.0 and cg_x_m == 0.0:
            return
        if any(self._pm_defaults[i][0] != 0.0 for i in self._pm_defaults):
            raise AutopilotError(f"{self.aircraft}: point masses {sorted(self._pm_defaults)} "
                                 "carry load already; allowed: plant loading on c172p only")
        cg = [self.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN,
                                    jp.INERTIA_CG_Z_IN)]
        weight_lb = self.get(jp.INERTIA_WEIGHT_LBS) + payload_kg * KG_TO_LB
        # forward (body +x) is structural -x: a = shift * W / (2 * dipole weight)
        arm_in = cg_x_m / IN_TO_M * weight_lb / (2.0 * LOADING_DIPOLE_LB)
        placed = ((PAYLOAD_POINTMASS, payload_kg * KG_TO_LB, cg[0]),
                  (DIPOLE_POINTMASSES[0], LOADING_DIPOLE_LB, cg[0] - arm_in),
                  (DIPOLE_POINTMASSES[1], -LOADING_DIPOLE_LB, cg[0] + arm_in))
        for i, w_lb, x_in in placed:
            if i in DIPOLE_POINTMASSES and cg_x_m == 0.0:
                continue
            self.set(jp.pointmass(jp.POINTMASS_WEIGHT_LBS, i), w_lb)
            self.set(jp.pointmass(jp.POINTMASS_X_IN, i), x_in)
            self.set(jp.pointmass(jp.POINTMASS_Y_IN, i), cg[1])
            self.set(jp.pointmass(jp.POINTMASS_Z_IN, i), cg[2])

    def mass_properties(self) -> dict:
        """The plant's mass, CG and pitch inertia as JSBSim has them now.

        Returns
        -------
        dict
            ``mass_kg``; ``cg_in``: (x, y, z) in JSBSim's structural frame (inches, x
            aft, z up); ``iyy_kg_m2``.
        """
        slug_ft2_to_kg_m2 = 14.59390294 * FT_TO_M ** 2  # 1 slug = 14.5939 kg
        return {"mass_kg": self.get(jp.INERTIA_WEIGHT_LBS) / KG_TO_LB,
                "cg_in": tuple(self.get(n) for n in (jp.INERTIA_CG_X_IN, jp.INERTIA_CG_Y_IN,
                                                     jp.INERTIA_CG_Z_IN)),
                "iyy_kg_m2": self.get(jp.INERTIA_IYY_SLUGS_FT2) * slug_ft2_to_kg_m2}

    def trim_controls(self) -> np.ndarray:
        """The controls found by the last ``reset`` trim, [thtl, de_deg, da_deg, dr_deg]."""
        return self._u_trim.copy()

    # ------------------------------------------------------------------ state / controls
    def state(self) -> np.ndarray:
        """The 12-state vector x (SI, radians; psi in [0, 2 pi); xN, yE from the start).

        Returns
        -------
        numpy.ndarray, shape (12,)
        """
        x = np.array([n.get_double_value() for n in self._state_nodes])
        x[VT] *= FT_TO_M
        x[PSI] = wrap_2pi(x[PSI])
        x[XN] = x[XN] * FT_TO_M + self._pos_offset_m[0]
        x[YE] = x[YE] * FT_TO_M + self._pos_offset_m[1]
        return x

    def controls(self) -> np.ndarray:
        """Actual surface positions and throttle, [thtl, de_deg, da_deg, dr_deg] (S-L).

        docs/jsbsim-c172p.md, Signs -- S-L readback is [throttle-pos-norm, elevator-pos-deg,
        -left-aileron-pos-deg, rudder-pos-deg].
        """
        thtl, de, left_ail, dr = (n.get_double_value() for n in self._pos_nodes)
        return np.array([thtl, de, -left_ail, dr])

    def commanded(self) -> np.ndarray:
        """The last commanded u after clipping and jams, [thtl, de_deg, da_deg, dr_deg]."""
        return self._u.copy()

    def apply(self, u) -> tuple[str, ...]:
        """Command u = [thtl, de_deg, da_deg, dr_deg] (Stevens-Lewis), held until changed.

        Clips to the aircraft's physical range (``autopilot.limits.PHYSICAL_U_MIN/MAX``)
        and zeroes JSBSim's pitch/roll/yaw trim commands so this owns the deflection.
        A jammed input (:meth:`jam`) gets its jammed value whatever u asks.

        Parameters
        ----------
        u : array_like, shape (4,)

        Returns
        -------
        tuple of str
            The names of the inputs that were clipped (also ``last_clipped``).
        """
        u = np.asarray(u, dtype=float).reshape(NU)
        if not np.all(np.isfinite(u)):
            raise ValueError(f"apply: non-finite input u = {u.tolist()}")
        uc = np.clip(u, limits.PHYSICAL_U_MIN, limits.PHYSICAL_U_MAX)
        self.last_clipped = tuple(INPUT_NAMES[i] for i in range(NU) if uc[i] != u[i])
        for i, value in self._jammed.items():  # a stuck input stays where it is stuck
            uc[i] = value
        for node, cmd in zip(self._cmd_nodes, sl_to_jsbsim_cmd(uc), strict=True):
            node.set_double_value(float(cmd))
        for node in self._trim_nodes:
            node.set_double_value(0.0)
        self._u = uc
        self._fresh_derivs = False
        return self.last_clipped

    # ------------------------------------------------------------------ time
    def advance(self, seconds: float, u=None) -> np.ndarray:
        """Step JSBSim at its own rate (1/120 s) for ``seconds``, holding the controls.

        Parameters
        ----------
        seconds : float
            Duration; rounded to a whole number of JSBSim steps (at least one).
        u : array_like, optional
            If given, ``apply(u)`` first.

        Returns
        -------
        numpy.ndarray, shape (12,)
            The state at the end.

        Raises
        ------
        autopilot.errors.PlantHealthError
            On a NaN state or ground contact (h AGL < 10 m).  A stopped engine is not
            one: the aircraft glides on (:meth:`fail_engine`).
        """
        if u is not None:
            self.apply(u)
        n_steps = max(1, int(round(seconds / self.dt_s)))
        run = self._fdm.run
        n_vt, n_agl = self._n_vt, self._n_h_agl
        min_agl_ft = MIN_H_AGL_M * M_TO_FT
        for _ in range(n_steps):
            self._update_mixture()
            run()
            vt = n_vt.get_double_value()
            if not math.isfinite(vt) or n_agl.get_double_value() < min_agl_ft:
                self._check_health(self.state())
        self._fresh_derivs = False
        x = self.state()
        self._check_health(x)
        return x

    def _update_mixture(self) -> None:
        """Lean the mixture with altitude as c172x's automatic mixture control does.

        docs/jsbsim-c172p.md, Propulsion -- mixture follows P/P_SL (JSBSim aircraft/c172x/c172x.xml,
        "Mixture control": P-psf / 2117, capped at 1).
        """
        if not self.lean_mixture:
            self._n_mixture.set_double_value(1.0)
            return
        ratio = self._n_p_psf.get_double_value() / MIXTURE_P_REF_PSF
        self._n_mixture.set_double_value(min(1.0, max(0.0, ratio)))

    def _check_health(self, x: np.ndarray) -> None:
        """Raise PlantHealthError if x has NaNs or the aircraft is low (ground contact)."""
        if not np.all(np.isfinite(x)):
            bad = [n for n, v in zip(("vt", "alpha", "beta", "phi", "theta", "psi", "p", "q",
                                      "r", "xN", "yE", "h"), x, strict=True)
                   if not math.isfinite(v)]
            raise PlantHealthError(self.t_s, "nan", f"non-finite state {bad}")
        h_agl_m = self._n_h_agl.get_double_value() * FT_TO_M
        if h_agl_m < MIN_H_AGL_M:
            raise PlantHealthError(self.t_s, "ground",
                                   f"h AGL = {h_agl_m:.1f} m < {MIN_H_AGL_M:.0f} m")

    # ------------------------------------------------------------------ faults
    def fail_engine(self) -> None:
        """Stop the engine for good: the magnetos off.

        docs/jsbsim-c172p.md, "Loading, engine failure, glide": the propeller stops
        with it (no windmilling) and ``propulsion/engine/set-running`` reads 0.  The
        flight goes on (a glide); :meth:`engine_running` tells.
        """
        self.set(jp.PROP_MAGNETO_CMD, 0)

    def engine_running(self) -> bool:
        """Whether JSBSim's engine runs (``propulsion/engine/set-running``)."""
        return self._n_running.get_double_value() >= 0.5

    def jam(self, i: int, value: float) -> None:
        """Stick input ``i`` at ``value`` from now on, whatever :meth:`apply` asks.

        Parameters
        ----------
        i : int
            The input (``autopilot.states`` THTL, DE, DA, DR).
        value : float
            Where it is stuck, in u's units (throttle 0..1, S-L degrees), inside the
            aircraft's physical range.  The c172p's FCS has nothing beyond scaling
            between command and position (docs/jsbsim-c172p.md, "Loading, engine
            failure, glide"), so the command sent is the jammed value and the surface
            is there from the next JSBSim step on.
        """
        i, value = int(i), float(value)
        lo, hi = limits.PHYSICAL_U_MIN[i], limits.PHYSICAL_U_MAX[i]
        if not lo <= value <= hi:
            raise AutopilotError(f"jam {INPUT_NAMES[i]} at {value:g}: allowed {lo:g} to "
                                 f"{hi:g}")
        self._jammed[i] = value
        self.apply(self._u)

    def unjam(self, i: int) -> None:
        """Free input ``i`` again; it follows the next :meth:`apply`."""
        self._jammed.pop(int(i), None)

    def jammed(self) -> dict:
        """The stuck inputs now: input index -> value."""
        return dict(self._jammed)

    def fail_sensor(self, i: int, mode: str, bias: float | None = None) -> None:
        """Fail the sensor of state ``i``: ``"nan"``, ``"freeze"`` (at its value now)
        or ``"bias"`` (``bias`` added, state units); :meth:`measure` shows it."""
        self.sensors.set(i, mode, bias, self.state())

    def repair_sensor(self, i: int) -> None:
        """The sensor of state ``i`` reads the truth again."""
        self.sensors.clear(i)

    def measure(self, x_true=None) -> np.ndarray:
        """The state as the sensors report it (:class:`autopilot.faults.SensorFaults`).

        Without a sensor fault it equals :meth:`state`, which stays the truth.

        Parameters
        ----------
        x_true : (12,) array, optional
            :meth:`state` at this instant, when the caller has read it already.

        Returns
        -------
        numpy.ndarray, shape (12,)
        """
        return self.sensors.read(self.state() if x_true is None else x_true)

    # ------------------------------------------------------------------ disturbances
    def _write_ic_motion(self, x, wind_ned_mps):
        """Write x's attitude, body velocity and rates into JSBSim's initial condition.

        JSBSim's ic/u,v,w-fps are earth-relative body velocities (measured): they get
        x's air-relative body velocity plus the wind in body axes (S-L eq. 1.4-10).
        Returns the wind in ft/s (NED) for the caller's IC wind.
        """
        w_fps = np.asarray(wind_ned_mps, dtype=float) * M_TO_FT
        cph, sph = math.cos(x[PHI]), math.sin(x[PHI])
        cth, sth = math.cos(x[THETA]), math.sin(x[THETA])
        cps, sps = math.cos(x[PSI]), math.sin(x[PSI])
        ned_to_body = np.array([
            [cth * cps, cth * sps, -sth],
            [sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth],
            [cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth]])
        vt_fps = x[VT] * M_TO_FT
        ca, sa = math.cos(x[ALPHA]), math.sin(x[ALPHA])
        cb, sb = math.cos(x[BETA]), math.sin(x[BETA])
        v_ground = (np.array([vt_fps * ca * cb, vt_fps * sb, vt_fps * sa * cb])
                    + ned_to_body @ w_fps)
        self.set(jp.IC_PHI_RAD, x[PHI])
        self.set(jp.IC_THETA_RAD, x[THETA])
        self.set(jp.IC_PSI_TRUE_RAD, x[PSI])
        self.set(jp.IC_U_FPS, v_ground[0])
        self.set(jp.IC_V_FPS, v_ground[1])
        self.set(jp.IC_W_FPS, v_ground[2])
        self.set(jp.IC_P_RAD_SEC, x[P])
        self.set(jp.IC_Q_RAD_SEC, x[Q])
        self.set(jp.IC_R_RAD_SEC, x[R])
        return w_fps

    def _start_in_wind(self, wind_ned_mps) -> None:
        """Re-start the trimmed still-air state with a steady wind, still trimmed.

        In uniform wind the aircraft's dynamics depend on the air-relative state only,
        so the still-air trim stays a trim if the ground velocity is shifted by the
        wind.  JSBSim's ic/u,v,w-fps are earth-relative body velocities: they get
        the trimmed air-relative body velocity plus the wind in body axes (S-L eq.
        1.4-10), with the wind in the IC; run_ic keeps the settled rpm (docs/jsbsim-c172p.md,
        Propulsion).  Measured: a 5.8 m/s wind then holds vt 45.00 m/s and h 1000.0 m
        for 10 s, where switching the wind on as a step swung vt 41-50 m/s and h +38 m.
        """
        x = self.state()
        x[P] = x[Q] = x[R] = 0.0
        w_fps = self._write_ic_motion(x, wind_ned_mps)
        self.set(jp.IC_VW_NORTH_FPS, w_fps[0])
        self.set(jp.IC_VW_EAST_FPS, w_fps[1])
        self.set(jp.IC_VW_DOWN_FPS, w_fps[2])
        self._fdm.run_ic()
        self.set_wind(wind_ned_mps)  # the atmosphere's wind as asked, vertical included
        self.apply(self._u_trim)
        # run_ic leaves the air-relative outputs (vt, alpha, beta: JSBSim's FGAuxiliary)
        # of the still-air state: measured in an 8 m/s crosswind, the first state read
        # beta -10.1 deg and vt 45.7 m/s, in an 8 m/s headwind vt 37.0 m/s, where the
        # aircraft flies at 45.0 m/s and 0 deg.  One pass with integration suspended
        # computes them for the wind without moving the aircraft.
        self._fresh_derivs = False
        self._evaluate_derivatives()

    def set_wind(self, wind_ned_mps) -> None:
        """Set the steady wind (north, east, down), m/s, toward which the air moves."""
        wn, we, wd = (float(w) * M_TO_FT for w in wind_ned_mps)
        self.set(jp.WIND_NORTH_FPS, wn)
        self.set(jp.WIND_EAST_FPS, we)
        self.set(jp.WIND_DOWN_FPS, wd)
        self._fresh_derivs = False

    # ------------------------------------------------------------------ model comparison
    def _set_freeze(self, frozen: bool) -> None:
        """Freeze (or release) the airframe: FGPropagate and FGAccelerations off/on."""
        self.set(jp.SIM_PROPAGATE_ENABLED, 0 if frozen else 1)
        self.set(jp.SIM_ACCELERATIONS_ENABLED, 0 if frozen else 1)

    def set_state(self, x, u, settle_s: float = 3.0) -> np.ndarray:
        """Put the plant at an arbitrary state x with controls u and a settled engine.

        The airframe is set through JSBSim's initial condition (``run_ic``), then frozen
        (FGPropagate and FGAccelerations disabled) for ``settle_s`` seconds while the
        engine rpm settles at this throttle and airspeed, then released
        (docs/jsbsim-c172p.md, Propulsion, "To put the plant in a state with a settled engine").
        The wind and turbulence settings are kept.  xN, yE are kept as an offset
        (JSBSim's from-start origin stays at the last reset's position).

        Parameters
        ----------
        x : array_like, shape (12,)
            Target state (SI, radians).
        u : array_like, shape (4,)
            Controls [thtl, de_deg, da_deg, dr_deg] (clipped as ``apply`` does).
        settle_s : float
            Engine settling time, seconds (rpm time constant ~1.5 s,
            docs/jsbsim-c172p.md, Propulsion).

        Returns
        -------
        numpy.ndarray, shape (12,)
            ``state()`` afterwards (equals x to round-off).

        Notes
        -----
        Time: ``t_s`` is restored to its value before the call; the settling steps do
        not count.  The settling steps and the derivative evaluation do run JSBSim's
        output directives (a CSV log gets rows for them).
        """
        x = np.asarray(x, dtype=float).reshape(NX)
        t0 = self.t_s
        self._set_freeze(False)
        self.set(jp.IC_H_SL_FT, x[H] * M_TO_FT)
        self._write_ic_motion(x, (0.0, 0.0, 0.0))
        self.apply(u)
        self._fdm.run_ic()
        self._pos_offset_m[:] = (x[XN], x[YE])
        self._set_freeze(True)
        # No fuel burn while the engine settles: repeated set_state calls would
        # otherwise lighten the aircraft (measured over one compare run: 0.09 m/s^2
        # of vertical acceleration at trim), away from the loading the model uses.
        fuel_frozen = self.get(jp.PROP_FUEL_FREEZE)
        self.set(jp.PROP_FUEL_FREEZE, 1)
        run = self._fdm.run
        for _ in range(max(0, int(round(settle_s / self.dt_s)))):
            self._update_mixture()
            run()
        self.set(jp.PROP_FUEL_FREEZE, fuel_frozen)
        self._set_freeze(False)
        # run_ic once more (it keeps the settled rpm, docs/jsbsim-c172p.md, Propulsion):
        # FGPropagate's multi-step integrators restart their derivative history here.
        # Without it, the first step after a settle mixes in the derivative of the
        # unsettled engine
        # (measured: a 0.35 m/s^2 kick in vt_dot after a 1965 -> 2389 rpm settle).
        self._fdm.run_ic()
        self._fdm.set_sim_time(t0)
        self._fresh_derivs = False
        self._evaluate_derivatives()
        return self.state()

    def _evaluate_derivatives(self) -> None:
        """Make JSBSim compute accelerations at the current state without moving it.

        Integration is suspended (dt = 0) and JSBSim runs ``_EVAL_PASSES`` passes: the
        state and time do not change, the rpm does not change, and alpha-dot/beta-dot
        converge to the values consistent with the accelerations.
        """
        if self._fresh_derivs:
            return
        self._fdm.suspend_integration()
        try:
            for _ in range(_EVAL_PASSES):
                self._fdm.run()
        finally:
            self._fdm.resume_integration()
        self._fresh_derivs = True

    def accelerations(self) -> np.ndarray:
        """JSBSim's body accelerations at the current state.

        Returns
        -------
        numpy.ndarray, shape (6,)
            [udot, vdot, wdot] (m/s^2): body-frame time derivatives of the
            ground-relative body velocity components (JSBSim accelerations/udot-ft_sec2
            etc.), and [pdot, qdot, rdot] (rad/s^2).  Order: ``ACCEL_NAMES``.

        Notes
        -----
        Computed by zero-length JSBSim passes (integration suspended) at the current
        state: no time passes and the state does not change.
        """
        self._evaluate_derivatives()
        a = np.array([n.get_double_value() for n in self._accel_nodes])
        a[:3] *= FT_TO_M
        return a

    def state_derivative(self) -> np.ndarray:
        """x_dot of the paper's 12-state vector at the current state, from JSBSim.

        vt_dot, alpha_dot, beta_dot follow from the air-relative body velocity
        (u_a, v_a, w_a) and its derivative udot_a = udot + omega x w_b for a steady NED
        wind w (Stevens-Lewis eq. 2.4-? kinematics of vt, alpha, beta); phi_dot,
        theta_dot, psi_dot from the Euler kinematic equations; p, q, r dots are
        JSBSim's; xN_dot, yE_dot, h_dot are JSBSim's NED ground velocity.

        Returns
        -------
        numpy.ndarray, shape (12,)
        """
        acc = self.accelerations()
        x = self.state()
        ua, va, wa = (self.get(n) * FT_TO_M for n in (jp.U_AERO_FPS, jp.V_AERO_FPS,
                                                       jp.W_AERO_FPS))
        u, v, w = (self.get(n) * FT_TO_M for n in (jp.U_FPS, jp.V_FPS, jp.W_FPS))
        omega = x[[P, Q, R]]
        wind_b = np.array([u - ua, v - va, w - wa])  # body-axis wind, m/s
        uvw_a_dot = acc[:3] + np.cross(omega, wind_b)
        uad, vad, wad = uvw_a_dot
        vt = math.sqrt(ua * ua + va * va + wa * wa)
        vt_dot = (ua * uad + va * vad + wa * wad) / vt
        alpha_dot = (ua * wad - wa * uad) / (ua * ua + wa * wa)
        beta_dot = (vt * vad - va * vt_dot) / (vt * vt * math.cos(x[BETA]))
        phi, theta = x[PHI], x[THETA]
        p, q, r = omega
        sphi, cphi = math.sin(phi), math.cos(phi)
        phi_dot = p + math.tan(theta) * (q * sphi + r * cphi)
        theta_dot = q * cphi - r * sphi
        psi_dot = (q * sphi + r * cphi) / math.cos(theta)
        vn, ve, vd = (self.get(n) * FT_TO_M for n in (jp.V_NORTH_FPS, jp.V_EAST_FPS,
                                                       jp.V_DOWN_FPS))
        return np.array([vt_dot, alpha_dot, beta_dot, phi_dot, theta_dot, psi_dot,
                         acc[3], acc[4], acc[5], vn, ve, -vd])

    # ------------------------------------------------------------------ output
    def enable_csv_log(self, path, rate_hz: float | None = None) -> Path:
        """Log JSBSim's own CSV output to ``path`` (default: every step, 120 Hz).

        The directive is filled in from jsbsim_data/csv_output.xml.template.  JSBSim
        opens its outputs in ``run_ic``: call this before ``reset`` (a call after it
        takes effect at the next ``reset``).

        Returns
        -------
        pathlib.Path
            The CSV file path (absolute).
        """
        path = Path(path).resolve()
        rate = 1.0 / self.dt_s if rate_hz is None else float(rate_hz)
        directive = _fill_template(CSV_TEMPLATE, self._run_dir / f"csv_output_{path.stem}.xml",
                                   path=path, rate_hz=f"{rate:g}")
        self._load_output(directive)
        return path

    def enable_flightgear(self, host: str = "localhost", port: int = 5550,
                          rate_hz: float = 60.0) -> None:
        """Send JSBSim's native FLIGHTGEAR UDP packets to ``host:port`` at ``rate_hz``.

        The directive is filled in from jsbsim_data/flightgear_output.xml.template.
        Like ``enable_csv_log``, it takes effect at the next ``reset``.
        """
        directive = _fill_template(FLIGHTGEAR_TEMPLATE,
                                   self._run_dir / f"flightgear_output_{int(port)}.xml",
                                   host=host, port=int(port), rate_hz=f"{float(rate_hz):g}")
        self._load_output(directive)

    def _load_output(self, directive: Path, remember: bool = True) -> None:
        """Load an output directive file (kept to re-load on a rebuilt FGFDMExec)."""
        if not self._fdm.set_output_directive(str(directive)):
            raise AutopilotError(f"JSBSim rejected the output directive {directive}")
        self._fdm.enable_output()
        if remember:
            self._directives.append(directive)


__all__ = ["ACCEL_NAMES", "C172Plant", "sl_to_jsbsim_cmd"]
