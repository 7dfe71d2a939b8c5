"""The plant's truth at every JSBSim step, for the sensors.

A truth record is one element of a numpy structured array of :data:`TRUTH_DTYPE`
(fields in :mod:`autopilot.sensors.truth`, which reads single records and documents
what each JSBSim property means).  :class:`TruthRecorder` is the plant stage's recorder
of a flight with real sensors: installed as the plant's step hook
(``JSBSimPlant.step_hook``), it reads the raw properties after every JSBSim step
(25 property nodes, ~1.5 us) and :meth:`TruthRecorder.take` turns a control period's
rows into records at once (one vectorized conversion instead of one per step).  The
ideal path installs none and reads nothing more than today.
"""

from __future__ import annotations

import numpy as np

from autopilot.core import props as jp
from autopilot.core.states import NX, PSI, VT, XN, YE, wrap_2pi
from autopilot.core.units import M_PER_FT as FT_TO_M
from autopilot.plant.plant import STATE_PROPS

#: one truth record (the fields: :mod:`autopilot.sensors.truth`)
TRUTH_DTYPE = np.dtype([
    ("t_s", np.float64),
    ("x", np.float64, (12,)),
    ("v_ned_mps", np.float64, (3,)),
    ("f_body_mps2", np.float64, (3,)),
    ("omega_body_rps", np.float64, (3,)),
    ("wind_ned_mps", np.float64, (3,)),
])

V_NED_PROPS = (jp.V_NORTH_FPS, jp.V_EAST_FPS, jp.V_DOWN_FPS)
F_BODY_PROPS = (jp.FBX_TOTAL_LBS, jp.FBY_TOTAL_LBS, jp.FBZ_TOTAL_LBS)
OMEGA_PROPS = (jp.PI_RAD_SEC, jp.QI_RAD_SEC, jp.RI_RAD_SEC)
WIND_PROPS = (jp.TOTAL_WIND_NORTH_FPS, jp.TOTAL_WIND_EAST_FPS, jp.TOTAL_WIND_DOWN_FPS)
#: the raw row: the 12 state properties, then these, then the time
_RAW_PROPS = STATE_PROPS + V_NED_PROPS + F_BODY_PROPS + (jp.INERTIA_MASS_SLUGS,) \
    + OMEGA_PROPS + WIND_PROPS
_N_RAW = len(_RAW_PROPS) + 1


class TruthRecorder:
    """Records a JSBSim plant's truth after every step it takes.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant
        Read through its session's property nodes; ``install`` makes it the plant's
        ``step_hook``.

    Notes
    -----
    A period's trace starts with the record the previous one ended on (consecutive
    traces share their boundary record, as ``autopilot.sensors.truth.advance_traced``'s
    do), so the first :meth:`take` after :meth:`start` holds the record of the start.
    """

    def __init__(self, plant):
        self.plant = plant
        self._nodes = plant.session.nodes(_RAW_PROPS)
        self._clock = plant.session.fdm.get_sim_time
        self._rows: list[list[float]] = []

    def install(self) -> None:
        """Record after every JSBSim step from now on, starting with the state now."""
        self.start()
        self.plant.step_hook = self.record

    def uninstall(self) -> None:
        """Stop recording (the plant's step hook is cleared)."""
        self.plant.step_hook = None

    def start(self) -> None:
        """Forget the rows so far; the plant's state now is the first record."""
        self._rows = []
        self.record()

    def record(self) -> None:
        """Read one raw row (called by the plant after each step)."""
        row = [n.get_double_value() for n in self._nodes]
        row.append(self._clock())
        self._rows.append(row)

    def take(self) -> np.ndarray:
        """The records since the last take (its last record first), as TRUTH_DTYPE.

        Returns
        -------
        numpy.ndarray
            At least the one boundary record; the last record stays as the next
            trace's first.
        """
        raw = np.array(self._rows, dtype=float).reshape(-1, _N_RAW)
        self._rows = self._rows[-1:]
        return records_from_raw(raw, self.plant.position_offset_m)


def records_from_raw(raw: np.ndarray, pos_offset_m) -> np.ndarray:
    """Raw property rows (:class:`TruthRecorder`'s) -> truth records.

    The state conversion is ``JSBSimPlant.state()``'s (vt to m/s, psi to [0, 2 pi),
    position to metres from the start plus the offset of a ``set_state``); the
    specific force is the total non-gravitational force over the mass
    (docs/sensors.md, "The truth").
    """
    n = len(raw)
    rec = np.zeros(n, dtype=TRUTH_DTYPE)
    x = raw[:, :NX].copy()
    x[:, VT] *= FT_TO_M
    x[:, PSI] = wrap_2pi(x[:, PSI])
    x[:, XN] = x[:, XN] * FT_TO_M + pos_offset_m[0]
    x[:, YE] = x[:, YE] * FT_TO_M + pos_offset_m[1]
    rec["x"] = x
    k = NX
    rec["v_ned_mps"] = raw[:, k:k + 3] * FT_TO_M
    mass_slugs = raw[:, k + 6:k + 7]
    rec["f_body_mps2"] = raw[:, k + 3:k + 6] / mass_slugs * FT_TO_M
    rec["omega_body_rps"] = raw[:, k + 7:k + 10]
    rec["wind_ned_mps"] = raw[:, k + 10:k + 13] * FT_TO_M
    rec["t_s"] = raw[:, -1]
    return rec


__all__ = ["TRUTH_DTYPE", "TruthRecorder", "records_from_raw"]
