"""Driving explorers as a student would, for the tests, the benchmark and probes.

- :func:`find_explorers` — every explorer a lab's kernel has built
- :func:`slider_positions` — a slider's ends and the points between, in its own units
- :func:`sweep` — move every slider through its positions, one at a time
- :func:`random_settings` — random values for all sliders at once
"""

from __future__ import annotations

import gc
from collections.abc import Callable, Iterator

import numpy as np

from .base import Explorer

__all__ = ["find_explorers", "slider_positions", "sweep", "random_settings", "time_moves"]


def find_explorers() -> list[Explorer]:
    """Every :class:`~course_lib.widgets.base.Explorer` alive in this process, in creation order."""
    return [obj for obj in gc.get_objects() if isinstance(obj, Explorer)]


def slider_positions(slider, count: int = 5) -> np.ndarray:
    """``count`` positions from one end of ``slider`` to the other (log-spaced on a log slider)."""
    if hasattr(slider, "base"):
        return slider.base ** np.linspace(slider.min, slider.max, count)
    return np.linspace(slider.min, slider.max, count)


def sweep(explorer: Explorer, count: int = 5, restore: bool = True) -> Iterator[tuple[str, float, bool]]:
    """Move each slider through :func:`slider_positions`, one at a time.

    Yields ``(name, value, moved)`` after each move, ``moved`` telling whether
    the slider's value changed. With ``restore`` each slider goes back to where
    it was before the next one moves.
    """
    for name, slider in explorer.sliders.items():
        start = slider.value
        for value in slider_positions(slider, count):
            moved = not np.isclose(slider.value, value)
            explorer.set(**{name: value})
            yield name, float(value), moved
        if restore:
            explorer.set(**{name: start})


def random_settings(explorer: Explorer, count: int, seed: int = 1) -> Iterator[dict]:
    """Yield ``count`` random settings of all sliders (uniform in each slider's own units), applied."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        values = {}
        for name, slider in explorer.sliders.items():
            if hasattr(slider, "base"):
                values[name] = float(slider.base ** rng.uniform(slider.min, slider.max))
            else:
                values[name] = float(rng.uniform(slider.min, slider.max))
        explorer.set(**values)
        yield values


def time_moves(explorer: Explorer, move: Callable[[str, float], None], count: int) -> list[float]:
    """Seconds per call of ``move(name, value)`` over every slider's positions (each restored after)."""
    import time

    times = []
    for name, slider in explorer.sliders.items():
        start = slider.value
        for value in slider_positions(slider, count):
            t0 = time.perf_counter()
            move(name, float(value))
            times.append(time.perf_counter() - t0)
        explorer.set(**{name: start})
    return times
