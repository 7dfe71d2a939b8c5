"""Every mission ``autopilot explore`` ever found breaking an invariant, flown again.

Each file in ``tests/regressions/`` is a generated mission as the generator wrote it
(its header says what it broke when it was found); after the fix it must keep every
invariant of :mod:`autopilot.apps.explore.judge`.
"""

from pathlib import Path

import pytest

from autopilot.apps.explore.judge import failures, judge_run
from autopilot.flight import fly
from autopilot.mission import load_mission

FOUND = sorted((Path(__file__).parent.parent / "regressions").glob("*.yaml"))


def test_the_regression_folder_is_not_empty():
    assert len(FOUND) >= 5


@pytest.mark.slow
@pytest.mark.parametrize("path", FOUND, ids=[p.stem for p in FOUND])
def test_a_mission_that_once_broke_an_invariant_keeps_them_all(path, tmp_path):
    mission = load_mission(path)
    result = fly(mission, tmp_path / "run", plots=False)
    bad = failures(judge_run(mission, tmp_path / "run"))
    assert result.status == "complete"
    assert bad == [], [f"{b.invariant} (leg {b.leg}): {b.detail}" for b in bad]
