"""The docs speak of the product as it is, never of a tracker or notes users do not see.

- no line of README.md or ``docs/*.md`` names an issue by its number ("issue 22's
  floor", "(issue 14)", "issues 11-16"), nor across a line break: a floor is named
  by what it is, a history note says what was decided and why (the code keeps the
  same rule: ``tests/house/test_layout.py``);
- no link and no path in them leaves the repository (``../shared/...``, ``/work/...``):
  what the project relies on is restated in docs/.  The design notes cited by their
  names are ``tests/house/test_docs_paths.py``'s check, not repeated here.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

#: an issue by its number: "issue 22", "Issues 11-16", "issue #14"; the number may
#: wrap onto the next line
ISSUE = re.compile(r"\bissues?\s+#?[0-9]+", re.IGNORECASE)
#: a relative link's target: ``[text](target)``
LINK = re.compile(r"\]\(\s*<?([^)\s>]+)")
#: a path out of the repository written as text: up and out to a sibling folder, or the
#: machine's working tree
OUTSIDE_PATH = re.compile(r"(?:^|[\s(`'\"])(?:\.\./)+shared\b|(?<![\w.])/work/")


def issue_mentions(path: Path, text: str | None = None) -> list[str]:
    """The places a markdown text names an issue by its number.

    Parameters
    ----------
    path : Path
        The file (named in the messages).
    text : str, optional
        Its text; default: read from ``path``.

    Returns
    -------
    list of str
        ``"file:line: mention"`` for each, the line where the mention starts.
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    return [f"{path.name}:{text.count(chr(10), 0, m.start()) + 1}: {' '.join(m.group().split())}"
            for m in ISSUE.finditer(text)]


def outside_paths(path: Path, text: str | None = None) -> list[str]:
    """The links and paths of a markdown text that lead out of the repository.

    Parameters
    ----------
    path : Path
        The file (relative links resolve from its folder; named in the messages).
    text : str, optional
        Its text; default: read from ``path``.

    Returns
    -------
    list of str
        ``"file: target"`` for each link that resolves outside the repository, then
        ``"file:line: text"`` for each line that writes such a path.
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    bad = []
    for target in LINK.findall(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue
        dest = (path.parent / target.partition("#")[0]).resolve()
        if not dest.is_relative_to(ROOT):
            bad.append(f"{path.name}: {target}")
    bad += [f"{path.name}:{i}: {line.strip()}" for i, line in enumerate(text.splitlines(), 1)
            if OUTSIDE_PATH.search(line)]
    return bad


def test_no_doc_names_an_issue_by_its_number():
    bad = [b for doc in DOCS for b in issue_mentions(doc)]
    assert not bad, bad


def test_the_issue_check_finds_a_numbered_issue_on_a_line_and_across_one():
    text = ("The climb meets issue 22's floors.\nAs decided (Issue #14), and in\n"
            "the closing note of issues 11-16; since issue\n19 every leg is coordinated.\n"
            "Fine: the model's acceptance guards, osqp/osqp#785, "
            "https://github.com/osqp/osqp/issues/785, tissue 3, 22 issues.\n")
    assert issue_mentions(Path("made-up.md"), text) == [
        "made-up.md:1: issue 22", "made-up.md:2: Issue #14", "made-up.md:3: issues 11",
        "made-up.md:3: issue 19"]


def test_no_doc_leads_out_of_the_repository():
    bad = [b for doc in DOCS for b in outside_paths(doc)]
    assert not bad, bad


def test_the_outside_check_finds_links_and_paths_out_of_the_repository():
    page = ROOT / "docs" / "made-up.md"
    text = ("See [the notes](../../shared/notes.md) and [x](../../x.md#top).\n"
            "As ../shared/facts.md says.\nCopied from /work/shared/facts.md.\n"
            "Fine: [sensors](sensors.md#the-ekf), [README](../README.md), [top](#top), "
            "[web](https://example.com/work/x), `runs/.../`, autopilot/flight/\n")
    assert outside_paths(page, text) == [
        "made-up.md: ../../shared/notes.md", "made-up.md: ../../x.md#top",
        "made-up.md:1: See [the notes](../../shared/notes.md) and [x](../../x.md#top).",
        "made-up.md:2: As ../shared/facts.md says.",
        "made-up.md:3: Copied from /work/shared/facts.md."]
