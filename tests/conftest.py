"""The c172p met once before any test: its first use (engine stand, model compile,
envelope trims: seconds, announced on stderr) is behind every test then, so a test
that holds a command's stderr to one line sees that line whatever ran before it in
its process, on a fresh machine too.  Tests of the first use itself point
``AUTOPILOT_CACHE_DIR`` at a fresh folder (tests/apps/test_progress.py)."""

import pytest


@pytest.fixture(scope="session", autouse=True)
def c172p_met():
    from autopilot.model.envelope import limits_for

    limits_for("c172p")
