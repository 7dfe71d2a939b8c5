"""The house's size rules, measured from the tree: a few modules at the top, rooms of at
most 15 modules, no file over 600 lines, no function over 80 (docstrings aside), and
code that speaks of itself as it is (no issue numbers).  Each rule is also fed a tree
that breaks it.  The last rule holds the trees beside the package too: the tests, the
tools, the examples and the shipped missions and campaigns (their comments)."""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "autopilot"
MAX_TOP_MODULES = 6
MAX_MODULES_PER_PACKAGE = 15
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80
#: an issue by its number: "issue 22", "issues 11-16", "issue-14", "issue #14"; the
#: number may wrap onto the next line, a comment's next line too ("# 19", "#: 19")
ISSUE = re.compile(r"\bissues?(?:[ \t-]+|[ \t]*\n[ \t]*(?:#+:?[ \t]*)?)#?\d+", re.IGNORECASE)
#: the trees beside the package held to the same rule, and the files read in them
OTHER_TREES = ("tests", "tools", "examples", "missions", "campaigns")
SPOKEN = ("*.py", "*.yaml", "*.yml", "*.md")
#: the files that write made-up mentions on purpose, to show the checks what must fail
BAD_EXAMPLES = ("tests/house/test_layout.py", "tests/house/test_docs_speak.py")


def top_modules(pkg: Path) -> list[str]:
    """The modules at the package's top, ``__init__``/``__main__`` aside."""
    return sorted(p.name for p in pkg.glob("*.py") if p.stem not in ("__init__", "__main__"))


def crowded_packages(pkg: Path) -> dict[str, int]:
    """Packages with more than MAX_MODULES_PER_PACKAGE modules at one level."""
    out = {}
    for d in [pkg, *(p for p in pkg.rglob("*") if p.is_dir() and p.name != "__pycache__")]:
        n = len([p for p in d.glob("*.py") if p.stem != "__init__"])
        if n > MAX_MODULES_PER_PACKAGE:
            out[str(d.relative_to(pkg.parent))] = n
    return out


def long_files(pkg: Path) -> dict[str, int]:
    """Files over MAX_FILE_LINES lines."""
    return {str(p.relative_to(pkg.parent)): n for p in pkg.rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_FILE_LINES}


def long_functions(pkg: Path) -> dict[str, int]:
    """Functions over MAX_FUNCTION_LINES lines, their docstring not counted."""
    out = {}
    for p in pkg.rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            n = node.end_lineno - node.lineno + 1
            doc = node.body[0]
            if isinstance(doc, ast.Expr) and isinstance(doc.value, ast.Constant) \
                    and isinstance(doc.value.value, str):
                n -= doc.end_lineno - doc.lineno + 1
            if n > MAX_FUNCTION_LINES:
                out[f"{p.relative_to(pkg.parent)}:{node.name}"] = n
    return out


def issue_mentions(tree: Path, patterns: tuple[str, ...] = ("*.py",)) -> list[str]:
    """Lines that cite an issue by number, across a line break too.

    Parameters
    ----------
    tree : Path
        The folder searched, with its subfolders.
    patterns : tuple of str
        The file names read (glob patterns).

    Returns
    -------
    list of str
        ``"path:line"`` for each mention, the path relative to the tree's parent, the
        line where the mention starts; the files of BAD_EXAMPLES are not read.
    """
    out = []
    for p in sorted({p for pattern in patterns for p in tree.rglob(pattern)}):
        name = p.relative_to(tree.parent).as_posix()
        if name in BAD_EXAMPLES:
            continue
        text = p.read_text(encoding="utf-8")
        out += [f"{name}:{text.count(chr(10), 0, m.start()) + 1}" for m in ISSUE.finditer(text)]
    return out


def test_few_modules_at_the_top():
    assert len(top_modules(PKG)) <= MAX_TOP_MODULES, top_modules(PKG)


def test_no_crowded_package():
    assert crowded_packages(PKG) == {}


def test_no_long_file_and_no_long_function():
    assert long_files(PKG) == {}
    assert long_functions(PKG) == {}


def test_the_code_cites_no_issue_numbers():
    assert issue_mentions(PKG) == []


@pytest.mark.parametrize("tree", OTHER_TREES)
def test_the_trees_beside_the_code_cite_no_issue_numbers(tree):
    assert issue_mentions(ROOT / tree, SPOKEN) == []


def test_each_rule_sees_a_tree_that_breaks_it(tmp_path):
    pkg = tmp_path / "autopilot"
    room = pkg / "room"
    room.mkdir(parents=True)
    for k in range(MAX_TOP_MODULES + 1):
        (pkg / f"m{k}.py").write_text("")
    for k in range(MAX_MODULES_PER_PACKAGE + 1):
        (room / f"r{k}.py").write_text("")
    body = "\n".join(f"    x{k} = {k}" for k in range(MAX_FUNCTION_LINES))
    (room / "r0.py").write_text(f'def f():\n    """Doc."""\n{body}\n' + "#\n" * MAX_FILE_LINES)
    (room / "r1.py").write_text("# as issue 12 found\n")
    assert len(top_modules(pkg)) == MAX_TOP_MODULES + 1
    assert crowded_packages(pkg) == {"autopilot/room": MAX_MODULES_PER_PACKAGE + 1}
    assert list(long_files(pkg)) == ["autopilot/room/r0.py"]
    assert long_functions(pkg) == {"autopilot/room/r0.py:f": MAX_FUNCTION_LINES + 1}
    assert issue_mentions(pkg) == ["autopilot/room/r1.py:1"]


def test_the_issue_check_reads_yaml_comments_and_sees_a_wrapped_number(tmp_path):
    tests = tmp_path / "tests"
    (tests / "house").mkdir(parents=True)
    (tests / "m.yaml").write_text("# as Issue #14 asked\nh_m: 1000   # since issue\n# 19\n")
    (tests / "t.py").write_text('"""See issues 11-16, issue-22 and issue\n    19."""\n'
                                "#: as the issue\n#: 23 asked\n")
    (tests / "fine.py").write_text("# osqp/osqp#785, tissue 3, 22 issues, the model issue's\n")
    (tests / "house" / "test_docs_speak.py").write_text("# issue 12, on purpose\n")
    assert issue_mentions(tests, SPOKEN) == [
        "tests/m.yaml:1", "tests/m.yaml:2", "tests/t.py:1", "tests/t.py:1", "tests/t.py:1",
        "tests/t.py:3"]
