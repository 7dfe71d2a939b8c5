"""The build step pyproject.toml cannot state: the repository's data folders in the wheel.

``jsbsim_data/`` and ``missions/`` stay at the repository's top level; a wheel carries
copies of them inside the package, as ``autopilot/_data/<folder>``, where
``autopilot.core.datafiles`` finds them (docs/development.md, "Installing").  An
editable install copies nothing: the package reads the checkout's folders.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: the repository's folders the installed package needs (autopilot.core.datafiles)
DATA_FOLDERS = ("jsbsim_data", "missions")


class BuildWithData(build_py):
    """``build_py``, then the data folders copied into the built package."""

    def run(self):
        super().run()
        if self.editable_mode:
            return
        here = Path(__file__).resolve().parent
        for name in DATA_FOLDERS:
            target = Path(self.build_lib) / "autopilot" / "_data" / name
            shutil.rmtree(target, ignore_errors=True)
            shutil.copytree(here / name, target)


setup(cmdclass={"build_py": BuildWithData})
