"""The controller's own model of JSBSim's stock Cessna 172 (c172p).

Every number comes from ``c172.yaml``, generated from the installed jsbsim wheel by
``tools/extract_c172_data.py`` (each entry names its source).  The physics is one
source, compiled with numba (``autopilot.model.forces`` for the c172's forces and
moments, ``dynamics`` for the rigid body, ``atmosphere``, ``tables``), evaluated
through ``kernels`` for single points, batches, the controller's rollout and its
Jacobians alike.  ``C172Model`` is the Python face of it.

Modelled (each approximation can be switched off through ``ModelOptions``):

* aerodynamics exactly as c172p.xml's DRAG/SIDE/LIFT and ROLL/PITCH/YAW axes with
  flaps up, pre-stall lift column: CDo, CDwbh(alpha), CDDe |de|, CDbeta |beta|;
  CYb(beta), CYdr, CYp(alpha) b/2V p, CYr(alpha) b/2V r; CLwbh(alpha), CLDe, CLq,
  CLadot; Clb(beta), Clp, Clr(alpha), ClDa, Cldr; Cmo, Cmalpha, Cmq, Cmadot, Cmde;
  Cnb(beta), Cnp, Cnr, Cnda, Cndr. Forces act at the aero reference point (moment
  transfer to the CG, including the CG's lateral offset from the pilot and fuel);
* ``alpha_dot``: the CLadot / Cmadot terms, solved in closed form by the EOM;
* ``propwash``: Cmde and Cndr use qbar_induced = 0.5 rho (u + 2 v_i)^2, v_i from
  momentum theory with the propeller thrust (as c172p.xml / FGPropeller);
* propeller thrust T = CT(J) rho n^2 D^4 along body x at the thruster location
  (``thrust_offset``: its moment arm about the CG), with the rpm from a table of the
  engine/propeller steady power balance measured on JSBSim (throttle, axial air
  speed, altitude; mixture = P/P_SL as the plant leans it);
* ``prop_torque``: the reaction roll moment -sense P / omega, P = CP(J) rho n^3 D^5;
* ``p_factor``: FGPropeller's shift of the thrust acting point by p_factor x the
  inflow angle;
* ``gyroscopic``: h_eng = -sense Ixx_prop omega (JSBSim adds omega x (Ixx omega sense
  x_b) to the moments, which is S-L's -omega x h with that h_eng).

Deliberate simplifications (what the model leaves out of JSBSim's c172p):

* no engine or rpm dynamics: the rpm is the steady power-balance value at the current
  throttle, axial airspeed and altitude (JSBSim: thrust lag t63 ~ 1.5 s) and it is
  trilinear between the table's breakpoints;
* no manifold-pressure lag, mixture always P/P_SL, no fuel burn (constant mass, CG
  and inertia at the default loading with 2 x 100 lb of fuel);
* the products of inertia Jxy, Jyz that the pilot's seat offset creates in JSBSim
  (~5 and ~11 kg m^2, < 0.6 % of Jx, Jy) are neglected (S-L symmetric-aircraft form);
* no ground effect (kCDge = kCLge = 1; exact above h/b = 1.1, i.e. ~12 m AGL), no
  ground reactions, no flaps (flap-pos-deg = 0 everywhere);
* no stall hysteresis: the pre-stall CLwbh column is used at every alpha; tables are
  clamped at their ends as JSBSim does;
* no propeller tip-Mach corrections (CT_MACH/CP_MACH are 1 below tip Mach 0.85, which
  the c172p never reaches);
* ISA atmosphere, no wind or turbulence; constant gravity g (``g_mps2``, the plant's
  effective value at latitude 0), flat, non-rotating earth (no Coriolis, no change of
  g with height or latitude: < 0.01 m/s^2 over the envelope at the equator);
* the propeller's induced velocity uses the steady thrust, the inflow of the propwash
  is the body-axis u at the CG (as JSBSim does).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import yaml

from .. import limits
from . import kernels
from .layout import K_ENGINE, pack

DATA_FILE = Path(__file__).with_name("c172.yaml")


@dataclass(frozen=True)
class ModelOptions:
    """Switches for every modelled effect that is an approximation or may be dropped.

    Attributes
    ----------
    alpha_dot : bool
        CLadot and Cmadot terms (closed-form alpha_dot).
    propwash : bool
        Propwash dynamic pressure on elevator (Cmde) and rudder (Cndr) authority;
        off: free-stream qbar.
    prop_torque : bool
        Propeller reaction torque (roll).
    gyroscopic : bool
        Propeller angular momentum h_eng in the moment equations.
    p_factor : bool
        P-factor shift of the thrust acting point.
    thrust_offset : bool
        Thrust line offset from the CG (pitching/yawing moment of thrust).
    moment_transfer : bool
        Aero forces act at the aero reference point, not at the CG.
    g_mps2 : float
        Gravitational acceleration.  Default: the plant's effective gravity where it
        flies (JSBSim 1.3.3 WGS84 gravity at latitude 0, 1000 m: 32.18870 ft/s^2 =
        9.81111 m/s^2 (measured, accelerations/gravity-ft_sec2), less the earth-rotation
        centrifugal term omega_E^2 r = 0.03392 m/s^2); 9.80665 is standard gravity.
    """

    alpha_dot: bool = True
    propwash: bool = True
    prop_torque: bool = True
    gyroscopic: bool = True
    p_factor: bool = True
    thrust_offset: bool = True
    moment_transfer: bool = True
    g_mps2: float = 9.7772


#: libyaml's safe loader when PyYAML was built with it (9x faster on c172.yaml: 11 ms
#: against 94 ms, measured), else the pure-Python one; both construct plain data only
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_data(path: Path = DATA_FILE) -> dict:
    """Read c172.yaml."""
    return yaml.load(Path(path).read_text(), Loader=_SAFE_LOADER)  # noqa: S506 - safe


def _as_f64(a):
    return np.ascontiguousarray(a, dtype=np.float64)


class CompiledModel:
    """What every model on the compiled kernels shares: f, rollout, Jacobians.

    A subclass sets ``K, I`` (the packed constants), ``nx`` and ``tau_s`` (0: the
    12-state model; > 0: the engine-lag state, ``autopilot.model.engine_lag``).
    """

    nx = 12
    nu = 4
    tau_s = 0.0
    #: relative central-difference step (error ~ step^2 f''' + eps/step ~ 1e-10)
    fd_step = 1e-5

    def _pair(self, x, u):
        """(x, u) as contiguous float64 batches of one length (u broadcast)."""
        x = np.atleast_2d(_as_f64(x))
        u = np.atleast_2d(_as_f64(u))
        n = max(x.shape[0], u.shape[0])
        if x.shape[0] != n:
            x = _as_f64(np.broadcast_to(x, (n, x.shape[1])))
        if u.shape[0] != n:
            u = _as_f64(np.broadcast_to(u, (n, u.shape[1])))
        return x, u

    def f(self, x, u):
        """State derivative x_dot = f(x, u).

        Parameters
        ----------
        x : array_like, shape (nx,) or (N, nx)
        u : array_like, shape (4,) or (N, 4)

        Returns
        -------
        ndarray, shape (nx,) or (N, nx)
            A single point for 1-D x and u, else one row per point (u broadcast).
        """
        x = _as_f64(x)
        u = _as_f64(u)
        if x.ndim == 1 and u.ndim == 1:
            return kernels.f_point(x, u, self.tau_s, self.K, self.I)
        x, u = self._pair(x, u)
        return kernels.f_batch(x, u, self.tau_s, self.K, self.I)

    def f_scalar(self, x, u):
        """State derivative on plain Python sequences, as a list (trim and tools use it).

        Parameters
        ----------
        x : sequence of nx float
        u : sequence of 4 float

        Returns
        -------
        list of nx float
        """
        return kernels.f_point(np.array(x, dtype=np.float64), np.array(u, dtype=np.float64),
                               self.tau_s, self.K, self.I).tolist()

    #: ``rollout`` takes ``xdot_bias`` (the offset-free controller's disturbances)
    takes_xdot_bias = True
    _NO_BIAS = np.zeros(0)

    def rollout(self, x0, U, dt, substeps, xdot_bias=None):
        """RK4 rollout of plan U from x0 (step 3 of the paper's Table 1), compiled.

        Parameters
        ----------
        x0 : (nx,) array
        U : (hp, 4) array
            Row k is held over interval k.
        dt : float
            Interval length, s.
        substeps : int
            RK4 steps per interval.
        xdot_bias : (nx,) array, optional
            A constant added to the state derivative everywhere, x' = f(x, u) + bias
            (the disturbances of the offset-free controller, ``autopilot.mpc.
            disturbance``); None: f itself, exactly.

        Returns
        -------
        X : (hp+1, nx) array
            x^0 .. x^hp.
        F : (hp, nx) array
            f(x^k, u^(k+1)), the first RK4 stage of each interval.
        """
        bias = self._NO_BIAS if xdot_bias is None else _as_f64(xdot_bias)
        if bias.shape[0] not in (0, np.shape(x0)[-1]):
            raise ValueError(f"rollout: xdot_bias has {bias.shape[0]} entries; allowed "
                             f"{np.shape(x0)[-1]} (one per state) or None")
        return kernels.rollout(_as_f64(x0), _as_f64(U), float(dt), int(substeps),
                               self.tau_s, self.K, self.I, bias)

    def _jacobians(self, X, U):
        X, U = self._pair(X, U)
        return kernels.jacobians(X, U, self.tau_s, self.fd_step, self.K, self.I)

    #: throttle settings searched by ``least_thrust_throttle``
    _THTL_GRID = np.linspace(0.0, 0.6, 121)
    _THTL_GRID_U = np.column_stack([_THTL_GRID, np.zeros((121, 3))])

    def least_thrust_throttle(self, vt_mps: float, h_m: float) -> float:
        """The throttle at which the propeller gives the least thrust (most drag).

        At high airspeed the c172p's propeller windmills near idle: its thrust is
        negative and falls as the throttle opens (more rpm, more drag) until about
        this throttle, then rises (measured on the model, which follows JSBSim's rpm
        and CT tables: 0 up to 45 m/s, 0.16 at 55 m/s, 0.29 at 65 m/s, near 1000 m).
        Below it, more throttle means less thrust; above it thrust rises with the
        throttle.  0 when the thrust rises from idle on.
        """
        X = np.zeros((len(self._THTL_GRID), 12))
        X[:, 0], X[:, 11] = float(vt_mps), float(h_m)
        thrust = kernels.propulsion_batch(X, self._THTL_GRID_U, self.K, self.I)[:, 1]
        return float(self._THTL_GRID[int(np.argmin(thrust))])


class C172Model(CompiledModel):
    """The controller's own Stevens-Lewis model of JSBSim's c172p.

    A pure function of (x, u): the object holds only constants fixed at construction
    (no mutable derived state), so one instance may be shared freely.

    Parameters
    ----------
    options : ModelOptions, optional
        Effect switches; keyword arguments override single fields, e.g.
        ``C172Model(alpha_dot=False)``.
    data_path : path, optional
        The aircraft data file (default: the packaged ``c172.yaml``).
    **overrides
        Fields of ``ModelOptions``.

    Notes
    -----
    x = [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h] (SI, rad),
    u = [thtl, de_deg, da_deg, dr_deg] in Stevens-Lewis signs (``autopilot.states``).
    """

    #: u[0] drives an engine whose lag ``autopilot.model.engine_lag`` can add
    has_engine = True
    #: the c172p's physical control ranges (the trim's bounds)
    u_min, u_max = limits.PHYSICAL_U_MIN, limits.PHYSICAL_U_MAX

    def __init__(self, options: ModelOptions | None = None, data_path=DATA_FILE, **overrides):
        opts = options or ModelOptions()
        if overrides:
            opts = ModelOptions(**{**opts.__dict__, **overrides})
        self.options = opts
        self.K, self.I, named = pack(load_data(data_path), opts)
        #: the packed constants by name (``data.g``, ``data.mass``, ``data.k_adot`` ...)
        self.data = SimpleNamespace(**named)

    @property
    def engine_running(self) -> bool:
        """False for the stopped-engine copy made by ``with_engine(False)``."""
        return bool(self.K[K_ENGINE] != 0.0)

    def with_engine(self, running: bool) -> C172Model:
        """A copy of this model whose engine runs or is stopped (no thrust, torque, h_eng).

        The c172p's propeller stops with its engine (it does not windmill), so a stopped
        engine removes the propeller's thrust, torque and angular momentum; the rpm
        table still gives the inflow ratio (irrelevant without thrust).
        """
        other = object.__new__(type(self))
        other.__dict__.update(self.__dict__)
        other.K = self.K.copy()
        other.K[K_ENGINE] = 1.0 if running else 0.0
        other.data = SimpleNamespace(**{**vars(self.data), "k_engine": other.K[K_ENGINE]})
        return other

    def accelerations(self, x, u):
        """Body-axis accelerations the plant reports, for model-vs-plant comparison.

        Returns
        -------
        ndarray, shape (7,) or (N, 7)
            [udot, vdot, wdot (m/s^2), pdot, qdot, rdot (rad/s^2), alpha_dot (rad/s)],
            udot.. being d/dt of the body velocity components (not accelerometer
            readings).
        """
        single = np.ndim(x) == 1 and np.ndim(u) == 1
        X, U = self._pair(x, u)
        out = kernels.accelerations_batch(X, U, self.K, self.I)
        return out[0] if single else out

    def propulsion(self, x, u):
        """Propeller rpm, thrust (N), shaft power (W) and induced velocity at (x, u)."""
        single = np.ndim(x) == 1 and np.ndim(u) == 1
        X, U = self._pair(x, u)
        out = kernels.propulsion_batch(X, U, self.K, self.I)
        if single:
            out = out[0]
        return {"rpm": out[..., 0] * 60.0 / (2.0 * np.pi), "thrust_n": out[..., 1],
                "power_w": out[..., 2], "v_induced_mps": out[..., 3]}

    def jacobians(self, X, U):
        """Jacobians A = df/dx and B = df/du on a batch, by central differences (compiled).

        Every point is perturbed in every component of [x, u] except xN and yE (on which
        f does not depend: flat earth, ISA by altitude only, so their columns are exactly
        zero), by ``fd_step * max(1, |z|)``; a single point and the same point inside a
        batch give bit-identical results.

        Parameters
        ----------
        X : array_like, shape (N, 12) or (12,)
        U : array_like, shape (N, 4) or (4,)

        Returns
        -------
        A : ndarray, shape (N, 12, 12) (or (12, 12) for 1-D inputs)
        B : ndarray, shape (N, 12, 4) (or (12, 4))
        """
        single = np.ndim(X) == 1 and np.ndim(U) == 1
        A, B = self._jacobians(X, U)
        if single:
            return A[0], B[0]
        return A, B

    # -- trim and modes --------------------------------------------------------------
    def trim(self, vt_mps=45.0, h_m=1000.0, psi_rad=0.0):
        """Straight, level, zero-sideslip trim; see ``autopilot.model.trim.trim``."""
        from .trim import trim

        return trim(self, vt_mps=vt_mps, h_m=h_m, psi_rad=psi_rad)

    def trim_turn(self, vt_mps=45.0, h_m=1000.0, phi_rad=None, bank_deg=None):
        """Steady level coordinated turn; see ``autopilot.model.trim.trim_turn``."""
        from .trim import trim_turn

        return trim_turn(self, vt_mps=vt_mps, h_m=h_m, phi_rad=phi_rad, bank_deg=bank_deg)

    def modes(self, x, u):
        """Named linear modes at (x, u); see ``autopilot.model.modes.modes``."""
        from .modes import modes

        return modes(self, x, u)
