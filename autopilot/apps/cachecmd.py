"""``autopilot cache``: list the cache's entries, prune them, or clear the cache.

``autopilot cache`` (or ``cache list``) prints the root and one line per entry: its
kind, name, size and days since its last use.  ``autopilot cache prune`` deletes the
entries not used for ``--days`` (default :data:`autopilot.core.cache.MAX_AGE_DAYS`)
and then, with ``--max-mb``, the least recently used until the cache fits;
``--dry-run`` only lists them.  ``autopilot cache clear`` deletes every entry.  What
the entries are and how they are keyed: docs/development.md, "The cache".
"""

from __future__ import annotations

import time

from autopilot.core import cache
from autopilot.core.errors import AutopilotError

HELP = "list the cache (generated models, engine tables, limits), prune it or clear it"


def configure(parser) -> None:
    """Add the ``cache`` subcommand's arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    """
    parser.add_argument("action", nargs="?", default="list", choices=("list", "prune", "clear"),
                        help="list (default), prune or clear")
    parser.add_argument("--days", type=float, default=cache.MAX_AGE_DAYS,
                        help="prune: entries unused for more days go "
                             f"(default {cache.MAX_AGE_DAYS:g})")
    parser.add_argument("--max-mb", type=float, default=None,
                        help="prune: then the least recently used until the cache holds "
                             "at most this many MB")
    parser.add_argument("--dry-run", action="store_true",
                        help="prune: only list what would be deleted")


def _line(e: cache.Entry, now: float) -> str:
    return (f"{e.kind:<10} {e.size / 1e6:8.2f} MB  {(now - e.last_used) / 86400.0:6.1f} d  "
            f"{e.name}")


def run(args) -> int:
    """Run ``autopilot cache``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    int
        0.

    Raises
    ------
    AutopilotError
        A negative ``--days`` or ``--max-mb``.
    """
    now = time.time()
    if args.action == "list":
        found = cache.entries()
        print(f"{cache.root()}: {len(found)} entries, "
              f"{sum(e.size for e in found) / 1e6:.1f} MB")
        for e in found:
            print(_line(e, now))
        return 0
    if args.action == "clear":
        cache.clear()
        print(f"{cache.root()}: cleared")
        return 0
    if args.days < 0 or (args.max_mb is not None and args.max_mb < 0):
        raise AutopilotError("autopilot cache prune: --days and --max-mb must be >= 0")
    max_bytes = None if args.max_mb is None else int(args.max_mb * 1e6)
    gone = cache.prune(args.days, max_bytes, dry_run=args.dry_run)
    verb = "would delete" if args.dry_run else "deleted"
    print(f"{cache.root()}: {verb} {len(gone)} entries, "
          f"{sum(e.size for e in gone) / 1e6:.1f} MB")
    for e in gone:
        print(_line(e, now))
    return 0
