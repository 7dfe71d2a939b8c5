"""Every script in tools/ starts and answers --help (a moved import fails here, not on
the day someone needs the tool: tools/soak.py once imported what the bench package no
longer exported)."""

import subprocess
import sys
from pathlib import Path

import pytest

TOOLS = sorted((Path(__file__).resolve().parents[2] / "tools").glob("*.py"))


@pytest.mark.parametrize("tool", TOOLS, ids=[t.stem for t in TOOLS])
def test_the_tool_answers_help(tool, tmp_path):
    out = subprocess.run([sys.executable, str(tool), "--help"], capture_output=True,
                         text=True, timeout=120, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.lstrip().startswith("usage:"), out.stdout[:300]
    assert list(tmp_path.iterdir()) == []            # --help writes nothing
