"""The one on-disk cache: where it lives, how its entries are keyed, written and pruned.

Root: ``$AUTOPILOT_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/autopilot``, else
``~/.cache/autopilot``.  One folder per kind of entry (:data:`KINDS`): ``aircraft/``
(the generated aero and model modules and numba's machine code for them, the derived
limits, the first-flight markers) and ``propulsion/`` (the engine tables the test
stand measured).

Keys: every entry is named ``<aircraft>_<what>_<key>`` and its key is one recipe,
:func:`key`: a SHA-256 of the contents of everything that produces it, the input
files' bytes (the aircraft's XML files, the engine and thruster files), the settings
that shape it (configuration, recipe), the versions of the libraries that compute it
and the source of the producing code.  The producing code is found, not listed: the
files of this package that the producing modules import, directly or through others
(every import statement, those inside functions included: :func:`module_files`), so an
edit to the code that makes an entry makes a new one, and an edit elsewhere does not.

Writes are atomic (a temporary file in the same folder renamed into place), so
processes that build the same entry at once (a campaign's workers) never read half a
file.  An entry that does not read back is built again by its owner.

Pruning: an entry's last use is its newest file time; a hit refreshes it
(:func:`mark_used`).  Every time an entry is written, the entries of its folder not
used for :data:`MAX_AGE_DAYS` are deleted; :func:`prune` (and ``autopilot cache
prune``) also takes another age or a size budget, dropping the least recently used
first (docs/development.md, "The cache").
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import os
import re
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

#: the environment variable that moves the cache (tests point it at a temporary folder)
ENV = "AUTOPILOT_CACHE_DIR"
#: the kinds of entry, each a folder under the root, and what they hold
KINDS = {
    "aircraft": "generated aero and model modules, derived limits, first-flight markers",
    "propulsion": "engine tables measured on the JSBSim test stand",
}
#: entries not used for this many days are deleted when their folder gets a new one
MAX_AGE_DAYS = 30.0
#: the package directory this module belongs to
PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: a file that records a generated module's last use (touching the module itself
#: would make numba and Python compile it again: both stamp it by its time)
USED_SUFFIX = ".used"


def root() -> Path:
    """The cache's root folder (not created).

    Returns
    -------
    Path
        ``$AUTOPILOT_CACHE_DIR``, else ``$XDG_CACHE_HOME/autopilot``, else
        ``~/.cache/autopilot``.
    """
    env = os.environ.get(ENV)
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "autopilot"


def folder(kind: str, root_dir=None, create: bool = True) -> Path:
    """The folder of one kind of entry.

    Parameters
    ----------
    kind : str
        One of :data:`KINDS`.
    root_dir : path, optional
        A root to use instead of :func:`root`.
    create : bool
        Make the folder if it does not exist.

    Returns
    -------
    Path
    """
    if kind not in KINDS:
        raise ValueError(f"cache kind {kind!r}: allowed {', '.join(KINDS)}")
    path = (Path(root_dir) if root_dir is not None else root()) / kind
    if create:
        path.mkdir(parents=True, exist_ok=True)
    return path


def safe_name(name: str) -> str:
    """``name`` with every character but letters and digits made ``_`` (file names)."""
    return "".join(ch if ch.isalnum() else "_" for ch in str(name))


# -------------------------------------------------------------------------- keys
#: an import statement of the package (``from autopilot.x import a, b`` with its names,
#: parenthesized over lines too, or ``import autopilot.x``), wherever it stands
_IMPORT = re.compile(r"^[ \t]*(?:from[ \t]+(\w[\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)"
                     r"|import[ \t]+(\w[\w.]*(?:[ \t]*,[ \t]*[\w.]+)*))", re.M)


def _imported(path: Path, package_dir: Path) -> set[Path]:
    """The package's files that the import statements of ``path`` name (the module an
    import names, not the packages on the way: their ``__init__`` only re-exports)."""
    st = path.stat()
    return _imported_cached(path, st.st_mtime_ns, st.st_size, package_dir)


@functools.lru_cache(maxsize=1024)
def _imported_cached(path: Path, _mtime_ns: int, _size: int, package_dir: Path):
    out = set()
    for name in _import_names(path.read_text(encoding="utf-8")):
        out.update(_imported_name(name, package_dir))
    return frozenset(out)


def _import_names(source: str) -> set[str]:
    """Every module an import statement of ``source`` may name (a line scan: ten times
    faster than a parse, and a docstring's example import only adds a file)."""
    names = set()
    for m in _IMPORT.finditer(source):
        if m.group(1):
            names.add(m.group(1))
            listed = re.sub(r"#[^\n]*", "", m.group(2))
            names.update(f"{m.group(1)}.{t}" for t in re.split(r"[\s,()]+", listed)
                         if t.isidentifier() and t != "as")
        else:
            names.update(n.split()[0] for n in m.group(3).split(","))
    return names


def module_files(modules, package_dir=PACKAGE_DIR) -> tuple[Path, ...]:
    """The package's source files that produce what ``modules`` compute.

    Parameters
    ----------
    modules : iterable of str
        Dotted module names of the package (``"autopilot.aircraft.propulsion.stand"``).
    package_dir : path
        An ``autopilot`` package directory (the installed one by default; a test
        passes a copy).

    Returns
    -------
    tuple of Path
        The modules' files and, transitively, every file of the package any of them
        imports (module level or inside a function), sorted.
    """
    package_dir = Path(package_dir).resolve()
    todo = []
    for name in modules:
        found = _imported_name(name, package_dir)
        if not found:
            raise ValueError(f"{name!r} is not a module of {package_dir}")
        todo.extend(found)
    seen: set[Path] = set()
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo.extend(_imported(path, package_dir) - seen)
    return tuple(sorted(seen))


def _imported_name(name: str, package_dir: Path) -> list[Path]:
    """The file of module ``name`` if it is one of the package's (else nothing)."""
    parts = name.split(".")
    if parts[0] != package_dir.name:
        return []
    base = package_dir.joinpath(*parts[1:])
    return [p for p in (base / "__init__.py", base.with_suffix(".py")) if p.is_file()]


def code_digest(modules: tuple, package_dir=PACKAGE_DIR) -> str:
    """SHA-256 of the relative names and bytes of :func:`module_files` of ``modules``.

    Parameters
    ----------
    modules : tuple of str
    package_dir : path

    Returns
    -------
    str
    """
    package_dir = Path(package_dir).resolve()
    h = hashlib.sha256()
    for path in module_files(tuple(modules), package_dir):
        h.update(path.relative_to(package_dir).as_posix().encode() + b"\0")
        h.update(path.read_bytes())
    return h.hexdigest()


def versions(*modules: str) -> str:
    """``name version`` of each library (its ``__version__``), and Python's version.

    Parameters
    ----------
    *modules : str
        Importable names (``"numba"``, ``"jsbsim"``).

    Returns
    -------
    str
    """
    out = [f"{name} {getattr(importlib.import_module(name), '__version__', '?')}"
           for name in modules]
    return " ".join(out + [f"python {sys.version}"])


def imports_of(source: str, package_dir=PACKAGE_DIR) -> tuple[str, ...]:
    """The modules of the package that a (generated) source imports.

    Parameters
    ----------
    source : str
        Python source text.
    package_dir : path
        The package directory the names are looked up in.

    Returns
    -------
    tuple of str
        Dotted names of the package's modules it imports, sorted (for :func:`key`'s
        ``code``).
    """
    names = _import_names(source)
    package_dir = Path(package_dir).resolve()
    return tuple(sorted(n for n in names if _imported_name(n, package_dir)))


def key(parts=(), files=(), code=(), package_dir=PACKAGE_DIR, length: int = 24) -> str:
    """The key of an entry: a digest of everything that produces it.

    Parameters
    ----------
    parts : iterable of str
        Settings and versions, in a fixed order (a configuration's JSON, a recipe's,
        :func:`versions`).
    files : iterable of path
        Input files: their names and bytes (sorted by path, each counted once).
    code : iterable of str
        The producing modules (their sources and those they import:
        :func:`code_digest`).
    package_dir : path
        The package the modules are read from.
    length : int
        Hex digits kept.

    Returns
    -------
    str
    """
    h = hashlib.sha256()
    for part in parts:
        h.update(str(part).encode() + b"\0")
    for path in sorted({Path(p).resolve() for p in files}):
        data = path.read_bytes()
        h.update(f"{path.name} {len(data)}\0".encode())
        h.update(data)
    if code:
        h.update(code_digest(tuple(code), package_dir).encode())
    return h.hexdigest()[:length]


# -------------------------------------------------------------------------- entries
def write_atomic(path, data, prune_days: float | None = MAX_AGE_DAYS) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    Parameters
    ----------
    path : path
    data : str or bytes
    prune_days : float or None
        Then delete the entries of the folder not used for that many days (None: no
        pruning, for a file outside the cache).

    Returns
    -------
    Path
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w" if isinstance(data, str) else "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    if prune_days is not None:
        _prune_folder(path.parent, prune_days, keep=path)
    return path


def mark_used(path) -> None:
    """Record that an entry was used now (a hit), so pruning keeps it.

    A generated module (``.py``) is not touched: numba and Python stamp their
    compiled code by the source's time; a ``<name>.used`` file beside it is.
    """
    path = Path(path)
    try:
        if path.suffix == ".py":
            path.with_suffix(USED_SUFFIX).touch()
        else:
            os.utime(path)
    except OSError:
        pass    # a read-only cache: it is not pruned either


@dataclass(frozen=True)
class Entry:
    """One cache entry: the files that share a name stem.

    Attributes
    ----------
    kind : str
        Its folder (:data:`KINDS`).
    name : str
        The stem, ``<aircraft>_<what>_<key>``.
    files : tuple of Path
        Its files (the module, numba's index and machine code, Python's bytecode, a
        ``.used`` stamp, a half-written temporary file).
    size : int
        Bytes.
    last_used : float
        The newest file time (seconds since the epoch).
    """

    kind: str
    name: str
    files: tuple
    size: int
    last_used: float


def _stem(name: str) -> str:
    return name.split(".", 1)[0]


def _folder_entries(kind: str, path: Path) -> list[Entry]:
    groups: dict[str, list] = {}
    for sub in (path, path / "__pycache__"):
        if sub.is_dir():
            for f in sub.iterdir():
                if f.is_file():
                    groups.setdefault(_stem(f.name), []).append(f)
    out = []
    for name, files in sorted(groups.items()):
        stats = []
        for f in files:
            try:
                stats.append(f.stat())
            except OSError:
                continue       # deleted meanwhile (another process pruning)
        if stats:
            out.append(Entry(kind, name, tuple(sorted(files)), sum(s.st_size for s in stats),
                             max(s.st_mtime for s in stats)))
    return out


def entries(root_dir=None) -> list[Entry]:
    """Every entry of the cache, by kind and name.

    Parameters
    ----------
    root_dir : path, optional
        A root to use instead of :func:`root`.

    Returns
    -------
    list of Entry
    """
    out = []
    for kind in KINDS:
        out.extend(_folder_entries(kind, folder(kind, root_dir, create=False)))
    return out


def _delete(entry: Entry) -> None:
    for f in entry.files:
        try:
            f.unlink()
        except OSError:
            pass


def _prune_folder(path: Path, days: float, keep: Path | None = None) -> None:
    kind = path.name
    limit = time.time() - days * 86400.0
    for e in _folder_entries(kind, path):
        if e.last_used < limit and (keep is None or e.name != _stem(keep.name)):
            _delete(e)


def prune(max_age_days: float | None = MAX_AGE_DAYS, max_bytes: int | None = None,
          root_dir=None, dry_run: bool = False) -> list[Entry]:
    """Delete the entries not used for ``max_age_days``, then the least recently used
    until the cache holds at most ``max_bytes``.

    Parameters
    ----------
    max_age_days : float or None
        Entries unused for longer go (None: no age limit; 0: every entry).
    max_bytes : int or None
        A size budget for the whole cache (None: none).
    root_dir : path, optional
        A root to use instead of :func:`root`.
    dry_run : bool
        Only say what would go.

    Returns
    -------
    list of Entry
        The entries deleted (or that would be), oldest first.
    """
    now = time.time()
    live = sorted(entries(root_dir), key=lambda e: e.last_used)
    gone = []
    if max_age_days is not None:
        gone = [e for e in live if e.last_used <= now - max_age_days * 86400.0]
        live = [e for e in live if e not in gone]
    if max_bytes is not None:
        total = sum(e.size for e in live)
        while live and total > max_bytes:
            e = live.pop(0)
            gone.append(e)
            total -= e.size
    if not dry_run:
        for e in gone:
            _delete(e)
    return gone


def clear(root_dir=None) -> None:
    """Delete the whole cache (the next run builds every entry again)."""
    for kind in KINDS:
        shutil.rmtree(folder(kind, root_dir, create=False), ignore_errors=True)
