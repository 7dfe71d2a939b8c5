"""The closed loop of one mission run (DESIGN.md, "The flow").

::

    x = plant.reset(initial condition)            (trimmed)
    every dT:  x = plant.state()
               leg = sequencer.update(t, x)        (None: mission over)
               u, diag = controller.step(x, u_prev, leg.target)
               plant.apply(u); log.record(t, x, u, ...); plant.advance(dT)
                                                   (paced to wall time with --realtime)

The controller is injected: anything with ``step(x, u_prev, target) -> (u, diag)``
flies (:func:`make_controller` builds the project's INL-MPC). The plant never knows
what controls it; the controller never touches JSBSim.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from autopilot.errors import AutopilotError, PlantHealthError
from autopilot.faults import FaultSchedule
from autopilot.flightlog import FlightLog, setpoint_row
from autopilot.mission import Mission, Sequencer
from autopilot.mpc.settings import MPCSettings
from autopilot.pacing import Pacer

#: exit codes of ``autopilot fly`` (missions issue)
EXIT_OK, EXIT_USER_ERROR, EXIT_PLANT_HEALTH, EXIT_INTERRUPTED = 0, 2, 3, 130


def make_controller(settings: MPCSettings):
    """The project's controller: INL-MPC on the Stevens-Lewis c172 model.

    Parameters
    ----------
    settings : MPCSettings

    Returns
    -------
    autopilot.mpc.INLMPC
    """
    from autopilot.model import C172Model
    from autopilot.mpc import INLMPC

    return INLMPC(C172Model(), settings)


def make_plant(run_dir=None):
    """The project's plant: JSBSim's stock c172p (:class:`autopilot.plant.C172Plant`)."""
    from autopilot.plant import C172Plant

    return C172Plant(run_dir=run_dir)


@dataclass
class FlightResult:
    """How a flight ended.

    Attributes
    ----------
    status : str
        ``"complete"``, ``"plant_health"`` (the log is kept) or ``"interrupted"``.
    reason : str
        Why it ended early; empty when complete.
    out_dir : Path
    summary : dict
        The final ``summary.json``.
    wall_s : float
        Wall time of the whole loop.
    """

    status: str
    reason: str
    out_dir: Path
    summary: dict = field(default_factory=dict)
    wall_s: float = 0.0

    @property
    def exit_code(self) -> int:
        """0 complete, 3 plant-health end, 130 interrupted."""
        return {"complete": EXIT_OK, "plant_health": EXIT_PLANT_HEALTH}.get(
            self.status, EXIT_INTERRUPTED)


def _fault_schedule(mission: Mission, plant) -> FaultSchedule:
    """The mission's :class:`FaultSchedule`, checked against the plant: a jam needs a
    plant whose surfaces follow the controller's commands.  Without faults it still
    records the estimator's flags."""
    jams = [f.index for f in mission.faults if f.kind == "jam"]
    if jams and not getattr(plant, "can_jam", True):
        raise AutopilotError(f"{mission.path}: faults[{jams[0]}]: a jam needs a plant whose "
                             f"surfaces the controller commands, and "
                             f"{type(plant).__name__}'s are its own autopilot's; allowed: "
                             "a jam with inl-mpc, lmpc or pid")
    return FaultSchedule(mission.faults, mission.settings)


def _glide(faults) -> dict:
    """The summary's ``glide`` entry: which target flew after an engine failure."""
    return {"glide": faults.report()["glide"]}


def fly(mission: Mission, out_dir, *, controller=None, plant=None, plots: bool = True,
        progress=None, plant_log: bool = False, flightgear: tuple | None = None,
        extra: dict | None = None, stop_after_s: float | None = None,
        realtime: float | None = None) -> FlightResult:
    """Fly a mission headless and leave ``flight.csv``, ``summary.json`` and plots.

    Parameters
    ----------
    mission : Mission
        A validated mission (:func:`autopilot.mission.load_mission`).
    out_dir : str or Path
        Run directory; created.
    controller : object, optional
        ``step(x, u_prev, target) -> (u, diag)``; default :func:`make_controller`.
    plant : object, optional
        A ``C172Plant``-like plant; default :func:`make_plant`.
    plots : bool
        Draw the plots into ``out_dir/plots`` at the end.
    progress : callable, optional
        Called as ``progress(t_s, total_s, leg_index, leg_name)`` every step.
    plant_log : bool
        Also write JSBSim's own CSV at full rate to ``out_dir/plant.csv``.
    flightgear : (str, int), optional
        Stream the flight to FlightGear at (host, port) over UDP.
    extra : dict, optional
        Added to the summary's top level.
    stop_after_s : float, optional
        End the flight (as interrupted) after this much mission time; for tests and
        quick looks.
    realtime : float, optional
        Pace the loop to this many times real time (:class:`autopilot.pacing.Pacer`;
        the flight is the same, only slower); None runs as fast as it can.

    Returns
    -------
    FlightResult

    Raises
    ------
    KeyboardInterrupt
        Re-raised after the log and an incomplete summary are written.
    """
    pacer = Pacer(realtime)  # a bad factor is refused before anything is written
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    settings = mission.settings
    if controller is None:
        controller = make_controller(settings)
    if plant is None:
        plant = make_plant(run_dir=out_dir / ".jsbsim")
    if plant_log:
        plant.enable_csv_log(out_dir / "plant.csv")
    if flightgear is not None:
        plant.enable_flightgear(flightgear[0], int(flightgear[1]))

    faults = _fault_schedule(mission, plant)
    x = plant.reset(**mission.plant_kwargs())
    u = np.asarray(plant.trim_controls(), dtype=float)
    info = {"trim_controls": u.tolist(), **(extra or {})}
    info.update(faults.report())  # the same lists, filled in as the flight goes
    log = FlightLog(out_dir, mission, extra=info)
    seq = Sequencer(mission)
    total_s = mission.longest_s
    status, reason = "complete", ""
    t_s = float(plant.t_s)
    first = seq.update(round(t_s, 6), x)
    if first is not None and hasattr(controller, "prepare"):
        # the first step's one-time work (compiled code, OSQP set-up), before the clock
        controller.prepare(x, u, first.target)
    t_wall0 = time.perf_counter()
    pacer.start()
    try:
        while True:
            t_s = round(float(plant.t_s), 6)  # JSBSim sums 1/120 s steps
            x = plant.state()  # the truth: the sequencer and the log see it
            n_before = len(seq.records)
            active = seq.update(t_s, x)
            if len(seq.records) != n_before and n_before > 0:
                log.write_summary(seq.records, status="running", extra=_glide(faults))
            if active is None:
                break
            if stop_after_s is not None and t_s >= stop_after_s - 1e-9:
                status, reason = "interrupted", f"stopped at t = {t_s:.1f} s (stop_after_s)"
                break
            faults.update(t_s, plant, controller, x)  # may change the plant, tell the ctl
            target = faults.target(active)  # the leg's, or the glide's after an engine out
            x_seen = plant.measure(x)  # the state as the sensors report it
            t0 = time.perf_counter()
            u_new, diag = controller.step(x_seen, u, target)
            mpc_ms = (time.perf_counter() - t0) * 1e3
            u = np.asarray(u_new, dtype=float)
            plant.apply(u)
            fault_text, sensor_text = faults.label(), faults.observe(t_s, diag)
            u_flown = plant.commanded() if faults.jammed else u  # a jam where it is stuck
            log.record(t_s, active.index, x, u_flown, diag, mpc_ms,
                       setpoint_row(target, log.sp_states), fault=fault_text,
                       sensor=sensor_text)
            if progress is not None:
                progress(t_s, total_s, active.index, active.leg.name)
            pacer.advance(plant, settings.dt_s)
    except PlantHealthError as exc:
        status, reason = "plant_health", str(exc)
        t_s = exc.t_s
    except KeyboardInterrupt:
        seq.stop(float(plant.t_s), "interrupted")
        log.close()
        log.write_summary(seq.records, status="interrupted",
                          reason=f"interrupted (Ctrl-C) at t = {plant.t_s:.1f} s",
                          extra={"wall_s": time.perf_counter() - t_wall0,
                                 "realtime": pacer.report(), **_glide(faults)})
        raise
    except BaseException as exc:
        seq.stop(float(plant.t_s), "error")
        log.close()
        log.write_summary(seq.records, status="error", reason=f"{type(exc).__name__}: {exc}",
                          extra={"wall_s": time.perf_counter() - t_wall0,
                                 "realtime": pacer.report(), **_glide(faults)})
        raise
    wall_s = time.perf_counter() - t_wall0
    if status != "complete":
        seq.stop(t_s, status)
    log.close()
    sim_s = float(plant.t_s)
    faults.finish()
    summary = log.write_summary(seq.records, status=status, reason=reason, extra={
        "wall_s": wall_s, "real_time_factor": (sim_s / wall_s if wall_s > 0 else None),
        "realtime": pacer.report(), **_glide(faults)})
    if plots and log.rows:
        from autopilot.plots import plot_run

        summary["plots"] = [p.name for p in plot_run(out_dir)]
        log.write_summary(seq.records, status=status, reason=reason,
                          extra={"plots": summary["plots"]})
    return FlightResult(status=status, reason=reason, out_dir=out_dir, summary=summary,
                        wall_s=wall_s)
