"""Model against plant: ``autopilot compare [--aircraft NAME] [--log DIR] [--out DIR]
[--trim vt_mps=V,h_m=H]`` (docs/compare.md).

The work is in :mod:`autopilot.apps.compare.core` (parts 0 to 5 in order and the summary,
with the aircraft's scenario and part 0 in :mod:`~autopilot.apps.compare.scenario`, and
parts 1, 2, 3 and 4 in :mod:`~autopilot.apps.compare.derivatives`,
:mod:`~autopilot.apps.compare.prediction`, :mod:`~autopilot.apps.compare.responses` and
:mod:`~autopilot.apps.compare.modes`), the guards' verdicts in
:mod:`~autopilot.apps.compare.guards`, the table in :mod:`~autopilot.apps.compare.table`, the
plots in :mod:`~autopilot.apps.compare.plots` and the names they share in
:mod:`~autopilot.apps.compare.names`; imports flow core -> table/plots -> guards -> names.
This package module holds only the command-line hooks, so ``autopilot --help`` does
not import numpy, the model or JSBSim.  Names of ``core``
are reachable from here too (``autopilot.apps.compare.run_compare``), imported on first
use.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from autopilot.core.errors import AutopilotError

#: the help's one line (``autopilot --help``), the parts counted as they print
HELP = ("measure where the prediction model and JSBSim disagree (parts 0-5: trim, "
        "derivatives, prediction, responses, modes, simplifications)")


def __getattr__(name):
    """Forward ``autopilot.apps.compare.<name>`` to :mod:`autopilot.apps.compare.core` lazily."""
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib

    core = importlib.import_module("autopilot.apps.compare.core")
    try:
        return getattr(core, name)
    except AttributeError:
        raise AttributeError(f"module 'autopilot.apps.compare' has no attribute {name!r}") from None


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
    p.add_argument("--trim", metavar="vt_mps=V,h_m=H", default=None,
                   help="the trim point every part uses (parts 0, 3 and 4 trim there, "
                        "part 4 also at 0.8 and 1.2 times V, and the tour is flown "
                        "there) instead of the cruise point the aircraft's envelope "
                        "derives; either key may be left out")


def _startup_s() -> float | None:
    """Seconds since this process started (Linux: /proc), or None where unknown."""
    import os

    try:
        with open("/proc/self/stat") as fh:
            start_ticks = float(fh.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as fh:
            uptime = float(fh.read().split()[0])
        return max(0.0, uptime - start_ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return None


def _progress_line(text: str) -> None:
    """One progress line of a long comparison, on stderr (the table goes to stdout)."""
    print(text, file=sys.stderr, flush=True)


def run_cli(args) -> int:
    """Run ``autopilot compare``; prints a line on stderr as each part starts and ends,
    then the table.

    Returns 0 when every guard line passes and 1 when one fails (a model regression),
    the verdict the table's last line prints, so scripts and CI can act on it; 2 is a
    user error.
    """
    startup = _startup_s()
    if args.samples < 1:
        raise AutopilotError(f"--samples {args.samples}: allowed an integer >= 1")
    if args.starts < 1:
        raise AutopilotError(f"--starts {args.starts}: allowed an integer >= 1")
    if args.out:
        out = Path(args.out)
    else:
        out = Path("runs") / f"compare-{time.strftime('%Y%m%d-%H%M%S')}"
    from autopilot.apps.compare.guards import guards_pass
    from autopilot.apps.compare.scenario import parse_trim
    from autopilot.apps.compare.table import format_times

    trim = None if args.trim is None else parse_trim(args.trim)
    from autopilot.apps.compare.core import run_compare
    from autopilot.apps.compare.table import format_table
    from autopilot.apps.console import aircraft_arg, compile_notice, mark_cache_warm

    cold = []   # the notice once the inputs are checked: a bad one stays one line
    summary = run_compare(out, args.log, n_envelope=args.samples, seed=args.seed,
                          max_starts=args.starts, progress=_progress_line,
                          aircraft=aircraft_arg(args.aircraft),
                          checked=lambda: cold.append(compile_notice()), trim=trim)
    if any(cold):
        mark_cache_warm()
    print(format_table(summary))
    print(f"\nwrote {out / 'summary.json'} and {len(summary.get('plots', []))} plots in "
          f"{out / 'plots'}/")
    print(format_times(summary, startup))
    if not guards_pass(summary["guards"]):
        print("autopilot compare: the model fails the model's acceptance guards (see the table)",
              file=sys.stderr)
        return 1
    return 0


