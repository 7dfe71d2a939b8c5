"""Flying a route leg: its path from the mission and the aircraft, its end, its record.

The sequencer (:mod:`autopilot.mission.sequencer`) starts a :class:`RouteLeg` for
every ``goto`` or ``loiter`` leg.  It holds the leg's path (an
:class:`autopilot.guidance.path.Path`, handed to the controller in the leg's target) and
says when the route ends the leg:

* a **goto** leg's track runs from the previous goto point when the leg before is a
  goto, else from where the aircraft is when the leg starts, to the leg's point.
  When the next leg is a goto too, the turn onto its track is flown by
  (:func:`autopilot.guidance.turns.fly_by`): the arc tangent to both tracks at the radius
  the turn can be flown at, ``R = Vg_max^2 / (g tan(phi_max))``, with Vg_max the
  largest ground speed over the turn's courses at the leg's airspeed in the wind
  the controller estimates.  The leg ends where that arc begins,
  ``R tan(|turn| / 2)`` before the point along the track (``ended_by: turn``);
  the next leg's path starts with the arc.  A turn sharper than
  ``chain.MAX_FLY_BY_DEG`` (a reversal) and a last goto end when the along-track
  distance reaches the point (``ended_by: waypoint``).
* a **loiter** leg joins its circle in its direction from wherever the aircraft is
  (:mod:`autopilot.guidance.entry`) and circles its point; it ends on its ``end:``
  (``duration_s``, or ``turns`` counted around the centre from the capture, the
  first time the aircraft is within :data:`CAPTURE_M` of the circle circling its
  way: ``ended_by: turns``).

The controller's horizon looks ahead across a waypoint: a goto leg's path goes on
with the turn and the next track(s), up to ``chain.LOOKAHEAD_M`` past the leg's end.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import XN, YE
from autopilot.estimation.wind import air_velocity_ne
from autopilot.guidance.direct import direct_to
from autopilot.guidance.entry import first_turn, loiter_entry
from autopilot.guidance.path import Path
from autopilot.guidance.primitives import Arc, Line, bearing, direction
from autopilot.guidance.turns import (
    INTERCEPT_RAD,
    max_ground_speed_mps,
    s_turn_onto,
    turn_onto,
    turn_radius_m,
)
from autopilot.mission.chain import (
    chain_path,
    goto_chain,
    leg_speed,
    route_bank_bound,
)
from autopilot.mission.legs import Goto, Loiter, Mission
from autopilot.mission.targets import route_bank_limit

#: the exit turn is planned again when the wind estimate has moved by more than this
#: since it was planned (m/s) ...
REPLAN_WIND_MPS = 0.5
#: ... while the turn is still farther ahead than this along the track, m
FREEZE_M = 1000.0
#: a loiter is "reached" (captured) once the aircraft is within this of its circle, m,
#: circling its way: its last step's direction within :data:`CAPTURE_COURSE_DEG` of
#: the circle's (the log's route capture, ``autopilot.analysis.routes``, asks the same 30 deg;
#: an entry turn that crosses the circle on its way round is no capture)
CAPTURE_M = 10.0
CAPTURE_COURSE_DEG = 30.0
#: a goto leg whose track starts where the aircraft is, and whose direction is more
#: than this from the aircraft's ground track, begins with the turns onto it (an
#: S-turn at the turn radius, :func:`autopilot.guidance.turns.s_turn_onto`), deg.  A track
#: 120 deg to the right was otherwise met by turning the long way (240 deg); one 33
#: deg off was 16 m off at 1000 m along (the S-turn joins it at 590 m)
START_TURN_DEG = 10.0
#: a goto whose track starts where the aircraft is and points farther than this from
#: its ground track is flown direct to its point (the turn toward it, then the line
#: from where the turn ends), deg
DIRECT_TO_DEG = 90.0
#: ... its turn begun after this long straight on (the roll into it), s: begun where the
#: aircraft was, wings level, the turn was late from the start and the bank rose to
#: 32.5 deg against the limit's 25 catching up (the pa28 in a 13 m/s wind)
ROLL_IN_S = 3.0
#: a loiter whose circle goes through a goto leg's point in the track's direction
#: (within this angle, deg, and a tenth of its radius) is the goto path's lookahead; a
#: loiter that ends on its turns where the next goto's track leaves it so is joined
#: to that track the last :data:`EXIT_LOOKAHEAD_DEG` of its sweep
TANGENT_DEG = 20.0
EXIT_LOOKAHEAD_DEG = 170.0
#: the aircraft moves on to the next primitive of its path once it is this much nearer
#: to it than to the current one, m (:meth:`RouteLeg.update`)
SKIP_M = 10.0
#: an entry left by more than this fraction of its turn radius is planned again from
#: where the aircraft is (a goto's: direct to its point; a loiter's: its entry from
#: here).  The pa28 cut inside a teardrop's arc and, near its centre, flew away from
#: the track; another, 250 m outside its loiter's circle and flying along it, circled
#: it 3 km out with 6 deg of bank, its errors along the circle all but nil
LOST_ENTRY_RADII = 0.5
#: a loiter is joined by the path of :mod:`autopilot.guidance.entry` (turns and a line
#: onto the circle in its direction) from anywhere, but where the aircraft is within
#: a turn radius of the circle flying within this of its direction: there the
#: circle's own errors turn it the short way, deg (an entry turns at the bank limit:
#: on the circle 9 deg outward of it, in missions/routes/mixed.yaml, it planned a
#: 130 deg turn inside the circle and a line, and flew 77 m off; the circle alone
#: 1.1 m).  Before, a line was planned only from outside 1.5 radii; from nearer, a
#: wrong-way start circled the wrong way or flew away (the circle's course error
#: wraps at 180 deg)
NEAR_COURSE_DEG = 90.0


class RouteLeg:
    """The route of an active route leg: its path, its end, its record.

    Parameters
    ----------
    mission : Mission
    index : int
        The leg.
    t_s : float
        Mission time at the leg's start.
    x : (12,) array
        The state estimate at the leg's start.
    entry : Corner or None
        The fly-by turn the leg before ended on (a goto after a goto), else None.
    wind_ne : (2,) array
        The controller's wind estimate now.
    """

    def __init__(self, mission: Mission, index: int, t_s: float, x, entry, wind_ne):
        self.mission, self.index = mission, index
        self.leg = mission.legs[index]
        self.route = self.leg.route
        self.t_start_s = float(t_s)
        self.entry = entry
        self.reached_at_s = None
        p = np.asarray(x, dtype=float)[[XN, YE]]
        self.bank_bound_rad = route_bank_bound(mission, index, wind_ne)
        if isinstance(self.route, Loiter):
            self.track = Arc(self.route.point, self.route.radius_m, self.route.turn)
            self.wind_planned = np.asarray(wind_ne, dtype=float)[:2].copy()
            self.entry = self._loiter_entry(x, wind_ne)
            self.path = Path(self.entry + (self.track,), self.track)
            self.corner = None
            self._entry_desc = [e.describe() for e in self.entry] or None
            d = p - self.route.point
            self._theta = self._theta0 = math.atan2(d[1], d[0])
            self._p_last = p.copy()
            self.swept_rad = 0.0
            self._exit = None          # planned at the capture (:meth:`_loiter_exit`)
            return
        prev = mission.legs[index - 1] if index > 0 else None
        after_goto = isinstance(getattr(prev, "route", None), Goto)
        a = prev.route.point if after_goto else p
        b = self.route.point
        if np.hypot(*(b - a)) < 1.0:     # already there: a track along the ground track
            a = b - direction(float(x[5]))
        self.entry = ()
        if entry is not None:            # the turn the goto leg before ended on
            self.entry = (entry.arc,) if entry.arc is not None else entry.turnaround
            if entry.arc is None and self._joins_past(self.entry, Line(a, b)):
                self.entry, a = self._direct(x, wind_ne, p, b)
        elif not after_goto:
            self.entry, a = self._join_first_track(x, wind_ne, a, b)
        self._a = a
        self._entry_desc = [e.describe() for e in self.entry] or None
        self._plan(x, wind_ne)

    def _loiter_entry(self, x, wind_ne, prefer=None) -> tuple:
        """How the aircraft joins its loiter circle in its direction, from where it is.

        :func:`autopilot.guidance.entry.loiter_entry` at the radius the leg turns at its bank
        limit at the largest ground speed of a whole turn in the wind (``Va + |w|``,
        at most the circle's radius), from the ground course now.  Within a turn radius
        of the circle and flying within 90 deg of its direction, nothing: the circle's
        own errors turn the aircraft the short way onto it (:data:`NEAR_COURSE_DEG`).
        """
        x = np.asarray(x, dtype=float)
        p = x[[XN, YE]]
        wind = np.asarray(wind_ne, dtype=float)[:2]
        v = air_velocity_ne(x) + wind
        chi = math.atan2(v[1], v[0])
        limit, _ = route_bank_limit(self.leg, self.mission.settings)
        r = min(turn_radius_m(leg_speed(self.leg, x) + float(np.hypot(*wind)), limit),
                self.route.radius_m)
        near = abs(float(np.hypot(*(p - self.route.point))) - self.route.radius_m) < r
        t = self.track.tangent(p[None, :])[0]
        if near and abs(math.remainder(chi - bearing(t), 2.0 * math.pi)) < math.radians(
                NEAR_COURSE_DEG):
            return ()
        entry = loiter_entry(p, chi, r, self.track, prefer)
        self.wind_planned = wind.copy()
        return entry

    def _loiter_exit(self):
        """(exit point, the next goto's track from it) when the loiter ends on its turns
        where that track leaves the circle in its direction, else None (planned at the
        capture: the turns are counted from there, ``_theta0`` its angle)."""
        legs, k = self.mission.legs, self.index + 1
        turns = self.leg.end.turns
        if (turns is None or self.leg.end.duration_s is not None or k >= len(legs)
                or not isinstance(legs[k].route, Goto)):
            return None
        c, radius, turn = self.route.point, self.route.radius_m, self.route.turn
        theta = self._theta0 + turn * 2.0 * math.pi * turns   # from the capture
        e = c + radius * direction(theta)
        nxt = legs[k].route.point
        if np.hypot(*(nxt - e)) < 2.0 * radius:
            return None
        line = Line(e, nxt)
        t_e = self.track.tangent(e[None, :])[0]
        return (e, line) if float(t_e @ line.t) >= math.cos(math.radians(TANGENT_DEG)) \
            else None

    def _tangent_loiter(self) -> Arc | None:
        """The next leg's circle when it goes through this goto's point in its track's
        direction (:data:`TANGENT_DEG`), for the path's lookahead; else None."""
        legs, k = self.mission.legs, self.index + 1
        if k >= len(legs) or not isinstance(legs[k].route, Loiter):
            return None
        lo = legs[k].route
        circle = Arc(lo.point, lo.radius_m, lo.turn)
        b = self.track.b
        if abs(float(np.hypot(*(b - lo.point))) - lo.radius_m) > 0.1 * lo.radius_m:
            return None
        t = circle.tangent(b[None, :])[0]
        return circle if float(t @ self.track.t) >= math.cos(math.radians(TANGENT_DEG)) \
            else None

    def _start_turn(self, x, wind_ne, track: Line) -> tuple:
        """The turns onto a track the aircraft does not fly along
        (:data:`START_TURN_DEG`): the S-turn, else the turn past and the intercept
        (:func:`autopilot.guidance.turns.turn_onto`); or nothing."""
        v = air_velocity_ne(np.asarray(x, dtype=float)) + np.asarray(wind_ne, float)[:2]
        course = math.atan2(v[1], v[0])
        turn = math.remainder(track.course - course, 2.0 * math.pi)
        if abs(turn) <= math.radians(START_TURN_DEG):
            return ()
        va = leg_speed(self.leg, x)
        vg = max_ground_speed_mps(va, wind_ne, course, turn + math.copysign(
            INTERCEPT_RAD, turn))
        limit, _ = route_bank_limit(self.leg, self.mission.settings)
        p, radius = np.asarray(x, dtype=float)[[XN, YE]], turn_radius_m(max(vg, 1.0), limit)
        return s_turn_onto(p, course, track, radius) or turn_onto(p, course, track, radius)

    @staticmethod
    def _joins_past(entry: tuple, track: Line) -> bool:
        """Whether a fly-over's turn back (:class:`autopilot.guidance.turns.Corner`'s
        ``turnaround``) meets the track only past its last quarter: a short track after a
        reversal, which the teardrop overshoots (a 685 m track back in a 13 m/s wind
        was joined 1176 m along, past its point, and the aircraft flew away)."""
        if not entry:
            return False
        end = entry[-1].end if isinstance(entry[-1], Arc) else entry[-1].b
        return float(track.along(end[None, :])[0]) > 0.75 * track.length

    def _direct(self, x, wind_ne, p, b) -> tuple:
        """(entry, track start) direct to ``b`` from the aircraft at ``p``."""
        v = air_velocity_ne(np.asarray(x, dtype=float)) + np.asarray(wind_ne, float)[:2]
        course = math.atan2(v[1], v[0])
        vg = float(np.hypot(*v))
        entry, t = direct_to(p, course, b, self._turn_radius(x, wind_ne, course),
                             lead_m=ROLL_IN_S * vg)
        return entry, t

    def _join_first_track(self, x, wind_ne, a, b) -> tuple:
        """(entry, track start) of a goto whose track starts where the aircraft is.

        Within :data:`DIRECT_TO_DEG` of the aircraft's ground track, the S-turn onto
        the track from here (:meth:`_start_turn`); farther round (a point abeam or
        behind), or where no S-turn joins it, direct to the point: the turn toward
        it at the turn radius, then the track from where that turn ends
        (:func:`autopilot.guidance.direct.direct_to`).  The track from the aircraft to a
        point behind it cannot be joined without a loop; flown as such, the aircraft
        circled off past the point and flew away.
        """
        v = air_velocity_ne(np.asarray(x, dtype=float)) + np.asarray(wind_ne, float)[:2]
        course = math.atan2(v[1], v[0])
        off = abs(math.remainder(math.atan2(*(b - a)[::-1]) - course, 2.0 * math.pi))
        if off <= math.radians(DIRECT_TO_DEG):
            entry = self._start_turn(x, wind_ne, Line(a, b))
            if entry or off <= math.radians(START_TURN_DEG):
                return entry, a
        entry, t = self._direct(x, wind_ne, a, b)
        if float(np.hypot(*(b - t))) < 1.0:
            return self._start_turn(x, wind_ne, Line(a, b)), a
        return entry, t

    def _turn_radius(self, x, wind_ne, course: float) -> float:
        """The radius the leg's turns can be flown at from ``course``: the largest
        ground speed round the compass in the wind, at the leg's bank limit."""
        va = leg_speed(self.leg, x)
        vg = max_ground_speed_mps(va, wind_ne, course, 2.0 * math.pi)
        limit, _ = route_bank_limit(self.leg, self.mission.settings)
        return turn_radius_m(max(vg, 1.0), limit)

    def _plan(self, x, wind_ne) -> None:
        chain = goto_chain(self.mission, self.index, self._a, x, wind_ne)
        self.track, self.corner = chain[0]
        self.path = chain_path(chain, self.entry)
        arcs = list(self.entry[:1]) + ([self.corner.arc] if self.flies_by else [])
        self.bank_bound_rad = route_bank_bound(self.mission, self.index, wind_ne, arcs)
        circle = self._tangent_loiter() if self.corner is None else None
        if circle is not None:              # the loiter ahead, joined at the point
            self.path = Path(self.path.primitives + (circle,), self.path.track)
        self.wind_planned = np.asarray(wind_ne, dtype=float).copy()
        d = self.corner.anticipation_m if self.corner is not None else 0.0
        self.end_along_m = self.track.length - d

    @property
    def flies_by(self) -> bool:
        """Whether the leg ends on a fly-by turn onto the next goto's track."""
        return self.corner is not None and self.corner.arc is not None

    def update(self, x, wind_ne) -> bool:
        """Follow the aircraft along its path; whether the path changed.

        A primitive the aircraft has passed is dropped (the controller measures every
        predicted point from the path's first primitive on, so the path must move on
        with the aircraft: once round a loiter's far side, the entry line would
        otherwise be "not passed" again).  The exit turn is planned again for a new
        wind estimate while it is more than :data:`FREEZE_M` ahead, when the estimate
        moved by more than :data:`REPLAN_WIND_MPS` since the last plan; a loiter's
        entry likewise, until the capture (:meth:`_replan_entry`).
        """
        p = np.asarray(x, dtype=float)[[XN, YE]]
        changed = self._prune(p)
        if isinstance(self.route, Loiter):
            return self._replan_entry(x, wind_ne) or self._join_exit(p) or changed
        if self.entry and self._lost_entry(x, wind_ne, p):
            bound = self.bank_bound_rad   # never lowered mid-leg: the turn flown so far
            self.entry, self._a = self._direct(x, wind_ne, p, self.route.point)
            self._entry_desc = [e.describe() for e in self.entry] or None
            self._plan(x, wind_ne)
            if bound is not None and self.bank_bound_rad is not None:
                self.bank_bound_rad = max(bound, self.bank_bound_rad)
            return True
        if self.corner is None:
            return changed
        wind_ne = np.asarray(wind_ne, dtype=float)
        if np.hypot(*(wind_ne - self.wind_planned)) <= REPLAN_WIND_MPS:
            return changed
        if self.end_along_m - float(self.track.along(p)[0]) < FREEZE_M:
            return changed
        self._plan(x, wind_ne)
        self._prune(p)
        return True

    def _lost_entry(self, x, wind_ne, p) -> bool:
        """Whether the aircraft left the entry it flies by :data:`LOST_ENTRY_RADII`."""
        v = air_velocity_ne(np.asarray(x, dtype=float)) + np.asarray(wind_ne, float)[:2]
        r = self._turn_radius(x, wind_ne, math.atan2(v[1], v[0]))
        return float(self.path.primitives[0].gap(p[None, :])[0]) > LOST_ENTRY_RADII * r

    def _replan_entry(self, x, wind_ne) -> bool:
        """The loiter's entry planned again from where the aircraft is, until the
        capture: when the aircraft left it (or the circle) by :data:`LOST_ENTRY_RADII`,
        or, while an entry is still ahead of the circle, in a wind estimate that moved
        by more than :data:`REPLAN_WIND_MPS` since its plan (the first leg is planned
        in calm air at t = 0); keeping the first turn's sense."""
        wind_ne = np.asarray(wind_ne, dtype=float)[:2]
        if self.reached_at_s is not None:
            return False
        lost = self._lost_entry(x, wind_ne, np.asarray(x, dtype=float)[[XN, YE]])
        if not lost and (len(self.path.primitives) < 2 or np.hypot(
                *(wind_ne - self.wind_planned)) <= REPLAN_WIND_MPS):
            return False
        entry = self._loiter_entry(x, wind_ne, first_turn(self.entry, self.track))
        if not entry and not self.entry:
            return False   # near enough for the circle's own errors to turn it on
        self.wind_planned = wind_ne.copy()
        self.entry = entry
        self.path = Path(self.entry + (self.track,), self.track)
        self._entry_desc = [e.describe() for e in self.entry] or None
        return True

    def _join_exit(self, p) -> bool:
        """The last part of a loiter that ends on its turns: the circle to its exit,
        then the next goto's track (:meth:`_loiter_exit`); once, when it is near."""
        if self._exit is None:
            return False
        left = 2.0 * math.pi * self.leg.end.turns - self.swept_rad
        if left > math.radians(EXIT_LOOKAHEAD_DEG) or left <= 0.0:
            return False
        e, line = self._exit
        self._exit = None
        arc = Arc(self.route.point, self.route.radius_m, self.route.turn, p, e)
        self.path = Path((arc, line), self.track)
        return True

    def _prune(self, p) -> bool:
        """Drop the leading primitives the aircraft at ``p`` has passed, or left for the
        next one (nearer to it by :data:`SKIP_M`: a turn cut short by a turn ahead
        that never reaches the end of the one before)."""
        prims = self.path.primitives
        k = 0
        q = p[None, :]
        while k < len(prims) - 1 and (bool(prims[k].passed(q)[0]) or float(
                prims[k + 1].gap(q)[0]) < float(prims[k].gap(q)[0]) - SKIP_M):
            k += 1
        if k == 0:
            return False
        self.path = Path(prims[k:], self.path.track)
        self.entry = tuple(e for e in self.entry if any(q is e for q in prims[k:]))
        return True

    def ended(self, t_s: float, x) -> str | None:
        """``"turn"``, ``"waypoint"`` or ``"turns"`` when the route ends the leg now."""
        p = np.asarray(x, dtype=float)[[XN, YE]]
        elapsed = t_s - self.t_start_s
        if isinstance(self.route, Loiter):
            return self._loiter_ended(p, elapsed)
        # past the end along the track once its entry is flown (a turn back toward a
        # point behind starts "past" it: the direct-to turn's track begins beyond)
        if not self.entry and float(self.track.along(p)[0]) >= self.end_along_m - 1e-9:
            self.reached_at_s = elapsed
            return "turn" if self.flies_by else "waypoint"
        return None

    def _loiter_ended(self, p, elapsed: float) -> str | None:
        """The capture (within :data:`CAPTURE_M` of the circle, circling its way: the
        angle about the centre grew in its direction since the last step, the step
        within :data:`CAPTURE_COURSE_DEG` of the circle's direction), and the turns
        counted from it (``ended_by: turns``); before the capture none count."""
        d = p - self.route.point
        theta = math.atan2(d[1], d[0])
        step = self.route.turn * math.remainder(theta - self._theta, 2.0 * math.pi)
        self._theta = theta
        move, self._p_last = p - self._p_last, p.copy()
        if self.reached_at_s is None:
            t = self.track.tangent(p[None, :])[0]
            off = math.atan2(t[0] * move[1] - t[1] * move[0], float(t @ move))
            if (abs(np.hypot(*d) - self.route.radius_m) > CAPTURE_M or step <= 0.0
                    or abs(off) > math.radians(CAPTURE_COURSE_DEG)):
                return None
            self.reached_at_s = elapsed
            self._theta0 = theta
            self._exit = self._loiter_exit()
            return None
        self.swept_rad += step
        turns = self.leg.end.turns
        if turns is not None and self.swept_rad >= 2.0 * math.pi * turns - 1e-9:
            return "turns"
        return None

    def _bank_record(self) -> dict:
        b = self.bank_bound_rad
        return {"bank_bound_deg": None if b is None else math.degrees(b)}

    def record(self) -> dict:
        """The leg's route for ``summary.json`` (user units: m, deg)."""
        if isinstance(self.route, Loiter):
            return {**self.track.describe(), "kind": "loiter",
                    "turns": self.leg.end.turns, "entry": self._entry_desc,
                    **self._bank_record()}
        out = {**self.track.describe(), "kind": "goto", "turn": None,
               "entry": self._entry_desc, **self._bank_record()}
        if self.corner is not None:
            out["turn"] = {"at_ne_m": self.track.b.tolist(),
                           "turn_deg": math.degrees(self.corner.turn_rad),
                           "fly_by": self.flies_by,
                           "radius_m": (float(self.corner.arc.radius) if self.flies_by
                                        else None),
                           "anticipation_m": float(self.corner.anticipation_m)}
        return out


__all__ = ["CAPTURE_COURSE_DEG", "CAPTURE_M", "FREEZE_M", "LOST_ENTRY_RADII",
           "REPLAN_WIND_MPS", "RouteLeg"]
