"""Figures drawn without pyplot: headless, and the user's backend left as it was.

A :class:`matplotlib.figure.Figure` made directly, on an Agg canvas of its own
(``matplotlib.backends.backend_agg``), is no window and leaves pyplot and its
backend alone; it measures its texts and saves PNGs as pyplot's Agg figures do.  So
the package never calls ``matplotlib.use``: importing
:mod:`autopilot.plots` in a notebook keeps the notebook's backend, and a command draws
on a machine without a display all the same.
"""

from __future__ import annotations

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def subplots(nrows: int = 1, ncols: int = 1, *, figsize, **kwargs):
    """A new figure and its grid of axes, as ``pyplot.subplots`` gives them.

    Parameters
    ----------
    nrows, ncols : int
        The grid.
    figsize : (float, float)
        Width and height, inches.
    **kwargs
        ``sharex``, ``sharey``, ``squeeze``, ... (:meth:`matplotlib.figure.Figure.subplots`).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : matplotlib.axes.Axes or numpy.ndarray of them
    """
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig, fig.subplots(nrows, ncols, **kwargs)
