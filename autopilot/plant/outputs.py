"""JSBSim's own outputs of a flight: its CSV log and FlightGear's native UDP packets.

The directives are filled in from the project's templates in ``jsbsim_data/`` (the
checkout's, or the copy installed with the package: :mod:`autopilot.core.datafiles`).  JSBSim
opens its outputs in ``run_ic``, so an output enabled before ``reset`` starts with the
flight (one enabled after it, at the next ``reset``).
"""

from __future__ import annotations

from pathlib import Path

from autopilot.core.datafiles import data_dir
from autopilot.plant.session import Session, fill_template

#: the project's own JSBSim XML (output-directive templates)
JSBSIM_DATA_DIR = data_dir("jsbsim_data")
CSV_TEMPLATE = JSBSIM_DATA_DIR / "csv_output.xml.template"
FLIGHTGEAR_TEMPLATE = JSBSIM_DATA_DIR / "flightgear_output.xml.template"


def enable_csv_log(session: Session, run_dir: Path, path, rate_hz: float | None = None) -> Path:
    """Log JSBSim's own CSV output to ``path`` (default: every step, 120 Hz).

    Parameters
    ----------
    session : Session
    run_dir : Path
        Where the filled-in directive is written.
    path : str or Path
        The CSV file.
    rate_hz : float, optional

    Returns
    -------
    pathlib.Path
        The CSV file path (absolute).
    """
    path = Path(path).resolve()
    rate = 1.0 / session.dt_s if rate_hz is None else float(rate_hz)
    directive = fill_template(CSV_TEMPLATE, Path(run_dir) / f"csv_output_{path.stem}.xml",
                              path=path, rate_hz=f"{rate:g}")
    session.load_output(directive)
    return path


def enable_flightgear(session: Session, run_dir: Path, host: str = "localhost",
                      port: int = 5550, rate_hz: float = 60.0) -> None:
    """Send JSBSim's native FLIGHTGEAR UDP packets to ``host:port`` at ``rate_hz``.

    Parameters
    ----------
    session : Session
    run_dir : Path
        Where the filled-in directive is written.
    host : str
    port : int
    rate_hz : float
    """
    directive = fill_template(FLIGHTGEAR_TEMPLATE,
                              Path(run_dir) / f"flightgear_output_{int(port)}.xml",
                              host=host, port=int(port), rate_hz=f"{float(rate_hz):g}")
    session.load_output(directive)
