"""Where an aircraft's definition lives, and where JSBSim looks for its other files.

An aircraft is named either by a model of the ``jsbsim`` wheel (``c172p``, ``737``:
the folder ``<root>/aircraft/<name>/`` holding ``<name>.xml``) or by a path to a
folder laid out the same way (``<dir>/<name>.xml`` with ``<name>`` the folder's
name), or to the ``.xml`` file itself.  The wheel's ``engine/`` and ``systems/``
folders stay the fallbacks for a user's model, as they are for JSBSim run with the
wheel's root and the user's aircraft path.

JSBSim's search rules, reproduced here (its C++ is the reference):

* ``FGFDMExec::LoadModel`` (``src/FGFDMExec.cpp``): the model file is
  ``<aircraft path>/<name>/<name>.xml``;
* ``FGModel::FindFullPathName`` and ``CheckPathName`` (``src/models/FGModel.cpp``,
  ``src/input_output/FGModelLoader.cpp``): a relative ``file=`` is looked for in the
  aircraft's folder, with ``.xml`` appended unless the name already ends in it; an
  absolute one is taken as written;
* ``FGFCS::FindFullPathName`` (``src/models/FGFCS.cpp``): a ``<system file=...>``
  not in the aircraft's folder is looked for in its ``Systems/`` and ``systems/``
  subfolders, then in the wheel's ``systems/``;
* ``FGPropulsion::FindFullPathName`` (``src/models/FGPropulsion.cpp``): engine and
  thruster files in the aircraft's ``Engines/``, ``engines/``, ``Engine/`` and
  ``engine/`` subfolders, then the wheel's ``engine/``.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from autopilot.core.errors import AutopilotError


@lru_cache(maxsize=1)
def wheel_root() -> Path:
    """The installed jsbsim wheel's data folder (``jsbsim.get_default_root_dir()``)."""
    import jsbsim

    return Path(jsbsim.get_default_root_dir())


def wheel_aircraft() -> list[str]:
    """Names of the wheel's aircraft (folders ``aircraft/<name>/<name>.xml``), sorted."""
    base = wheel_root() / "aircraft"
    return sorted(p.name for p in base.iterdir() if (p / f"{p.name}.xml").is_file())


@dataclass(frozen=True)
class AircraftFiles:
    """An aircraft's model file and the folders its other files are looked for in.

    Attributes
    ----------
    name : str
        The model name (the main file's stem).
    directory : Path
        The aircraft's folder (JSBSim's full aircraft path).
    main : Path
        ``<directory>/<name>.xml``.
    engine_dir, systems_dir : Path
        The fallback folders for engines and systems (the wheel's).
    in_wheel : bool
        True for a model of the jsbsim wheel.
    """

    name: str
    directory: Path
    main: Path
    engine_dir: Path
    systems_dir: Path
    in_wheel: bool

    def model_file(self, file: str) -> Path | None:
        """A ``file=`` of the aircraft's sections (aerodynamics, autopilot ...), or None."""
        return _check(self.directory, file)

    def system_file(self, file: str) -> Path | None:
        """A ``<system file=...>``: the folder, ``Systems/``, ``systems/``, the wheel's."""
        for base in (self.directory, self.directory / "Systems",
                     self.directory / "systems", self.systems_dir):
            found = _check(base, file)
            if found is not None:
                return found
        return None

    def engine_file(self, file: str) -> Path | None:
        """An engine or thruster file: ``Engines/``, ``engines/``, ``Engine/``,
        ``engine/`` of the aircraft's folder, then the wheel's ``engine/``."""
        d = self.directory
        for base in (d / "Engines", d / "engines", d / "Engine", d / "engine",
                     self.engine_dir):
            found = _check(base, file)
            if found is not None:
                return found
        return None


def _xml_name(file: str) -> str:
    """``CheckPathName``: ``.xml`` is appended unless the name ends in it."""
    return file if file.endswith(".xml") else file + ".xml"


def _check(base: Path, file: str) -> Path | None:
    path = Path(file)
    if path.is_absolute():
        return path if path.is_file() else None
    full = base / _xml_name(file)
    return full if full.is_file() else None



def is_dir(path) -> bool:
    """``Path(path).is_dir()``, False where the OS refuses the name (too long, bad
    bytes): a typo in a file must get its one-line error, not an OSError."""
    try:
        return Path(path).is_dir()
    except (OSError, ValueError):
        return False


def _is_file(path) -> bool:
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def locate(spec) -> AircraftFiles:
    """Find an aircraft by wheel name or by path.

    Parameters
    ----------
    spec : str or Path
        A name of the wheel's ``aircraft/`` folder (``"c172p"``), a folder holding
        ``<folder name>.xml``, or a path to the model's ``.xml`` file.

    Returns
    -------
    AircraftFiles

    Raises
    ------
    AutopilotError
        One line: an unknown name with the closest names, or a path without a model.
    """
    root = wheel_root()
    text = str(spec).strip()
    if not text:
        raise AutopilotError("aircraft: empty name; allowed: a jsbsim aircraft name "
                             "(e.g. c172p) or a folder holding <name>/<name>.xml")
    # a typo can be any length: shown cut, and no long run of digits echoed back
    shown = re.sub(r"(\d{17})\d{4,}", r"\1...", text if len(text) <= 60 else text[:57] + "...")
    path = Path(text).expanduser()
    looks_like_path = ("/" in text or "\\" in text or text.endswith(".xml")
                       or is_dir(path) and not is_dir(root / "aircraft" / text))
    if not looks_like_path:
        names = wheel_aircraft()
        if text in names:
            d = root / "aircraft" / text
            return AircraftFiles(text, d, d / f"{text}.xml", root / "engine",
                                 root / "systems", True)
        raise AutopilotError(f"aircraft {shown!r}: not an aircraft of the jsbsim wheel; "
                             f"closest: {', '.join(closest(text, names)) or 'none'}; "
                             "or give a folder holding <name>.xml")
    if path.suffix == ".xml":
        if not _is_file(path):
            raise AutopilotError(f"aircraft {shown!r}: no such file")
        d, name = path.resolve().parent, path.stem
    else:
        if not is_dir(path):
            raise AutopilotError(f"aircraft {shown!r}: no such folder; allowed: a jsbsim "
                                 "aircraft name or a folder holding <name>.xml")
        d = path.resolve()
        name = d.name
    main = d / f"{name}.xml"
    if not _is_file(main):
        raise AutopilotError(f"aircraft {shown!r}: {main} does not exist; allowed: a "
                             "folder <name>/ holding <name>.xml")
    return AircraftFiles(name, d, main, root / "engine", root / "systems", False)


def closest(name: str, names: list[str], n: int = 3) -> list[str]:
    """Up to ``n`` of ``names`` closest to ``name`` (difflib, case-insensitive)."""
    lower = {s.lower(): s for s in names}
    hits = difflib.get_close_matches(name.lower(), list(lower), n=n, cutoff=0.4)
    return [lower[h] for h in hits]
