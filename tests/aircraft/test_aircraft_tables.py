"""Folding a table's constant keys (``autopilot.aircraft.xml.tables.fold``) is exact.

Each branch of ``fold`` against ``evaluate`` of the whole table at the same keys: a
2-D table on a constant row key, on a constant column key, a 3-D table on a constant
outer key, every key constant; the constants away from the breakpoints and from the
middle between two (where swapped interpolation weights would give the same value),
and outside the breakpoints (clamped).
"""

import numpy as np
import pytest

from autopilot.aircraft.xml.tables import Table1, Table2, TableN, evaluate, fold

ROWS = np.array([-0.2, 0.0, 0.1, 0.4])
COLS = np.array([0.0, 10.0, 20.0, 30.0])
#: no two neighbours alike, no plane: a swapped weight shows everywhere
V = np.array([[0.3, -1.1, 2.0, 0.7],
              [1.9, 0.4, -0.6, 3.1],
              [-2.2, 1.5, 0.9, -0.3],
              [0.8, 2.6, -1.7, 1.2]])
KEYS = np.linspace(-0.3, 0.5, 41)
COL_KEYS = np.linspace(-5.0, 35.0, 41)
#: constants: a third of a cell, three quarters of one, on a breakpoint, outside
ROW_CONSTS = (-0.2 + 0.2 / 3.0, 0.1 + 0.75 * 0.3, 0.0, -0.5, 0.9)
COL_CONSTS = (10.0 / 3.0, 17.5, 20.0, -4.0, 40.0)


def _table2():
    return Table2(ROWS, COLS, V)


@pytest.mark.parametrize("rc", ROW_CONSTS)
def test_a_constant_row_key_folds_to_the_column_table_at_that_row(rc):
    t = _table2()
    folded, kept = fold(t, [rc, None])
    assert kept == (1,) and isinstance(folded, Table1)
    want = evaluate(t, [np.full_like(COL_KEYS, rc), COL_KEYS])
    assert np.allclose(evaluate(folded, [COL_KEYS]), want, rtol=0.0, atol=1e-13)


def test_the_row_fold_weights_the_nearer_row_more():
    """A third of the way from the row at -0.2 to the row at 0: 2/3 of the first row
    and 1/3 of the second, by hand."""
    folded, _ = fold(_table2(), [-0.2 + 0.2 / 3.0, None])
    assert np.allclose(folded.y, 2.0 / 3.0 * V[0] + 1.0 / 3.0 * V[1], rtol=0.0, atol=1e-14)


@pytest.mark.parametrize("cc", COL_CONSTS)
def test_a_constant_column_key_folds_to_the_row_table_at_that_column(cc):
    t = _table2()
    folded, kept = fold(t, [None, cc])
    assert kept == (0,) and isinstance(folded, Table1)
    want = evaluate(t, [KEYS, np.full_like(KEYS, cc)])
    assert np.allclose(evaluate(folded, [KEYS]), want, rtol=0.0, atol=1e-13)


def test_the_column_fold_weights_the_nearer_column_more():
    folded, _ = fold(_table2(), [None, 10.0 / 3.0])
    assert np.allclose(folded.y, 2.0 / 3.0 * V[:, 0] + 1.0 / 3.0 * V[:, 1], rtol=0.0,
                       atol=1e-14)


def test_one_row_and_one_column_tables_fold_to_their_1d_table():
    one_col = Table2(ROWS, np.array([0.0]), V[:, :1])
    one_row = Table2(np.array([0.0]), COLS, V[:1])
    assert fold(one_col, [0.05, None])[0] == pytest.approx(float(np.interp(0.05, ROWS, V[:, 0])))
    t, kept = fold(one_row, [None, None])
    assert kept == (1,) and np.array_equal(t.y, V[0])


@pytest.mark.parametrize("outer", (1.0 + 1.0 / 3.0, 2.75, 1.0, 0.0, 4.0))
def test_a_3d_table_folds_on_its_outer_key(outer):
    t = TableN(np.array([1.0, 2.0, 3.0]), (Table2(ROWS, COLS, V), Table2(ROWS, COLS, 2.0 * V - 1.0),
                                           Table2(ROWS, COLS, -V)))
    rk, ck = np.meshgrid(KEYS, COL_KEYS)
    rk, ck = rk.ravel(), ck.ravel()
    folded, kept = fold(t, [None, None, outer])
    assert kept == (0, 1)
    want = evaluate(t, [rk, ck, np.full_like(rk, outer)])
    assert np.allclose(evaluate(folded, [rk, ck]), want, rtol=0.0, atol=1e-13)
    # and then on its row key too
    folded, kept = fold(t, [0.05, None, outer])
    assert kept == (1,)
    want = evaluate(t, [np.full_like(COL_KEYS, 0.05), COL_KEYS, np.full_like(COL_KEYS, outer)])
    assert np.allclose(evaluate(folded, [COL_KEYS]), want, rtol=0.0, atol=1e-13)


def test_every_key_constant_is_the_tables_value():
    value, kept = fold(_table2(), [0.05, 12.0])
    assert kept == ()
    assert value == pytest.approx(float(evaluate(_table2(), [np.array(0.05), np.array(12.0)])))
