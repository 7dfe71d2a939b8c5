"""What the flight tests share: a mission flown once and read back, and the checks a
broken file must pass through the CLI (imported by the test modules, not a test)."""

import json
from pathlib import Path

from autopilot.flight import fly
from autopilot.record.log import read_log


class Flown:
    """One flown mission: its result, log columns, summary and mission.

    Parameters
    ----------
    mission : autopilot.mission.Mission
    out_dir : Path
    **fly_kwargs
        Passed to :func:`autopilot.flight.fly` (``controller``, ``plots`` ...).
    """

    def __init__(self, mission, out_dir, **fly_kwargs):
        self.mission = mission
        self.result = fly(mission, out_dir, **fly_kwargs)
        self.dir = Path(out_dir)
        self.log = read_log(self.dir / "flight.csv")
        self.summary = json.loads((self.dir / "summary.json").read_text())

    def __getitem__(self, col):
        return self.log[col]

    @property
    def t(self):
        return self.log["t_s"]

    def events(self, kind):
        return [e for e in self.summary["events"] if e["kind"] == kind]


#: what a command says while it works, before any error: the first use of an aircraft,
#: a compile, the plain progress lines off a terminal (autopilot/apps/console.py)
PROGRESS = ("autopilot: first use of", "autopilot: compiling", "autopilot: [")


def without_progress(err: str) -> str:
    """A command's stderr without its progress lines: what is left of a refusal must be
    its one line, whatever a cold cache announced before it."""
    return "".join(ln for ln in err.splitlines(keepends=True) if not ln.startswith(PROGRESS))


def expected_error(path: Path) -> str:
    """The error text a broken file's first line promises (``# expect: ...``)."""
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# expect: "), f"{path.name} lacks its '# expect:' line"
    return first[len("# expect: "):]


def assert_refused(rc, capsys, path: Path, out_dir: Path) -> None:
    """The CLI refused ``path``: exit 2, one line naming it with the promised text,
    nothing on stdout and nothing written."""
    cap = capsys.readouterr()
    assert rc == 2
    lines = without_progress(cap.err).strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith(f"autopilot: error: {path}: ")
    assert expected_error(path) in lines[0]
    assert "Traceback" not in cap.err
    assert cap.out == ""
    assert not out_dir.exists(), "validation must run before anything is written"
