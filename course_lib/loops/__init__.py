"""Closed loops of the course, built from a plant and a controller, apart from how they are shown.

Each function returns a :class:`ClosedLoop`: matrices with named inputs
(``r``, ``d``, ...), outputs (``y``, ``u``, ``e``, ...) and states, which can
simulate itself (:meth:`ClosedLoop.simulate`) and gives its poles and static
gains. Writing the loop as matrices directly is the same as
``control.interconnect`` of the named blocks (the tests hold each to that) but
about a hundred times cheaper, so the explorers can rebuild a loop on every
slider move.

- :mod:`.output_feedback` — ``u = C(s) (r - y)``: :func:`close_loop`, :func:`loop_transfer`
- :mod:`.state_feedback` — ``u = -K x + V r``, optionally with integral action
- :mod:`.observer` — ``u = -K x_hat + V r`` with a Luenberger or steady-state Kalman observer
"""

from .closed_loop import ClosedLoop, Response
from .observer import observer_loop
from .output_feedback import close_loop, loop_transfer
from .state_feedback import state_feedback_loop

__all__ = ["ClosedLoop", "Response", "close_loop", "loop_transfer", "state_feedback_loop", "observer_loop"]
