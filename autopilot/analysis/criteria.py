"""How an autopilot should fly any mission: the envelope criteria, judged from a log.

the floors for a mission a user writes with set points only.  Every leg is
classified by what its set points ask, against the state at the leg's start:

* **level** (holds ``h``, set point within 1 m of the altitude at the start):
  |h - h_sp| <= 15 m at all times, through speed changes, heading changes and turns;
* **no bank set point**: |phi| <= 30 deg (the 25 deg default limit plus overshoot);
* **heading change** (holds ``psi``, |change| > 2 deg): within 1 deg of the set point
  from at most |change| / (4 deg/s) + 15 s on; overshoot <= 1.5 deg;
* **speed change** (holds ``vt``, change > 1 m/s): within 1 m/s from at most 30 s on;
  overshoot <= 0.5 m/s;
* **climb or descent** (holds ``h``, change > 15 m): altitude overshoot <= 3 m and
  |vt - vt_sp| <= 2 m/s (from 30 s on when the leg changes its speed as well, which
  is then judged as a speed change too);
* every leg: |beta| <= 1 deg, no fallback, at most ``max_iter`` iterations a step; a
  leg with no rows in the log fails (``flown``).

The floors scale to the aircraft where speed matters and adds three: the
airspeed band of a climb is max(2 m/s, 4 % of vt_sp); the heading rate is
min(4 deg/s, 0.8 g tan(25 deg) / V) (the rate a 25 deg bank gives at V, with a
margin; 4 deg/s up to 92 m/s); a climb or descent ends within 2 m of its set point;
a bank set point is held within 1.5 deg from 15 s on; and the log's first row is
trimmed (|beta| <= 0.5 deg).

In rough air (turbulence in the mission) the bands widen to :data:`ROUGH_AIR`: the
floors are set for calm air only, and severity-3 gusts alone exceed those bands
(measured in missions/envelope/gusty-changes.yaml: heading excursions of 5 deg after
the heading has settled, h 10 m, beta 3 deg); a steady wind changes nothing, since
the controller flies relative to the air.  :func:`judge` returns every measured figure with its
floor; ``autopilot check`` and the tests read it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from autopilot.analysis.settling import overshoot, settled_from, target_start
from autopilot.core.states import STATE_NAMES, wrap_180
from autopilot.guidance.turns import heading_rate_dps
from autopilot.mission import Mission, setpoint_column

#: floors in calm air and a steady wind
CALM = {"level_h_m": 15.0, "bank_deg": 30.0, "heading_tol_deg": 1.0,
        "heading_rate_dps": 4.0, "heading_extra_s": 15.0, "heading_overshoot_deg": 1.5,
        "speed_tol_mps": 1.0, "speed_within_s": 30.0, "speed_overshoot_mps": 0.5,
        "climb_overshoot_m": 3.0, "climb_dvt_mps": 2.0, "climb_dvt_frac": 0.04,
        "climb_end_m": 2.0, "bank_tol_deg": 1.5, "bank_within_s": 15.0,
        "beta_deg": 1.0, "first_beta_deg": 0.5}
#: the same floors in turbulence (the gusts alone exceed the calm-air bands)
ROUGH_AIR = {"level_h_m": 30.0, "bank_deg": 40.0, "heading_tol_deg": 8.0,
             "heading_rate_dps": 4.0, "heading_extra_s": 30.0,
             "heading_overshoot_deg": 8.0, "speed_tol_mps": 4.0, "speed_within_s": 45.0,
             "speed_overshoot_mps": 4.0, "climb_overshoot_m": 15.0, "climb_dvt_mps": 6.0,
             "climb_dvt_frac": 0.12, "climb_end_m": 15.0, "bank_tol_deg": 8.0,
             "bank_within_s": 30.0, "beta_deg": 6.0, "first_beta_deg": 0.5}


@dataclass
class Check:
    """One measured figure against its floor."""

    leg: str
    what: str
    measured: float
    floor: float
    unit: str = ""

    @property
    def ok(self) -> bool:
        """True when the figure meets its floor (a NaN never does)."""
        return bool(self.measured <= self.floor)

    def __str__(self):
        mark = "ok  " if self.ok else "FAIL"
        return (f"{mark} {self.leg}: {self.what} {self.measured:.2f} (floor "
                f"{self.floor:g}{(' ' + self.unit) if self.unit else ''})")


@dataclass
class Verdict:
    """Every check of a flown mission."""

    checks: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when every check passes."""
        return all(c.ok for c in self.checks)

    def failures(self) -> list:
        """The checks that did not pass."""
        return [c for c in self.checks if not c.ok]


def _settle_time(t, err, tol) -> float:
    """Time from t[0] after which |err| <= tol holds to the end (inf if never)."""
    return settled_from(t, err, tol) - float(t[0])


def flown_target(log: dict, sel):
    """The rows of a leg that flew the target it ended on, and that target's set points.

    The log's set-point columns hold the target the controller was given at each
    step (the leg's, or a fault's such as the glide after an engine failure), so a
    leg is judged against what it was asked to fly last.

    Parameters
    ----------
    log : dict
        ``flight.csv`` columns.
    sel : array of int
        The leg's rows (at least one).

    Returns
    -------
    rows : array of int
        The rows of the last target (all of ``sel`` for a leg flown on one target).
    sp : dict of str to array
        State name -> its set point on those rows, for the states that target holds.
    """
    cols = {n: setpoint_column(n) for n in STATE_NAMES if setpoint_column(n) in log}
    rows = sel[target_start([log[c][sel] for c in cols.values()]):]
    sp = {n: log[c][rows] for n, c in cols.items() if np.isfinite(log[c][rows[-1]])}
    return rows, sp


def _setpoint_checks(add, log, rows, sp, f) -> None:
    """The level, climb, heading and speed checks of one leg's last target."""
    t = log["t_s"][rows]
    start = rows[0]
    speed_change = "vt" in sp and abs(log["vt_mps"][start] - sp["vt"][0]) > 1.0
    if "h" in sp:
        change = abs(sp["h"][0] - log["h_m"][start])
        err_h = log["h_m"][rows] - sp["h"]
        if change <= 1.0:
            add("level |h - h_sp| max", np.max(np.abs(err_h)), f["level_h_m"], "m")
        elif change > 15.0:
            add("climb/descent h overshoot", overshoot(err_h), f["climb_overshoot_m"], "m")
            add("climb/descent |h - h_sp| at the end", abs(err_h[-1]), f["climb_end_m"], "m")
            if "vt" in sp:
                # a leg that changes its speed too is held to the band once the
                # speed change is given its time (the speed checks below)
                late = t - t[0] >= (f["speed_within_s"] if speed_change else 0.0)
                add("climb/descent |vt - vt_sp| max" + (
                    f" from {f['speed_within_s']:g} s" if speed_change else ""),
                    np.max(np.abs(log["vt_mps"][rows] - sp["vt"])[late], initial=0.0),
                    max(f["climb_dvt_mps"], f["climb_dvt_frac"] * float(sp["vt"][-1])),
                    "m/s")
    if "psi" in sp:
        err = wrap_180(log["psi_deg"][rows] - sp["psi"])
        err = np.degrees(np.unwrap(np.radians(err)))
        # continuous, on the branch where the leg ends: a 180 deg change starts at
        # +-180 and the side it unwraps from is a coin toss (the estimated heading the
        # set point was taken from against the true one the log holds)
        err -= 360.0 * np.round(err[-1] / 360.0)
        change = abs(err[0])
        if change > 2.0:
            vt = float(sp["vt"][-1]) if "vt" in sp else float(log["vt_mps"][start])
            allowed = change / heading_rate_dps(vt, f["heading_rate_dps"]) \
                + f["heading_extra_s"]
            add(f"heading within {f['heading_tol_deg']:g} deg after (s)",
                _settle_time(t, err, f["heading_tol_deg"]), allowed, "s")
            add("heading overshoot", overshoot(err), f["heading_overshoot_deg"], "deg")
    if "phi" in sp:
        err = log["phi_deg"][rows] - sp["phi"]
        late = t - t[0] >= f["bank_within_s"]
        add(f"|phi - phi_sp| max from {f['bank_within_s']:g} s",
            np.max(np.abs(err[late]), initial=0.0), f["bank_tol_deg"], "deg")
    if speed_change:
        err = log["vt_mps"][rows] - sp["vt"]
        add(f"speed within {f['speed_tol_mps']:g} m/s after (s)",
            _settle_time(t, err, f["speed_tol_mps"]), f["speed_within_s"], "s")
        add("speed overshoot", overshoot(err), f["speed_overshoot_mps"], "m/s")


def judge(mission: Mission, log: dict, rough_air: bool | None = None) -> Verdict:
    """The envelope criteria of every leg of a flown mission.

    Each leg's set-point checks are against the target it flew last, read from the
    log's set-point columns (:func:`flown_target`); the bank, sideslip, fallback and
    iteration checks cover all its rows; a leg with no rows fails ``flown (0 = yes)``.

    Parameters
    ----------
    mission : Mission
    log : dict
        ``flight.csv`` columns (:func:`autopilot.record.log.read_log`).
    rough_air : bool, optional
        Use the rough-air floors; default: when the mission has turbulence.

    Returns
    -------
    Verdict
    """
    if rough_air is None:
        rough_air = mission.initial.turbulence_severity > 0
    f = ROUGH_AIR if rough_air else CALM
    v = Verdict()
    if len(log["t_s"]):
        v.checks.append(Check("start", "first row |beta| (trimmed)",
                              float(abs(log["beta_deg"][0])), f["first_beta_deg"], "deg"))
    for index, leg in enumerate(mission.legs):
        sel = np.flatnonzero(log["leg"] == index)
        if sel.size == 0:      # a leg the log never reached has no figure to pass
            v.checks.append(Check(leg.name, "flown (0 = yes)", 1.0, 0.0))
            continue

        def add(what, measured, floor, unit="", name=leg.name):
            v.checks.append(Check(name, what, float(measured), float(floor), unit))
        rows, sp = flown_target(log, sel)
        _setpoint_checks(add, log, rows, sp, f)
        if "phi" not in sp:
            add("|phi| max (no bank set point)", np.max(np.abs(log["phi_deg"][sel])),
                f["bank_deg"], "deg")
        add("|beta| max", np.max(np.abs(log["beta_deg"][sel])), f["beta_deg"], "deg")
        add("fallbacks", np.nansum(log["fallback"][sel]), 0)
        add("iterations max", np.max(log["mpc_iters"][sel]), mission.settings.max_iter)
    return v
