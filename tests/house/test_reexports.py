"""Each name is imported from where it is defined: no module passes on what it imports.

- a module of ``autopilot/`` (its packages' ``__init__.py`` aside, which are the
  packages' faces) lists in ``__all__`` only names it defines, and keeps no import it
  does not use (``noqa: F401``) but one imported for its side effect;
- every ``from autopilot.x.m import n`` of the package, the tests, the tools and the
  examples, and every ``m.n`` read through a module ``m`` imported whole, names
  something ``m`` defines, or ``m`` is a package.

Each rule is also fed a made-up tree that breaks it.
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _modules(root: Path) -> dict[str, Path]:
    """Dotted name -> file, for every module and package under ``root/autopilot``."""
    out = {}
    for p in (root / "autopilot").rglob("*.py"):
        parts = list(p.relative_to(root).with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    return out


def _bindings(tree: ast.Module) -> tuple[set[str], set[str]]:
    """The names a module's top level defines, and those it imports."""
    defined, imported = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            defined.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            defined.update(n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name))
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            imported.update(a.asname or a.name.split(".")[0] for a in node.names)
    return defined - imported, imported


def _all(tree: ast.Module) -> list[str]:
    for node in tree.body:
        if (isinstance(node, ast.Assign) and isinstance(node.value, (ast.List, ast.Tuple))
                and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)):
            return [e.value for e in node.value.elts if isinstance(e, ast.Constant)]
    return []


def passed_on(root: Path) -> list[str]:
    """Names a module of the package passes on: in ``__all__`` but imported, or kept
    imported though unused (``noqa: F401`` on an ``from`` import).

    Parameters
    ----------
    root : Path
        The repository (or a made-up tree with an ``autopilot/`` folder).

    Returns
    -------
    list of str
        ``"module: name"`` for each.
    """
    bad = []
    for name, p in sorted(_modules(root).items()):
        if p.name == "__init__.py":
            continue
        text = p.read_text(encoding="utf-8")
        tree = ast.parse(text)
        defined, _ = _bindings(tree)
        bad += [f"{name}: {n} in __all__, not defined here" for n in _all(tree)
                if n not in defined]
        lines = text.splitlines()
        for node in tree.body:
            if isinstance(node, ast.ImportFrom) and "noqa: F401" in lines[node.lineno - 1]:
                bad.append(f"{name}: line {node.lineno} keeps unused imports (noqa: F401)")
    return bad


def indirect_imports(root: Path, files) -> list[str]:
    """Imports of an ``autopilot`` name from a module that only imports it.

    Parameters
    ----------
    root : Path
        The repository (or a made-up tree with an ``autopilot/`` folder).
    files : iterable of Path
        The files whose imports are read.

    Returns
    -------
    list of str
        ``"file:line: module.name"`` for each import (or read through a module
        imported whole) of a name the module does not define.
    """
    mods = _modules(root)
    imports = {}
    for m, p in mods.items():
        if p.name != "__init__.py":
            imports[m] = _bindings(ast.parse(p.read_text(encoding="utf-8")))[1]
    bad = []
    for f in files:
        tree = ast.parse(Path(f).read_text(encoding="utf-8"))
        alias = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module in imports:
                bad += [f"{Path(f).name}:{node.lineno}: {node.module}.{a.name}"
                        for a in node.names if a.name in imports[node.module]]
            if isinstance(node, ast.ImportFrom) and node.module:
                alias.update({a.asname or a.name: f"{node.module}.{a.name}" for a in node.names
                              if f"{node.module}.{a.name}" in imports})
            elif isinstance(node, ast.Import):
                alias.update({a.asname: a.name for a in node.names
                              if a.asname and a.name in imports})
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Load)
                    and isinstance(node.value, ast.Name) and node.value.id in alias
                    and node.attr in imports[alias[node.value.id]]):
                bad.append(f"{Path(f).name}:{node.lineno}: {alias[node.value.id]}.{node.attr}")
    return bad


def _code_files(root: Path):
    return [*sorted((root / "autopilot").rglob("*.py")), *sorted((root / "tests").rglob("*.py")),
            *sorted((root / "tools").glob("*.py")), *sorted((root / "examples").glob("*.py"))]


def test_no_module_passes_on_what_it_imports():
    assert passed_on(ROOT) == []


def test_every_name_is_imported_from_where_it_is_defined():
    assert indirect_imports(ROOT, _code_files(ROOT)) == []


def _made_up_tree(tmp_path: Path) -> Path:
    pkg = tmp_path / "autopilot" / "geo"
    pkg.mkdir(parents=True)
    (tmp_path / "autopilot" / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("from autopilot.geo.shapes import Line\n")
    (pkg / "shapes.py").write_text("class Line:\n    pass\n\n\ndef _rows():\n    pass\n")
    (pkg / "path.py").write_text(
        "from autopilot.geo.shapes import Line, _rows  # noqa: F401 - as before\n\n"
        "__all__ = ['Line', 'Path']\n\n\nclass Path:\n    pass\n")
    return tmp_path


def test_the_rules_catch_a_module_that_passes_names_on(tmp_path):
    root = _made_up_tree(tmp_path)
    assert passed_on(root) == ["autopilot.geo.path: Line in __all__, not defined here",
                               "autopilot.geo.path: line 1 keeps unused imports (noqa: F401)"]
    user = tmp_path / "test_user.py"
    user.write_text("from autopilot.geo import Line\nfrom autopilot.geo.path import Path, _rows\n"
                    "from autopilot.geo import path\n\nprint(path.Line, path.Path)\n")
    assert indirect_imports(root, [user]) == ["test_user.py:2: autopilot.geo.path._rows",
                                              "test_user.py:5: autopilot.geo.path.Line"]
