"""Moving an explorer's sliders as a student would, for the explorer tests."""

import warnings

import numpy as np

from course_lib.widgets.testing import sweep


def plotted(explorer):
    """The y data of every moving line of the explorer (copies)."""
    return [np.asarray(line.get_ydata(), dtype=float).copy() for line in explorer.lines.values()
            if hasattr(line, "get_ydata")]


def sweep_every_slider(explorer, plotted, after_move=None):
    """Move each slider through its ends and points between; every move that changes a value must change a plot.

    ``plotted(explorer)`` returns the plotted data arrays; ``after_move(explorer, name)`` may check more
    after each move. Warnings are errors.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        before = plotted(explorer)
        for name, value, moved in sweep(explorer, restore=False):
            after = plotted(explorer)
            if moved:
                assert any(a.shape != b.shape or not np.array_equal(a, b, equal_nan=True)
                           for a, b in zip(before, after)), f"moving {name} to {value} changed no plot"
            if after_move is not None:
                after_move(explorer, name)
            before = after
