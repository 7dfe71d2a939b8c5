"""The project's exception types.

``AutopilotError`` is for anything a user can cause (a bad mission file, an
unreachable set point, a trim that cannot be met): the CLI prints its message as
one line and exits with code 2.  ``PlantHealthError`` ends a flight cleanly when the
simulated aircraft is no longer flying (NaN state, ground contact): the flight log is
kept and the CLI exits with code 3.  A stopped engine is not one: the aircraft glides.
"""


class AutopilotError(Exception):
    """A user-caused error; its message names what is wrong and what is allowed."""


class PlantHealthError(Exception):
    """The plant stopped being a flying aircraft.

    Parameters
    ----------
    t_s : float
        Simulation time of the event, seconds.
    cause : str
        Short machine-readable cause: ``"nan"`` or ``"ground"``.
    detail : str
        Human-readable description.
    """

    def __init__(self, t_s: float, cause: str, detail: str = ""):
        self.t_s = float(t_s)
        self.cause = cause
        self.detail = detail
        msg = f"plant health: {cause} at t = {self.t_s:.2f} s"
        super().__init__(msg + (f": {detail}" if detail else ""))
