"""No dead code: every function, class and method of ``autopilot/`` is used somewhere.

A definition counts as used when its name is read anywhere in the package, the tests,
the tools or the examples (a call, an attribute, an import), or is written in a string
that is not a docstring (the generated code names the compiled helpers it calls; a
schedule dispatches ``_end`` by its action ``"end"``).  Dunder methods are Python's
to call.  The check is also fed a made-up tree with a function nothing names.
"""

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORD = re.compile(r"[A-Za-z_]\w*")


def _docstrings(tree: ast.AST) -> set[int]:
    """The ids of the string constants that are docstrings."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
                    and isinstance(body[0].value.value, str):
                out.add(id(body[0].value))
    return out


def unused_definitions(package: Path, files) -> list[str]:
    """The functions, classes and methods of ``package`` that nothing names.

    Parameters
    ----------
    package : Path
        The folder whose definitions are checked.
    files : iterable of Path
        Every file whose names and strings count as uses (the package's own too).

    Returns
    -------
    list of str
        ``"file:line name"`` of each unused definition.
    """
    used, defs = set(), []
    for f in files:
        tree = ast.parse(Path(f).read_text(encoding="utf-8"))
        docs = _docstrings(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Name):
                used.add(node.id)
            elif isinstance(node, ast.Attribute):
                used.add(node.attr)
            elif isinstance(node, ast.alias):
                used.update((node.asname or node.name).split(".") + node.name.split("."))
            elif (isinstance(node, ast.Constant) and isinstance(node.value, str)
                  and id(node) not in docs):
                words = WORD.findall(node.value)
                used.update(words)
                used.update("_" + w for w in words)         # dispatch by name
            if (isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))
                    and Path(f).is_relative_to(package)
                    and not (node.name.startswith("__") and node.name.endswith("__"))):
                defs.append((Path(f), node.lineno, node.name))
    return [f"{f.relative_to(package.parent)}:{line} {name}" for f, line, name in defs
            if name not in used]


def _files(root: Path):
    return [*sorted((root / "autopilot").rglob("*.py")), *sorted((root / "tests").rglob("*.py")),
            *sorted((root / "tools").glob("*.py")), *sorted((root / "examples").glob("*.py"))]


def test_every_definition_of_the_package_is_used():
    assert unused_definitions(ROOT / "autopilot", _files(ROOT)) == []


def test_the_check_finds_a_function_nothing_names(tmp_path):
    pkg = tmp_path / "autopilot"
    pkg.mkdir()
    (pkg / "geo.py").write_text(
        '"""Shapes: wind_text is named in this docstring only."""\n\n\n'
        "def area(r):\n    return 3 * r * r\n\n\n"
        "def wind_text(w):\n    return str(w)\n\n\n"
        "class Box:\n    def __repr__(self):\n        return 'Box'\n\n"
        "    def _end(self):\n        pass\n\n"
        "    def _start(self):\n        pass\n\n"
        "    def run(self, action):\n        getattr(self, f'_{action}')()\n\n\n"
        "Box().run('start')\nprint(area(2))\n")
    assert unused_definitions(pkg, [pkg / "geo.py"]) == ["autopilot/geo.py:8 wind_text",
                                                         "autopilot/geo.py:16 _end"]
