"""Measured facts of JSBSim's c172p the tests hold the translated aircraft to.

docs/jsbsim-c172p.md, "Commanding the surfaces": the surface travel per unit command
of aircraft/c172p/c172p.xml's flight control, measured on JSBSim 1.3.3 (Stevens-Lewis
signs: elevator trailing edge down, aileron right-wing down, rudder trailing edge
left positive).  The code derives these from the XML (``Aircraft.controls``); the
tests compare.
"""

import numpy as np

from autopilot.core.bounds import PAPER_U_MAX, PAPER_U_MIN

ELEVATOR_DEG_PER_CMD_POS = 22.9957
ELEVATOR_DEG_PER_CMD_NEG = 27.9947
AILERON_DEG_PER_CMD_POS = 14.9972
AILERON_DEG_PER_CMD_NEG = 19.9962
RUDDER_DEG_PER_CMD = 15.9970
PHYSICAL_U_MIN = np.array([0.0, -ELEVATOR_DEG_PER_CMD_NEG, -AILERON_DEG_PER_CMD_POS,
                           -RUDDER_DEG_PER_CMD])
PHYSICAL_U_MAX = np.array([1.0, ELEVATOR_DEG_PER_CMD_POS, AILERON_DEG_PER_CMD_NEG,
                           RUDDER_DEG_PER_CMD])
#: the default input bounds: the paper's within the physical ranges
U_MIN = np.maximum(PAPER_U_MIN, PHYSICAL_U_MIN)
U_MAX = np.minimum(PAPER_U_MAX, PHYSICAL_U_MAX)
