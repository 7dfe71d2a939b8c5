"""Input and state limits: the aircraft's physical ranges and the paper's bounds.

Everything is in the units of the state/input vectors (``autopilot.states``):
throttle 0..1, surfaces in Stevens-Lewis degrees, states in SI/radians.
"""

import math

import numpy as np

# c172p's physical surface ranges in Stevens-Lewis signs. Source: JSBSim
# aircraft/c172p/c172p.xml flight_control, scale factors measured in
# docs/jsbsim-c172p.md ("Commanding the surfaces"): elevator +22.9957 /
# -27.9947 deg per unit command, left aileron +14.9972 / -19.9962, rudder +-15.9970.
# S-L delta_a = -(left aileron), so S-L da runs from -14.9972 to +19.9962.
ELEVATOR_DEG_PER_CMD_POS = 22.9957   # +1 cmd -> +23 deg (S-L +de, nose down)
ELEVATOR_DEG_PER_CMD_NEG = 27.9947   # -1 cmd -> -28 deg
AILERON_DEG_PER_CMD_POS = 14.9972    # +1 cmd -> left aileron +15 deg -> S-L da = -15
AILERON_DEG_PER_CMD_NEG = 19.9962    # -1 cmd -> left aileron -20 deg -> S-L da = +20
RUDDER_DEG_PER_CMD = 15.9970

PHYSICAL_U_MIN = np.array([0.0, -ELEVATOR_DEG_PER_CMD_NEG, -AILERON_DEG_PER_CMD_POS,
                           -RUDDER_DEG_PER_CMD])
PHYSICAL_U_MAX = np.array([1.0, ELEVATOR_DEG_PER_CMD_POS, AILERON_DEG_PER_CMD_NEG,
                           RUDDER_DEG_PER_CMD])

# The paper's input bounds (SPEC section 6): thtl 0..1, de +-20, da +-20, dr +-15 deg,
# intersected with the physical ranges above.
PAPER_U_MIN = np.array([0.0, -20.0, -20.0, -15.0])
PAPER_U_MAX = np.array([1.0, 20.0, 20.0, 15.0])
U_MIN = np.maximum(PAPER_U_MIN, PHYSICAL_U_MIN)
U_MAX = np.minimum(PAPER_U_MAX, PHYSICAL_U_MAX)

# The paper's input rate bounds (SPEC section 6): thtl +-0.2 1/s, surfaces +-2 deg/s.
UDOT_MAX = np.array([0.2, 2.0, 2.0, 2.0])
UDOT_MIN = -UDOT_MAX

# The paper's state bounds (SPEC section 6): vt 10..76 m/s, alpha, beta, h.
# Indexed by state name; states not listed are unbounded.
STATE_BOUNDS = {
    "vt": (10.0, 76.0),
    "alpha": (-math.radians(16.0), math.radians(16.0)),
    "beta": (-math.radians(15.0), math.radians(15.0)),
    "h": (0.0, 4000.0),
}

# Where a mission's set points may lie (missions issue): vt 30..65 m/s,
# h 100..3500 m, |bank| <= 45 deg, |beta| <= 10 deg.
ENVELOPE = {
    "vt": (30.0, 65.0),
    "h": (100.0, 3500.0),
    "phi": (-math.radians(45.0), math.radians(45.0)),
    "beta": (-math.radians(10.0), math.radians(10.0)),
}

# Plant-only loading a mission may ask for (``plant:`` section; docs/missions.md).
# payload_kg is mass added at the CG: down to -80 kg, i.e. without the c172p's 180 lb
# (81.6 kg) pilot point mass (docs/jsbsim-c172p.md, "Loading"; the autopilot flies
# without one; the fuel stays, the engine needs it), up to +235 kg, the 2400 lb
# maximum weight of the Cessna 172P (Pilot's Operating Handbook, section 6) less the
# c172p's 1880 lb default loading.
PAYLOAD_KG = (-80.0, 235.0)
# cg_x_m moves the CG along body x (positive forward) from the c172p's 42.12 in aft
# of the datum (docs/jsbsim-c172p.md, "Loading") within the 172P's 35.0 to 47.3 in
# CG range (Pilot's Operating Handbook, section 6): 0.13 m aft to 0.18 m forward.
CG_X_M = (-0.13, 0.18)
