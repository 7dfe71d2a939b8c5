"""The docs name the code as it is.

- every ``autopilot/...`` path and every ``autopilot.x.y`` dotted name in README.md,
  ``docs/*.md`` and the code's docstrings and comments (``autopilot/``, ``tools/``,
  ``examples/``) exists: a file or folder of the repository, a module or package, or a
  name a module defines (a class's attribute one level down); so does every file the
  docs name by its bare ``name.py``;
- nothing (docs, code, tests, tools, examples, missions, campaigns) cites the design
  notes outside the repository by name (SPEC, DESIGN, REFERENCE): their facts are
  restated in docs/;
- the layout of docs/development.md lists every package under ``autopilot/``, each
  with its layer, and nothing that does not exist.
"""

import ast
import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "autopilot"
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
DEVELOPMENT = ROOT / "docs" / "development.md"

#: a repository path: not inside another path (``~/.cache/autopilot/...``)
PATH = re.compile(r"(?<![\w/$~.-])autopilot/[\w./*-]*")
#: a dotted name: ``autopilot.`` then at least one identifier
DOTTED = re.compile(r"(?<![\w/.-])autopilot(?:\.[A-Za-z_]\w*)+")


def doc_paths(text: str) -> list[str]:
    """The ``autopilot/...`` paths a markdown text names (a trailing dot dropped)."""
    return [m.rstrip(".") for m in PATH.findall(text)]


#: a bare file name in inline code: `` `name.py` `` (``name.py`` alone, no folder)
BARE = re.compile(r"`([\w*]+\.py)\b")


def doc_bare_files(text: str) -> list[str]:
    """The bare ``name.py`` file names a markdown text gives in inline code."""
    return BARE.findall(text)


def bare_file_exists(name: str) -> bool:
    """Whether some file of the code (package, tests, tools, examples, the top) has that
    name."""
    return (ROOT / name).is_file() or any(
        any((ROOT / d).rglob(name)) for d in ("autopilot", "tests", "tools", "examples"))


#: paths that exist only in a built wheel (the data folders' copies,
#: ``autopilot/core/datafiles.py``), not in a checkout
BUILT_ONLY = ("autopilot/_data/",)


def doc_dotted(text: str) -> list[str]:
    """The ``autopilot.x.y`` dotted names a markdown text names."""
    return DOTTED.findall(text)


def path_exists(path: str) -> bool:
    """Whether a path of the docs names a file or folder (a glob: one that matches)."""
    if path.startswith(BUILT_ONLY):
        return True
    if "*" in path:
        return any(ROOT.glob(path))
    return (ROOT / path.rstrip("/")).exists()


def _module_file(dotted: str) -> Path | None:
    """The file of a module or package named by its dotted name, or None."""
    base = ROOT.joinpath(*dotted.split("."))
    if (base / "__init__.py").exists():
        return base / "__init__.py"
    return base.with_suffix(".py") if base.with_suffix(".py").exists() else None


def _defined(tree: ast.AST) -> dict[str, ast.AST | str]:
    """The names a module or class body binds, each to its node (an import: the
    dotted name it imports)."""
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                for n in ast.walk(t):
                    if isinstance(n, ast.Name):
                        names[n.id] = node
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            for a in node.names:
                names[a.asname or a.name] = f"{node.module}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                names[a.asname or a.name.split(".")[0]] = (a.name if a.asname
                                                           else a.name.split(".")[0])
        elif isinstance(node, (ast.If, ast.Try)):
            names.update(_defined(ast.Module(body=node.body, type_ignores=[])))
    return names


def dotted_exists(dotted: str) -> bool:
    """Whether a dotted name names a module, a package, or a name one defines.

    The longest prefix that is a module decides; what follows must be bound at its
    top level, and a second part an attribute of the class bound there.  A name with a
    one-letter part (``autopilot.x.y``) is a placeholder, not a name.
    """
    parts = dotted.split(".")
    if any(len(p) == 1 for p in parts[1:]):
        return True
    for k in range(len(parts), 0, -1):
        f = _module_file(".".join(parts[:k]))
        if f is None:
            continue
        rest = parts[k:]
        if not rest:
            return True
        names = _defined(ast.parse(f.read_text(encoding="utf-8")))
        if rest[0] not in names and "__getattr__" in names:    # a lazy package
            return hasattr(importlib.import_module(".".join(parts[:k])), rest[0])
        if rest[0] not in names:
            return False
        if len(rest) == 1:
            return True
        node = names[rest[0]]
        if isinstance(node, str):      # imported: where it comes from decides
            return not node.startswith("autopilot") or dotted_exists(
                ".".join([node, *rest[1:]]))
        return (len(rest) == 2 and isinstance(node, ast.ClassDef)
                and rest[1] in _defined(node))
    return False


def stale_names(path: Path, text: str | None = None) -> list[str]:
    """The paths and dotted names a markdown file gives that do not exist.

    Parameters
    ----------
    path : Path
        The markdown file (named in the messages).
    text : str, optional
        Its text; default: read from ``path``.

    Returns
    -------
    list of str
        One ``"file: name"`` per name that names nothing.
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    bad = [p for p in doc_paths(text) if not path_exists(p)]
    bad += [d for d in doc_dotted(text) if not dotted_exists(d)]
    if path.suffix == ".md":
        bad += [b for b in doc_bare_files(text) if not bare_file_exists(b)]
    return [f"{path.name}: {b}" for b in bad]


def test_every_path_and_dotted_name_in_the_docs_exists():
    bad = [b for doc in DOCS for b in stale_names(doc)]
    assert not bad, bad


def test_every_path_and_dotted_name_in_the_code_exists():
    code = [*sorted(PKG.rglob("*.py")), *sorted((ROOT / "tools").glob("*.py")),
            *sorted((ROOT / "examples").glob("*.py"))]
    bad = [f"{f.relative_to(ROOT)}: {b}" for f in code for b in stale_names(f)]
    assert not bad, bad


def test_the_checker_finds_names_that_do_not_exist():
    text = ("The log is `autopilot/flightlog.py`; the QP is `autopilot/mpc/qp.py`, "
            "see `autopilot.control.mpc.qp.no_such_solver` and `autopilot.routelog`, "
            "`autopilot.control.mpc.INLMPC.no_such_method`, and `autopilot/core/*.txt`; "
            "`xmltree.py` reads. "
            "Fine: `autopilot/control/mpc/qp.py`, `autopilot.control.mpc.INLMPC.step`, "
            "`autopilot.core.states.wrap_pi`, `autopilot/aircraft/`, "
            "`~/.cache/autopilot/propulsion/`, `tree.py`, `autopilot.x.y` (a placeholder), "
            "`autopilot/_data/missions/` (built into a wheel).")
    assert stale_names(Path("made-up.md"), text) == [
        "made-up.md: autopilot/flightlog.py", "made-up.md: autopilot/mpc/qp.py",
        "made-up.md: autopilot/core/*.txt",
        "made-up.md: autopilot.control.mpc.qp.no_such_solver",
        "made-up.md: autopilot.routelog",
        "made-up.md: autopilot.control.mpc.INLMPC.no_such_method",
        "made-up.md: xmltree.py"]


# --- no citations of files outside the repository ----------------------------------

#: the design notes the project started from live outside the repository: their
#: facts are restated in docs/ and cited there, never the notes by name
OUTSIDE = re.compile(r"\bSPEC\b(?! ?=)|\bSPEC-|\bDESIGN\b|DESIGN\.md|\bREFERENCE\b(?!_)|REFERENCE-")


def outside_citations(path: Path, text: str | None = None) -> list[str]:
    """The lines of a file that cite a design note outside the repository.

    Parameters
    ----------
    path : Path
        The file (named in the messages).
    text : str, optional
        Its text; default: read from ``path``.

    Returns
    -------
    list of str
        ``"file:line: text"`` for each such line.
    """
    text = path.read_text(encoding="utf-8") if text is None else text
    return [f"{path.name}:{i}: {line.strip()}" for i, line in enumerate(text.splitlines(), 1)
            if OUTSIDE.search(line)]


def test_nothing_cites_a_file_outside_the_repository():
    files = [*DOCS, *sorted(PKG.rglob("*.py")), *sorted((ROOT / "tools").glob("*.py")),
             *sorted((ROOT / "examples").glob("*.py")),
             *[p for p in sorted((ROOT / "tests").rglob("*.py")) if p.name != "test_docs_paths.py"],
             *sorted((ROOT / "missions").rglob("*.yaml")),
             *sorted((ROOT / "campaigns").rglob("*.yaml"))]
    bad = [b for f in files for b in outside_citations(f)]
    assert not bad, bad


def test_the_citation_check_finds_the_notes_by_name():
    text = ("The paper's settings (SPEC section 6).\nAs DESIGN conventions say.\n"
            "Trimmed as REFERENCE-beyond-c172 trims.\nTURB_TYPE_MILSPEC_DRYDEN = 3\n"
            "WALK_REFERENCE_S = 600.0\nSPECIAL_CONFIGURATION = ()\n")
    assert outside_citations(Path("made-up.py"), text) == [
        "made-up.py:1: The paper's settings (SPEC section 6).",
        "made-up.py:2: As DESIGN conventions say.",
        "made-up.py:3: Trimmed as REFERENCE-beyond-c172 trims."]


# --- docs/development.md's layout --------------------------------------------------

LAYOUT_HEADING = "## Layout"


def layout_rows(text: str) -> dict[str, str]:
    """The layout section's packages, each to its layer: ``autopilot/x/y/  [layer] ...``."""
    section = text.split(LAYOUT_HEADING, 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\s+((?:autopilot/)?[\w/]+/)\s+\[(\w+)\]", section, flags=re.M)
    return {p.removeprefix("autopilot/").rstrip("/"): layer for p, layer in rows}


def tree_packages() -> set[str]:
    """Every package under ``autopilot/`` (a folder with an ``__init__.py``), as ``a/b``."""
    return {str(p.parent.relative_to(PKG)) for p in PKG.rglob("__init__.py")
            if p.parent != PKG}


def layout_problems(rows: dict[str, str], packages: set[str], layer_of) -> list[str]:
    """What a layout's rows get wrong against the tree and the import layers.

    Parameters
    ----------
    rows : dict
        Package (``a/b``) -> the layer its row names.
    packages : set of str
        The packages of the tree.
    layer_of : callable
        Package (``a/b``) -> the name of its layer in ``tests/house/test_imports.py``.

    Returns
    -------
    list of str
        One message per package missing, listed but absent, or given a wrong layer.
    """
    out = [f"{p}: not in the layout" for p in sorted(packages - rows.keys())]
    out += [f"{p}: listed, no such package" for p in sorted(rows.keys() - packages)]
    out += [f"{p}: layer {rows[p]}, not {layer_of(p)}" for p in sorted(rows.keys() & packages)
            if rows[p] != layer_of(p)]
    return out


def _layer_of(package: str) -> str:
    from test_imports import LAYERS, layer_of
    return LAYERS[layer_of("autopilot." + package.replace("/", "."))][0]


def test_the_layout_lists_every_package_with_its_layer():
    rows = layout_rows(DEVELOPMENT.read_text(encoding="utf-8"))
    assert not layout_problems(rows, tree_packages(), _layer_of)


def test_the_layout_check_finds_a_missing_a_made_up_and_a_misplaced_package():
    rows = layout_rows(DEVELOPMENT.read_text(encoding="utf-8"))
    rows.pop("guidance")
    rows["control/fuzzy"] = "control"
    rows["plots"] = "record"
    assert layout_problems(rows, tree_packages(), _layer_of) == [
        "guidance: not in the layout", "control/fuzzy: listed, no such package",
        "plots: layer record, not plots"]
