"""Controllers of the course, built as explicit state-space models or gains.

- :mod:`.pid` — the PID family (P, PI, PD, PID with a filtered derivative)

A controller takes the control error ``e = r - y`` and returns the plant input
``u``; state-feedback and observer gains are matrices that :mod:`course_lib.loops`
closes around a plant.
"""

from .pid import pid

__all__ = ["pid"]
