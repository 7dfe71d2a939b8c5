"""JSBSim's tables (``FGTable``): reading, validation, evaluation and folding.

Semantics (JSBSim ``src/math/FGTable.cpp``, ``GetValue``):

* 1-D: linear between breakpoints, the end values outside them (no extrapolation);
  inside, with ``x0 < key <= x1`` the value is ``f (y1 - y0) + y0``,
  ``f = (key - x0) / (x1 - x0)``;
* 2-D (``<tableData>`` whose first line holds the column breakpoints): the column
  and row fractions are each clamped to [0, 1], the rows interpolated first, then the
  columns; a single data column makes it a 1-D table of the row key, a single row a
  1-D table of the column key;
* 3-D and more: several ``<tableData breakPoint="...">`` children, each a table of one
  dimension less; the outermost key (``lookup="table"``) is clamped at the first and
  last breakpoint and interpolated between the two neighbouring sub-tables.

Reading follows ``FGTable``'s checks: the number of columns infers the dimension, only
numeric characters are allowed, breakpoints must increase, every cell must be
filled and the declared lookup axes must match the data.  A table any of whose keys
is a frozen constant is folded to a table of fewer keys (``fold``), exactly, so the
compiled model looks up only what varies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from autopilot.aircraft.xml.tree import Node, refusal

_NUMERIC = set("0123456789.-+eE \t\n\r")


@dataclass(frozen=True, eq=False)
class Table1:
    """A 1-D table: breakpoints ``x`` and values ``y``."""

    x: np.ndarray
    y: np.ndarray

    ndim = 1


@dataclass(frozen=True, eq=False)
class Table2:
    """A 2-D table: row breakpoints, column breakpoints, values[row, column]."""

    rows: np.ndarray
    cols: np.ndarray
    v: np.ndarray

    ndim = 2


@dataclass(frozen=True, eq=False)
class TableN:
    """A table of 3 or more keys: breakpoints of the last key and one sub-table each."""

    bps: np.ndarray
    subs: tuple

    @property
    def ndim(self) -> int:
        """Number of keys."""
        return self.subs[0].ndim + 1


# -- reading -------------------------------------------------------------------------
def _rows(el: Node) -> tuple[list[list[float]], list[int]]:
    """The rows of numbers of a ``<tableData>`` and the file line of each."""
    out, lines = [], []
    for k, line in enumerate(el.text.splitlines()):
        s = line.strip()
        if not s:
            continue
        if set(s) - _NUMERIC:
            raise refusal(el, f"illegal character in table data line {el.line + k}: {s!r}",
                          "numbers separated by blanks")
        try:
            out.append([float(t) for t in s.split()])
        except ValueError:
            raise refusal(el, f"not a number in table data line {el.line + k}: {s!r}",
                          "numbers separated by blanks") from None
        lines.append(el.line + k)
    if not out:
        raise refusal(el, "<tableData> is empty", "rows of numbers")
    return out, lines


def _increasing(el: Node, values, what: str) -> None:
    v = np.asarray(values)
    bad = np.nonzero(np.diff(v) <= 0)[0]
    if len(bad):
        i = int(bad[0]) + 1
        raise refusal(el, f"{what} breakpoints do not increase: {v[i - 1]:g} then "
                      f"{v[i]:g}", "strictly increasing breakpoints")


def read_leaf(el: Node):
    """A ``<tableData>`` of numbers as a Table1 or Table2 (``FGTable``'s inference)."""
    rows, lines = _rows(el)
    n0 = len(rows[0])
    if len(rows) >= 2 and len(rows[1]) == n0 + 1:
        for r, line in zip(rows[1:], lines[1:], strict=True):
            if len(r) != n0 + 1:
                raise refusal(el, f"line {line}: a row of a 2-D table with {len(r)} "
                              f"numbers, expected {n0 + 1}", f"{n0 + 1} numbers per row "
                              "(the row breakpoint and one value per column)")
        cols = np.array(rows[0])
        data = np.array(rows[1:])
        _increasing(el, cols, "column")
        _increasing(el, data[:, 0], "row")
        return Table2(rows=data[:, 0].copy(), cols=cols, v=data[:, 1:].copy())
    for r, line in zip(rows, lines, strict=True):
        if len(r) != 2:
            raise refusal(el, f"line {line}: {len(r)} numbers, neither a 1-D table row "
                          "(2) nor a 2-D table (column breakpoints first, then one more "
                          "number per row)", "2 numbers per row (1-D) or a 2-D layout")
    data = np.array(rows)
    _increasing(el, data[:, 0], "row")
    return Table1(x=data[:, 0].copy(), y=data[:, 1].copy())


def read_table_data(el: Node):
    """The data of a ``<table>`` (or of a nested ``<tableData>``) as a table object."""
    subs = el.findall("tableData")
    if el.tag == "tableData" and not subs:
        return read_leaf(el)
    if el.tag != "tableData" and len(subs) == 1:
        return read_leaf(subs[0])
    if len(subs) > 1:
        bps, tabs = [], []
        for s in subs:
            bp = s.get("breakPoint")
            if not bp:
                raise refusal(s, "missing breakPoint on a nested <tableData>",
                              "<tableData breakPoint=\"number\">")
            try:
                bps.append(float(bp))
            except ValueError:
                raise refusal(s, f"breakPoint {bp!r} is not a number") from None
            tabs.append(read_table_data(s))
        if tabs[0].ndim < 2:
            raise refusal(subs[0], "the sub-tables of a 3-D table must be 2-D",
                          "2-D <tableData> blocks")
        for s, t in zip(subs, tabs, strict=True):
            if t.ndim != tabs[0].ndim:
                raise refusal(s, f"sub-table is {t.ndim}-D, the first is "
                              f"{tabs[0].ndim}-D", "sub-tables of one dimension")
        _increasing(el, bps, "table")
        return TableN(bps=np.array(bps), subs=tuple(tabs))
    raise refusal(el, "<tableData> elements are missing", "<tableData> with the numbers")


# -- evaluation (numpy, vectorized) --------------------------------------------------
def _eval1(x, y, key):
    key = np.asarray(key, dtype=float)
    n = len(x)
    if n == 1:
        return np.full_like(key, y[0])
    i = np.clip(np.searchsorted(x, key, side="left"), 1, n - 1)
    x0, y0 = x[i - 1], y[i - 1]
    val = (key - x0) / (x[i] - x0) * (y[i] - y0) + y0
    return np.where(key <= x[0], y[0], np.where(key >= x[-1], y[-1], val))


def _frac(bp, key):
    n = len(bp)
    i = np.clip(np.searchsorted(bp, key, side="left"), 1, n - 1)
    f = np.clip((key - bp[i - 1]) / (bp[i] - bp[i - 1]), 0.0, 1.0)
    return i, f


def _eval2(t: Table2, rk, ck):
    rk = np.asarray(rk, dtype=float)
    ck = np.asarray(ck, dtype=float)
    nr, nc = t.v.shape
    if nc == 1:
        return _eval1(t.rows, t.v[:, 0], rk)
    c, cf = _frac(t.cols, ck)
    if nr == 1:
        y0 = t.v[0, c - 1]
        return cf * (t.v[0, c] - y0) + y0
    r, rf = _frac(t.rows, rk)
    col1 = rf * t.v[r, c - 1] + (1.0 - rf) * t.v[r - 1, c - 1]
    col2 = rf * t.v[r, c] + (1.0 - rf) * t.v[r - 1, c]
    return cf * (col2 - col1) + col1


def evaluate(t, keys):
    """The table's value at ``keys`` (sequence of arrays: row, column, table ...)."""
    if isinstance(t, Table1):
        return _eval1(t.x, t.y, keys[0])
    if isinstance(t, Table2):
        return _eval2(t, keys[0], keys[1])
    outer = np.asarray(keys[t.ndim - 1], dtype=float)
    vals = np.array([np.broadcast_to(evaluate(s, keys), outer.shape) for s in t.subs])
    n = len(t.bps)
    i = np.clip(np.searchsorted(t.bps, outer, side="left"), 1, n - 1)
    f = (outer - t.bps[i - 1]) / (t.bps[i] - t.bps[i - 1])
    idx = np.arange(outer.size).reshape(outer.shape)
    y0 = vals.reshape(n, -1)[i - 1, idx.ravel()].reshape(outer.shape)
    y1 = vals.reshape(n, -1)[i, idx.ravel()].reshape(outer.shape)
    val = f * (y1 - y0) + y0
    return np.where(outer <= t.bps[0], vals[0], np.where(outer >= t.bps[-1], vals[-1], val))


# -- folding constant keys -------------------------------------------------------------
def _same_grid(a, b) -> bool:
    return (isinstance(a, Table2) and isinstance(b, Table2) and a.v.shape == b.v.shape
            and np.array_equal(a.rows, b.rows) and np.array_equal(a.cols, b.cols))


def fold(t, consts):
    """Fold the constant keys of a table.

    Parameters
    ----------
    t : Table1, Table2 or TableN
    consts : list of float or None
        Per key (row, column, table ...): its constant value, or None if it varies.

    Returns
    -------
    (table, kept) or (float, ())
        The reduced table and the indices of the keys it still reads; a number when
        every key it depends on is constant.  Tables that cannot be reduced exactly
        are returned unchanged with all their keys.
    """
    consts = list(consts)
    if all(c is not None for c in consts):
        return float(evaluate(t, [np.array(c) for c in consts])), ()
    if isinstance(t, Table1):
        return t, (0,)
    if isinstance(t, Table2):
        return _fold2(t, consts[0], consts[1])
    return _foldn(t, consts)


def _fold2(t: Table2, rc, cc):
    nr, nc = t.v.shape
    if nc == 1:
        if rc is not None:
            return float(_eval1(t.rows, t.v[:, 0], rc)), ()
        return Table1(t.rows, t.v[:, 0].copy()), (0,)
    if nr == 1:
        if cc is not None:
            return float(_eval2(t, 0.0, cc)), ()
        return Table1(t.cols, t.v[0].copy()), (1,)
    if rc is not None:
        r, rf = _frac(t.rows, np.asarray(rc, dtype=float))
        w = rf * t.v[r] + (1.0 - rf) * t.v[r - 1]
        return Table1(t.cols, np.asarray(w, dtype=float)), (1,)
    if cc is not None:
        c, cf = _frac(t.cols, np.asarray(cc, dtype=float))
        u = cf * (t.v[:, c] - t.v[:, c - 1]) + t.v[:, c - 1]
        return Table1(t.rows, np.asarray(u, dtype=float)), (0,)
    return t, (0, 1)


def _foldn(t: TableN, consts):
    outer = consts[t.ndim - 1]
    inner = consts[: t.ndim - 1]
    if outer is not None:
        n = len(t.bps)
        if outer <= t.bps[0] or n == 1:
            return fold(t.subs[0], inner)
        if outer >= t.bps[-1]:
            return fold(t.subs[-1], inner)
        i = int(np.searchsorted(t.bps, outer, side="left"))
        a, b = t.subs[i - 1], t.subs[i]
        if _same_grid(a, b):
            f = (outer - t.bps[i - 1]) / (t.bps[i] - t.bps[i - 1])
            return fold(Table2(a.rows, a.cols, f * (b.v - a.v) + a.v), inner)
        return t, tuple(range(t.ndim))
    if all(c is not None for c in inner):
        vals = np.array([evaluate(s, [np.array(c) for c in inner]) for s in t.subs])
        return Table1(t.bps, vals.astype(float)), (t.ndim - 1,)
    return t, tuple(range(t.ndim))
