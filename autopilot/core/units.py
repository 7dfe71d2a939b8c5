"""Units of JSBSim's aircraft files and the constants JSBSim converts with.

The aircraft files give a value's unit in a ``unit`` attribute; JSBSim converts it to
its own unit (ft, in, lbs, slug ft^2, rad) with a fixed table of pairwise factors
(JSBSim ``src/input_output/FGXMLElement.cpp``, the ``convert`` table of
``Element::Element``).  The factors below are that table's entries for the
conversions the translator needs, so a value read here equals the value JSBSim uses
to the last bit.  A value without a ``unit`` attribute is taken as given, as JSBSim
does.

The physical constants are JSBSim's own (``src/FGJSBBase.h``: ``radtodeg``,
``slugtolb``, ``fttom``, ``inchtoft``); the SI factors at the bottom convert the
translator's results (computed in JSBSim's units) to the project's SI.
"""

from __future__ import annotations

import math

# -- JSBSim's constants (src/FGJSBBase.h) ------------------------------------------
RADTODEG = 180.0 / math.pi
DEGTORAD = math.pi / 180.0
SLUGTOLB = 32.174049
LBTOSLUG = 1.0 / SLUGTOLB
FTTOM = 0.3048
INCHTOFT = 1.0 / 12.0

# -- exact SI factors for the project's outputs ---------------------------------------
#: standard gravity, m/s^2 (exact, by definition)
G0_MPS2 = 9.80665
#: m per ft (exact, international foot)
M_PER_FT = 0.3048
#: kg per lbm (exact)
KG_PER_LB = 0.45359237
#: N per lbf (exact: lbm x standard gravity)
N_PER_LBF = 4.4482216152605
#: N m per lbf ft
NM_PER_LBFFT = N_PER_LBF * M_PER_FT
#: kg per slug (lbf s^2/ft = N_PER_LBF / M_PER_FT)
KG_PER_SLUG = N_PER_LBF / M_PER_FT
#: kg m^2 per slug ft^2
KGM2_PER_SLUGFT2 = KG_PER_SLUG * M_PER_FT * M_PER_FT
#: m per inch (exact)
M_PER_IN = 0.0254
#: ft per m, lbm per kg: the plant's conversions of JSBSim's properties
FT_PER_M = 1.0 / M_PER_FT
LB_PER_KG = 1.0 / KG_PER_LB
#: kg per slug rounded to 9 decimals, 1.4e-11 below :data:`KG_PER_SLUG`: the factor the
#: propeller reader has always converted a propeller's inertia with (its identified
#: engine tables and every flight were made with it, so it stays, bit for bit)
KG_PER_SLUG_ROUNDED = 14.593902937
#: kg m^2 per slug ft^2 of a propeller's inertia (from :data:`KG_PER_SLUG_ROUNDED`)
KGM2_PER_SLUGFT2_PROPELLER = KG_PER_SLUG_ROUNDED * M_PER_FT * M_PER_FT
#: slug/ft^3 per kg/m^3
SLUGFT3_PER_KGM3 = M_PER_FT ** 3 / KG_PER_SLUG
#: psf (lbf/ft^2) per Pa
PSF_PER_PA = M_PER_FT * M_PER_FT / N_PER_LBF
#: Rankine per Kelvin
RANKINE_PER_K = 1.8

# -- FGXMLElement.cpp's conversion table, by target unit ------------------------------
_M_FT = 3.2808399          # convert["M"]["FT"]
_CM_FT = 0.032808399       # convert["CM"]["FT"]
_KM_FT = 3280.8399         # convert["KM"]["FT"]
_LBS_KG = 0.45359237       # convert["LBS"]["KG"]
_SLUG_KG = 14.59390        # convert["SLUG"]["KG"]
_SLUGFT2_KGM2 = 1.35594    # convert["SLUG*FT2"]["KG*M2"]
_KGL_LBSGAL = 8.3454045    # convert["KG/L"]["LBS/GAL"]
_GAL_FT3 = 0.133681        # convert["GAL"]["FT3"]
_LTR_IN3 = 61.0237441      # convert["LTR"]["IN3"]

#: factor[target][supplied]: value_in_target = value_in_supplied * factor
CONVERT = {
    "FT": {"FT": 1.0, "M": _M_FT, "CM": _CM_FT, "KM": _KM_FT, "IN": 1.0 / 12.0},
    "IN": {"IN": 1.0, "FT": 12.0, "M": _M_FT * 12.0},
    "FT2": {"FT2": 1.0, "M2": _M_FT * _M_FT, "CM2": _CM_FT * _CM_FT, "IN2": 1.0 / 144.0},
    "LBS": {"LBS": 1.0, "KG": 1.0 / _LBS_KG, "SLUG": _SLUG_KG / _LBS_KG},
    "SLUG*FT2": {"SLUG*FT2": 1.0, "KG*M2": 1.0 / _SLUGFT2_KGM2},
    "RAD": {"RAD": 1.0, "DEG": 1.0 / (180.0 / math.pi)},
    "DEG": {"DEG": 1.0, "RAD": 180.0 / math.pi},
    "LBS/GAL": {"LBS/GAL": 1.0, "KG/L": _KGL_LBSGAL},
    "GAL": {"GAL": 1.0, "FT3": 1.0 / _GAL_FT3, "IN3": 1.0 / (1728.0 * _GAL_FT3),
            "LTR": _LTR_IN3 / (1728.0 * _GAL_FT3)},
}


def factor(supplied: str, target: str) -> float | None:
    """JSBSim's factor from ``supplied`` to ``target`` unit, or None if it has none.

    Parameters
    ----------
    supplied : str
        The ``unit`` attribute as written ("" for none: factor 1).
    target : str
        JSBSim's unit for the quantity ("FT", "LBS", "SLUG*FT2", ...).

    Returns
    -------
    float or None
    """
    if not supplied:
        return 1.0
    return CONVERT.get(target, {}).get(supplied)


def allowed(target: str) -> str:
    """The units accepted for a quantity in ``target`` unit, for error messages."""
    return ", ".join(sorted(CONVERT.get(target, {target: 1.0})))
