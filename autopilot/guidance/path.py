"""Paths over the ground: straight tracks and circles, and the errors of a flight on them.

A route leg asks the controller to follow a path.  This module is its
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
:mod:`autopilot.control.mpc.pathcost` turns into the rows of the QP's output cost.
``Line`` and ``Arc`` live in :mod:`autopilot.guidance.primitives`, the turns between
them (the fly-by geometry of a corner, :func:`fly_by`; the turn radius over the
ground at a bank angle, :func:`turn_radius_m`) in :mod:`autopilot.guidance.turns`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from autopilot.guidance.primitives import Arc, Line, as_rows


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
        measured against (:mod:`autopilot.analysis.routes`).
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
        P = as_rows(P)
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
            (:mod:`autopilot.control.mpc.pathcost` fades the course weight near a centre).
        """
        P, V = as_rows(P), as_rows(V)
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
