"""The JSBSim properties the engine test stand and its checks read, each spelled once.

Names the plant uses too live in ``autopilot.core.props``; the engine-indexed
ones below are engine 0's names, ``indexed(name, i)`` gives engine i's
(``propulsion/engine/thrust-lbs`` -> ``propulsion/engine[1]/thrust-lbs``,
``fcs/throttle-cmd-norm`` -> ``fcs/throttle-cmd-norm[1]``; JSBSim's
``CreateIndexedPropertyName`` makes ``[0]`` and the bare name the same node).
Source: the properties FGPropeller, FGEngine, FGFCS and FGPropulsion tie (JSBSim
src/models/propulsion/*.cpp, src/models/FGFCS.cpp, src/models/FGPropulsion.cpp).
"""

#: the propeller's rpm (FGPropeller::GetRPM); engine-rpm is this times the gear ratio
PROP_PROPELLER_RPM = "propulsion/engine/propeller-rpm"
#: blade pitch, deg (tied to FGPropeller's Pitch: writable)
PROP_BLADE_ANGLE = "propulsion/engine/blade-angle"
#: 1: the governor holds rpm (writable)
PROP_CONSTANT_SPEED_MODE = "propulsion/engine/constant-speed-mode"
PROP_INDUCED_VELOCITY_FPS = "propulsion/engine/prop-induced-velocity_fps"
PROP_THRUST_COEFFICIENT = "propulsion/engine/thrust-coefficient"
PROP_ADVANCE_RATIO = "propulsion/engine/advance-ratio"
PROP_TORQUE_FTLB = "propulsion/engine/propeller-torque-ftlb"
PROP_POWER_FTLBPS = "propulsion/engine/propeller-power-ftlbps"
#: the governor's rpm demand, 0 (minrpm) .. 1 (maxrpm)
FCS_ADVANCE_CMD_NORM = "fcs/advance-cmd-norm"

#: total propulsive body forces (lbf) and moments about the CG (lbf ft)
FORCES_PROP = ("forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs")
MOMENTS_PROP = ("moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft")

#: the initial condition's Mach number (run_ic sets vt from it at the IC altitude)
IC_MACH = "ic/mach"
ATM_RHO_SLUGS_FT3 = "atmosphere/rho-slugs_ft3"
ATM_A_FPS = "atmosphere/a-fps"


def indexed(name: str, index: int) -> str:
    """Engine ``index``'s form of an engine-0 property name."""
    i = int(index)
    if name.startswith("propulsion/engine/"):
        return f"propulsion/engine[{i}]/" + name[len("propulsion/engine/"):]
    return f"{name}[{i}]"
