"""``python -m autopilot ...``: the ``autopilot`` command line (:mod:`autopilot.apps.cli`)."""

from autopilot.apps.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
