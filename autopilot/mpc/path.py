"""Paths over the ground: straight tracks and circles, and the errors of a flight on them.

A route leg asks the controller to follow a path (issue 23).  This module is its
geometry, in metres north and east of where the mission started (the log's ``xN_m``,
``yE_m``), vectorized over many points (the stages of a prediction):

* :class:`Line`: a straight track from ``a`` to ``b``;
* :class:`Arc`: a circle about ``center`` flown right (clockwise seen from above,
  north up) or left, whole (a loiter) or from ``start`` to ``end`` (the fly-by turn
  from one track onto the next);
* :class:`Path`: the primitives a leg's prediction is measured against, in flying
  order, and the leg's own ``track`` (the segment or the circle the user asked for).

Errors are signed the same way on every primitive:

* **cross-track** ``e_x``: the distance from the path, positive to the right of the
  direction of travel (a track north with the aircraft east of it: ``e_x > 0``);
* **course error** ``e_chi``: the ground track angle minus the path's direction at
  the nearest point, wrapped to (-pi, pi] (``atan2`` of the cross and dot products
  of the path's unit tangent and the ground velocity).

Each comes with its gradient (:meth:`Path.errors` returns both), which
:mod:`autopilot.mpc.pathcost` turns into the rows of the QP's output cost.  The
fly-by geometry of a corner is :func:`fly_by`; the turn radius over the ground at a
bank angle :func:`turn_radius_m`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

#: standard gravity, m/s^2
G0_MPS2 = 9.80665
#: a point closer than this to a circle's centre has no direction from it, m
_MIN_RADIUS_M = 1e-6


def _rows(P) -> np.ndarray:
    return np.atleast_2d(np.asarray(P, dtype=float))


def unit(v) -> np.ndarray:
    """The unit vector of a 2-vector (north, east)."""
    v = np.asarray(v, dtype=float)
    return v / math.hypot(v[0], v[1])


def bearing(v) -> float:
    """The direction of a 2-vector (north, east), rad, clockwise from north."""
    return math.atan2(float(v[1]), float(v[0]))


def direction(chi: float) -> np.ndarray:
    """The unit vector (north, east) of a course ``chi`` (rad, clockwise from north)."""
    return np.array([math.cos(chi), math.sin(chi)])


@dataclass(frozen=True, eq=False)
class Line:
    """A straight track from ``a`` to ``b`` (north, east, m).

    Attributes
    ----------
    a, b : (2,) arrays
    """

    a: np.ndarray
    b: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "a", np.asarray(self.a, dtype=float).reshape(2))
        object.__setattr__(self, "b", np.asarray(self.b, dtype=float).reshape(2))
        if not self.length > 0:
            raise ValueError(f"Line from {self.a} to {self.b}: the points coincide")

    @property
    def length(self) -> float:
        """The segment's length, m."""
        return float(math.hypot(*(self.b - self.a)))

    @property
    def t(self) -> np.ndarray:
        """The unit tangent (north, east)."""
        return (self.b - self.a) / self.length

    @property
    def n(self) -> np.ndarray:
        """The unit normal to the right of the direction of travel."""
        t = self.t
        return np.array([-t[1], t[0]])

    @property
    def course(self) -> float:
        """The track's direction, rad clockwise from north."""
        return bearing(self.t)

    def along(self, P) -> np.ndarray:
        """Along-track distance of points (k, 2) from ``a``, m."""
        return (_rows(P) - self.a) @ self.t

    def xtrack(self, P) -> np.ndarray:
        """Signed cross-track distance of points (k, 2), positive right, m."""
        return (_rows(P) - self.a) @ self.n

    def xtrack_grad(self, P) -> np.ndarray:
        """d xtrack / d (north, east) at points (k, 2): the right normal, (k, 2)."""
        return np.broadcast_to(self.n, _rows(P).shape)

    def tangent(self, P) -> np.ndarray:
        """The path's unit tangent at the points' nearest path points, (k, 2)."""
        return np.broadcast_to(self.t, _rows(P).shape)

    def tangent_angle_grad(self, P) -> np.ndarray:
        """d (the tangent's direction) / d (north, east): zero on a line, (k, 2)."""
        return np.zeros(_rows(P).shape)

    def passed(self, P) -> np.ndarray:
        """Whether points (k, 2) are past the end's perpendicular (k,)."""
        return (_rows(P) - self.b) @ self.t > 0.0

    def gap(self, P) -> np.ndarray:
        """Distance of points (k, 2) from the segment (not the line), m."""
        P = _rows(P)
        s = np.clip((P - self.a) @ self.t, 0.0, self.length)
        q = self.a + s[:, None] * self.t
        return np.hypot(*(P - q).T)

    def describe(self) -> dict:
        """The geometry in plain numbers (``summary.json``)."""
        return {"kind": "line", "from_ne_m": self.a.tolist(), "to_ne_m": self.b.tolist(),
                "length_m": self.length, "course_deg": math.degrees(self.course) % 360.0}


@dataclass(frozen=True, eq=False)
class Arc:
    """A circle about ``center`` flown in ``turn`` direction, whole or start to end.

    Attributes
    ----------
    center : (2,) array
        North, east, m.
    radius : float
        m, > 0.
    turn : int
        +1 right (clockwise seen from above, north up), -1 left.
    start, end : (2,) arrays or None
        Where a partial arc (a fly-by turn) begins and ends, on the circle; None: the
        whole circle, never passed (a loiter).
    """

    center: np.ndarray
    radius: float
    turn: int
    start: np.ndarray | None = None
    end: np.ndarray | None = None

    def __post_init__(self):
        object.__setattr__(self, "center", np.asarray(self.center, dtype=float).reshape(2))
        if not self.radius > 0 or self.turn not in (-1, 1):
            raise ValueError(f"Arc radius {self.radius}, turn {self.turn}: allowed a "
                             "positive radius and turn +1 or -1")
        for name in ("start", "end"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, np.asarray(v, dtype=float).reshape(2))

    def _radial(self, P):
        d = _rows(P) - self.center
        r = np.hypot(d[:, 0], d[:, 1])
        safe = np.maximum(r, _MIN_RADIUS_M)
        rhat = d / safe[:, None]
        rhat[r < _MIN_RADIUS_M] = (1.0, 0.0)
        return r, safe, rhat

    def distance(self, P) -> np.ndarray:
        """Distance of points (k, 2) from the centre, m."""
        return self._radial(P)[0]

    def xtrack(self, P) -> np.ndarray:
        """Signed cross-track distance, positive right of the direction of travel (k,).

        Right of travel is inside a right-hand circle and outside a left-hand one:
        ``turn * (radius - r)``.
        """
        r = self._radial(P)[0]
        return self.turn * (self.radius - r)

    def xtrack_grad(self, P) -> np.ndarray:
        """d xtrack / d (north, east), (k, 2)."""
        return -self.turn * self._radial(P)[2]

    def tangent(self, P) -> np.ndarray:
        """The direction of travel at the points' nearest circle points, (k, 2)."""
        rhat = self._radial(P)[2]
        return self.turn * np.column_stack([-rhat[:, 1], rhat[:, 0]])

    def tangent_angle_grad(self, P) -> np.ndarray:
        """d (the tangent's direction) / d (north, east): that of the bearing, (k, 2)."""
        _, safe, rhat = self._radial(P)
        return np.column_stack([-rhat[:, 1], rhat[:, 0]]) / safe[:, None]

    def passed(self, P) -> np.ndarray:
        """Whether points are past the end's radial line (k,); a whole circle: never."""
        P = _rows(P)
        if self.end is None:
            return np.zeros(len(P), dtype=bool)
        t_end = self.tangent(self.end[None, :])[0]
        return (P - self.end) @ t_end > 0.0

    def gap(self, P) -> np.ndarray:
        """Distance of points (k, 2) from the arc (its circle within its sweep), m."""
        P = _rows(P)
        r, _, rhat = self._radial(P)
        if self.end is None:
            return np.abs(r - self.radius)
        a0, a1 = (math.atan2(*(q - self.center)[::-1]) for q in (self.start, self.end))
        sweep = (self.turn * (a1 - a0)) % (2.0 * math.pi)
        ang = (self.turn * (np.arctan2(rhat[:, 1], rhat[:, 0]) - a0)) % (2.0 * math.pi)
        ends = np.minimum(np.hypot(*(P - self.start).T), np.hypot(*(P - self.end).T))
        return np.where(ang <= sweep, np.abs(r - self.radius), ends)

    def swept(self, P) -> np.ndarray:
        """Angle swept in the turn direction from the first point, rad, unwrapped (k,)."""
        d = _rows(P) - self.center
        theta = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        return self.turn * (theta - theta[0])

    def describe(self) -> dict:
        """The geometry in plain numbers (``summary.json``)."""
        out = {"kind": "circle" if self.end is None else "arc",
               "center_ne_m": self.center.tolist(), "radius_m": float(self.radius),
               "direction": "right" if self.turn > 0 else "left"}
        if self.end is not None:
            out["start_ne_m"], out["end_ne_m"] = self.start.tolist(), self.end.tolist()
        return out


@dataclass(frozen=True, eq=False)
class Path:
    """What a route leg's prediction is measured against, and the leg's own track.

    Attributes
    ----------
    primitives : tuple of Line and Arc
        In flying order: a fly-by turn onto the leg's track (when the leg before was a
        goto that turned here), the track, the turn onto the next goto's track and
        that track (the horizon looks ahead across the waypoint).  Each point is
        measured against the first primitive whose end it has not passed, never an
        earlier one than the point before it (:meth:`assign`); the last is never
        passed.
    track : Line or Arc
        The leg's own path: the segment from the previous goto point (or the start)
        to the goto point, or the loiter circle.  What the log's cross-track error is
        measured against (:mod:`autopilot.routelog`).
    """

    primitives: tuple
    track: object

    @functools.cached_property
    def table(self) -> np.ndarray:
        """The primitives as rows of numbers, for the compiled path errors.

        Per primitive: [kind (0 line, 1 arc), ``a`` (line) or ``center`` (arc),
        the unit tangent (line) or (radius, turn) (arc), the gate point (2), 1 when
        it has a gate (a whole circle has none), the gate's direction (2)]; a point
        has passed a primitive when (p - gate) . direction > 0.
        """
        rows = []
        for p in self.primitives:
            if isinstance(p, Line):
                rows.append([0.0, *p.a, *p.t, *p.b, 1.0, *p.t])
            elif p.end is None:
                rows.append([1.0, *p.center, p.radius, float(p.turn), 0.0, 0.0, 0.0, 0.0, 0.0])
            else:
                t_end = p.tangent(p.end[None, :])[0]
                rows.append([1.0, *p.center, p.radius, float(p.turn), *p.end, 1.0, *t_end])
        return np.ascontiguousarray(rows, dtype=float)

    def assign(self, P) -> np.ndarray:
        """Index of the primitive each point of a sequence (k, 2) is measured against."""
        P = _rows(P)
        n = len(self.primitives)
        if n == 1:
            return np.zeros(len(P), dtype=int)
        passed = np.array([p.passed(P) for p in self.primitives[:-1]]
                          + [np.zeros(len(P), dtype=bool)])
        first = np.argmin(passed, axis=0)            # the first primitive not passed
        return np.maximum.accumulate(first)

    def errors(self, P, V, index=None):
        """Cross-track and course errors of points with ground velocities, and gradients.

        Parameters
        ----------
        P : (k, 2) array
            Positions (north, east), m.
        V : (k, 2) array
            Ground velocities (north, east), m/s.
        index : (k,) array of int, optional
            The primitive of each point (default :meth:`assign` of P).

        Returns
        -------
        E : (k, 2) array
            ``e_x`` (m) and ``e_chi`` (rad) of each point.
        dP : (k, 2, 2) array
            d E / d (north, east): row 0 cross-track, row 1 course.
        dV : (k, 2) array
            d e_chi / d (v_north, v_east) (the cross-track does not depend on V).
        arc_r : (k,) array
            Each point's distance from its primitive's centre over that radius (1 on
            a line): how well defined the course reference is
            (:mod:`autopilot.mpc.pathcost` fades the course weight near a centre).
        """
        P, V = _rows(P), _rows(V)
        idx = self.assign(P) if index is None else np.asarray(index)
        k = len(P)
        E = np.empty((k, 2))
        dP = np.zeros((k, 2, 2))
        T = np.empty((k, 2))
        rel = np.ones(k)
        for i, prim in enumerate(self.primitives):
            sel = idx == i
            if not np.any(sel):
                continue
            Ps = P[sel]
            E[sel, 0] = prim.xtrack(Ps)
            dP[sel, 0, :] = prim.xtrack_grad(Ps)
            T[sel] = prim.tangent(Ps)
            dP[sel, 1, :] = -prim.tangent_angle_grad(Ps)
            if isinstance(prim, Arc):
                rel[sel] = prim.distance(Ps) / prim.radius
        cross = T[:, 0] * V[:, 1] - T[:, 1] * V[:, 0]
        dot = T[:, 0] * V[:, 0] + T[:, 1] * V[:, 1]
        E[:, 1] = np.arctan2(cross, dot)
        speed2 = np.maximum(V[:, 0] ** 2 + V[:, 1] ** 2, 1e-9)
        dV = np.column_stack([-V[:, 1], V[:, 0]]) / speed2[:, None]
        return E, dP, dV, rel


def rotate(v, angle_rad: float) -> np.ndarray:
    """A (north, east) vector turned by ``angle_rad`` (+ clockwise seen from above)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def turn_around(p, course_rad: float, turn_rad: float, radius_m: float) -> Arc:
    """The arc that turns from ``course_rad`` at point ``p`` by ``turn_rad`` (+ right).

    Tangent to the course at ``p``, of ``radius_m``, turning the way the sign of
    ``turn_rad`` says; it ends where the direction of travel is the new course.
    """
    side = 1 if turn_rad >= 0 else -1
    n = np.array([-math.sin(course_rad), math.cos(course_rad)])   # right of the course
    center = np.asarray(p, dtype=float) + side * radius_m * n
    end = center + rotate(-side * radius_m * n, turn_rad)
    return Arc(center, radius_m, side, np.asarray(p, dtype=float), end)


#: the angle a turn onto a track behind the aircraft intercepts it at, rad (the
#: textbook 45 deg intercept)
INTERCEPT_RAD = math.radians(45.0)


def turn_onto(p, course_rad: float, track: Line, radius_m: float,
              intercept_rad: float = INTERCEPT_RAD) -> tuple:
    """How an aircraft at ``p`` on ``course_rad`` joins a track far off its course.

    A reversal at a fly-over waypoint, or a track that starts where the aircraft is
    and points behind it: turning onto the track's direction alone ends two radii off
    the track (a reversal), which then takes kilometres to capture.  Instead: turn
    the short way round at ``radius_m`` past the track's direction by
    ``intercept_rad``, fly straight to the track, and turn onto it (a fly-by of the
    intercept angle).  Where the intercept meets the track too soon for its turn (or
    never), the plain turn onto the track's direction.

    Parameters
    ----------
    p : (2,) array
        The aircraft (on, or near, the track's line).
    course_rad : float
        Its ground track.
    track : Line
    radius_m : float
    intercept_rad : float

    Returns
    -------
    tuple of Line and Arc
        The primitives from ``p`` to the track, in flying order (the track itself not
        included).
    """
    p = np.asarray(p, dtype=float)
    turn = wrap_angle(track.course - course_rad)
    side = 1 if turn >= 0 else -1
    arc1 = turn_around(p, course_rad, side * (abs(turn) + intercept_rad), radius_m)
    u = direction(course_rad + side * (abs(turn) + intercept_rad))
    # arc1.end + lam u = track.a + tau t
    M = np.column_stack([u, -track.t])
    if abs(np.linalg.det(M)) > 1e-9:
        lam, _tau = np.linalg.solve(M, track.a - arc1.end)
        cross = arc1.end + lam * u
        d = radius_m * math.tan(intercept_rad / 2.0)
        if lam > d + 1.0:
            join = Line(cross, cross + track.t * max(track.length, 10.0 * d))
            corner = fly_by(Line(arc1.end, cross), join, radius_m, math.pi, max_share=1.0)
            if corner.arc is not None:
                return (arc1, Line(arc1.end, corner.arc.start), corner.arc)
    return (turn_around(p, course_rad, turn, radius_m),)


def s_turn_onto(p, course_rad: float, track: Line, radius_m: float) -> tuple:
    """Two turns of ``radius_m`` from ``p`` on ``course_rad`` onto ``track``'s line.

    The short way round past the track's direction by theta, then back by theta, the
    second turn ending tangent to the track: theta is found by bisection on the
    second turn's end's cross-track error (0 to 150 deg).  The tightest join of a
    track that starts where the aircraft is but points elsewhere: a plain turn onto
    the track's direction ends off it (R (1 - cos turn): 71 m for 33 deg at 443 m),
    and the capture from there took more than the 1000 m the floors give.

    Returns
    -------
    tuple of Arc
        (first turn, second turn), or () when no theta joins the track ahead of ``p``.
    """
    p = np.asarray(p, dtype=float)
    turn = wrap_angle(track.course - course_rad)
    side = 1 if turn >= 0 else -1

    def arcs(theta):
        a1 = turn_around(p, course_rad, side * (abs(turn) + theta), radius_m)
        a2 = turn_around(a1.end, course_rad + side * (abs(turn) + theta), -side * theta,
                         radius_m)
        return a1, a2

    def offset(theta):
        return float(track.xtrack(arcs(theta)[1].end[None, :])[0])

    grid = np.radians(np.linspace(1.0, 150.0, 60))
    vals = [offset(t) for t in grid]
    for k in range(len(grid) - 1):
        if vals[k] == 0.0 or vals[k] * vals[k + 1] < 0.0:
            lo, hi = grid[k], grid[k + 1]
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                if offset(lo) * offset(mid) <= 0.0:
                    hi = mid
                else:
                    lo = mid
            a1, a2 = arcs(0.5 * (lo + hi))
            if float(track.along(a2.end[None, :])[0]) > float(track.along(p[None, :])[0]):
                return (a1, a2)
            return ()
    return ()


def turn_radius_m(speed_mps: float, bank_rad: float) -> float:
    """The radius of a level coordinated turn at ``speed_mps`` and ``bank_rad``.

    r = V^2 / (g tan(phi)): the lift's horizontal part, m g tan(phi), is the
    centripetal force m V^2 / r.
    """
    return float(speed_mps) ** 2 / (G0_MPS2 * math.tan(float(bank_rad)))


def ground_speed_mps(airspeed_mps: float, wind_ne_mps, course_rad) -> np.ndarray:
    """Ground speed on a course in a steady wind, the aircraft crabbing into it.

    The wind's component across the course is cancelled by the crab; along the
    course the air's and the wind's components add:
    ``Vg = w . t + sqrt(Va^2 - (w x t)^2)`` (the cross term capped at Va).

    Parameters
    ----------
    airspeed_mps : float
    wind_ne_mps : (2,) array
        The wind (north, east), toward which the air moves.
    course_rad : float or array
        Ground track angles, rad clockwise from north.

    Returns
    -------
    array
        Ground speeds, m/s (>= 0).
    """
    chi = np.asarray(course_rad, dtype=float)
    wn, we = float(wind_ne_mps[0]), float(wind_ne_mps[1])
    along = wn * np.cos(chi) + we * np.sin(chi)
    across = -wn * np.sin(chi) + we * np.cos(chi)
    air = np.sqrt(np.maximum(airspeed_mps ** 2 - across ** 2, 0.0))
    return np.maximum(along + air, 0.0)


def max_ground_speed_mps(airspeed_mps: float, wind_ne_mps, chi_from: float,
                         turn_rad: float, samples: int = 33) -> float:
    """The largest ground speed over the courses a turn sweeps.

    Parameters
    ----------
    airspeed_mps : float
    wind_ne_mps : (2,) array
    chi_from : float
        The course the turn starts on, rad.
    turn_rad : float
        The signed turn, rad (+ right).  A whole circle: 2 pi.
    samples : int
        Courses sampled over the turn.

    Returns
    -------
    float
    """
    chi = chi_from + np.linspace(0.0, turn_rad, samples)
    return float(np.max(ground_speed_mps(airspeed_mps, wind_ne_mps, chi)))


def wrap_angle(a: float) -> float:
    """An angle wrapped to (-pi, pi] (``autopilot.states.wrap_pi`` for scalars)."""
    w = math.remainder(float(a), 2.0 * math.pi)
    return math.pi if w == -math.pi else w


#: a fly-over's turn begins this share of its radius past the waypoint
#: (:class:`Corner`): the controller rolls into a turn it sees ahead before the turn
#: begins; begun at the waypoint, the roll-in cut inside it, the aircraft never got to
#: the point, and flew on along its perpendicular (measured on
#: missions/routes/out-and-back.yaml)
FLY_OVER_ROLL_SHARE = 0.5
#: a turn within this of the fly-by limit is flown by (a route whose points are
#: written to the metre makes 120.0007 deg of an equilateral triangle's 120), rad
TURN_SLACK_RAD = 1e-3


@dataclass(frozen=True, eq=False)
class Corner:
    """How a goto leg turns onto the next goto's track at its point.

    Attributes
    ----------
    turn_rad : float
        The signed change of course (+ right), rad, in (-pi, pi].
    anticipation_m : float
        How far before the waypoint, along the incoming track, the turn begins (the
        leg ends there); 0 for a fly-over (a turn sharper than the fly-by limit).
    arc : Arc or None
        The fly-by turn, tangent to both tracks; None for a fly-over or a straight on.
    turnaround : tuple
        A fly-over's turn onto the next track: a straight :data:`FLY_OVER_ROLL_SHARE`
        of the turn radius past the waypoint (the roll into the turn, which the controller begins
        ahead of it, is over by the point), then :func:`turn_onto`: the short way
        round and past the track's direction, a straight intercept, a turn onto the
        track; empty for a fly-by or a straight on.
    """

    turn_rad: float
    anticipation_m: float
    arc: Arc | None
    turnaround: tuple = ()


def fly_by(track_in: Line, track_out: Line, radius_m: float, max_turn_rad: float,
           max_share: float = 0.5, max_anticipation_m: float = math.inf) -> Corner:
    """The fly-by turn from one track onto the next at their common point.

    The turn is the arc of ``radius_m`` tangent to both tracks: it begins
    ``d = R tan(|turn| / 2)`` before the waypoint and ends ``d`` after it, so a turn
    flown at that radius joins the next track without flying over the point and past
    the track.  ``d`` is at most ``max_share`` of either track's length (the radius
    then shrinks to fit: a short track cannot hold a wide turn at both ends).  A turn
    sharper than ``max_turn_rad`` (a reversal: ``d`` grows without bound) is a
    fly-over: the leg ends at the waypoint and the next track is captured from there.

    Parameters
    ----------
    track_in, track_out : Line
        ``track_in.b`` is where ``track_out`` begins.
    radius_m : float
        The turn radius over the ground.
    max_turn_rad : float
        The sharpest turn flown by.
    max_share : float
        The largest part of either track the turn may take.
    max_anticipation_m : float
        The farthest before the waypoint the turn may begin (the radius shrinks to
        fit, as for a short track).

    Returns
    -------
    Corner
    """
    turn = wrap_angle(track_out.course - track_in.course)
    if abs(turn) < 1e-6:
        return Corner(turn, 0.0, None)
    if abs(turn) > max_turn_rad + TURN_SLACK_RAD:
        # (the roll-in stub as a share of the turn radius: R / 4 is 2.3-3.3 s of
        # flight at 25-30 deg of bank and 40-60 m/s, as long as the roll into it takes)
        stub = Line(track_in.b, track_in.b + track_in.t * FLY_OVER_ROLL_SHARE * radius_m)
        return Corner(turn, 0.0, None, (stub,) + turn_onto(stub.b, track_in.course,
                                                           track_out, radius_m))
    half = math.tan(abs(turn) / 2.0)
    d = min(radius_m * half, max_share * track_in.length, max_share * track_out.length,
            max_anticipation_m)
    radius = d / half
    side = 1 if turn > 0 else -1
    start = track_in.b - d * track_in.t
    end = track_out.a + d * track_out.t
    center = start + side * radius * track_in.n
    return Corner(turn, d, Arc(center, radius, side, start, end))
