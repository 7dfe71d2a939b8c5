"""Forces and moments of JSBSim's stock Cessna 172 (c172p), for the controller's model.

Every number comes from ``c172.yaml``, generated from the installed jsbsim wheel by
``tools/extract_c172_data.py`` (each entry names its source).  The aircraft part
returns the body force and the moment about the CG as affine functions of alpha_dot
(see ``autopilot.model.dynamics``) plus the propeller's angular momentum.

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

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from .dynamics import InertiaCoefficients
from .ops import Table1, Table3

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


def _struct_to_body(r, cg):
    """JSBSim structural (x aft, y right, z up) point -> body vector from the CG."""
    return (-(r[0] - cg[0]), r[1] - cg[1], -(r[2] - cg[2]))


class C172Data:
    """Constants of the c172p, flattened to plain floats and tables for speed.

    Parameters
    ----------
    raw : dict
        Contents of c172.yaml.
    opts : ModelOptions
    """

    def __init__(self, raw: dict, opts: ModelOptions):
        af, ae, pr, en = raw["airframe"], raw["aero"], raw["propeller"], raw["engine"]
        v = {k: e["value"] for k, e in ae.items() if "value" in e}
        self.S = af["S_m2"]["value"]
        self.b = af["b_m"]["value"]
        self.cbar = af["cbar_m"]["value"]
        self.mass = af["mass_kg"]["value"]
        self.jx, self.jy = af["Jx_kgm2"]["value"], af["Jy_kgm2"]["value"]
        self.jz, self.jxz = af["Jz_kgm2"]["value"], af["Jxz_kgm2"]["value"]
        self.c = InertiaCoefficients.from_inertia(self.jx, self.jy, self.jz, self.jxz)
        cg = af["cg_m"]["value"]
        rp = _struct_to_body(af["aero_rp_m"]["value"], cg) if opts.moment_transfer else (0, 0, 0)
        self.rx, self.ry, self.rz = (float(t) for t in rp)
        loc = pr["location_m"]["value"]
        tl = _struct_to_body(loc, cg) if opts.thrust_offset else (0.0, 0.0, 0.0)
        self.tx, self.ty, self.tz = (float(t) for t in tl)
        self.sense = pr["sense"]["value"]
        # FGPropeller shifts the acting point by factor * (w, v) with factor in inch per
        # (ft/s) of tangential speed ratio: in SI the shift is p_factor * 0.0254 m/rad
        self.kpf = self.sense * pr["p_factor"]["value"] * 0.0254 if opts.p_factor else 0.0
        self.D = pr["diameter_m"]["value"]
        self.D4 = self.D ** 4
        self.D5 = self.D ** 5
        self.disk_area = 0.25 * math.pi * self.D * self.D
        self.ixx_prop = pr["ixx_kgm2"]["value"]
        self.k_torque = 1.0 if opts.prop_torque else 0.0
        self.k_gyro = 1.0 if opts.gyroscopic else 0.0
        self.k_adot = 1.0 if opts.alpha_dot else 0.0
        self.k_wash = 1.0 if opts.propwash else 0.0
        self.g = float(opts.g_mps2)
        self.ct = Table1(pr["C_THRUST"]["x"], pr["C_THRUST"]["y"])
        self.cp = Table1(pr["C_POWER"]["x"], pr["C_POWER"]["y"])
        self.rpm = Table3(en["h_m"], en["u_mps"], en["thtl"], en["rpm"], extrapolate_c=True)
        for name in ("CDo", "CDDe", "CDbeta", "CYdr", "CLDe", "CLadot", "CLq", "Clp", "ClDa",
                     "Cldr", "Cmo", "Cmalpha", "Cmq", "Cmadot", "Cmde", "Cnp", "Cnr", "Cnda",
                     "Cndr"):
            setattr(self, name, float(v[name]))
        for name in ("CDwbh", "CYb", "CYp", "CYr", "CLwbh", "Clb", "Clr", "Cnb"):
            setattr(self, "t_" + name, Table1(ae[name]["x"], ae[name]["y"]))


DEG = math.pi / 180.0


def propulsion(ops, d: C172Data, thtl, ub, h, rho):
    """Propeller rpm, thrust, power, induced velocity from the steady power balance.

    Returns
    -------
    omega : prop angular speed, rad/s
    thrust : N, along body x
    power : shaft power absorbed by the propeller, W
    v_ind : induced velocity at the disk, m/s (momentum theory, FGPropeller)
    """
    rpm = ops.interp3(d.rpm, h, ub, thtl)
    n = rpm / 60.0
    n_safe = ops.where(n > 0.01, n, 0.01)
    J = ub / (n_safe * d.D)
    thrust = ops.interp1(d.ct, J) * rho * n * n * d.D4
    power = ops.interp1(d.cp, J) * rho * n_safe * n_safe * n_safe * d.D5
    vsum = ub * ops.abs(ub) + 2.0 * thrust / (rho * d.disk_area)
    root = 0.5 * ops.sqrt(ops.abs(vsum))
    v_ind = -0.5 * ub + ops.where(vsum > 0.0, root, -root)
    return 2.0 * math.pi * n_safe, thrust, power, v_ind


def forces_moments(ops, d: C172Data, x, u, rho):
    """Body forces and CG moments of the c172p, affine in alpha_dot.

    Parameters
    ----------
    ops : namespace (``ops.SCALAR`` or ``ops.NUMPY``)
    d : C172Data
    x : sequence of 12 (floats or arrays)
    u : sequence of 4: [thtl, de_deg, da_deg, dr_deg], Stevens-Lewis signs
    rho : air density, kg/m^3

    Returns
    -------
    tuple of 13
        (Fx0, Fy0, Fz0, Fx1, Fy1, Fz1, L0, M0, N0, L1, M1, N1, h_eng), see
        ``dynamics.eom``.
    """
    vt, alpha, beta, p, q, r, h = x[0], x[1], x[2], x[6], x[7], x[8], x[11]
    thtl = u[0]
    de = u[1] * DEG
    da = u[2] * DEG
    dr = u[3] * DEG
    ail_left = -da  # JSBSim's left-aileron position: + = right roll; S-L +da = left roll
    ca, sa = ops.cos(alpha), ops.sin(alpha)
    cb, sb = ops.cos(beta), ops.sin(beta)
    ub = vt * ca * cb
    vb = vt * sb
    wb = vt * sa * cb
    qbar = 0.5 * rho * vt * vt
    qs = qbar * d.S
    b2v = d.b / (2.0 * vt)
    c2v = d.cbar / (2.0 * vt)

    omega, thrust, power, v_ind = propulsion(ops, d, thtl, ub, h, rho)
    vw = ub + 2.0 * v_ind
    wash = d.k_wash * (0.5 * rho * vw * vw) / qbar + (1.0 - d.k_wash)

    # wind-axis coefficients (c172p.xml DRAG, SIDE, LIFT)
    cd = (d.CDo + ops.interp1(d.t_CDwbh, alpha) + d.CDDe * ops.abs(de)
          + d.CDbeta * ops.abs(beta))
    cy = (ops.interp1(d.t_CYb, beta) + d.CYdr * dr
          + b2v * (ops.interp1(d.t_CYp, alpha) * p + ops.interp1(d.t_CYr, alpha) * r))
    cl = ops.interp1(d.t_CLwbh, alpha) + d.CLDe * de + d.CLq * c2v * q
    cl1 = d.k_adot * d.CLadot * c2v          # per rad/s of alpha_dot
    # body-axis moment coefficients about the aero reference point
    croll = (ops.interp1(d.t_Clb, beta) + b2v * (d.Clp * p + ops.interp1(d.t_Clr, alpha) * r)
             + d.ClDa * ail_left + d.Cldr * dr)
    cm = d.Cmo + d.Cmalpha * alpha + d.Cmq * c2v * q + d.Cmde * wash * de
    cm1 = d.k_adot * d.Cmadot * c2v
    cn = (ops.interp1(d.t_Cnb, beta) + b2v * (d.Cnp * p + d.Cnr * r)
          + d.Cnda * ail_left + d.Cndr * wash * dr)

    # wind -> body (S-L eq. 2.3-2 transposed; JSBSim mTw2b): F_b = Tw2b (-D, Y, -L)
    dd, yy, ll = -qs * cd, qs * cy, -qs * cl
    fx = ca * cb * dd - ca * sb * yy - sa * ll
    fy = sb * dd + cb * yy
    fz = sa * cb * dd - sa * sb * yy + ca * ll
    ll1 = -qs * cl1
    fx1 = -sa * ll1
    fz1 = ca * ll1
    # moments at the aero reference point, moved to the CG: M_cg = M_rp + r_rp x F
    rx, ry, rz = d.rx, d.ry, d.rz
    la = qs * d.b * croll + ry * fz - rz * fy
    ma = qs * d.cbar * cm + rz * fx - rx * fz
    na = qs * d.b * cn + rx * fy - ry * fx
    l1 = ry * fz1
    m1 = qs * d.cbar * cm1 + rz * fx1 - rx * fz1
    n1 = -ry * fx1

    # propeller: thrust at the (P-factor shifted) thruster location, reaction torque
    tang = ops.sqrt(vb * vb + wb * wb)
    vax = ub + v_ind
    tang_safe = ops.where(tang > 1e-9, tang, 1.0)
    ang_per_tang = ops.where(tang > 1e-9, ops.atan2(tang, vax) / tang_safe, 1.0 / vax)
    dy = d.kpf * ang_per_tang * wb           # structural y shift = body y shift
    dz = -d.kpf * ang_per_tang * vb          # structural z shift (up) -> body z (down)
    ty = d.ty + dy
    tz = d.tz + dz
    lp = -d.sense * d.k_torque * power / omega
    mp = tz * thrust
    np_ = -ty * thrust
    h_eng = -d.sense * d.k_gyro * d.ixx_prop * omega

    return (fx + thrust, fy, fz, fx1, 0.0 * fx1, fz1,
            la + lp, ma + mp, na + np_, l1, m1, n1, h_eng)


# ---------------------------------------------------------------------------------------
# The model object: a pure function of (x, u)
# ---------------------------------------------------------------------------------------
import numpy as np  # noqa: E402

from . import ops as _ops  # noqa: E402
from .atmosphere import atmosphere  # noqa: E402
from .dynamics import eom  # noqa: E402


class C172Model:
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

    nx = 12
    nu = 4
    #: u[0] drives an engine whose lag ``autopilot.model.engine_lag`` can add
    has_engine = True

    def __init__(self, options: ModelOptions | None = None, data_path=DATA_FILE, **overrides):
        opts = options or ModelOptions()
        if overrides:
            opts = ModelOptions(**{**opts.__dict__, **overrides})
        self.options = opts
        self.data = C172Data(load_data(data_path), opts)

    # -- evaluation ------------------------------------------------------------------
    def _eval(self, ops, x, u):
        d = self.data
        rho = atmosphere(x[11], ops)[0]
        fm = forces_moments(ops, d, x, u, rho)
        return eom(ops, x, fm, d.mass, d.c, d.g)

    def f_scalar(self, x, u):
        """State derivative on plain Python sequences (the fast single-point path).

        Parameters
        ----------
        x : sequence of 12 float
        u : sequence of 4 float

        Returns
        -------
        list of 12 float
        """
        return self._eval(_ops.SCALAR, x, u)[0]

    def f(self, x, u):
        """State derivative x_dot = f(x, u).

        Parameters
        ----------
        x : array_like, shape (12,) or (N, 12)
        u : array_like, shape (4,) or (N, 4)

        Returns
        -------
        ndarray, shape (12,) or (N, 12)
            A 1-D x takes the scalar (math-module) path; a 2-D x one vectorized numpy
            evaluation over the whole batch.
        """
        return self._evaluate(x, u, 0)

    def _evaluate(self, x, u, which):
        """Output ``which`` of ``_eval`` (0: x_dot, 1: accelerations) on a point or batch.

        A single point takes the scalar (math-module) path, a batch one numpy call.
        """
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        if x.ndim == 1 and u.ndim == 1:
            return np.array(self._eval(_ops.SCALAR, x.tolist(), u.tolist())[which])
        out = self._batch(x, u)[which]
        return np.stack(np.broadcast_arrays(*out), axis=-1)

    def _batch(self, x, u):
        x = np.atleast_2d(x)
        u = np.atleast_2d(u)
        n = max(x.shape[0], u.shape[0])
        x = np.broadcast_to(x, (n, 12))
        u = np.broadcast_to(u, (n, 4))
        return self._eval(_ops.NUMPY, list(x.T), list(u.T))

    def accelerations(self, x, u):
        """Body-axis accelerations the plant reports, for model-vs-plant comparison.

        Returns
        -------
        ndarray, shape (7,) or (N, 7)
            [udot, vdot, wdot (m/s^2), pdot, qdot, rdot (rad/s^2), alpha_dot (rad/s)],
            udot.. being d/dt of the body velocity components (not accelerometer
            readings).
        """
        return self._evaluate(x, u, 1)

    def propulsion(self, x, u):
        """Propeller rpm, thrust (N), shaft power (W) and induced velocity at (x, u)."""
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        ub = x[..., 0] * np.cos(x[..., 1]) * np.cos(x[..., 2])
        rho = atmosphere(x[..., 11], _ops.NUMPY)[0]
        omega, thrust, power, v_ind = propulsion(_ops.NUMPY, self.data, u[..., 0], ub,
                                                 x[..., 11], rho)
        return {"rpm": omega * 60.0 / (2.0 * math.pi), "thrust_n": thrust, "power_w": power,
                "v_induced_mps": v_ind}

    # -- Jacobians -------------------------------------------------------------------
    #: relative central-difference step (error ~ step^2 f''' + eps/step ~ 1e-10)
    fd_step = 1e-5
    #: the columns of [x, u] perturbed: all but xN and yE, on which f does not depend
    #: (flat earth, ISA by altitude only), so their Jacobian columns are exactly zero
    _fd_columns = np.array([i for i in range(16) if i not in (9, 10)])

    def jacobians(self, X, U):
        """Jacobians A = df/dx and B = df/du on a batch, by batched central differences.

        All 2 x 16 perturbed copies of all N points go through ONE vectorized model
        evaluation, so a single point and the same point inside a batch give
        bit-identical results.

        Parameters
        ----------
        X : array_like, shape (N, 12) or (12,)
        U : array_like, shape (N, 4) or (4,)

        Returns
        -------
        A : ndarray, shape (N, 12, 12) (or (12, 12) for 1-D inputs)
        B : ndarray, shape (N, 12, 4) (or (12, 4))
        """
        X = np.asarray(X, dtype=float)
        U = np.asarray(U, dtype=float)
        single = X.ndim == 1 and U.ndim == 1
        X = np.atleast_2d(X)
        U = np.atleast_2d(U)
        n = max(X.shape[0], U.shape[0])
        X = np.broadcast_to(X, (n, 12))
        U = np.broadcast_to(U, (n, 4))
        Z = np.concatenate([X, U], axis=1)                       # (n, 16)
        cols = self._fd_columns                                   # (k,) perturbed
        k = len(cols)
        step = self.fd_step * np.maximum(1.0, np.abs(Z[:, cols]))  # (n, k)
        dZ = np.zeros((n, k, 16))
        dZ[:, np.arange(k), cols] = step
        Zp = (Z[:, None, :] + dZ).reshape(-1, 16)
        Zm = (Z[:, None, :] - dZ).reshape(-1, 16)
        Zall = np.concatenate([Zp, Zm], axis=0)
        F = self.f(Zall[:, :12], Zall[:, 12:])
        fp, fm = F[: n * k].reshape(n, k, 12), F[n * k:].reshape(n, k, 12)
        h2 = (Zp - Zm).reshape(n, k, 16)[:, np.arange(k), cols]  # 2 h as rounded
        J = np.zeros((n, 12, 16))
        J[:, :, cols] = ((fp - fm) / h2[:, :, None]).transpose(0, 2, 1)
        A, B = J[:, :, :12], J[:, :, 12:]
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
