"""Stevens & Lewis's inertia coefficients c1..c9 (eq. 2.4-6), from the body inertia.

An aircraft's model (``autopilot.model.aircraft_model``) computes them from its
definition's inertia into the body constants of ``K``, where the compiled rigid body
(``autopilot.model.dynamics``) reads them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class InertiaCoefficients:
    """Stevens & Lewis c1..c9 (eq. 2.4-6) from Jx, Jy, Jz, Jxz (kg m^2)."""

    c1: float
    c2: float
    c3: float
    c4: float
    c5: float
    c6: float
    c7: float
    c8: float
    c9: float

    @classmethod
    def from_inertia(cls, jx, jy, jz, jxz):
        """Build c1..c9 from the body-axis inertia (S-L sign of Jxz = +int x z dm)."""
        gam = jx * jz - jxz * jxz
        return cls(
            c1=((jy - jz) * jz - jxz * jxz) / gam,
            c2=(jx - jy + jz) * jxz / gam,
            c3=jz / gam,
            c4=jxz / gam,
            c5=(jz - jx) / jy,
            c6=jxz / jy,
            c7=1.0 / jy,
            c8=(jx * (jx - jy) + jxz * jxz) / gam,
            c9=jx / gam,
        )
