"""Faults in flight (issue 14): a mission's ``faults:`` list, applied on a schedule.

A mission may list faults (format in ``docs/missions.md``, "Faults")::

    faults:
      - {at_s: 30, kind: engine}                          # stops and stays stopped
      - {at_s: 20, kind: jam, input: da_deg, value: 3}    # optional for_s
      - {at_s: 40, kind: sensor, state: vt_mps, mode: nan, for_s: 5}
      - {at_s: 10, kind: solver, for_s: 3}

:func:`autopilot.faultfile.parse_faults` validates them into :class:`Fault` records
(one-line errors, exit 2, like the rest of the file).  In flight,
:class:`FaultSchedule` is called once per control step: it applies a fault to the
plant at ``at_s`` and clears it at ``at_s + for_s`` (both rounded to whole control
steps), announces engine and jam faults to the controller ``announce_s`` later (a
detection delay; a controller without ``announce`` is not told), switches an
injected solver failure on and off, and records every start, end, announcement and
reaction as an event.  Sensor faults are never announced: the controller's estimator
has to notice them (``autopilot/mpc/estimator.py``); :meth:`FaultSchedule.observe`
records the first and the last step of each episode it flags.

The flight loop's reactions to what the controller was told: after an engine failure
every leg is flown on :func:`glide_target`; after a jammed aileron or rudder the
target is adapted by :func:`jam_target`.  :class:`SensorFaults` is what the plant's
``measure()`` makes of its true state.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from autopilot.states import (
    INPUT_NAMES,
    INPUT_USER_UNIT,
    NX,
    PSI,
    STATE_INDEX,
    STATE_NAMES,
    STATE_USER_UNIT,
    from_user_units,
    wrap_2pi,
)
from autopilot.yamldoc import fmt

FAULT_KINDS = ("engine", "jam", "sensor", "solver")
SENSOR_MODES = ("nan", "freeze", "bias")
#: the detection delay of an engine or jam fault when the file gives none (issue 14)
DEFAULT_ANNOUNCE_S = 1.0
#: the c172p's best-glide true airspeed with the engine stopped, m/s, gliding from 1500
#: m down to ~850 m in the default loading (docs/jsbsim-c172p.md, "Loading, engine
#: failure, glide": measured by ``python tools/glide.py``, 41.9 m/s; the best glide
#: sits where the glide's elevator trim crosses 0, the minimum of the 0.06 |de| drag)
BEST_GLIDE_VT_MPS = 42.0
#: its glide ratio (horizontal distance flown over height lost), same source
BEST_GLIDE_RATIO = 10.36

def state_key(n: str) -> str:
    """A state's key in a file, e.g. ``"vt"`` -> ``"vt_mps"``."""
    return f"{n}_{STATE_USER_UNIT[n]}"


def input_key(n: str) -> str:
    """An input's key in a file, e.g. ``"da"`` -> ``"da_deg"``, ``"thtl"``."""
    return f"{n}_{INPUT_USER_UNIT[n]}" if INPUT_USER_UNIT[n] else n


STATE_KEYS = {state_key(n): n for n in STATE_NAMES}
INPUT_KEYS = {input_key(n): n for n in INPUT_NAMES}
#: a state key's unit in words, for messages
UNIT_WORD = {"mps": "m/s", "deg": "deg", "dps": "deg/s", "m": "m"}


@dataclass(frozen=True)
class Fault:
    """One entry of a mission's ``faults:`` list (user units, as in the file).

    Attributes
    ----------
    index : int
        Its place in the list (``faults[index]``).
    kind : str
        ``"engine"``, ``"jam"``, ``"sensor"`` or ``"solver"``.
    at_s : float
        Mission time it happens.
    for_s : float or None
        How long it lasts; None: to the end (an engine fault always).
    announce_s : float or None
        Engine and jam: how long after ``at_s`` the controller is told.
    input : str or None
        Jam: the input name (``autopilot.states.INPUT_NAMES``, e.g. ``"da"``).
    value : float or None
        Jam: where the input is stuck (throttle 0..1, Stevens-Lewis degrees).  Sensor
        bias: the offset added, in the state key's unit (m/s, deg, deg/s, m).
    state : str or None
        Sensor: the state name (``autopilot.states.STATE_NAMES``, e.g. ``"vt"``).
    mode : str or None
        Sensor: ``"nan"``, ``"freeze"`` (the value at ``at_s``) or ``"bias"``.
    """

    index: int
    kind: str
    at_s: float
    for_s: float | None = None
    announce_s: float | None = None
    input: str | None = None
    value: float | None = None
    state: str | None = None
    mode: str | None = None

    @property
    def end_s(self) -> float:
        """When it ends (inf for one that lasts to the end)."""
        return math.inf if self.for_s is None else self.at_s + self.for_s

    @property
    def label(self) -> str:
        """Its name in ``flight.csv``'s ``fault`` column, e.g. ``jam:da_deg=3``."""
        if self.kind == "jam":
            return f"jam:{input_key(self.input)}={fmt(self.value)}"
        if self.kind == "sensor":
            what = f"bias{self.value:+g}" if self.mode == "bias" else self.mode
            return f"sensor:{state_key(self.state)}={what}"
        return self.kind

    def to_dict(self) -> dict:
        """The fault as a file would write it (user keys), for the summary."""
        out = {"at_s": self.at_s, "kind": self.kind}
        if self.input is not None:
            out["input"] = input_key(self.input)
        if self.state is not None:
            out["state"] = state_key(self.state)
        for key in ("mode", "value", "for_s", "announce_s"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        return out

    def describe(self) -> str:
        """One line for ``autopilot check``: what happens when."""
        until = "to the end" if self.for_s is None else f"for {fmt(self.for_s)} s"
        told = (f"; the controller is told {fmt(self.announce_s)} s later"
                if self.announce_s is not None else "")
        if self.kind == "engine":
            return (f"at {fmt(self.at_s)} s the engine stops for good{told} and glides "
                    f"from then on ({fmt(BEST_GLIDE_VT_MPS)} m/s, wings level, the heading "
                    "held, the altitude free)")
        if self.kind == "jam":
            unit = " deg" if INPUT_USER_UNIT[self.input] else ""
            then = f" and plans with {input_key(self.input)} fixed there"
            if self.input in ("da", "dr"):
                beta = ("sideslip free" if self.input == "da" else
                        f"sideslip within {jam_sideslip_limit_deg(self.value):.1f} deg")
                then += (f" ({beta}, bank within {fmt(JAM_BANK_LIMIT_DEG)} deg, the "
                         f"other surfaces at up to {fmt(JAM_SURFACE_RATE_DPS)} deg/s)")
            elif self.input == "de":
                then += (f" (the other surfaces at up to {fmt(JAM_SURFACE_RATE_DPS)} "
                         "deg/s)")
            return (f"at {fmt(self.at_s)} s {input_key(self.input)} jams at "
                    f"{fmt(self.value)}{unit} {until}{told}{then}")
        if self.kind == "sensor":
            what = {"nan": "reads NaN", "freeze": "freezes at its value"}.get(self.mode)
            if self.mode == "bias":
                what = f"reads {self.value:+g} {UNIT_WORD[STATE_USER_UNIT[self.state]]} off"
            return (f"at {fmt(self.at_s)} s the {state_key(self.state)} sensor {what} "
                    f"{until} (not announced)")
        return f"at {fmt(self.at_s)} s every QP of the controller fails {until}"


# ---------------------------------------------------------------------------------
# Sensors
# ---------------------------------------------------------------------------------

class SensorFaults:
    """What faulty sensors make of the true state (the plant's ``measure``).

    Modes per state: ``nan`` (no reading), ``freeze`` (stuck at the value it had when
    the fault started) and ``bias`` (the truth plus an offset).  Pure arithmetic on
    the 12-state vector; the plant owns one.
    """

    def __init__(self):
        self._faults: dict[int, tuple[str, float]] = {}

    def set(self, i: int, mode: str, value: float | None = None, x_now=None) -> None:
        """Fail the sensor of state ``i``.

        Parameters
        ----------
        i : int
            State index (``autopilot.states``).
        mode : str
            ``"nan"``, ``"freeze"`` or ``"bias"``.
        value : float, optional
            The bias in state units (SI, radians).
        x_now : (12,) array, optional
            The true state now: where a frozen sensor stays.
        """
        if mode == "nan":
            self._faults[int(i)] = ("nan", math.nan)
        elif mode == "freeze":
            self._faults[int(i)] = ("freeze", float(np.asarray(x_now, dtype=float)[i]))
        elif mode == "bias":
            self._faults[int(i)] = ("bias", float(value))
        else:
            raise ValueError(f"sensor mode {mode!r}: allowed {', '.join(SENSOR_MODES)}")

    def clear(self, i: int | None = None) -> None:
        """Repair the sensor of state ``i`` (all of them when None)."""
        if i is None:
            self._faults.clear()
        else:
            self._faults.pop(int(i), None)

    def active(self) -> dict:
        """State index -> (mode, value) of every failed sensor."""
        return dict(self._faults)

    def read(self, x) -> np.ndarray:
        """The reading of the true state ``x`` (a copy; x is not changed)."""
        out = np.array(x, dtype=float).reshape(NX)
        for i, (mode, value) in self._faults.items():
            if mode == "bias":
                out[i] += value
                if i == PSI:
                    out[i] = wrap_2pi(out[i])
            else:
                out[i] = value
        return out


# ---------------------------------------------------------------------------------
# The glide
# ---------------------------------------------------------------------------------

def glide_target(leg, settings, psi_rad: float, vt_mps: float = BEST_GLIDE_VT_MPS):
    """The target a leg is flown on once an engine failure has been announced.

    Airspeed at the c172p's best glide, wings level, the heading held, no sideslip;
    the altitude free (no weight).  Weights and typical deviations are the
    controller's defaults (``autopilot.mpc.settings.DEFAULT_Q``); the leg's own
    bounds and R stay in force, and so does the default bank limit.

    Parameters
    ----------
    leg : autopilot.mission.Leg
        The leg in force.
    settings : autopilot.mpc.MPCSettings
    psi_rad : float
        The heading to hold (the heading when the failure was announced).
    vt_mps : float
        The airspeed to hold.

    Returns
    -------
    autopilot.mpc.Target
    """
    from autopilot.mpc.settings import DEFAULT_Q
    from autopilot.sequencer import make_target

    sp = {"vt": float(vt_mps), "beta": 0.0, "phi": 0.0, "psi": float(wrap_2pi(psi_rad))}
    glide = dataclasses.replace(leg, name=f"{leg.name} (glide)", setpoints=sp,
                                psi_relative_rad=None, q={n: DEFAULT_Q[n] for n in sp},
                                typical={})
    x_sp = np.zeros(NX)
    for n, v in sp.items():
        x_sp[STATE_INDEX[n]] = v
    return make_target(glide, x_sp, settings)


#: the surfaces' rate bound once a surface has jammed, deg/s (the paper's is 2): the
#: free surfaces must take over the stuck one's job at once.  The c172p's FCS has no
#: rate limit (docs/jsbsim-c172p.md, "Loading, engine failure, glide").  The aileron
#: jam of missions/faults/aileron-jam.yaml asks about -9 deg of rudder (python
#: tools/jam_trim.py), ~5 s at 2 deg/s, while it rolls the aircraft at up to 13 deg/s;
#: without the jam reactions it banked to 37 deg and spiralled into the ground
#: (python tools/fault_figures.py --no-jam-reactions)
JAM_SURFACE_RATE_DPS = 20.0
#: the bank limit once the aileron or the rudder has jammed, deg: shallow turns, for
#: the roll and sideslip the free surfaces have left.  With the rudder stuck at +5 deg
#: the sideslip of a steady right turn grows with the bank (model trim,
#: python tools/jam_trim.py: 5.2 deg straight, 5.6 at 12 deg of bank, 6.2 at 25 deg)
JAM_BANK_LIMIT_DEG = 15.0
#: the sideslip a stuck rudder sets in straight level flight, per degree of rudder:
#: 2.07 deg at +2, 5.2 at +5, 10.8 at +10 (model trims at 45 m/s, python
#: tools/jam_trim.py; both moments scale with the dynamic pressure, so the ratio
#: hardly changes with airspeed)
JAM_SIDESLIP_PER_RUDDER_DEG = 1.04
#: the sideslip bound after a rudder jam: the jam's own sideslip plus this margin, and
#: never below the minimum, deg.  Without a bound the sideslip was free and peaked at
#: 6.4..6.7 deg in missions/faults/rudder-jam.yaml (+5 deg; the turn against the jam
#: adds ~0.6 deg, the roll into it more); held as a soft bound at 5.2 + 0.5 deg it
#: peaks at 5.74 and the turn takes the bank that keeps it (42.5 s for the 90 deg,
#: python tools/fault_figures.py)
JAM_SIDESLIP_MARGIN_DEG = 0.5
JAM_SIDESLIP_MIN_DEG = 3.0


def jam_sideslip_limit_deg(rudder_deg: float) -> float:
    """The sideslip bound after the rudder jammed at ``rudder_deg`` (S-L degrees)."""
    return max(JAM_SIDESLIP_MIN_DEG,
               JAM_SIDESLIP_PER_RUDDER_DEG * abs(rudder_deg) + JAM_SIDESLIP_MARGIN_DEG)


def jam_target(target, jammed, settings):
    """A target adapted to jammed inputs (the controller fixes them in its plan).

    With the aileron or the rudder stuck the sideslip is no longer the leg's to hold:
    a stuck aileron leaves the rudder's sideslip (the dihedral effect) as the roll
    control, a stuck rudder sets the sideslip itself; its weight goes to 0, and the
    bank is limited to :data:`JAM_BANK_LIMIT_DEG` (never more than the leg's limit).
    A stuck rudder's sideslip gets a soft bound (:func:`jam_sideslip_limit_deg`),
    which the controller holds with the bank and the turn rate.  After any surface
    jam the free surfaces get :data:`JAM_SURFACE_RATE_DPS` as their rate bound (never
    less than the leg's).

    Parameters
    ----------
    target : autopilot.mpc.Target
        The leg's (or the glide's) target.
    jammed : dict of str to float
        The jammed inputs as announced: name (``autopilot.states.INPUT_NAMES``) to the
        value it is stuck at.
    settings : autopilot.mpc.MPCSettings
        The bounds of a target without its own.

    Returns
    -------
    autopilot.mpc.Target
    """
    surfaces = {"de", "da", "dr"}
    if not set(jammed) & surfaces:
        return target
    pick = lambda own, default: np.array(default if own is None else own, dtype=float)  # noqa: E731
    kw = {"udot_min": pick(target.udot_min, settings.udot_min),
          "udot_max": pick(target.udot_max, settings.udot_max)}
    for j, n in enumerate(INPUT_NAMES):
        if n in surfaces and n not in jammed:
            kw["udot_min"][j] = min(kw["udot_min"][j], -JAM_SURFACE_RATE_DPS)
            kw["udot_max"][j] = max(kw["udot_max"][j], JAM_SURFACE_RATE_DPS)
    if set(jammed) & {"da", "dr"}:
        q = np.array(target.q, dtype=float)
        q[STATE_INDEX["beta"]] = 0.0
        if np.any(q > 0):
            kw["q"] = q
        i, lim = STATE_INDEX["phi"], math.radians(JAM_BANK_LIMIT_DEG)
        kw["x_min"] = pick(target.x_min, settings.x_min)
        kw["x_max"] = pick(target.x_max, settings.x_max)
        kw["x_min"][i], kw["x_max"][i] = max(kw["x_min"][i], -lim), min(kw["x_max"][i], lim)
    if "dr" in jammed:
        i, lim = STATE_INDEX["beta"], math.radians(jam_sideslip_limit_deg(jammed["dr"]))
        kw["x_min"][i], kw["x_max"][i] = max(kw["x_min"][i], -lim), min(kw["x_max"][i], lim)
    return dataclasses.replace(target, **kw)


# ---------------------------------------------------------------------------------
# In flight
# ---------------------------------------------------------------------------------

class FaultSchedule:
    """Applies a mission's faults in flight; the events it records go to the summary.

    Call :meth:`update` once per control step before the controller's step (it may
    change the plant and tell the controller), :meth:`target` for the target to fly,
    and :meth:`observe` after the step (the estimator's flags).

    Parameters
    ----------
    faults : sequence of Fault
    settings : autopilot.mpc.MPCSettings
        The mission's controller settings: the control period (fault times are
        rounded to whole steps of it) and the glide target's bounds and defaults.
    glide_vt_mps : float
        The airspeed of the glide after an announced engine failure.

    Attributes
    ----------
    events : list of dict
        ``t_s``, ``kind`` (``start``, ``end``, ``announce``, ``target``,
        ``estimator``), ``fault`` (index in the list, or None), ``what`` and, where
        the controller reacted, ``reaction``.
    glide : dict or None
        Once an engine failure is announced: ``from_s``, ``vt_mps``, ``psi_deg``.
    """

    def __init__(self, faults, settings, glide_vt_mps: float = BEST_GLIDE_VT_MPS):
        self.faults = tuple(faults)
        self.settings = settings
        self.dt_s = float(settings.dt_s)
        self.glide_vt_mps = float(glide_vt_mps)
        self.events: list[dict] = []
        self.glide: dict | None = None
        self._active: dict[int, Fault] = {}
        self._targets: dict[tuple, object] = {}
        self._told_jams: dict[str, float] = {}  # jams the controller was told of: value
        self._episodes: dict[str, dict] = {}
        # (step, order, action, fault): ends before starts before announcements, so a
        # fault that follows another of the same input at once is applied after it ends
        actions = []
        for f in self.faults:
            k0 = self._step(f.at_s)  # durations in whole steps from the applied step
            actions.append((k0, 1, "start", f))
            k1 = None
            if f.for_s is not None:
                k1 = k0 + max(1, self._step(f.for_s))
                actions.append((k1, 0, "end", f))
            if f.announce_s is not None:
                delay = self._step(f.announce_s)
                actions.append((k0 + delay, 2, "announce", f))
                if k1 is not None:  # the end is detected with the same delay
                    actions.append((k1 + delay, 2, "unannounce", f))
        self._actions = sorted(actions, key=lambda a: (a[0], a[1], a[3].index))

    def _step(self, t_s: float) -> int:
        """Whole control steps in ``t_s`` (halves up: 0.25 s is one step of 0.5 s)."""
        return int(math.floor(t_s / self.dt_s + 0.5 + 1e-9))

    # -- each step ----------------------------------------------------------------
    def update(self, t_s: float, plant, controller, x_true) -> None:
        """Apply what is due at ``t_s``: faults start or end, the controller is told.

        Parameters
        ----------
        t_s : float
            Mission time of this control step.
        plant : C172Plant
        controller : object
            Told through ``announce`` and ``solver_failing`` where it has them.
        x_true : (12,) array
            The true state now (the glide holds its heading at the announcement).
        """
        k = self._step(t_s)
        while self._actions and self._actions[0][0] <= k:
            _, _, action, f = self._actions.pop(0)
            getattr(self, f"_{action}")(round(float(t_s), 6), f, plant, controller, x_true)

    def _event(self, t_s, kind_, f, what, reaction=None):
        ev = {"t_s": t_s, "kind": kind_, "fault": None if f is None else f.index,
              "what": what}
        if reaction is not None:
            ev["reaction"] = reaction
        k = len(self.events)  # in time order (an episode's end is known a step late)
        while k and self.events[k - 1]["t_s"] > t_s:
            k -= 1
        self.events.insert(k, ev)

    def _start(self, t_s, f: Fault, plant, controller, x_true):
        reaction = None
        if f.kind == "engine":
            plant.fail_engine()
        elif f.kind == "jam":
            plant.jam(INPUT_NAMES.index(f.input), f.value)
        elif f.kind == "sensor":
            i = STATE_INDEX[f.state]
            bias = None if f.value is None else float(from_user_units(f.state, f.value))
            plant.fail_sensor(i, f.mode, bias)
        else:
            reaction = self._solver(controller, True)
        self._active[f.index] = f
        self._event(t_s, "start", f, f.describe(), reaction)

    def _end(self, t_s, f: Fault, plant, controller, x_true):
        reaction = None
        if f.kind == "jam":
            plant.unjam(INPUT_NAMES.index(f.input))
        elif f.kind == "sensor":
            plant.repair_sensor(STATE_INDEX[f.state])
        elif f.kind == "solver":
            reaction = self._solver(controller, False)
        self._active.pop(f.index, None)
        self._event(t_s, "end", f, f"{f.label} ends", reaction)

    def _solver(self, controller, failing: bool) -> str:
        if not hasattr(controller, "solver_failing"):
            return "the controller solves no QP: nothing to fail"
        controller.solver_failing = failing
        return ("every step is a flagged fallback" if failing else
                "the controller solves its QPs again")

    def _announce(self, t_s, f: Fault, plant, controller, x_true):
        announce = getattr(controller, "announce", None)
        if announce is None:
            self._event(t_s, "announce", f, f"{f.label} detected",
                        "not told: the controller has no announce; it flies on as before")
            return
        if f.kind == "engine":
            reaction = announce("engine")
        else:
            reaction = announce("jam", INPUT_NAMES.index(f.input), f.value)
            if f.input != "thtl":
                self._told_jams[f.input] = float(f.value)
                if f.input == "da":
                    reaction += f"; sideslip free, bank within {JAM_BANK_LIMIT_DEG:g} deg"
                elif f.input == "dr":
                    reaction += (f"; sideslip within {jam_sideslip_limit_deg(f.value):.1f} "
                                 f"deg, bank within {JAM_BANK_LIMIT_DEG:g} deg")
                reaction += f"; the free surfaces' rate bound {JAM_SURFACE_RATE_DPS:g} deg/s"
        self._event(t_s, "announce", f, f"{f.label} announced to the controller", reaction)
        if f.kind == "engine":
            psi = float(x_true[PSI])
            self.glide = {"from_s": t_s, "vt_mps": self.glide_vt_mps,
                          "psi_deg": math.degrees(psi), "_psi_rad": psi}
            self._event(t_s, "target", f, f"every leg from now on: glide at "
                        f"{self.glide_vt_mps:g} m/s, wings level, heading "
                        f"{math.degrees(psi):.1f} deg held, altitude free")

    def _unannounce(self, t_s, f: Fault, plant, controller, x_true):
        announce = getattr(controller, "announce", None)
        if announce is None:
            return
        reaction = announce("unjam", INPUT_NAMES.index(f.input))
        self._told_jams.pop(f.input, None)
        self._event(t_s, "announce", f, f"{f.label} over, announced to the controller",
                    reaction)

    def target(self, active):
        """The target to fly now: the leg's, or its glide target after an announced
        engine failure, adapted to the announced jams (:func:`jam_target`).

        Parameters
        ----------
        active : autopilot.sequencer.ActiveLeg
        """
        if self.glide is None and not self._told_jams:
            return active.target
        key = (active.index, self.glide is not None, frozenset(self._told_jams.items()))
        t = self._targets.get(key)
        if t is None:
            t = active.target
            if self.glide is not None:
                t = glide_target(active.leg, self.settings, self.glide["_psi_rad"],
                                 self.glide_vt_mps)
            t = jam_target(t, dict(self._told_jams), self.settings)
            self._targets[key] = t
        return t

    def label(self) -> str:
        """The ``fault`` column now: the active faults' labels, ``;``-separated."""
        return ";".join(f.label for f in self._active.values())

    @property
    def jammed(self) -> bool:
        """Whether a jam is active in the plant now."""
        return any(f.kind == "jam" for f in self._active.values())

    @property
    def solver_failing(self) -> bool:
        """Whether an injected solver fault is active now."""
        return any(f.kind == "solver" for f in self._active.values())

    def observe(self, t_s: float, diag) -> str:
        """Record the estimator's flags of this step; the ``sensor`` column's text.

        An episode of a state starts at its first flagged step and ends at the last
        one before a step without a flag; both are events.
        """
        t_s = round(float(t_s), 6)
        flags = dict(getattr(diag, "sensor_flags", None) or {})
        for name, why in flags.items():
            ep = self._episodes.get(name)
            if ep is None:
                self._episodes[name] = {"first_s": t_s, "last_s": t_s, "steps": 1,
                                        "why": [why]}
                self._event(t_s, "estimator", None, f"{name}: {why}; flown on the model's "
                            "prediction")
            else:
                ep["last_s"], ep["steps"] = t_s, ep["steps"] + 1
                if why not in ep["why"]:
                    ep["why"].append(why)
        for name in [n for n in self._episodes if n not in flags]:
            self._close(name)
        return ";".join(f"{n}:{w}" for n, w in flags.items())

    def _close(self, name: str) -> None:
        ep = self._episodes.pop(name)
        self._event(ep["last_s"], "estimator", None,
                    f"{name}: last flagged step ({'/'.join(ep['why'])}; {ep['steps']} steps "
                    f"from {fmt(ep['first_s'])} s); the measurement is used again after it")

    def finish(self) -> None:
        """Close the estimator's open episodes at the end of the flight."""
        for name in list(self._episodes):
            self._close(name)

    def report(self) -> dict:
        """The summary's fault blocks: ``faults``, ``events``, ``glide``."""
        glide = None if self.glide is None else {
            k: v for k, v in self.glide.items() if not k.startswith("_")}
        return {"faults": [f.to_dict() for f in self.faults], "events": self.events,
                "glide": glide}
