"""JSBSim XML read with line numbers, ``file=`` includes resolved, one-line errors.

``read(path)`` parses a file into ``Node`` objects that remember their file and line,
so every refusal can say where: ``<file>:<line>: <element>: what; allowed ...``
(``refusal``).  ``Node.lines`` gives an element's text as JSBSim's ``Element`` holds
it: the character data split into lines, each stripped, empty lines dropped.

Includes follow JSBSim (``src/input_output/FGModelLoader.cpp``, ``FGModel::Upload``
in ``src/models/FGModel.cpp``): an element with a ``file`` attribute is completed by
the root element of that file, which must carry the same tag; the file's attributes
are merged in and its children appended after the element's own.  Where the file is
looked for depends on the section (``locate.py``).
"""

from __future__ import annotations

import xml.parsers.expat
from pathlib import Path

from autopilot.core.errors import AutopilotError
from autopilot.core.units import allowed, factor


class Node:
    """One XML element: tag, attributes, text, children, and where it was written.

    Parameters
    ----------
    tag : str
    attrib : dict of str
    file : Path
    line : int
    """

    __slots__ = ("tag", "attrib", "file", "line", "children", "parent", "_text")

    def __init__(self, tag: str, attrib: dict, file: Path, line: int):
        self.tag = tag
        self.attrib = dict(attrib)
        self.file = Path(file)
        self.line = int(line)
        self.children: list[Node] = []
        self.parent: Node | None = None
        self._text: list[str] = []

    # -- content -----------------------------------------------------------------
    @property
    def text(self) -> str:
        """The element's own character data (children's text excluded)."""
        return "".join(self._text)

    @property
    def lines(self) -> list[str]:
        """The character data as JSBSim's data lines: stripped, empty ones dropped."""
        return [s.strip() for s in self.text.splitlines() if s.strip()]

    def get(self, name: str, default: str = "") -> str:
        """An attribute's value, ``default`` if absent."""
        return self.attrib.get(name, default)

    def find(self, tag: str) -> Node | None:
        """The first child with this tag, or None (JSBSim's ``FindElement``)."""
        for c in self.children:
            if c.tag == tag:
                return c
        return None

    def findall(self, tag: str) -> list[Node]:
        """Every child with this tag, in document order."""
        return [c for c in self.children if c.tag == tag]

    def iter(self, tag: str):
        """This element and its descendants with this tag, depth first."""
        if self.tag == tag:
            yield self
        for c in self.children:
            yield from c.iter(tag)

    def where(self) -> str:
        """``file:line`` of this element."""
        return f"{self.file}:{self.line}"

    # -- values ------------------------------------------------------------------
    def number(self) -> float:
        """The element's text as one number (JSBSim's ``GetDataAsNumber``)."""
        lines = self.lines
        if len(lines) != 1:
            got = "no data" if not lines else f"{len(lines)} lines"
            raise refusal(self, f"expected one number, got {got}")
        return parse_number(self, lines[0])

    def __repr__(self) -> str:
        return f"<Node {self.tag} {self.where()}>"


def parse_number(node: Node, text: str) -> float:
    """``text`` (written in ``node``) as a float, or a one-line refusal."""
    try:
        value = float(text)
    except ValueError:
        raise refusal(node, f"{text!r} is not a number") from None
    if value != value:
        raise refusal(node, f"{text!r} is not a number")
    return value


def refusal(node: Node | None, what: str, allowed: str | None = None,
            file: Path | None = None) -> AutopilotError:
    """The project's one-line error for something in an aircraft file.

    Parameters
    ----------
    node : Node or None
        The element at fault (gives file, line and element name).
    what : str
        What is wrong.
    allowed : str, optional
        What would be accepted.
    file : Path, optional
        The file, when there is no element (a missing file).

    Returns
    -------
    AutopilotError
        ``<file>:<line>: <element>: what; allowed ...`` (to be raised).
    """
    if node is not None:
        head = f"{node.file}:{node.line}: <{node.tag}>: "
    else:
        head = f"{file}: "
    msg = head + what
    if allowed:
        msg += f"; allowed: {allowed}"
    return AutopilotError(msg)


def read(path: Path) -> Node:
    """Parse one XML file into Nodes with file and line numbers.

    Parameters
    ----------
    path : Path

    Returns
    -------
    Node
        The root element.

    Raises
    ------
    AutopilotError
        The file is missing or unreadable, or not well-formed XML (with the line).
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise AutopilotError(f"{path}: cannot read: {exc.strerror or exc}") from None
    parser = xml.parsers.expat.ParserCreate()
    stack: list[Node] = []
    root: list[Node] = []

    def start(tag, attrib):
        node = Node(tag, attrib, path, parser.CurrentLineNumber)
        if stack:
            node.parent = stack[-1]
            stack[-1].children.append(node)
        else:
            root.append(node)
        stack.append(node)

    def end(_tag):
        stack.pop()

    def chars(data):
        if stack:
            stack[-1]._text.append(data)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as exc:
        msg = xml.parsers.expat.ErrorString(exc.code)
        raise AutopilotError(f"{path}:{exc.lineno}: XML: {msg} (column {exc.offset + 1}); "
                             "allowed: well-formed XML") from None
    return root[0]


def include(node: Node, path: Path) -> Node:
    """Complete ``node`` by the file it names, as JSBSim's model loader does.

    The file's root must have ``node``'s tag; its attributes are merged into
    ``node`` (the node's own win) and its children appended after the node's own.
    ``node`` is changed in place and returned.
    """
    doc = read(path)
    if doc.tag != node.tag:
        raise refusal(node, f"file={node.get('file')!r} holds <{doc.tag}>, "
                      f"expected <{node.tag}>")
    for k, v in doc.attrib.items():
        node.attrib.setdefault(k, v)
    for c in doc.children:
        c.parent = node
        node.children.append(c)
    return node


def converted(node: Node, target: str) -> float:
    """``node``'s number in JSBSim's unit ``target`` (its ``unit`` attribute applied).

    JSBSim's ``FindElementValueAsNumberConvertTo`` (``FGXMLElement.cpp``): no ``unit``
    attribute means the value is already in ``target``.
    """
    unit = node.get("unit")
    f = factor(unit, target)
    if f is None:
        raise refusal(node, f"unit {unit!r} cannot be converted to {target}",
                      allowed(target))
    return node.number() * f


def child_value(parent: Node, tag: str, target: str, default: float | None = None) -> float:
    """The converted number of ``parent``'s first ``<tag>``; ``default`` if absent.

    Raises a refusal naming ``parent`` when the child is missing and no default is
    given.
    """
    el = parent.find(tag)
    if el is None:
        if default is None:
            raise refusal(parent, f"no <{tag}>", f"<{tag}> with a number in {target}")
        return default
    return converted(el, target)


def triplet(node: Node, target: str) -> tuple[float, float, float]:
    """A location or orientation (``x/y/z`` or ``roll/pitch/yaw``), unit applied.

    JSBSim's ``FindElementTripletConvertTo``: the ``unit`` attribute is the
    element's, a missing component is 0.
    """
    unit = node.get("unit")
    f = factor(unit, target)
    if f is None:
        raise refusal(node, f"unit {unit!r} cannot be converted to {target}",
                      allowed(target))
    out = []
    for a, b in (("x", "roll"), ("y", "pitch"), ("z", "yaw")):
        el = node.find(a) or node.find(b)
        out.append(el.number() * f if el is not None else 0.0)
    return out[0], out[1], out[2]
