"""The data a flight needs besides the code: found in a checkout and when installed.

The repository keeps ``jsbsim_data/`` (JSBSim's output-directive templates) and
``missions/`` (the standard missions ``autopilot bench`` flies, and every other
shipped mission) at its top level.  A wheel (``pip install .``) carries copies of
both inside the package, as ``autopilot/_data/jsbsim_data`` and
``autopilot/_data/missions`` (written by the build step of ``setup.py``;
docs/development.md, "Installing").  :func:`data_dir` gives the installed copy when
there is one, else the checkout's folder.
"""

from __future__ import annotations

from pathlib import Path

#: the ``autopilot`` package directory
PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: where a wheel puts the repository's data folders
INSTALLED_DATA_DIR = PACKAGE_DIR / "_data"
#: the folders shipped with the package (the names of the repository's folders)
DATA_FOLDERS = ("jsbsim_data", "missions")


def checkout_root() -> Path | None:
    """The repository the package is run from, or None when it is installed.

    Returns
    -------
    pathlib.Path or None
        The folder holding ``pyproject.toml`` next to the ``autopilot`` package (a
        checkout, or an editable install of one).
    """
    root = PACKAGE_DIR.parent
    return root if (root / "pyproject.toml").is_file() else None


def data_dir(name: str) -> Path:
    """The folder of shipped data called ``name``: the installed copy, else the
    checkout's.

    Parameters
    ----------
    name : str
        One of :data:`DATA_FOLDERS`.

    Returns
    -------
    pathlib.Path
        ``autopilot/_data/<name>`` when the package was installed from a wheel, else
        ``<checkout>/<name>`` (which a file's open reports when it is missing).
    """
    if name not in DATA_FOLDERS:
        raise ValueError(f"no shipped data folder {name!r}; allowed: {', '.join(DATA_FOLDERS)}")
    installed = INSTALLED_DATA_DIR / name
    if installed.is_dir():
        return installed
    return PACKAGE_DIR.parent / name
