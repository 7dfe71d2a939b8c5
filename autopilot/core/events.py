"""The events of a flight: what happened when, for the summary and the plots.

Stages that notice something (the fault schedule, the estimator's flag episodes, the
sequencer's fault reactions) add an event; ``summary.json`` lists them under
``events`` in time order.
"""

from __future__ import annotations


class Events:
    """An ordered list of events (dicts with ``t_s``, ``kind``, ``fault``, ``what``).

    Attributes
    ----------
    items : list of dict
        ``t_s``; ``kind`` (``start``, ``end``, ``announce``, ``target``,
        ``estimator``); ``fault`` (its index in the mission's list, or None);
        ``what``; and where something reacted, ``reaction``.
    """

    def __init__(self):
        self.items: list[dict] = []

    def add(self, t_s: float, kind: str, fault: int | None, what: str,
            reaction: str | None = None) -> None:
        """Record an event, kept in time order (an episode's end is known a step late).

        Parameters
        ----------
        t_s : float
        kind : str
        fault : int or None
        what : str
        reaction : str, optional
        """
        ev = {"t_s": t_s, "kind": kind, "fault": fault, "what": what}
        if reaction is not None:
            ev["reaction"] = reaction
        k = len(self.items)
        while k and self.items[k - 1]["t_s"] > t_s:
            k -= 1
        self.items.insert(k, ev)
