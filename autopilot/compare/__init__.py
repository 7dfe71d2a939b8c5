"""Model against plant: ``autopilot compare [--aircraft NAME] [--log DIR] [--out DIR]``
(issues 6 and 21).

The work is in :mod:`autopilot.compare.core` (the five parts and the summary, with
the aircraft's scenario and part 0 in :mod:`~autopilot.compare.scenario`, and parts
1, 2, 3 and 4 in :mod:`~autopilot.compare.derivatives`,
:mod:`~autopilot.compare.prediction`, :mod:`~autopilot.compare.responses` and
:mod:`~autopilot.compare.modes`), the table
in :mod:`~autopilot.compare.table`, the plots in :mod:`~autopilot.compare.plots` and
the names they share in :mod:`~autopilot.compare.names`; imports flow core ->
table/plots -> names.  This package module holds only the command-line hooks, so
``autopilot --help`` does not import numpy, the model or JSBSim.  Names of ``core``
are reachable from here too (``autopilot.compare.run_compare``), imported on first
use.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from autopilot.errors import AutopilotError


def __getattr__(name):
    """Forward ``autopilot.compare.<name>`` to :mod:`autopilot.compare.core` lazily."""
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib

    core = importlib.import_module("autopilot.compare.core")
    try:
        return getattr(core, name)
    except AttributeError:
        raise AttributeError(f"module 'autopilot.compare' has no attribute {name!r}") from None


# ---------------------------------------------------------------------------------
# CLI
# ---------------------------------------------------------------------------------

def configure_cli(p) -> None:
    """Add ``autopilot compare``'s arguments to an argparse parser."""
    p.add_argument("--aircraft", metavar="NAME", default="c172p",
                   help="a JSBSim wheel aircraft (c172p, c182, 737, ...) or an aircraft "
                        "folder (default c172p)")
    p.add_argument("--log", metavar="DIR", default=None,
                   help="a run directory written by 'autopilot fly' with that aircraft "
                        "(default: fly the aircraft's standard tour first, into "
                        "OUT/flight)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="output directory (default runs/compare-YYYYmmdd-HHMMSS)")
    p.add_argument("--samples", type=int, default=200,
                   help="seeded envelope states for the derivative mismatch (default 200)")
    p.add_argument("--seed", type=int, default=3, help="their seed (default 3)")
    p.add_argument("--starts", type=int, default=300,
                   help="at most this many start states along the log (default 300)")


def _progress_line(text: str) -> None:
    """One progress line of a long comparison, on stderr (the table goes to stdout)."""
    print(text, file=sys.stderr, flush=True)


def run_cli(args) -> int:
    """Run ``autopilot compare``; prints a line on stderr as each part starts and ends,
    then the table.

    Returns 0 when the model meets the model issue's guards and 1 when it does not
    (a model regression), so scripts and CI can act on it; 2 is a user error.
    """
    if args.samples < 1:
        raise AutopilotError(f"--samples {args.samples}: allowed an integer >= 1")
    if args.starts < 1:
        raise AutopilotError(f"--starts {args.starts}: allowed an integer >= 1")
    if args.out:
        out = Path(args.out)
    else:
        out = Path("runs") / f"compare-{time.strftime('%Y%m%d-%H%M%S')}"
    from autopilot.compare.core import format_table, run_compare
    from autopilot.console import aircraft_arg, compile_notice, mark_cache_warm

    cold = []   # the notice once the inputs are checked: a bad one stays one line
    summary = run_compare(out, args.log, n_envelope=args.samples, seed=args.seed,
                          max_starts=args.starts, progress=_progress_line,
                          aircraft=aircraft_arg(args.aircraft),
                          checked=lambda: cold.append(compile_notice()))
    if any(cold):
        mark_cache_warm()
    print(format_table(summary))
    print(f"\nwrote {out / 'summary.json'} and {len(summary.get('plots', []))} plots in "
          f"{out / 'plots'}/ in {summary['wall_s']:.0f} s")
    if not summary["guards_ok"]:
        print("autopilot compare: the model fails the model issue's guards (see the table)",
              file=sys.stderr)
        return 1
    return 0


