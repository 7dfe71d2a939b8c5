"""Three short flights on the truth give the stored logs, row for row.

The flights of ``tests/reference_flights.py`` (the paper's climb, a route, a fault)
are flown in this process and their ``flight.csv`` compared with the stored copies,
the timing columns aside.  A refactoring must leave them unchanged; a change of
behaviour re-baselines them (``python tests/reference_flights.py``) with the reason in
its commit.  Numbers are compared to 1e-9 in the log's own units (it prints 9
decimals), text exactly.
"""

import math

import pytest
from reference_flights import FLIGHTS, STORED, comparable, fly_reference

TOL = 1e-9


def _same(a: str, b: str) -> bool:
    try:
        x, y = float(a), float(b)
    except ValueError:
        return a == b
    if math.isnan(x) or math.isnan(y):
        return math.isnan(x) and math.isnan(y)
    return abs(x - y) <= TOL


def first_difference(got, want) -> str | None:
    """Where two logs' rows first differ (None: the same)."""
    if got[0] != want[0]:
        return f"columns {got[0]} != {want[0]}"
    if len(got) != len(want):
        return f"{len(got) - 1} rows != {len(want) - 1}"
    for k, (g, w) in enumerate(zip(got, want, strict=True)):
        for col, a, b in zip(got[0], g, w, strict=True):
            if not _same(a, b):
                return f"row {k} ({col}): {a} != {b}"
    return None


@pytest.mark.parametrize("name", sorted(FLIGHTS))
def test_the_reference_flight_gives_its_stored_log(tmp_path, name):
    got = comparable(fly_reference(name, tmp_path / name).read_text())
    want = comparable((STORED / f"{name}.csv").read_text())
    assert first_difference(got, want) is None, first_difference(got, want)


def test_the_comparison_sees_a_nudged_state_and_a_lost_row():
    want = comparable((STORED / "climb.csv").read_text())
    nudged = [r[:] for r in want]
    h = want[0].index("h_m")
    nudged[5][h] = repr(float(nudged[5][h]) + 1e-6)
    assert "row 5 (h_m)" in first_difference(nudged, want)
    assert "rows" in first_difference(want[:-1], want)
    assert first_difference(want, want) is None
