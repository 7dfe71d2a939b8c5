"""Missions a user could write, generated over the whole space, flown and judged.

:mod:`~autopilot.apps.explore.generate` samples missions (routes, loiters, set-point
sequences) over an aircraft's envelope, the geometry of its turns and the wind;
:mod:`~autopilot.apps.explore.judge` holds the invariants every such flight must keep,
whatever its geometry; :mod:`~autopilot.apps.explore.command` is ``autopilot explore``,
which flies them on the campaign engine and keeps every mission that broke one
(docs/explore.md).
"""
