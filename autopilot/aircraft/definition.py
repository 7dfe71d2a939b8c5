"""An aircraft's definition files read into sections, includes resolved.

``read_definition(files)`` reads ``<name>.xml`` and every file it pulls in the way
JSBSim's ``FGFDMExec::LoadModel`` does (``src/FGFDMExec.cpp``): the sections
``metrics`` and ``mass_balance`` (required), ``propulsion``, every ``system``, then
``autopilot`` and ``flight_control`` (the flight-control system runs its channels in
that order: systems, autopilot, flight control), and ``aerodynamics``.  A section with
``file=`` is completed from that file (``autopilot.aircraft.xml.tree.include``;
systems are looked for as ``FGFCS`` does, the rest in the aircraft's folder).  Every
file read is recorded, so the generated code's cache key covers all of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from autopilot.aircraft.locate import AircraftFiles
from autopilot.aircraft.xml.tree import Node, include, read, refusal

#: sections whose ``file=`` is looked for in the aircraft's folder
_MODEL_SECTIONS = ("metrics", "mass_balance", "propulsion", "aerodynamics", "autopilot",
                   "flight_control")


@dataclass
class Definition:
    """The sections of one aircraft definition.

    Attributes
    ----------
    files : AircraftFiles
    root : Node
        ``<fdm_config>`` of the main file.
    metrics, mass_balance : Node
    propulsion, aerodynamics : Node or None
    systems : list of Node
        Every ``<system>``, then ``<autopilot>`` and ``<flight_control>``, in the order
        JSBSim's FCS runs them.
    read_files : list of Path
        Every file read (main file first).
    """

    files: AircraftFiles
    root: Node
    metrics: Node
    mass_balance: Node
    propulsion: Node | None
    aerodynamics: Node | None
    systems: list[Node] = field(default_factory=list)
    read_files: list[Path] = field(default_factory=list)


def _resolve(node: Node, files: AircraftFiles, read_files: list[Path], system: bool) -> Node:
    name = node.get("file")
    if not name:
        return node
    path = files.system_file(name) if system else files.model_file(name)
    if path is None:
        where = ("the aircraft folder, its Systems/ and systems/, and the wheel's systems/"
                 if system else "the aircraft folder")
        raise refusal(node, f"file={name!r} not found in {where}",
                      "a file name relative to the aircraft folder (.xml optional)")
    read_files.append(path)
    return include(node, path)


def read_definition(files: AircraftFiles) -> Definition:
    """Read an aircraft's main file and the section files it names.

    Parameters
    ----------
    files : AircraftFiles

    Returns
    -------
    Definition

    Raises
    ------
    AutopilotError
        A missing or malformed file, a missing required section, an include that does
        not exist (one line: file, line, element).
    """
    root = read(files.main)
    read_files = [files.main]
    if root.tag != "fdm_config":
        raise refusal(root, "the aircraft file's root element must be <fdm_config>",
                      "<fdm_config>")
    sections = {}
    for tag in _MODEL_SECTIONS:
        el = root.find(tag)
        sections[tag] = _resolve(el, files, read_files, False) if el is not None else None
    for tag in ("metrics", "mass_balance"):
        if sections[tag] is None:
            raise refusal(root, f"no <{tag}> section (JSBSim requires it)", f"<{tag}>")
    systems = [_resolve(el, files, read_files, True) for el in root.findall("system")]
    for tag in ("autopilot", "flight_control"):
        if sections[tag] is not None:
            systems.append(sections[tag])
    return Definition(files=files, root=root, metrics=sections["metrics"],
                      mass_balance=sections["mass_balance"],
                      propulsion=sections["propulsion"],
                      aerodynamics=sections["aerodynamics"], systems=systems,
                      read_files=read_files)
