"""Helper library of the course labs *Feedback control systems for mechatronics and robotics*.

The labs import its modules by topic::

    from course_lib import models, analysis, design, loops, sim, plots, widgets, checks

- :mod:`~course_lib.models` — the course's plants as named state-space models
- :mod:`~course_lib.analysis` — stability, step-response metrics, margins
- :mod:`~course_lib.design` — controllers (PID, ...)
- :mod:`~course_lib.loops` — the closed feedback loop from plant and controller
- :mod:`~course_lib.sim` — simulation on fixed time grids
- :mod:`~course_lib.plots` — the course's figure style
- :mod:`~course_lib.widgets` — the interactive explorers
- :mod:`~course_lib.checks` — exercise checks with one-line verdicts
"""

from importlib.metadata import PackageNotFoundError, version as _version


try:
    __version__ = _version("course-labs")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0"

__all__ = ["__version__", "require"]


def require(minimum: str) -> None:
    """Stop with a clear message if the installed ``course_lib`` is older than ``minimum``.

    Each lab calls this in its setup cell, so a student with an old environment
    learns how to update it instead of meeting a confusing error further down.

    Parameters
    ----------
    minimum : str
        The lowest version the lab works with, e.g. ``"0.1"``.
    """
    def as_tuple(text: str) -> tuple[int, ...]:
        return tuple(int(part) for part in text.split(".")[:3] if part.isdigit())

    if as_tuple(__version__) < as_tuple(minimum):
        raise RuntimeError(
            f"This lab needs course_lib {minimum} or newer, but {__version__} is installed. "
            "Update the course environment: run `make lab` again (or "
            "`pip install -r environment.txt`) in the course folder, then restart the kernel."
        )
