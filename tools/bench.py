"""Benchmarks of the controller; the same as ``autopilot bench`` (see :mod:`autopilot.apps.bench`).

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/bench.py                 # full: bench.json in runs/bench
    python tools/bench.py --quick --out /tmp/b
"""

import sys

from autopilot.apps.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench"] + sys.argv[1:]))
