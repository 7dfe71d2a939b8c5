"""Missions a user could write, sampled over the whole space (docs/explore.md).

A generated mission is an ordinary mission document (the dict a mission file holds),
drawn from a :class:`numpy.random.Generator` seeded by ``(seed, index)``, so the same
seed and index give the same mission on any machine.  Three kinds:

``route``
    up to four ``goto`` legs at distances from under one turn radius to many, turns up
    to reversals, some climbing or descending, usually ending in a ``loiter`` whose
    centre lies anywhere around the last point (on it, on the circle, inside, outside),
    either direction, its radius from the least the leg's speed, bank limit and wind
    allow upward;
``loiter``
    one loiter leg entered from any bearing, distance and heading;
``setpoints``
    two to four set-point legs across the aircraft's envelope: climbs and descents,
    speed changes, absolute and relative headings (up to reversals) and coordinated
    turns, each leg long enough for what it asks.

Every mission flies in a steady wind of 0..``wind_max_mps`` from any direction, on
ideal or realistic sensors, at the aircraft's default controller settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.core.units import G0_MPS2
from autopilot.guidance.turns import turn_radius_m

#: the kinds of mission the generator writes
KINDS = ("route", "loiter", "setpoints")
#: the bank limit a mission flies at when it does not set one (MPCSettings' default)
DEFAULT_BANK_LIMIT_DEG = 25.0
#: how long a loiter is judged once the capture bound has passed, s
LOITER_JUDGED_S = 120.0
#: the capture bound's allowance past (distance + 2R) / V, s (the loiter floor's)
CAPTURE_ALLOWANCE_S = 150.0


@dataclass(frozen=True)
class Envelope:
    """What the generator needs to know of an aircraft (SI units).

    Attributes
    ----------
    aircraft : str
    cruise_h_m, cruise_vt_mps : float
        Its derived cruise point (the missions start there or near).
    vt_range_mps : (float, float)
        Airspeeds the set points are drawn from: 1.3 times the stall speed up to 0.9
        times the fastest level flight, inside the set-point envelope.
    h_range_m : (float, float)
        Altitudes the set points are drawn from, inside the envelope and under 0.7 of
        the ceiling.
    climb_mps : float
        Its best climb rate at the cruise altitude.
    """

    aircraft: str
    cruise_h_m: float
    cruise_vt_mps: float
    vt_range_mps: tuple
    h_range_m: tuple
    climb_mps: float

    @classmethod
    def of(cls, lim) -> Envelope:
        """The envelope of an :class:`autopilot.core.bounds.AircraftLimits`."""
        v_lo, v_hi = lim.envelope["vt"]
        h_lo, h_hi = lim.envelope["h"]
        vt = (max(v_lo, 1.3 * lim.vs_mps), min(v_hi, 0.9 * lim.vt_level_max_mps))
        h = (max(h_lo, 300.0), min(h_hi, 0.7 * lim.ceiling_m))
        h_c, v_c = lim.cruise
        return cls(aircraft=lim.aircraft, cruise_h_m=float(h_c), cruise_vt_mps=float(v_c),
                   vt_range_mps=(float(vt[0]), float(max(vt[0], vt[1]))),
                   h_range_m=(float(h[0]), float(max(h[0], h[1]))),
                   climb_mps=float(max(lim.climb_mps, 1.0)))


def rng_for(seed: int, index: int) -> np.random.Generator:
    """The generator of mission ``index`` of a run seeded ``seed``."""
    return np.random.default_rng([int(seed), int(index)])


def loiter_radius_min_m(vt_mps: float, wind_mps: float, bank_deg: float) -> float:
    """The least loiter radius a circle flown at ``bank_deg`` allows: the turn radius at
    the downwind side's ground speed, (V + W)^2 / (g tan(bank))."""
    return turn_radius_m(vt_mps + wind_mps, math.radians(bank_deg))


def capture_bound_s(distance_m: float, radius_m: float, vt_mps: float) -> float:
    """When a loiter must be captured, from the leg's start: (D + 2R) / V + 150 s."""
    return (distance_m + 2.0 * radius_m) / vt_mps + CAPTURE_ALLOWANCE_S


def _r(x: float, digits: int = 1) -> float:
    return float(round(float(x), digits))


def _wind(rng, wind_max_mps: float) -> tuple:
    speed = float(rng.uniform(0.0, wind_max_mps)) if wind_max_mps > 0 else 0.0
    if rng.random() < 0.15:
        speed = 0.0                      # calm air, as often as a user flies it
    toward = float(rng.uniform(0.0, 2.0 * math.pi))
    return speed, [_r(speed * math.cos(toward), 2), _r(speed * math.sin(toward), 2), 0.0]


def _base(kind, rng, env: Envelope, wind_max_mps, sensors, seed, index):
    speed, wind = _wind(rng, wind_max_mps)
    h0 = _r(np.clip(env.cruise_h_m + rng.uniform(-300.0, 600.0), *env.h_range_m), 0)
    vt0 = _r(np.clip(env.cruise_vt_mps * rng.uniform(0.95, 1.1), *env.vt_range_mps))
    doc = {"mission": f"gen-{kind}-{env.aircraft}-s{seed}-{index}",
           "description": f"generated ({kind}, seed {seed}, index {index})",
           "aircraft": env.aircraft,
           "sensors": str(rng.choice(sensors)),
           "initial": {"h_m": h0, "vt_mps": vt0, "psi_deg": _r(rng.uniform(0.0, 360.0)),
                       "wind_ned_mps": wind},
           "legs": []}
    return doc, speed


def _loiter_leg(rng, name, at_ne, vt, wind, turn_r, distance=None) -> dict:
    """A loiter whose centre lies at a random bearing from ``at_ne``: on the point, on
    the circle, inside or outside it, up to four radii off."""
    radius = _r(loiter_radius_min_m(vt, wind, DEFAULT_BANK_LIMIT_DEG)
                * rng.uniform(1.02, 2.5), 0)
    if distance is None:
        distance = float(rng.choice([0.0, radius, rng.uniform(0.2, 4.0) * radius]))
    bearing = rng.uniform(0.0, 2.0 * math.pi)
    c = np.asarray(at_ne, float) + distance * np.array([math.cos(bearing), math.sin(bearing)])
    duration = capture_bound_s(distance + 2.0 * turn_r, radius, max(vt - wind, 1.0)) \
        + LOITER_JUDGED_S
    return {"name": name,
            "loiter": {"north_m": _r(c[0]), "east_m": _r(c[1]), "radius_m": radius,
                       "direction": str(rng.choice(["left", "right"]))},
            "end": {"duration_s": _r(duration, 0)}}


def route(rng, env: Envelope, wind_max_mps=15.0, sensors=("ideal", "realistic"),
          seed=0, index=0) -> dict:
    """A route mission: up to four gotos, usually ending in a loiter."""
    doc, wind = _base("route", rng, env, wind_max_mps, sensors, seed, index)
    vt, h = doc["initial"]["vt_mps"], doc["initial"]["h_m"]
    turn_r = turn_radius_m(vt + wind, math.radians(DEFAULT_BANK_LIMIT_DEG))
    p = np.zeros(2)
    course = math.radians(doc["initial"]["psi_deg"])
    n_goto = int(rng.integers(1, 5))
    for k in range(n_goto):
        course += rng.uniform(-math.pi, math.pi) * (1.0 if k else rng.choice([0.3, 1.0]))
        dist = max(150.0, turn_r * math.exp(rng.uniform(math.log(0.4), math.log(10.0))))
        p = p + dist * np.array([math.cos(course), math.sin(course)])
        leg = {"name": f"wp{k + 1}", "goto": {"north_m": _r(p[0]), "east_m": _r(p[1])}}
        if k == 0:
            leg["setpoints"] = {"vt_mps": vt, "h_m": h}
        elif rng.random() < 0.3:
            h = _r(np.clip(h + rng.choice([-1.0, 1.0]) * rng.uniform(50.0, 300.0),
                           *env.h_range_m), 0)
            leg["setpoints"] = {"h_m": h}
        doc["legs"].append(leg)
    if rng.random() < 0.7:
        doc["legs"].append(_loiter_leg(rng, "orbit", p, vt, wind, turn_r))
    return doc


def loiter(rng, env: Envelope, wind_max_mps=15.0, sensors=("ideal", "realistic"),
           seed=0, index=0) -> dict:
    """A mission of one loiter, entered from any bearing, distance and heading."""
    doc, wind = _base("loiter", rng, env, wind_max_mps, sensors, seed, index)
    vt = doc["initial"]["vt_mps"]
    turn_r = turn_radius_m(vt + wind, math.radians(DEFAULT_BANK_LIMIT_DEG))
    leg = _loiter_leg(rng, "orbit", (0.0, 0.0), vt, wind, turn_r)
    leg["setpoints"] = {"vt_mps": vt, "h_m": doc["initial"]["h_m"]}
    doc["legs"].append(leg)
    return doc


def setpoint_time_s(env: Envelope, dh_m: float, dvt_mps: float, dpsi_deg: float,
                    vt_mps: float) -> float:
    """A generous time for one leg's changes: climbs at 0.4 of the best climb rate,
    descents at 4 m/s, 0.5 m/s^2 of speed change, turns at the bank limit's rate, and 60
    s to settle."""
    climb = dh_m / (0.4 * env.climb_mps) if dh_m > 0 else -dh_m / 4.0
    rate = G0_MPS2 * math.tan(math.radians(DEFAULT_BANK_LIMIT_DEG)) / vt_mps
    return climb + abs(dvt_mps) / 0.5 + math.radians(abs(dpsi_deg)) / rate + 60.0


def setpoints(rng, env: Envelope, wind_max_mps=15.0, sensors=("ideal", "realistic"),
              seed=0, index=0) -> dict:
    """A set-point mission: two to four legs of climbs, speed changes, headings, turns."""
    doc, _ = _base("setpoints", rng, env, wind_max_mps, sensors, seed, index)
    h, vt = doc["initial"]["h_m"], doc["initial"]["vt_mps"]
    psi = doc["initial"]["psi_deg"]
    for k in range(int(rng.integers(2, 5))):
        sp, dh, dvt, dpsi = {}, 0.0, 0.0, 0.0
        if rng.random() < 0.5:
            h_new = _r(np.clip(h + rng.uniform(-800.0, 800.0), *env.h_range_m), 0)
            sp["h_m"], dh, h = h_new, h_new - h, h_new
        if rng.random() < 0.4:
            v_new = _r(rng.uniform(*env.vt_range_mps))
            sp["vt_mps"], dvt, vt = v_new, v_new - vt, v_new
        turn = rng.random()
        if turn < 0.2:                      # a coordinated turn, for a minute or two
            sp["phi_deg"] = _r(rng.choice([-1.0, 1.0]) * rng.uniform(10.0, 30.0))
            duration = setpoint_time_s(env, dh, dvt, 0.0, vt) + rng.uniform(30.0, 90.0)
            psi = None
        elif turn < 0.5 or not sp:
            if rng.random() < 0.5:
                dpsi = _r(rng.uniform(-180.0, 180.0))
                sp["psi_deg"] = f"{dpsi:+g}"
            else:
                target = _r(rng.uniform(0.0, 360.0))
                dpsi = (target - psi + 180.0) % 360.0 - 180.0 if psi is not None else 180.0
                sp["psi_deg"] = target
            psi = None if psi is None else (psi + dpsi) % 360.0
            duration = setpoint_time_s(env, dh, dvt, dpsi, vt)
        else:
            duration = setpoint_time_s(env, dh, dvt, 0.0, vt)
        doc["legs"].append({"name": f"leg{k + 1}", "setpoints": sp,
                            "end": {"duration_s": _r(duration, 0)}})
    return doc


_MAKERS = {"route": route, "loiter": loiter, "setpoints": setpoints}


def generate(kind: str, env: Envelope, seed: int, index: int, *, wind_max_mps=15.0,
             sensors=("ideal", "realistic")) -> dict:
    """Mission ``index`` of kind ``kind`` for seed ``seed``, as a mission document.

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    env : Envelope
        The aircraft's (:meth:`Envelope.of` its limits).
    seed, index : int
        Which mission: the same pair gives the same document.
    wind_max_mps : float
        The strongest steady wind drawn.
    sensors : sequence of str
        The sensor presets drawn from.

    Returns
    -------
    dict
        A mission document (:func:`autopilot.mission.parse_mission` reads it).
    """
    return _MAKERS[kind](rng_for(seed, index), env, wind_max_mps=wind_max_mps,
                         sensors=tuple(sensors), seed=seed, index=index)


__all__ = ["CAPTURE_ALLOWANCE_S", "KINDS", "LOITER_JUDGED_S", "Envelope", "capture_bound_s",
           "generate", "loiter_radius_min_m", "rng_for", "setpoint_time_s"]
