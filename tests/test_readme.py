"""README's promises: its first lines are the two set-up commands; its example runs."""

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_opens_with_the_two_setup_commands():
    lines = [ln.strip() for ln in README.read_text().splitlines()[:6] if ln.strip()]
    assert lines[1] == "pip install -e . && autopilot fly missions/climb.yaml"
    assert lines[2] == "pip install -e '.[dev]' && pytest"
    ci = (README.parent / ".ci" / "run").read_text()
    assert "pip install -e '.[dev]' && pytest" in ci


def test_readme_python_example_flies(capsys):
    """The 'From Python' example, executed as written: the climb has begun."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) == 1
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)  # noqa: S102 - our own README
    out = capsys.readouterr().out
    assert "QP solved" in out
    assert scope["x"][scope["H"]] > 1010.0  # climbing towards 1500 m
    assert not scope["diag"].fallback
