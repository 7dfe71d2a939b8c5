"""Faults in flight: a mission's ``faults:`` list, published as typed commands.

The mission file lists faults (:mod:`autopilot.mission.faultfile`), each with its
command (``autopilot.core.contracts``: an ``EngineFailure``, ``InputJam``,
``SensorFailure`` or ``SolverFailure``).  :class:`FaultSchedule` only decides when a
command is due and publishes it, as PX4's failure injection messages are published:
each stage subscribes to the kinds it handles (its ``fault_kinds``) and applies the
command itself (its ``apply_fault``) (docs/faults.md, "The command path"):

* the plant an engine failure (:class:`autopilot.plant.JSBSimPlant`);
* the actuator stage a jam (:class:`autopilot.flight.stages.Actuators`);
* the sensor stage a sensor fault (:mod:`autopilot.flight.sensing`: with ideal
  sensors the reading of the state it measures fails at once; real sensors apply
  their faults to their samples at the samples' own times and subscribe to nothing);
* the guard around the controller a solver fault, and the announcements of engine
  and jam faults to a controller that takes them
  (:class:`autopilot.flight.stages.GuardedController`);
* the sequencer those announcements too, when the controller is told: its target
  is the reaction (a glide, a jam-adapted target: :mod:`autopilot.mission.targets`).

A fault starts at ``at_s`` and ends at ``at_s + for_s`` (both rounded to whole control
steps).  Engine and jam faults are announced ``announce_s`` later (a detection delay).
Sensor faults are never announced: the estimator has to notice them (with real
sensors the EKF, :mod:`autopilot.estimation`; with ideal ones the controller's checks,
:mod:`autopilot.estimation.checks`); :class:`FlagEpisodes` records the first and
last step of each episode either flags.  Every start, end, announcement and reaction
is an event (:class:`autopilot.core.events.Events`), written from the stages'
reactions (``autopilot.core.contracts.FaultReaction``).
"""

from __future__ import annotations

import math

from autopilot.core.contracts import FaultKind, FaultPhase
from autopilot.core.events import Events
from autopilot.core.yamldoc import fmt
from autopilot.mission.faultfile import Fault

#: the announcement's event when no stage takes it (a controller that is not told)
NOT_TOLD = "not told: the controller has no announce; it flies on as before"


class FaultSchedule:
    """Publishes a mission's fault commands to the stages subscribed to their kinds.

    Parameters
    ----------
    faults : sequence of Fault
    dt_s : float
        The control period: fault times are rounded to whole steps of it.
    events : Events
        Where the starts, ends, announcements and reactions are recorded.
    limits : autopilot.core.bounds.AircraftLimits, optional
        The aircraft's, for the start events' text (the glide's speed).
    """

    def __init__(self, faults, dt_s: float, events: Events, limits=None):
        self.faults = tuple(faults)
        self.dt_s = float(dt_s)
        self.events = events
        self.limits = limits
        self._active: dict[int, Fault] = {}
        self._subscribers: dict[FaultKind, list] = {k: [] for k in FaultKind}
        # (step, order, phase, fault): ends before starts before announcements, so a
        # fault that follows another of the same input at once is applied after it ends
        due = []
        for f in self.faults:
            k0 = self._step(f.at_s)  # durations in whole steps from the applied step
            due.append((k0, 1, FaultPhase.START, f))
            k1 = None
            if f.for_s is not None:
                k1 = k0 + max(1, self._step(f.for_s))
                due.append((k1, 0, FaultPhase.END, f))
            if f.announce_s is not None:
                delay = self._step(f.announce_s)
                due.append((k0 + delay, 2, FaultPhase.ANNOUNCE, f))
                if k1 is not None:  # the end is detected with the same delay
                    due.append((k1 + delay, 2, FaultPhase.UNANNOUNCE, f))
        self._due = sorted(due, key=lambda a: (a[0], a[1], a[3].index))

    def _step(self, t_s: float) -> int:
        """Whole control steps in ``t_s`` (halves up: 0.25 s is one step of 0.5 s)."""
        return int(math.floor(t_s / self.dt_s + 0.5 + 1e-9))

    def subscribe(self, stage) -> None:
        """Publish every command of the kinds ``stage.fault_kinds`` to ``stage``.

        Parameters
        ----------
        stage : object
            ``fault_kinds`` (a set of :class:`FaultKind`) and ``apply_fault(cmd,
            phase, t_s) -> FaultReaction | None``.  Stages get a command in the order
            they subscribed.
        """
        for kind in stage.fault_kinds:
            self._subscribers[FaultKind(kind)].append(stage)

    def subscribers(self, kind: FaultKind) -> tuple:
        """The stages a command of ``kind`` is published to, in order."""
        return tuple(self._subscribers[FaultKind(kind)])

    def active(self, kind: FaultKind) -> bool:
        """Whether a fault of ``kind`` acts now (started and not ended)."""
        return any(f.kind is FaultKind(kind) for f in self._active.values())

    # -- each step ----------------------------------------------------------------
    def update(self, t_s: float) -> None:
        """Publish what is due at ``t_s``: faults start or end, announcements are made.

        Parameters
        ----------
        t_s : float
            Mission time of this control step.
        """
        k = self._step(t_s)
        while self._due and self._due[0][0] <= k:
            _, _, phase, f = self._due.pop(0)
            self._publish(round(float(t_s), 6), phase, f)

    def _publish(self, t_s: float, phase: FaultPhase, f: Fault) -> None:
        """Hand ``f``'s command to its kind's subscribers; their reactions as events."""
        reactions = [r for stage in self._subscribers[f.kind]
                     if (r := stage.apply_fault(f.command, phase, t_s)) is not None]
        text = "".join(r.text for r in reactions) or None
        if phase is FaultPhase.START:
            self._active[f.index] = f
            self.events.add(t_s, "start", f.index, f.describe(self.limits), text)
        elif phase is FaultPhase.END:
            self._active.pop(f.index, None)
            self.events.add(t_s, "end", f.index, f"{f.label} ends", text)
        elif not reactions:   # an announcement no stage takes
            if phase is FaultPhase.ANNOUNCE:
                self.events.add(t_s, "announce", f.index, f"{f.label} detected", NOT_TOLD)
        else:
            over = " over," if phase is FaultPhase.UNANNOUNCE else ""
            self.events.add(t_s, "announce", f.index,
                            f"{f.label}{over} announced to the controller", text)
        for r in reactions:
            if r.target is not None:
                self.events.add(t_s, "target", f.index, r.target)

    def label(self) -> str:
        """The ``fault`` column now: the active faults' labels, ``;``-separated."""
        return ";".join(f.label for f in self._active.values())

    def report(self) -> dict:
        """The summary's ``faults`` block: the list as the file gave it."""
        return {"faults": [f.to_dict() for f in self.faults]}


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
