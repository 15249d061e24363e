"""Moving an explorer's sliders as a student would, for the explorer tests."""

import warnings

import numpy as np


def positions(slider, count=5):
    """The slider's ends and points between, in its own units."""
    if hasattr(slider, "base"):
        return slider.base ** np.linspace(slider.min, slider.max, count)
    return np.linspace(slider.min, slider.max, count)


def sweep_every_slider(explorer, plotted, after_move=None):
    """Move each slider through :func:`positions`; every move that changes a value must change a plot.

    ``plotted(explorer)`` returns the plotted data arrays; ``after_move(explorer, name)`` may check more
    after each move. Warnings are errors.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name, slider in explorer.sliders.items():
            for value in positions(slider):
                moved = not np.isclose(slider.value, value)
                before = plotted(explorer)
                explorer.set(**{name: value})
                after = plotted(explorer)
                if moved:
                    assert any(a.shape != b.shape or not np.array_equal(a, b, equal_nan=True)
                               for a, b in zip(before, after)), f"moving {name} to {value:g} changed no plot"
                if after_move is not None:
                    after_move(explorer, name)
