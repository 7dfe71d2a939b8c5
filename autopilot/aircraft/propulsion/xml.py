"""Engines and thrusters of a JSBSim aircraft, read from its XML files.

``read_propulsion(aircraft_file, engine_dir)`` reads the ``<propulsion>`` section of
an aircraft file and, for every ``<engine>``, the engine file and the thruster file
it names, resolved as JSBSim resolves them (``FGPropulsion::FindFullPathName``: the
aircraft's own ``Engines/``, ``engines/``, ``Engine/``, ``engine/`` folders first,
then the root's ``engine/`` folder; ``.xml`` appended unless the name ends with it).
What it keeps is what the propulsion model needs (``autopilot.aircraft.propulsion.entry``):

* per thruster: its location (structural frame: x aft, y right, z up) and the
  transform from the thruster's axes to the body axes (``FGForce``'s ``mT`` from
  ``<orient>`` roll/pitch/yaw, or the ``<pointing>`` vector);
* per propeller (``FGPropeller``): diameter, Ixx, gear ratio, pitch range and
  governor (``minpitch``/``maxpitch``, ``minrpm``/``maxrpm``, ``constspeed``),
  ``ct_factor``/``cp_factor``, ``sense``, ``p_factor``, the ``version`` attribute
  (above 1.0 it flips the sign of the propeller's angular momentum), ``C_THRUST`` and
  ``C_POWER`` (of J, or of J and blade pitch for a variable-pitch propeller) and the
  helical-tip-Mach corrections ``CT_MACH``/``CP_MACH`` if present.

The engine's own physics (``FGPiston``, ``FGTurbine``, ...) is C++ and is not read:
the engine test stand (``autopilot.aircraft.propulsion.stand``) measures it.

Numbers are converted first to JSBSim's internal unit exactly as JSBSim does (its
table in ``src/input_output/FGXMLElement.cpp``), then to SI with exact factors, so a
value equals what JSBSim computes with, to rounding.  Bad input is one line naming
the file, the line and the element (``autopilot.core.errors.AutopilotError``).

All XML passes through one small function, :func:`read_xml`, so a richer reader
(line numbers and ``file=`` includes for the whole aircraft) can replace it.
"""

from __future__ import annotations

import math
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from autopilot.core.errors import AutopilotError

FT_M = 0.3048                      # m per ft (exact)
IN_M = 0.0254                      # m per inch (exact)
SLUG_KG = 14.593902937             # kg per slug (JSBSim FGJSBBase slugtolb * lbtokg)
SLUGFT2_KGM2 = SLUG_KG * FT_M * FT_M

#: JSBSim's conversions to the unit it reads each quantity in (FGXMLElement.cpp,
#: ``convert[...]``); a unit outside these is refused as JSBSim refuses it
_JSBSIM_CONVERT = {
    "IN": {"IN": 1.0, "FT": 12.0, "M": 3.2808399 * 12.0},
    "FT": {"FT": 1.0, "IN": 1.0 / 12.0, "M": 3.2808399, "CM": 0.032808399,
           "KM": 3280.8399},
    "RAD": {"RAD": 1.0, "DEG": 1.0 / (180.0 / math.pi)},
    "SLUG*FT2": {"SLUG*FT2": 1.0, "KG*M2": 1.0 / 1.35594},
}

#: engine elements the propulsion model takes, and the ones it refuses
ENGINE_KINDS = {"piston_engine": "piston", "turbine_engine": "turbine",
                "turboprop_engine": "turboprop", "electric_engine": "electric"}
REFUSED_ENGINES = ("rocket_engine", "brushless_dc_motor")
THRUSTER_KINDS = ("propeller", "direct")
REFUSED_THRUSTERS = ("nozzle", "rotor")
ENGINE_FOLDERS = ("Engines", "engines", "Engine", "engine")


@dataclass
class XmlNode:
    """One XML element: tag, attributes, its own text, children, file and line."""

    tag: str
    attrib: dict
    file: Path
    line: int
    text: str = ""
    children: list = field(default_factory=list)

    def find(self, tag: str):
        """The first child element named ``tag``, or None."""
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list:
        """Every child element named ``tag``, in document order."""
        return [c for c in self.children if c.tag == tag]

    def where(self) -> str:
        """``file:line: <tag name="...">`` for messages."""
        name = self.attrib.get("name")
        label = f'<{self.tag} name="{name}">' if name else f"<{self.tag}>"
        return f"{self.file}:{self.line}: {label}"


def read_xml(path: Path) -> XmlNode:
    """Parse an XML file into ``XmlNode``s that know their file and line.

    Parameters
    ----------
    path : Path

    Returns
    -------
    XmlNode
        The root element.

    Raises
    ------
    AutopilotError
        The file cannot be read or is not well-formed XML (with its line).
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise AutopilotError(f"{path}: cannot read it ({exc.strerror})") from None
    parser = xml.parsers.expat.ParserCreate()
    stack: list[XmlNode] = []
    roots: list[XmlNode] = []

    def start(tag, attrib):
        node = XmlNode(tag, dict(attrib), path, parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(node)
        stack.append(node)

    def end(_tag):
        stack.pop()

    def chars(text):
        if stack:
            stack[-1].text += text

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as exc:
        raise AutopilotError(f"{path}:{exc.lineno}: not well-formed XML "
                             f"({xml.parsers.expat.ErrorString(exc.code)})") from None
    return roots[0]


# ------------------------------------------------------------------ values and units
def fail(node: XmlNode, what: str) -> AutopilotError:
    """The one-line error about ``node``: ``file:line: <element>: what``."""
    return AutopilotError(f"{node.where()}: {what}")


def number(node: XmlNode) -> float:
    """The element's text as a number (as JSBSim's ``GetDataAsNumber``)."""
    text = node.text.strip()
    try:
        value = float(text)
    except ValueError:
        raise fail(node, f"{text[:20]!r} is not a number") from None
    if not math.isfinite(value):
        raise fail(node, f"{text[:20]!r}: allowed a finite number")
    return value


def _factor(node: XmlNode, target: str) -> float:
    unit = node.attrib.get("unit")
    if unit is None:
        return 1.0
    table = _JSBSIM_CONVERT[target]
    if unit not in table:
        raise fail(node, f'unit="{unit}"; allowed: {", ".join(table)}')
    return table[unit]


def value_as(parent: XmlNode, tag: str, target: str, default=None):
    """Child ``tag`` of ``parent`` in JSBSim's unit ``target`` (None: no such child)."""
    node = parent.find(tag)
    if node is None:
        return default
    return number(node) * _factor(node, target)


def triplet(node: XmlNode, target: str) -> tuple[float, float, float]:
    """(x|roll, y|pitch, z|yaw) of ``node`` in ``target`` units (absent: 0)."""
    k = _factor(node, target)
    out = []
    for first, second in (("x", "roll"), ("y", "pitch"), ("z", "yaw")):
        item = node.find(first)
        if item is None:
            item = node.find(second)
        out.append(number(item) * k if item is not None else 0.0)
    return tuple(out)


# ------------------------------------------------------------------ tables
@dataclass(frozen=True)
class Table:
    """A JSBSim lookup table of one or two keys (``FGTable``).

    Attributes
    ----------
    name : str
    rows : ndarray
        Row keys (increasing).
    cols : ndarray or None
        Column keys (increasing) of a 2-D table; None for 1-D.
    data : ndarray
        (n_rows,) or (n_rows, n_cols).
    where : str
        ``file:line: <table ...>`` of its definition.
    """

    name: str
    rows: np.ndarray
    cols: np.ndarray | None
    data: np.ndarray
    where: str

    @property
    def ndim(self) -> int:
        """1 or 2."""
        return 1 if self.cols is None else 2


def _rows_of(node: XmlNode) -> tuple[list[list[float]], list[int]]:
    """The numbers of each non-empty line of a <tableData>, and each line's number."""
    rows, lines = [], []
    for offset, line in enumerate(node.text.splitlines()):
        if not line.strip():
            continue
        try:
            rows.append([float(v) for v in line.split()])
        except ValueError:
            raise AutopilotError(f"{node.file}:{node.line + offset}: <tableData>: "
                                 f"{line.strip()[:30]!r} is not a row of numbers") from None
        lines.append(node.line + offset)
    return rows, lines


def _increasing(node: XmlNode, keys: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(keys)) or np.any(np.diff(keys) <= 0.0):
        raise fail(node, f"its {what} keys are not increasing")
    return keys


def read_table(node: XmlNode) -> Table:
    """A ``<table>`` element, its dimension inferred as ``FGTable`` infers it.

    One row of 2 numbers per line is 1-D; a first line of n column keys followed by
    lines of 1 + n numbers is 2-D.  Anything else (a ragged row, 3-D breakpoints,
    keys not increasing, no data) is refused with the element's file and line.
    """
    data_node = node.find("tableData")
    if data_node is None or len(node.findall("tableData")) != 1:
        raise fail(node, "needs exactly one <tableData> (1-D or 2-D)")
    rows, lines = _rows_of(data_node)
    if not rows:
        raise fail(node, "<tableData> is empty")
    name = node.attrib.get("name", "")
    if len(rows) > 1 and len(rows[1]) == len(rows[0]) + 1:
        for row, line in zip(rows[1:], lines[1:], strict=True):
            if len(row) != len(rows[1]):
                raise fail(node, f"line {line} has {len(row)} numbers; this 2-D table's "
                                 f"rows have {len(rows[1])} (a row key and {len(rows[0])} "
                                 "values)")
        cols = _increasing(node, np.array(rows[0]), "column")
        body = np.array(rows[1:])
        keys = _increasing(node, body[:, 0], "row")
        return Table(name, keys, cols, body[:, 1:], node.where())
    for row, line in zip(rows, lines, strict=True):
        if len(row) != 2:
            raise fail(node, f"line {line} has {len(row)} numbers; a 1-D table needs 2 per "
                             "row (a 2-D one: a row of n column keys, then rows of 1 + n)")
    body = np.array(rows)
    return Table(name, _increasing(node, body[:, 0], "row"), None, body[:, 1], node.where())


# ------------------------------------------------------------------ the model's data
@dataclass(frozen=True)
class Propeller:
    """An ``FGPropeller``'s data.

    SI units, except the blade pitch in degrees (as JSBSim's tables), rpm, and
    ``p_factor_in``: JSBSim's p_factor, the acting point's shift in inches per radian
    of inflow angle.  ``sense`` is +1 clockwise seen from behind; ``sense_multiplier``
    is -1 for a propeller file of version > 1 (FGPropeller flips the angular
    momentum's sign for those).
    """

    name: str
    file: Path
    diameter_m: float
    ixx_kgm2: float
    gear_ratio: float
    min_pitch_deg: float
    max_pitch_deg: float
    min_rpm: float
    max_rpm: float
    constant_speed: bool
    ct_factor: float
    cp_factor: float
    sense: float
    sense_multiplier: float
    p_factor_in: float
    c_thrust: Table
    c_power: Table
    ct_mach: Table | None
    cp_mach: Table | None

    @property
    def variable_pitch(self) -> bool:
        """FGPropeller's test: a variable-pitch propeller has maxpitch != minpitch."""
        return self.max_pitch_deg != self.min_pitch_deg


@dataclass(frozen=True)
class Thruster:
    """Where and along what a thruster acts, and its propeller if it has one.

    Attributes
    ----------
    kind : str
        ``"propeller"`` or ``"direct"``.
    file : Path or None
    location_in : tuple of 3 float
        Structural frame (x aft, y right, z up), inches (JSBSim's unit).
    transform : tuple of 9 float
        Row-major 3x3 matrix from the thruster's axes (x along the thrust) to the
        body axes (``FGForce::UpdateCustomTransformMatrix``).
    orient_rad : tuple of 3 float or None
        (roll, pitch, yaw) from ``<orient>``; None when ``<pointing>`` gives it.
    propeller : Propeller or None
    """

    kind: str
    file: Path | None
    location_in: tuple
    transform: tuple
    orient_rad: tuple | None
    propeller: Propeller | None

    @property
    def location_m(self) -> tuple:
        """The location in metres (structural frame)."""
        return tuple(v * IN_M for v in self.location_in)


@dataclass(frozen=True)
class Engine:
    """One engine of the aircraft: its kind, files and thruster."""

    index: int
    kind: str
    name: str
    file: Path | None
    thruster: Thruster
    where: str


@dataclass(frozen=True)
class PropulsionSpec:
    """Everything read for an aircraft's propulsion.

    Attributes
    ----------
    aircraft_file : Path
    engine_dir : Path
        The root ``engine/`` folder searched after the aircraft's own.
    engines : tuple of Engine
    files : tuple of Path
        Every file read (aircraft, engine and thruster files), for the cache key.
    """

    aircraft_file: Path
    engine_dir: Path
    engines: tuple
    files: tuple

    @property
    def aircraft_dir(self) -> Path:
        """The aircraft's folder."""
        return self.aircraft_file.parent


# ------------------------------------------------------------------ files
def resolve_engine_file(name: str, node: XmlNode, aircraft_dir: Path, engine_dir: Path):
    """The file an engine or thruster ``file=`` attribute names, found as JSBSim does.

    ``FGPropulsion::FindFullPathName``: the aircraft's ``Engines``, ``engines``,
    ``Engine`` and ``engine`` folders, then the root's engine folder; ``.xml`` is
    appended unless the name ends with it; an absolute name is taken as it is.
    """
    fname = name if name.endswith(".xml") else name + ".xml"
    if Path(fname).is_absolute():
        candidates = [Path(fname)]
    else:
        candidates = [aircraft_dir / d / fname for d in ENGINE_FOLDERS]
        candidates.append(engine_dir / fname)
    for path in candidates:
        if path.is_file():
            return path
    raise fail(node, f'file="{name}": no {fname} in {aircraft_dir}/Engines/ (or engines/, '
                     f"Engine/, engine/) nor in {engine_dir}/")


def _included(node: XmlNode, aircraft_dir: Path, engine_dir: Path, files: list):
    """The element a ``file=`` attribute loads (FGModelLoader::Open), or ``node`` itself."""
    name = node.attrib.get("file")
    if not name:
        return node
    path = resolve_engine_file(name, node, aircraft_dir, engine_dir)
    files.append(path)
    return read_xml(path)


def _definition(node: XmlNode, doc: XmlNode, kinds, refused, what: str):
    """The child that defines an engine or thruster: the loaded file's root or a child."""
    for candidate in (doc, *doc.children, *node.children):
        if candidate.tag in kinds:
            return candidate
    for candidate in (doc, *doc.children, *node.children):
        if candidate.tag in refused:
            raise fail(candidate, f"{what} type <{candidate.tag}> is not modelled; "
                                  f"allowed: {', '.join(kinds)}")
    found = doc.tag if doc is not node else "none"
    raise fail(doc if doc is not node else node,
               f"unknown {what} type <{found}>; allowed: {', '.join(kinds)}")


def _transform(thr: XmlNode) -> tuple[tuple, tuple | None]:
    """(row-major mT, orient) of a thruster (FGThruster constructor, FGForce)."""
    pointing = thr.find("pointing")
    if pointing is not None:
        px, py, pz = triplet(pointing, "RAD")
        return (px, 0.0, 0.0, py, 0.0, 0.0, pz, 0.0, 0.0), None
    orient = thr.find("orient")
    roll, pitch, yaw = triplet(orient, "RAD") if orient is not None else (0.0, 0.0, 0.0)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    cy, sy = math.cos(yaw), math.sin(yaw)
    mt = (cp * cy, sr * sp * cy - cr * sy, cr * cy * sp + sr * sy,
          cp * sy, sr * sp * sy + cr * cy, cr * sy * sp - sr * cy,
          -sp, sr * cp, cr * cp)
    return mt, (roll, pitch, yaw)


def _prop_tables(doc: XmlNode, variable: bool) -> dict:
    tables = {}
    for node in doc.findall("table"):
        name = node.attrib.get("name", "")
        if name not in ("C_THRUST", "C_POWER", "CT_MACH", "CP_MACH"):
            raise fail(node, "unknown propeller table; allowed: C_THRUST, C_POWER, "
                             "CT_MACH, CP_MACH")
        tables[name] = tab = read_table(node)
        want = 2 if variable and name in ("C_THRUST", "C_POWER") else 1
        if tab.ndim != want:
            shape = ("2-D (J x blade pitch, for a variable-pitch propeller)" if want == 2
                     else "1-D (of J)" if name.startswith("C_") else "1-D (of tip Mach)")
            raise fail(node, f"is {tab.ndim}-D; allowed: {shape}")
    for name in ("C_THRUST", "C_POWER"):
        if name not in tables:
            raise fail(doc, f"has no <table name=\"{name}\">; a propeller needs C_THRUST "
                            "and C_POWER")
    return tables


def _plain(parent: XmlNode, tag: str, default: float) -> float:
    """A child read as a plain number, no unit (JSBSim's FindElementValueAsNumber)."""
    node = parent.find(tag)
    return default if node is None else number(node)


def read_propeller(doc: XmlNode, thr: XmlNode) -> Propeller:
    """An FGPropeller from its ``<propeller>`` element and the aircraft's ``<thruster>``."""
    plain = {t: _plain(doc, t, 0.0) for t in ("minpitch", "maxpitch", "minrpm", "maxrpm")}
    constant = doc.find("maxrpm") is not None
    if doc.find("constspeed") is not None:
        constant = number(doc.find("constspeed")) != 0.0
    sense_node, pf_node = thr.find("sense"), thr.find("p_factor")
    p_factor = number(pf_node) if pf_node is not None else 0.0
    if p_factor < 0.0:
        raise fail(pf_node, f"{p_factor:g}; allowed: >= 0 (FGPropeller)")
    version = doc.attrib.get("version")
    try:
        newer = version is not None and float(version) > 1.0
    except ValueError:
        raise fail(doc, f'version="{version}" is not a number') from None
    variable = plain["maxpitch"] != plain["minpitch"]
    tabs = _prop_tables(doc, variable)
    ixx = max(value_as(doc, "ixx", "SLUG*FT2", 1e-6), 1e-6)
    dia = max(value_as(doc, "diameter", "FT", 0.001), 0.001)
    gear = max(_plain(doc, "gearratio", 1.0), 0.001)
    return Propeller(
        name=doc.attrib.get("name", ""), file=doc.file,
        diameter_m=dia * FT_M, ixx_kgm2=ixx * SLUGFT2_KGM2, gear_ratio=gear,
        min_pitch_deg=plain["minpitch"], max_pitch_deg=plain["maxpitch"],
        min_rpm=plain["minrpm"], max_rpm=plain["maxrpm"], constant_speed=constant,
        ct_factor=_plain(doc, "ct_factor", 1.0), cp_factor=_plain(doc, "cp_factor", 1.0),
        sense=1.0 if sense_node is None or number(sense_node) >= 0.0 else -1.0,
        sense_multiplier=-1.0 if newer else 1.0, p_factor_in=p_factor,
        c_thrust=tabs["C_THRUST"], c_power=tabs["C_POWER"],
        ct_mach=tabs.get("CT_MACH"), cp_mach=tabs.get("CP_MACH"))


def read_thruster(thr: XmlNode, aircraft_dir: Path, engine_dir: Path, files: list):
    """A ``<thruster>`` element of the aircraft file with the file it names."""
    doc = _included(thr, aircraft_dir, engine_dir, files)
    defn = _definition(thr, doc, THRUSTER_KINDS, REFUSED_THRUSTERS, "thruster")
    loc = thr.find("location")
    if loc is None:
        raise fail(thr, "has no <location> (x, y, z of the thrust's point)")
    mt, orient = _transform(thr)
    prop = read_propeller(defn, thr) if defn.tag == "propeller" else None
    return Thruster(kind=defn.tag, file=defn.file if defn is not thr else None,
                    location_in=triplet(loc, "IN"), transform=mt, orient_rad=orient,
                    propeller=prop)


def read_propulsion(aircraft_file: Path, engine_dir: Path) -> PropulsionSpec:
    """Read every engine and thruster of an aircraft.

    Parameters
    ----------
    aircraft_file : Path
        The aircraft's main file (``<fdm_config>``), e.g. ``aircraft/c172p/c172p.xml``.
    engine_dir : Path
        The JSBSim root's ``engine/`` folder.

    Returns
    -------
    PropulsionSpec
        No engines for an aircraft without a ``<propulsion>`` section (a glider).

    Raises
    ------
    AutopilotError
        One line naming the file, line and element: a missing file or thruster, an
        unknown or unmodelled engine or thruster type, a table with a wrong shape.
    """
    aircraft_file, engine_dir = Path(aircraft_file), Path(engine_dir)
    aircraft_dir = aircraft_file.parent
    files = [aircraft_file]
    root = read_xml(aircraft_file)
    prop = root.find("propulsion")
    if prop is not None and prop.attrib.get("file"):
        name = prop.attrib["file"]
        path = aircraft_dir / (name if name.endswith(".xml") else name + ".xml")
        if not path.is_file():
            raise fail(prop, f'file="{name}": no such file in {aircraft_dir}')
        files.append(path)
        prop = read_xml(path)
    engines = []
    for index, node in enumerate(prop.findall("engine") if prop is not None else []):
        doc = _included(node, aircraft_dir, engine_dir, files)
        defn = _definition(node, doc, ENGINE_KINDS, REFUSED_ENGINES, "engine")
        thr = node.find("thruster")
        if thr is None:
            raise fail(node, "has no <thruster> (JSBSim needs one per engine)")
        engines.append(Engine(
            index=index, kind=ENGINE_KINDS[defn.tag], name=defn.attrib.get("name", ""),
            file=defn.file if defn is not node else None,
            thruster=read_thruster(thr, aircraft_dir, engine_dir, files),
            where=node.where()))
    return PropulsionSpec(aircraft_file, engine_dir, tuple(engines), tuple(files))
