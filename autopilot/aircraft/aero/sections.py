"""The ``<aerodynamics>`` section: its axes, their functions and its pre-functions.

JSBSim (``src/models/FGAerodynamics.cpp``, ``Load``, ``DetermineAxisSystem`` and
``Run``):

* forces are given in one axis system: wind (``DRAG``/``SIDE``/``LIFT``, or
  ``X``/``Y``/``Z`` with ``frame="WIND"``; drag and lift positive aft and up), body
  (``X``/``Y``/``Z``, no frame or ``frame="BODY"``), body axial/normal
  (``AXIAL``/``SIDE``/``NORMAL``; axial and normal positive aft and up) or stability
  (``X``/``Y``/``Z`` with ``frame="STABILITY"``);
* moments (``ROLL``/``PITCH``/``YAW``) in body axes, or stability or wind axes with
  that ``frame``;
* each axis is the sum of its functions; a function with ``apply_at_cg="true"`` acts
  at the CG (no moment transfer); an axis named twice keeps the later one;
* the moments are taken about the aerodynamic reference point (shifted aft by
  ``aero_ref_pt_shift_x`` x chord when given) and moved to the CG with the forces not
  applied at the CG: M_cg = M_rp + r_rp x F;
* the functions directly under ``<aerodynamics>`` run before the axes
  (pre-functions); ``aero/cl-squared`` is the lift coefficient squared (see
  ``vocabulary.py`` for how the model takes it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from autopilot.aircraft.aero.functions import parse_function
from autopilot.aircraft.aero.ir import Expr
from autopilot.aircraft.fcs.system import declared_properties, function_writers
from autopilot.aircraft.fcs.writers import Writer
from autopilot.aircraft.xml.tree import Node, refusal
from autopilot.core.errors import AutopilotError

_INDEX = {"DRAG": 0, "SIDE": 1, "LIFT": 2, "ROLL": 3, "PITCH": 4, "YAW": 5,
          "AXIAL": 0, "NORMAL": 2, "X": 0, "Y": 1, "Z": 2}
FORCE_FRAMES = ("WIND", "BODY", "AXIAL_NORMAL", "STABILITY")
MOMENT_FRAMES = ("BODY", "STABILITY", "WIND")


@dataclass
class AeroTerm:
    """One axis function: the writer that computes it and whether it acts at the CG."""

    writer: Writer
    at_cg: bool


@dataclass
class Aerodynamics:
    """The aerodynamics as the translator holds it.

    Attributes
    ----------
    node : Node
    force_frame : str
        One of ``FORCE_FRAMES``.
    moment_frame : str
        One of ``MOMENT_FRAMES``.
    axes : list of 6 lists of AeroTerm
        Forces (axes 0..2 of ``force_frame``) and moments (ROLL, PITCH, YAW).
    rp_shift : Expr or None
        ``aero_ref_pt_shift_x``: the reference point's shift aft, in chords.
    writers : list of Writer
        Pre-functions, the axis functions and their named parts, in frame order.
    declared : dict
        Interface properties declared in the section: name -> (value, element).
    """

    node: Node
    force_frame: str
    moment_frame: str
    axes: list = field(default_factory=lambda: [[] for _ in range(6)])
    rp_shift: Expr | None = None
    writers: list = field(default_factory=list)
    declared: dict = field(default_factory=dict)


def _frames(el: Node) -> tuple[str, str]:
    force = moment = ""
    for ax in el.findall("axis"):
        name, frame = ax.get("name"), ax.get("frame")
        if name not in _INDEX:
            raise refusal(ax, f"unknown axis {name!r}", ", ".join(_INDEX))
        if frame not in ("", "BODY", "STABILITY", "WIND"):
            raise refusal(ax, f"unknown frame {frame!r}", "BODY, STABILITY, WIND")
        if name in ("X", "Y", "Z"):
            this = {"": "BODY", "BODY": "BODY", "STABILITY": "STABILITY",
                    "WIND": "WIND"}[frame]
        elif name in ("ROLL", "PITCH", "YAW"):
            m = frame or "BODY"
            if moment and moment != m:
                raise refusal(ax, f"moments in {m} axes after {moment} axes",
                              "one moment axis system")
            moment = m
            continue
        elif name in ("LIFT", "DRAG"):
            this = "WIND"
        elif name in ("AXIAL", "NORMAL"):
            this = "AXIAL_NORMAL"
        else:  # SIDE belongs to the wind or the axial/normal system
            continue
        if force and force != this:
            raise refusal(ax, f"forces in {this} axes after {force} axes (mixed axis "
                          "systems)", "one force axis system")
        force = this
    return force or "WIND", moment or "BODY"


def read_aerodynamics(el: Node, start: int) -> Aerodynamics:
    """Read ``<aerodynamics>`` into its axes and writers.

    Parameters
    ----------
    el : Node
    start : int
        The order number after the flight-control system's last writer.

    Returns
    -------
    Aerodynamics
    """
    force, moment = _frames(el)
    aero = Aerodynamics(el, force, moment, declared=declared_properties(el))
    order = start
    for f in el.findall("function"):
        if f.get("type") in ("", "pre"):
            order += 1
            aero.writers.extend(function_writers(f, order, "aero"))
    shift = el.find("aero_ref_pt_shift_x")
    if shift is not None:
        f = shift.find("function")
        if f is None:
            raise refusal(shift, "no <function>", "<function> giving the shift in chords")
        aero.rp_shift = parse_function(f)
    axes: dict[int, list] = {}
    for ax in el.findall("axis"):
        terms = []
        for f in ax.findall("function"):
            order += 1
            ws = function_writers(f, order, "aero")
            if not ws:   # an unnamed axis function still counts
                try:
                    expr = parse_function(f)
                except AutopilotError as exc:
                    ws = [Writer((f"aero/unnamed-{order}",), None, order, f, "aero",
                                 error=exc)]
                else:
                    ws = [Writer((f"aero/unnamed-{order}",), expr, order, f, "aero")]
            aero.writers.extend(ws)
            terms.append(AeroTerm(ws[0], f.get("apply_at_cg") == "true"))
        axes[_INDEX[ax.get("name")]] = terms
    for i, terms in axes.items():
        aero.axes[i] = terms
    return aero
