"""The intermediate representation of JSBSim's functions, tables and FCS components.

An expression is a tree of four node kinds:

* ``Const(value)``: a number;
* ``Ref(name, sign)``: a property, read with a sign (JSBSim accepts ``-name``);
* ``Op(op, args, params)``: an operator of ``ops.OPS`` applied to sub-expressions,
  ``params`` holding fixed numbers some operators carry (an aerosurface scale's
  domain and range);
* ``Lookup(keys, table)``: a table (``tables.Table1``/``Table2``/``TableN``) read at
  the values of its key expressions, JSBSim's ``FGTable`` semantics.

Every node remembers the XML element it came from (``node``), so a refusal found
late (an unknown property, a nonlinear use of alpha-dot) still names the file and
the line.  Nodes are immutable; transformations build new trees.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from autopilot.aircraft.xml.tree import Node


@dataclass(frozen=True, eq=False)
class Expr:
    """Base of the expression nodes; ``node`` is the XML element it was read from."""

    node: Node | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True, eq=False)
class Const(Expr):
    """A number."""

    value: float = 0.0


@dataclass(frozen=True, eq=False)
class Ref(Expr):
    """A property, times ``sign`` (+1 or -1)."""

    name: str = ""
    sign: float = 1.0


@dataclass(frozen=True, eq=False)
class Op(Expr):
    """An operator applied to ``args`` (``ops.OPS`` lists them)."""

    op: str = ""
    args: tuple = ()
    params: tuple = ()


@dataclass(frozen=True, eq=False)
class Lookup(Expr):
    """A table read at ``keys`` (row, column, table keys, in that order)."""

    keys: tuple = ()
    table: object = None


def const(value: float, node: Node | None = None) -> Const:
    """A constant node."""
    return Const(node=node, value=float(value))


def op(name: str, args, node: Node | None = None, params=()) -> Op:
    """An operator node."""
    return Op(node=node, op=name, args=tuple(args), params=tuple(params))


def children(e: Expr) -> tuple:
    """The sub-expressions of ``e``."""
    if isinstance(e, Op):
        return e.args
    if isinstance(e, Lookup):
        return e.keys
    return ()


def rebuild(e: Expr, new_children) -> Expr:
    """``e`` with its sub-expressions replaced (same kind, node and parameters)."""
    new_children = tuple(new_children)
    if isinstance(e, Op):
        return Op(node=e.node, op=e.op, args=new_children, params=e.params)
    if isinstance(e, Lookup):
        return Lookup(node=e.node, keys=new_children, table=e.table)
    return e


def walk(e: Expr):
    """Every node of the tree, parents before children."""
    stack = [e]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(reversed(children(n)))


def transform(e: Expr, fn) -> Expr:
    """Rebuild bottom-up: ``fn(node_with_new_children)`` at every node."""
    kids = children(e)
    if kids:
        e = rebuild(e, (transform(k, fn) for k in kids))
    return fn(e)


def describe(e: Expr) -> str:
    """A short text form for messages and docs (``product(aero/qbar-psf, 0.027)``)."""
    if isinstance(e, Const):
        return f"{e.value:g}"
    if isinstance(e, Ref):
        return ("-" if e.sign < 0 else "") + e.name
    if isinstance(e, Op):
        return f"{e.op}({', '.join(describe(a) for a in e.args)})"
    if isinstance(e, Lookup):
        return f"table{len(e.keys)}({', '.join(describe(k) for k in e.keys)})"
    return repr(e)
