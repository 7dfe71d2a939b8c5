"""Write docs/api.md, the API reference, from the package's numpydoc docstrings.

    python tools/api_reference.py            # writes docs/api.md
    python tools/api_reference.py --check    # exit 1 if docs/api.md is not up to date

Per package of ``autopilot/`` (in the layers' order, bottom up): its summary, then each
module with its summary and its public classes and functions, each with its
docstring's summary (the first paragraph).  Only what a module defines is listed
(``__all__``'s order where it has one), not what it imports; methods are left to the
docstrings.  The code is read, not imported: the page is the same on any machine.
``tests/house/test_api_reference.py`` holds docs/api.md to the code.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "autopilot"
PAGE = ROOT / "docs" / "api.md"

#: the packages' order: the layers, bottom up (``LAYERS`` in tests/house/test_imports.py)
LAYER_ORDER = ("core", "aircraft", "model", "plant", "sensors", "estimation", "guidance",
               "control", "mission", "record", "analysis", "plots", "flight", "apps")

HEADER = """\
# API reference

Every package, module, public class and public function of `autopilot`, each with
the summary its docstring opens with; the parameters, returns and the rest are in
the docstrings themselves. Written by `python tools/api_reference.py` from the code
(never by hand: `tests/house/test_api_reference.py` fails when this page and the code
differ). Packages go bottom up, in the layers of
[development.md](development.md#layout).
"""


#: a summary longer than this is cut at a word, with an ellipsis
MAX_SUMMARY = 160


def summary(doc: str | None) -> str:
    """A docstring's summary: the first sentence of its first paragraph ("" if none).

    Parameters
    ----------
    doc : str or None
        The docstring (as ``ast.get_docstring`` gives it).

    Returns
    -------
    str
        The first sentence on one line (to a full stop before a capital letter or the
        paragraph's end), cut at a word past :data:`MAX_SUMMARY` characters.
    """
    if not doc:
        return ""
    first = " ".join(doc.strip().split("\n\n", 1)[0].split())
    first = re.split(r"(?<=[.?!])\s+(?=[A-Z(])", first, maxsplit=1)[0]
    if len(first) > MAX_SUMMARY:
        first = first[:MAX_SUMMARY].rsplit(" ", 1)[0].rstrip(",;:") + " ..."
    return first


def public_names(tree: ast.Module) -> list[tuple[str, str, str]]:
    """The public classes and functions a module defines: (kind, name, summary).

    Parameters
    ----------
    tree : ast.Module
        The module's syntax tree.

    Returns
    -------
    list of tuple
        ``("class" or "def", name, summary)``, in ``__all__``'s order when the module
        has one (names it only imports left out), else in the order of definition.
    """
    defs = {n.name: n for n in tree.body
            if isinstance(n, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))}
    order = [name for name in defs if not name.startswith("_")]
    for node in tree.body:
        if (isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__all__"
                                                 for t in node.targets)
                and isinstance(node.value, (ast.List, ast.Tuple))):
            names = [e.value for e in node.value.elts if isinstance(e, ast.Constant)]
            order = [n for n in names if n in defs] + [n for n in order if n not in names]
    return [("class" if isinstance(defs[n], ast.ClassDef) else "def", n,
             summary(ast.get_docstring(defs[n]))) for n in order]


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def packages(root: Path = PKG) -> list[Path]:
    """The package folders under ``root``, in the layers' order, each before its children.

    Parameters
    ----------
    root : Path
        The ``autopilot/`` folder (or a copy of it).

    Returns
    -------
    list of Path
        ``root`` itself first, then every folder holding an ``__init__.py``.
    """
    found = sorted(p.parent for p in root.rglob("__init__.py") if p.parent != root)

    def key(p: Path):
        top = p.relative_to(root).parts[0]
        rank = LAYER_ORDER.index(top) if top in LAYER_ORDER else len(LAYER_ORDER)
        return rank, p.relative_to(root).parts
    return [root, *sorted(found, key=key)]


def _module_block(path: Path, root: Path, level: str) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    lines = [f"{level} `{_module_name(path, root)}`", ""]
    if doc := summary(ast.get_docstring(tree)):
        lines += [doc, ""]
    names = public_names(tree)
    for kind, name, text in names:
        shown = f"class `{name}`" if kind == "class" else f"`{name}()`"
        lines.append(f"- {shown}" + (f": {text}" if text else ""))
    return lines + ([""] if names else [])


def render(root: Path = PKG) -> str:
    """The API reference page of the package at ``root``, as markdown.

    Parameters
    ----------
    root : Path
        The ``autopilot/`` folder (or a copy of it).

    Returns
    -------
    str
        The whole page: a section per package, a subsection per module.
    """
    lines = [HEADER]
    for pkg in packages(root):
        init = pkg / "__init__.py"
        lines += _module_block(init, root, "##")
        for mod in sorted(pkg.glob("*.py")):
            if mod.name != "__init__.py":
                lines += _module_block(mod, root, "###")
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv=None) -> int:
    """Write docs/api.md, or with ``--check`` say whether it is up to date.

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 written or up to date; 1 ``--check`` found the page out of date.
    """
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0])
    ap.add_argument("--check", action="store_true",
                    help="write nothing; exit 1 if docs/api.md differs from the code")
    ap.add_argument("--out", type=Path, default=PAGE, help="the page (default: docs/api.md)")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        same = args.out.exists() and args.out.read_text(encoding="utf-8") == text
        if not same:
            print(f"{args.out}: out of date; run python tools/api_reference.py",
                  file=sys.stderr)
        return 0 if same else 1
    args.out.write_text(text, encoding="utf-8")
    print(f"{args.out}: {len(text.splitlines())} lines, {len(text.encode())} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
