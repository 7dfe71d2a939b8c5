"""``python -m autopilot ...``: the ``autopilot`` command line (:mod:`autopilot.apps.cli`)."""

from autopilot.apps.cli import main

raise SystemExit(main())
