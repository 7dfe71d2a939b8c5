"""The engine as the plant runs it: started for the trim, its mixture leaned, failed.

The c172p's piston engine (docs/jsbsim-c172p.md, "Initial condition, engine, trim" and
"Propulsion"): magnetos on and ``propulsion/set-running = -1`` start it; the mixture
follows P/P_SL as c172x's automatic mixture control does (JSBSim
aircraft/c172x/c172x.xml, system "Mixture control": P-psf / 2117, capped at 1), set
before every JSBSim step; an engine failure is the magnetos off (the propeller stops
with it).
"""

from __future__ import annotations

from autopilot import jsbsim_props as jp
from autopilot.plant.session import Session

#: atmosphere/P-psf at which c172x's automatic mixture control reaches 1.0
#: (JSBSim aircraft/c172x/c172x.xml, system "Mixture control": table 0 -> 0, 2117 -> 1)
MIXTURE_P_REF_PSF = 2117.0


class Engine:
    """Start, mixture and failure of the aircraft's engine.

    Parameters
    ----------
    session : Session
    lean_mixture : bool
        True: the mixture follows P/P_SL (the c172x's automatic mixture); False: held at
        1 (over-rich with height; docs/jsbsim-c172p.md's trim table was measured so).
    """

    def __init__(self, session: Session, lean_mixture: bool = True):
        self.session = session
        self.lean_mixture = bool(lean_mixture)
        self._n_running = session.node(jp.PROP_ENGINE_RUNNING)
        self._n_p_psf = session.node(jp.ATM_P_PSF)
        self._n_mixture = session.node(jp.FCS_MIXTURE_CMD_NORM)

    def start(self) -> None:
        """Magnetos on and every engine running (``set-running`` also resets the mixture
        command to 1, so the mixture law follows at once)."""
        self.session.set(jp.PROP_MAGNETO_CMD, 3)
        self.session.set(jp.PROP_SET_RUNNING, -1)
        self.update_mixture()

    def update_mixture(self) -> None:
        """Set the mixture for the air the engine breathes now (before a JSBSim step)."""
        if not self.lean_mixture:
            self._n_mixture.set_double_value(1.0)
            return
        ratio = self._n_p_psf.get_double_value() / MIXTURE_P_REF_PSF
        self._n_mixture.set_double_value(min(1.0, max(0.0, ratio)))

    def fail(self) -> None:
        """Stop the engine for good: the magnetos off.

        docs/jsbsim-c172p.md, "Loading, engine failure, glide": the propeller stops with
        it (no windmilling) and ``propulsion/engine/set-running`` reads 0.
        """
        self.session.set(jp.PROP_MAGNETO_CMD, 0)

    @property
    def running(self) -> bool:
        """Whether JSBSim's engine runs (``propulsion/engine/set-running``)."""
        return self._n_running.get_double_value() >= 0.5
