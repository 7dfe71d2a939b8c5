"""README is a front page that keeps its promises, and the docs' links resolve.

- README is at most 12 KB and its first lines are the two set-up commands (CI runs
  the second one verbatim);
- every relative link in README.md and docs/*.md names a file that exists, and an
  ``#anchor`` names a heading of that file (GitHub's slugs);
- every ``autopilot`` sub-command README shows answers ``--help``, every command line
  it shows parses, and every path it shows exists;
- its first mission is the shipped one, and loads;
- the "From Python" example (docs/design.md) runs as written.
"""

import re
import shlex
from pathlib import Path

import pytest
import yaml

from autopilot.apps.cli import COMMANDS, build_parser, main
from autopilot.core.errors import AutopilotError

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md"))
#: README's budget: 12 KB, counted as 12 000 bytes (the stricter reading)
README_MAX_BYTES = 12_000
#: where the "From Python" example lives
PYTHON_EXAMPLE = ROOT / "docs" / "design.md"


# --- reading markdown --------------------------------------------------------------

def _code_blocks(text: str) -> list[str]:
    """The fenced blocks (```), and the indented ones (4+ spaces after a blank line)."""
    blocks = re.findall(r"^\s*```[^\n]*\n(.*?)^\s*```", text, flags=re.S | re.M)
    prose = re.sub(r"^\s*```[^\n]*\n.*?^\s*```", "", text, flags=re.S | re.M)
    current, blank_before = [], True
    for line in prose.splitlines():
        if line.startswith("    ") and (current or blank_before):
            current.append(line.strip())
        else:
            if current:
                blocks.append("\n".join(current))
                current = []
            blank_before = not line.strip()
    if current:
        blocks.append("\n".join(current))
    return blocks


def _outside_code(text: str) -> str:
    """The text without its fenced and indented code blocks (inline code kept)."""
    text = re.sub(r"^\s*```[^\n]*\n.*?^\s*```", "", text, flags=re.S | re.M)
    lines, blank_before, in_code = [], True, False
    for line in text.splitlines():
        in_code = line.startswith("    ") and (in_code or blank_before)
        if not in_code:
            lines.append(line)
        blank_before = not line.strip()
    return "\n".join(lines)


def _prose(text: str) -> str:
    """The text without any code: the blocks and the inline code spans removed."""
    return re.sub(r"`[^`]*`", "", _outside_code(text))


def _inline_code(text: str) -> list[str]:
    """Inline code spans outside the code blocks (a span may wrap a line)."""
    text = re.sub(r"^\s*```[^\n]*\n.*?^\s*```", "", text, flags=re.S | re.M)
    return [" ".join(s.split()) for s in re.findall(r"`([^`\n]+(?:\n[^`\n]+)?)`", text)]


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)   # a link: its text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "").replace("*", "")
    text = text.strip().lower()
    text = "".join(ch for ch in text if ch.isalnum() or ch in " -_")
    return text.replace(" ", "-")


def anchors(text: str) -> set[str]:
    """Every heading's anchor in a markdown text (repeats get -1, -2, as on GitHub)."""
    seen, out = {}, set()
    for line in _outside_code(text).splitlines():
        m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    return out


LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def broken_links(path: Path, text: str | None = None) -> list[str]:
    """The relative links of a markdown file that do not resolve, each as a message.

    Parameters
    ----------
    path : Path
        The file (relative links are resolved from its directory).
    text : str, optional
        Its text; default: read from ``path``.

    Returns
    -------
    list of str
        One entry per broken link: the target, and what is wrong with it.
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    bad = []
    for target in LINK.findall(_prose(text)):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):    # https:, mailto: ...
            continue
        file_part, _, anchor = target.partition("#")
        dest = (path.parent / file_part).resolve() if file_part else path
        if file_part and not dest.exists():
            bad.append(f"{path.name}: {target}: no such file")
            continue
        if anchor:
            if dest.suffix != ".md" or dest.is_dir():
                bad.append(f"{path.name}: {target}: an anchor into a file without headings")
                continue
            heads = anchors(dest.read_text(encoding="utf-8") if file_part else text)
            if anchor not in heads:
                bad.append(f"{path.name}: {target}: no heading #{anchor} in {dest.name}")
    return bad


# --- README as a front page --------------------------------------------------------

def test_readme_is_at_most_12_kb():
    assert len(README.read_bytes()) <= README_MAX_BYTES


def test_readme_opens_with_the_two_setup_commands():
    lines = [ln.strip() for ln in README.read_text().splitlines()[:6] if ln.strip()]
    assert lines[1] == "pip install -e . && autopilot fly missions/climb.yaml"
    assert lines[2] == "pip install -e '.[dev]' && pytest"
    ci = (README.parent / ".ci" / "run").read_text()
    assert "pip install -e '.[dev]' && pytest" in ci


# --- links -------------------------------------------------------------------------

@pytest.mark.parametrize("path", [README, *DOCS], ids=lambda p: p.name)
def test_every_relative_link_resolves(path):
    assert broken_links(path) == []


def test_the_link_checker_finds_broken_links(tmp_path):
    (tmp_path / "other.md").write_text("# Other page\n\n## The `fly` command, step 2\n")
    page = tmp_path / "page.md"
    good = ("[a](other.md) [b](other.md#other-page) [c](other.md#the-fly-command-step-2) "
            "[d](#here) [e](https://example.com/nowhere)\n\n# Here\n")
    assert broken_links(page, good) == []
    bad = ("[a](missing.md) [b](other.md#no-such-heading) ![c](img/none.png) [d](#nowhere)"
           "\n\n    [in code](ignored.md)\n\n`[inline](ignored.md)`\n\n# Here\n")
    found = broken_links(page, bad)
    assert len(found) == 4, found
    assert "missing.md: no such file" in found[0]
    assert "no heading #no-such-heading in other.md" in found[1]
    assert "img/none.png: no such file" in found[2]
    assert "#nowhere: no heading #nowhere in page.md" in found[3]


def test_slugs_follow_githubs_rules():
    assert slug("Results on JSBSim (the paper's missions)") == (
        "results-on-jsbsim-the-papers-missions")
    assert slug("The defaults are not the paper's settings; `MPCSettings.paper()` is") == (
        "the-defaults-are-not-the-papers-settings-mpcsettingspaper-is")
    assert slug("Soak: one hour in one process") == "soak-one-hour-in-one-process"
    assert anchors("# A\n\n## A\n\n    # not a heading\n") == {"a", "a-1"}


# --- what README shows works -------------------------------------------------------

def _readme_code() -> list[str]:
    text = README.read_text()
    return _code_blocks(text) + _inline_code(text)


def _shown_commands() -> list[str]:
    """Every ``autopilot ...`` command line README shows, comments dropped."""
    out = []
    for code in _readme_code():
        for line in code.splitlines():
            line = line.split(" #")[0].strip()
            m = re.search(r"(?:^|&& )(autopilot [a-z][^&|;]*)", line)
            if m:
                out.append(m.group(1).strip())
    return out


def test_readme_shows_the_commands():
    subs = {c.split()[1] for c in _shown_commands()}
    assert {"fly", "check", "plot", "compare", "duel", "bench", "campaign"} <= subs


@pytest.mark.parametrize("sub", sorted({c.split()[1] for c in _shown_commands()}))
def test_every_subcommand_readme_names_answers_help(sub, capsys):
    assert sub in COMMANDS, f"README shows 'autopilot {sub}', which is no command"
    with pytest.raises(SystemExit) as exc:
        main([sub, "--help"])
    assert exc.value.code == 0
    assert f"usage: autopilot {sub}" in capsys.readouterr().out


def test_every_subcommand_the_docs_name_exists():
    """docs/*.md name only sub-commands ``autopilot`` has."""
    named = set()
    for path in DOCS:
        text = path.read_text(encoding="utf-8")
        for code in _code_blocks(text) + _inline_code(text):
            subs = re.findall(r"(?<![<\w])autopilot ([a-z][a-z-]*)\b(?!=)", code)
            named |= {(path.name, sub) for sub in subs}
    assert named
    assert [(doc, sub) for doc, sub in sorted(named) if sub not in COMMANDS] == []


def _is_template(cmd: str) -> bool:
    """A usage line (``MISSION``, ``[DIR ...]``), not a command to type as it is."""
    return bool(re.search(r"\b[A-Z]{3,}\b|\[|<|\.\.\.", cmd))


def test_every_command_readme_shows_parses():
    concrete = [c for c in _shown_commands() if not _is_template(c)]
    assert len(concrete) >= 8
    for cmd in concrete:
        try:
            build_parser().parse_args(shlex.split(cmd)[1:])
        except AutopilotError as exc:
            pytest.fail(f"README shows `{cmd}`, which does not parse: {exc}")


PATH = re.compile(r"^\.?[\w.-]+(?:/[\w.*-]+)+/?$")


def _shown_paths() -> set[str]:
    """Repository paths README shows in code (not the outputs a command writes)."""
    paths = set()
    for code in _readme_code():
        for tok in code.split():
            tok = tok.strip("`'\",;:()")
            if PATH.match(tok) and not tok.startswith(("runs/", "/")):
                paths.add(tok)
    return paths


def test_every_path_readme_shows_exists():
    paths = _shown_paths()
    assert "missions/first-mission.yaml" in paths and "missions/climb.yaml" in paths
    missing = [p for p in sorted(paths)
               if not (list(ROOT.glob(p)) if "*" in p else (ROOT / p).exists())]
    assert missing == []


def test_readme_first_mission_is_the_shipped_one():
    from autopilot.mission import load_mission

    blocks = re.findall(r"```yaml\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) == 1
    shipped = ROOT / "missions" / "first-mission.yaml"
    data = yaml.safe_load(shipped.read_text())
    data.pop("description", None)
    assert yaml.safe_load(blocks[0]) == data
    assert len(blocks[0].strip().splitlines()) <= 12
    assert "beta" not in blocks[0]          # coordinated by default
    mission = load_mission(shipped)
    assert [leg.name for leg in mission.legs] == ["climb", "turn-west", "descend"]


# --- the "From Python" example -----------------------------------------------------

def test_python_example_flies(capsys):
    """The 'From Python' example, executed as written: the climb has begun."""
    text = PYTHON_EXAMPLE.read_text()
    assert "## From Python" in text
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1
    scope = {}
    exec(compile(blocks[0], str(PYTHON_EXAMPLE.name), "exec"), scope)  # noqa: S102 - ours
    out = capsys.readouterr().out
    assert "QP solved" in out
    assert scope["x"][scope["H"]] > 1010.0  # climbing towards 1500 m
    assert not scope["diag"].fallback
