"""State and input vectors of the paper (its eq. 4; docs/design.md): names, indices, units.

x = [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h]  (SI, radians)
u = [thtl, de, da, dr]  (throttle 0..1, surfaces in degrees, Stevens-Lewis signs:
+de trailing edge down / nose-down moment, +da left roll moment, +dr left yaw moment)
"""

import math

import numpy as np

STATE_NAMES = ("vt", "alpha", "beta", "phi", "theta", "psi", "p", "q", "r", "xN", "yE", "h")
INPUT_NAMES = ("thtl", "de", "da", "dr")
NX = len(STATE_NAMES)
NU = len(INPUT_NAMES)

VT, ALPHA, BETA, PHI, THETA, PSI, P, Q, R, XN, YE, H = range(NX)
THTL, DE, DA, DR = range(NU)

STATE_INDEX = {name: i for i, name in enumerate(STATE_NAMES)}

#: which states are angles (stored in radians, shown to users in degrees)
ANGLE_STATES = frozenset({"alpha", "beta", "phi", "theta", "psi"})
RATE_STATES = frozenset({"p", "q", "r"})

#: the unit each state is shown in to a user (log columns, mission files)
STATE_USER_UNIT = {
    "vt": "mps", "alpha": "deg", "beta": "deg", "phi": "deg", "theta": "deg",
    "psi": "deg", "p": "dps", "q": "dps", "r": "dps", "xN": "m", "yE": "m", "h": "m",
}
INPUT_USER_UNIT = {"thtl": "", "de": "deg", "da": "deg", "dr": "deg"}


def to_user_units(name: str, value):
    """Convert a state value from SI/radians to the unit users see (deg, deg/s)."""
    if name in ANGLE_STATES or name in RATE_STATES:
        return np.degrees(value)
    return value


def from_user_units(name: str, value):
    """Convert a state value from the user unit (deg, deg/s) to SI/radians."""
    if name in ANGLE_STATES or name in RATE_STATES:
        return np.radians(value)
    return value


def wrap_pi(angle):
    """Wrap an angle (radians, scalar or array) to (-pi, pi].

    The one helper for heading errors, used everywhere (docs/development.md, Conventions).
    """
    if np.ndim(angle) == 0:
        a = math.remainder(float(angle), 2.0 * math.pi)  # in [-pi, pi]
        return math.pi if a == -math.pi else a
    a = np.remainder(np.asarray(angle, dtype=float) + np.pi, 2.0 * np.pi) - np.pi  # [-pi, pi)
    return np.where(a == -np.pi, np.pi, a)


def wrap_180(angle_deg):
    """Wrap an angle in degrees (scalar or array) to [-180, 180): heading errors in logs.

    The degree form of :func:`wrap_pi` for what works on ``flight.csv``'s columns
    (metrics, campaign errors, envelope checks); only its absolute value or its
    continuity are used, so the half-open end does not matter there.
    """
    return (np.asarray(angle_deg, dtype=float) + 180.0) % 360.0 - 180.0


def wrap_2pi(angle):
    """Wrap an angle (radians) to [0, 2 pi), the plant's heading convention."""
    if np.ndim(angle) == 0:
        a = math.fmod(float(angle), 2.0 * math.pi)
        a = a + 2.0 * math.pi if a < 0 else a
        return 0.0 if a >= 2.0 * math.pi else a
    return np.remainder(np.asarray(angle, dtype=float), 2.0 * np.pi)
