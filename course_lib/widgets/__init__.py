"""Interactive explorers: sliders for gains and parameters, plots that follow live.

:func:`loop_explorer` is the course's generic explorer of a feedback loop. Given
a plant, a function that builds the controller from named parameters, and a
slider range for each parameter, it shows

* the closed-loop response to a reference step (and to a disturbance step, where
  the task has one) with the reference drawn in,
* the control effort,
* the Bode plot of the loop transfer ``L = P C`` with the 0 dB and -180 deg lines,
* readouts: overshoot, settling time, steady-state error, gain and phase
  margins, closed-loop poles.

The figure is built once; moving a slider recomputes the loop with state-space
numerics on fixed grids and replaces the data of the existing lines. By default
the figure is a :class:`~course_lib.live.LiveFigure`: its axes, ticks and
labels are drawn once and only the moving lines are redrawn per frame, shown as
an image widget. ``renderer="canvas"`` shows it on an ipympl canvas instead,
redrawn whole on each move (slower; kept for comparison).

Two more explorers cover what is not a feedback loop, both on a
:class:`~course_lib.live.LiveFigure`:

* :func:`system_explorer` — an LTI system given as a function of parameters:
  step response, Bode plot, poles and zeros, with readouts (stable, marginally
  stable or UNSTABLE, overshoot, rise and settling time, static gain, dominant
  damping, poles) and readouts of the lab's own;
* :func:`curve_explorer` — any curves computed from parameters (say a
  nonlinear simulation against its linearization), in panels of the lab's
  choosing, with readouts and a banner.
"""

from .base import Param, SliderExplorer
from .curves import Curve, CurveExplorer, Frame, Panel, curve_explorer
from .loop import LoopExplorer, LoopReadout, loop_explorer
from .system import SystemExplorer, SystemReadout, system_explorer

__all__ = [
    "Param", "SliderExplorer",
    "LoopReadout", "LoopExplorer", "loop_explorer",
    "SystemReadout", "SystemExplorer", "system_explorer",
    "Curve", "Panel", "Frame", "CurveExplorer", "curve_explorer",
]
