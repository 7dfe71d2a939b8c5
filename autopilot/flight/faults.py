"""Faults in flight: a mission's ``faults:`` list, each acting where it lives.

The mission file lists faults (:mod:`autopilot.mission.faultfile`); in flight
:class:`FaultSchedule` is called once per control step and hands each to the stage it
belongs to (docs/design.md, "The flight pipeline"):

* an engine failure to the plant (``fail_engine``);
* a jam to the actuator stage (:class:`autopilot.flight.stages.Actuators`);
* a sensor fault to the sensor stage (:mod:`autopilot.flight.sensing`: with ideal
  sensors the reading of the state it measures fails at once; real sensors apply it
  to their samples at the samples' own times);
* a solver fault to the guard around the controller
  (:class:`autopilot.flight.stages.GuardedController`).

A fault starts at ``at_s`` and ends at ``at_s + for_s`` (both rounded to whole control
steps).  Engine and jam faults are announced ``announce_s`` later (a detection delay):
the controller is told (``announce``: its model or its plan changes) and so is the
sequencer, whose target is the reaction (a glide, a jam-adapted target:
:mod:`autopilot.mission.targets`).  Sensor faults are never announced: the estimator
has to notice them (with real sensors the EKF, :mod:`autopilot.estimation`; with ideal
ones the controller's checks, :mod:`autopilot.control.mpc.estimator`); :class:`FlagEpisodes`
records the first and last step of each episode either flags.  Every start, end,
announcement and reaction is an event (:class:`autopilot.core.events.Events`).
"""

from __future__ import annotations

import math

from autopilot.core.events import Events
from autopilot.core.states import INPUT_NAMES
from autopilot.core.yamldoc import fmt
from autopilot.mission.faultfile import Fault
from autopilot.mission.targets import (
    JAM_BANK_LIMIT_DEG,
    JAM_SURFACE_RATE_DPS,
    jam_sideslip_limit_deg,
)


class FaultSchedule:
    """Applies a mission's faults to the stages of a flight, on schedule.

    Parameters
    ----------
    faults : sequence of Fault
    dt_s : float
        The control period: fault times are rounded to whole steps of it.
    events : Events
        Where the starts, ends, announcements and reactions are recorded.
    """

    def __init__(self, faults, dt_s: float, events: Events):
        self.faults = tuple(faults)
        self.dt_s = float(dt_s)
        self.events = events
        self._active: dict[int, Fault] = {}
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
    def update(self, t_s: float, flight) -> None:
        """Apply what is due at ``t_s``: faults start or end, announcements are made.

        Parameters
        ----------
        t_s : float
            Mission time of this control step.
        flight : autopilot.flight.loop.Flight
            Its stages: ``plant``, ``sensors``, ``actuators``, ``controller`` (the
            guard), ``sequencer``; and ``truth``, the true state now.
        """
        k = self._step(t_s)
        apply = {"start": self._start, "end": self._end, "announce": self._announce,
                 "unannounce": self._unannounce}
        while self._actions and self._actions[0][0] <= k:
            _, _, action, f = self._actions.pop(0)
            apply[action](round(float(t_s), 6), f, flight)

    def _start(self, t_s, f: Fault, flight):
        reaction = None
        if f.kind == "engine":
            flight.plant.fail_engine()
        elif f.kind == "jam":
            flight.actuators.jam(INPUT_NAMES.index(f.input), f.value)
        elif f.kind == "sensor":
            flight.fail_sensor(f)
        else:
            reaction = self._solver(flight.controller, True)
        self._active[f.index] = f
        self.events.add(t_s, "start", f.index, f.describe(flight.mission.limits), reaction)

    def _end(self, t_s, f: Fault, flight):
        reaction = None
        if f.kind == "jam":
            flight.actuators.unjam(INPUT_NAMES.index(f.input))
        elif f.kind == "sensor":
            flight.repair_sensor(f)
        elif f.kind == "solver":
            reaction = self._solver(flight.controller, False)
        self._active.pop(f.index, None)
        self.events.add(t_s, "end", f.index, f"{f.label} ends", reaction)

    @staticmethod
    def _solver(guard, failing: bool) -> str:
        if not guard.can_fail:
            return "the controller solves no QP: nothing to fail"
        guard.failing = failing
        return ("every step is a flagged fallback" if failing else
                "the controller solves its QPs again")

    def _announce(self, t_s, f: Fault, flight):
        controller = flight.controller.controller
        if f.kind == "engine":
            reaction = controller.announce("engine")
        else:
            reaction = controller.announce("jam", INPUT_NAMES.index(f.input), f.value)
        if reaction is None:    # a controller that is not told of faults
            self.events.add(t_s, "announce", f.index, f"{f.label} detected",
                            "not told: the controller has no announce; it flies on as "
                            "before")
            return
        if f.kind != "engine" and f.input != "thtl":
            flight.sequencer.jammed(f.input, f.value)
            reaction += _jam_reaction(f)
        self.events.add(t_s, "announce", f.index, f"{f.label} announced to the controller",
                        reaction)
        if f.kind == "engine":
            what = flight.sequencer.engine_failed(t_s, flight.heading_estimate_rad)
            self.events.add(t_s, "target", f.index, what)

    def _unannounce(self, t_s, f: Fault, flight):
        reaction = flight.controller.controller.announce("unjam", INPUT_NAMES.index(f.input))
        if reaction is None:
            return
        flight.sequencer.jammed(f.input, None)
        self.events.add(t_s, "announce", f.index,
                        f"{f.label} over, announced to the controller", reaction)

    def label(self) -> str:
        """The ``fault`` column now: the active faults' labels, ``;``-separated."""
        return ";".join(f.label for f in self._active.values())

    def report(self) -> dict:
        """The summary's ``faults`` block: the list as the file gave it."""
        return {"faults": [f.to_dict() for f in self.faults]}


def _jam_reaction(f: Fault) -> str:
    """What the target does about a jammed surface, for the announcement's event."""
    text = ""
    if f.input == "da":
        text += f"; sideslip free, bank within {JAM_BANK_LIMIT_DEG:g} deg"
    elif f.input == "dr":
        text += (f"; sideslip within {jam_sideslip_limit_deg(f.value):.1f} "
                 f"deg, bank within {JAM_BANK_LIMIT_DEG:g} deg")
    return text + f"; the free surfaces' rate bound {JAM_SURFACE_RATE_DPS:g} deg/s"


#: what a flag of each source means, for its event
_FLAG_MEANS = {"controller": "flown on the model's prediction",
               "ekf": "not fused by the estimator"}


class FlagEpisodes:
    """Episodes of the sensor flags, as events: the controller's checks of its state
    (``vt:nan``) and the estimator's of its sensors (``pitot:frozen``, ``gps:lost``).

    An episode of a name starts at its first flagged step and ends at the last one
    before a step without a flag; both are events.

    Parameters
    ----------
    events : Events
    """

    def __init__(self, events: Events):
        self.events = events
        self._episodes: dict[str, dict] = {}

    def observe(self, t_s: float, diag, sensors: dict | None = None) -> str:
        """Record this step's flags; the ``sensor`` column's text.

        Parameters
        ----------
        t_s : float
        diag : StepDiagnostics
            Its ``sensor_flags``: the states the controller did not take as measured.
        sensors : dict, optional
            The estimator's flags: sensor -> ``nan``, ``frozen``, ``inconsistent``,
            ``lost`` (``Estimate.flags``).

        Returns
        -------
        str
            ``name:why`` pairs, ``;``-separated (empty without flags): the estimator's
            first, then the controller's.
        """
        t_s = round(float(t_s), 6)
        source = {name: "ekf" for name in (sensors or {})}
        flags = dict(sensors or {})
        for name, why in (diag.sensor_flags or {}).items():
            flags[name], source[name] = why, "controller"
        for name, why in flags.items():
            ep = self._episodes.get(name)
            if ep is None:
                self._episodes[name] = {"first_s": t_s, "last_s": t_s, "steps": 1,
                                        "why": [why]}
                self.events.add(t_s, "estimator", None,
                                f"{name}: {why}; {_FLAG_MEANS[source[name]]}")
            else:
                ep["last_s"], ep["steps"] = t_s, ep["steps"] + 1
                if why not in ep["why"]:
                    ep["why"].append(why)
        for name in [n for n in self._episodes if n not in flags]:
            self._close(name)
        return ";".join(f"{n}:{w}" for n, w in flags.items())

    def _close(self, name: str) -> None:
        ep = self._episodes.pop(name)
        self.events.add(ep["last_s"], "estimator", None,
                        f"{name}: last flagged step ({'/'.join(ep['why'])}; {ep['steps']} "
                        f"steps from {fmt(ep['first_s'])} s); the measurement is used "
                        "again after it")

    def finish(self) -> None:
        """Close the open episodes at the end of the flight."""
        for name in list(self._episodes):
            self._close(name)
