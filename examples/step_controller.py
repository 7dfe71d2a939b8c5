"""Build a Target and step INL-MPC against its own model, without JSBSim.

The plant here is the controller's own prediction model (the 12-state
Stevens-Lewis model of the c172p, generated from its JSBSim files, ``engine_lag_s =
0``), integrated with the same RK4 the
controller rolls its plans out with: the nominal case, where the prediction is
exact and what remains is the controller's own behaviour.

    python examples/step_controller.py            # about 1 s
"""

import math

import numpy as np

from autopilot.control.mpc import INLMPC, MPCSettings, Target
from autopilot.core.states import BETA, PHI, PSI, VT, H
from autopilot.model import model_for
from autopilot.model.rollout import rk4_rollout

model = model_for("c172p")
settings = MPCSettings(engine_lag_s=0.0)  # the paper's 12-state model: plant == model
ctrl = INLMPC(model, settings)

x, u = model.trim(vt_mps=45.0, h_m=1000.0, psi_rad=0.0)  # straight and level

# The paper's heading-change weights (docs/design.md), to 30 deg at 1000 m, 45 m/s.
x_sp = np.zeros(12)
x_sp[VT], x_sp[PSI], x_sp[H] = 45.0, math.radians(30.0), 1000.0
q = np.zeros(12)
q[[VT, BETA, PSI, H]] = [10.0, 1.0, 1.0, 10.0]
target = Target(x_sp=x_sp, q=q)  # R = 0.1 and the typical deviations: the paper's

max_phi_deg, iterations = 0.0, []
for _ in range(120):  # 60 s of flight at dT = 0.5 s
    u, diag = ctrl.step(x, u, target)
    iterations.append(diag.iterations)
    # the plant: one control period of the model, the first control held
    x = rk4_rollout(model.f, x, u[None, :], settings.dt_s, settings.substeps)[-1]
    max_phi_deg = max(max_phi_deg, abs(math.degrees(x[PHI])))

print(f"after 60 s: psi {math.degrees(x[PSI]):.2f} deg (set point 30), "
      f"h {x[H]:.2f} m, vt {x[VT]:.3f} m/s")
print(f"max |bank| {max_phi_deg:.1f} deg; Table 1 iterations per step: "
      f"mean {np.mean(iterations):.2f}, max {max(iterations)}; last QP {diag.qp_status}")
