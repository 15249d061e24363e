"""The explorer of a unity-feedback loop: step and disturbance response, effort, loop Bode plot."""

from __future__ import annotations

import html
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import control
import numpy as np
from ipympl.backend_nbagg import Canvas, FigureManager
from matplotlib.figure import Figure

from .. import analysis, live, loops, plots, sim
from .._validate import finite, one_of, positive

from .base import SliderExplorer, _fmt, _readout_grid

__all__ = ["LoopReadout", "LoopExplorer", "loop_explorer"]


@dataclass
class LoopReadout:
    """The numbers an explorer shows for the current parameter values."""

    values: dict
    stable: bool = False
    poles: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    metrics: analysis.StepMetrics | None = None
    margins: analysis.Margins | None = None
    steady_state_error: float = float("nan")
    error_after_disturbance: float = float("nan")
    peak_effort: float = float("nan")
    message: str = ""


class LoopExplorer(SliderExplorer):
    """Live explorer of a unity-feedback loop; build it with :func:`loop_explorer`.

    Attributes
    ----------
    sliders : dict of str to ipywidgets slider
        One slider per parameter, by name.
    figure : matplotlib.figure.Figure
        The figure, built once and updated in place.
    readout : LoopReadout
        The numbers for the current slider positions.
    widget : ipywidgets.VBox
        The whole explorer; displaying the explorer displays it.
    """

    def __init__(self, plant, controller: Callable[..., control.LTI], params: Mapping,
                 *, control_input=0, disturbance_input=None, output=0,
                 reference: float = 1.0, disturbance: tuple[float, float] | None = None,
                 t_final: float | None = None, n_points: int = 601, omega=None,
                 output_label: str = "output y", output_unit: str = "",
                 effort_label: str = "control input u", effort_unit: str = "",
                 title: str = "", renderer: str = "image"):
        self.renderer = one_of("renderer", renderer, ("image", "canvas"))
        if not isinstance(plant, control.StateSpace):
            plant = control.ss(plant)
        if not callable(controller):
            raise ValueError("controller must be a function of the parameters that returns a system, "
                             "e.g. lambda Kp, Ki: design.pid(Kp, Ki).")
        self._init_controls(params, title)
        self.plant = plant
        self.controller = controller
        self._signals = dict(control_input=control_input, output=output)
        self._disturbance_input = disturbance_input
        self.reference = finite("reference", reference)
        if disturbance is not None:
            if disturbance_input is None:
                raise ValueError("A disturbance needs disturbance_input: the plant input where it acts.")
            amplitude, at = disturbance
            self.disturbance = (finite("disturbance amplitude", amplitude),
                                positive("disturbance time", at, "in s"))
        else:
            self.disturbance = None
        self._labels = dict(y=(output_label, output_unit), u=(effort_label, effort_unit))

        initial = {name: p.value for name, p in self.params.items()}
        first_loop = self._close(initial)
        self.t = sim.time_grid(t_final or self._default_t_final(first_loop), n_points)
        if self.disturbance and self.disturbance[1] >= self.t[-1]:
            raise ValueError("The disturbance time must lie before t_final.")
        self.omega = np.logspace(*self._default_decades(first_loop), 500) if omega is None \
            else np.logspace(np.log10(omega[0]), np.log10(omega[1]), 500)
        iu = loops._index(plant, "input", control_input)
        iy = loops._index(plant, "output", output)
        self._plant_response = analysis.frequency_response(
            plant.A, plant.B[:, iu], plant.C[iy], plant.D[iy, iu], self.omega)
        inputs = np.zeros((2, self.t.size))
        inputs[0] = sim.step_input(self.t, self.reference)
        if self.disturbance:
            inputs[1] = sim.step_input(self.t, self.disturbance[0], at=self.disturbance[1])
        self._inputs = inputs

        self._build_figure()
        self._init_layout(self._view)
        self.update()

    # -- computation ---------------------------------------------------------------------

    def _close(self, values) -> loops.ClosedLoop:
        controller = self.controller(**values)
        return loops.close_loop(self.plant, controller, disturbance_input=self._disturbance_input,
                                **self._signals)

    @staticmethod
    def _default_t_final(loop: loops.ClosedLoop) -> float:
        poles = loop.poles()
        decay = -poles.real[poles.real < -1e-9]
        slowest = decay.min() if decay.size else 1.0
        return float(np.ceil(8.0 / slowest))

    def _default_decades(self, loop: loops.ClosedLoop) -> tuple[float, float]:
        magnitudes = np.abs(np.concatenate([loop.poles(), self.plant.poles()]))
        magnitudes = magnitudes[magnitudes > 1e-9]
        if magnitudes.size == 0:
            return -2.0, 2.0
        return float(np.floor(np.log10(magnitudes.min())) - 2), float(np.ceil(np.log10(magnitudes.max())) + 2)

    def evaluate(self, values: Mapping) -> tuple[LoopReadout, np.ndarray, np.ndarray]:
        """Readout and frequency response of the loop for parameter ``values``.

        Returns ``(readout, outputs, loop_response)``, where ``outputs`` holds the
        simulated ``(y, u, e)`` over :attr:`t` and ``loop_response`` is ``L(j w)``
        over :attr:`omega`.
        """
        readout = LoopReadout(values=dict(values))
        nan_outputs = np.full((3, self.t.size), np.nan)
        try:
            controller = control.ss(self.controller(**values))
            loop = loops.close_loop(self.plant, controller, disturbance_input=self._disturbance_input,
                                    **self._signals)
        except (ValueError, np.linalg.LinAlgError) as error:
            readout.message = str(error)
            return readout, nan_outputs, np.full(self.omega.shape, np.nan, dtype=complex)
        readout.poles = loop.poles()
        readout.stable = analysis.is_stable(readout.poles)
        outputs = sim.simulate(loop.A, loop.B, loop.C, loop.D, self.t, self._inputs)
        loop_response = self._plant_response * analysis.frequency_response(
            controller.A, controller.B, controller.C, controller.D, self.omega)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                readout.margins = analysis.loop_margins(loops.loop_transfer(
                    self.plant, controller, **self._signals))
            except (ValueError, np.linalg.LinAlgError):
                readout.margins = None
        if readout.stable:
            gain = loop.dc_gain()
            final_tracking = gain[0, 0] * self.reference
            window = self.t < self.disturbance[1] if self.disturbance else slice(None)
            readout.metrics = analysis.step_metrics(self.t[window], outputs[0, window],
                                                    final_value=final_tracking,
                                                    reference=self.reference)
            readout.steady_state_error = self.reference - final_tracking
            if self.disturbance:
                final_disturbed = final_tracking + gain[0, 1] * self.disturbance[0]
                readout.error_after_disturbance = self.reference - final_disturbed
            readout.peak_effort = float(np.nanmax(np.abs(outputs[1])))
        return readout, outputs, loop_response

    # -- figure --------------------------------------------------------------------------

    def _build_figure(self) -> None:
        self.figure = Figure(figsize=(8.2, 4.8), layout="none")   # not the style's constrained layout
        # Fixed margins instead of a layout engine: the axes never move while the sliders do,
        # and there is room for tick labels of five characters (longer ones get a ×10^n offset).
        grid = self.figure.add_gridspec(2, 2, height_ratios=(1.4, 1.0), left=0.1, right=0.965,
                                        bottom=0.1, top=0.93, wspace=0.3, hspace=0.26)
        self.ax_y = self.figure.add_subplot(grid[0, 0])
        self.ax_u = self.figure.add_subplot(grid[1, 0], sharex=self.ax_y)
        self.ax_mag = self.figure.add_subplot(grid[0, 1])
        self.ax_phase = self.figure.add_subplot(grid[1, 1], sharex=self.ax_mag)
        y_label, y_unit = self._labels["y"]
        u_label, u_unit = self._labels["u"]
        plots.time_axes(self.ax_y, y_label, y_unit, xlabel="")
        plots.time_axes(self.ax_u, u_label, u_unit)
        plots.bode_axes(self.ax_mag, self.ax_phase, title="loop transfer L = C·P")
        for ax in (self.ax_y, self.ax_u):
            ax.set_xlim(self.t[0], self.t[-1])
        self.ax_mag.set_xlim(self.omega[0], self.omega[-1])

        self.line_reference, = self.ax_y.plot(self.t, self._inputs[0], "--", color="0.45",
                                              linewidth=1.2, label="reference r")
        self.line_y, = self.ax_y.plot(self.t, np.zeros_like(self.t), label="output y")
        self.line_u, = self.ax_u.plot(self.t, np.zeros_like(self.t), color="C2")
        if self.disturbance:
            for ax in (self.ax_y, self.ax_u):
                ax.axvline(self.disturbance[1], color="C3", linewidth=0.9, linestyle=":")
            self.ax_y.plot([], [], color="C3", linewidth=0.9, linestyle=":", label="disturbance on")
        self.ax_y.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=3, frameon=False,
                         fontsize=8, borderaxespad=0.2, handlelength=1.6)
        for ax in (self.ax_y, self.ax_u, self.ax_mag):
            # Short tick labels (with a ×10^n offset) keep the axes from jumping as limits change.
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        self.line_mag, = self.ax_mag.semilogx(self.omega, np.zeros_like(self.omega))
        self.line_phase, = self.ax_phase.semilogx(self.omega, np.zeros_like(self.omega))
        self.ax_mag.axhline(0.0, color="0.3", linewidth=0.9)
        self.ax_phase.axhline(-180.0, color="0.3", linewidth=0.9)
        self.marker_pm, = self.ax_phase.plot([], [], "o", color="C3", markersize=6)
        self.marker_gm, = self.ax_mag.plot([], [], "o", color="C3", markersize=6)
        self.banner = self.ax_y.text(
            0.5, 0.5, "", transform=self.ax_y.transAxes, ha="center", va="center",
            fontsize=12, fontweight="bold", color="white", visible=False,
            bbox=dict(boxstyle="round", facecolor="#c62828", edgecolor="none", alpha=0.92))
        moving = [self.line_y, self.line_u, self.line_mag, self.line_phase, self.marker_pm, self.marker_gm,
                  self.banner]
        if self.renderer == "image":
            self._live = live.LiveFigure(self.figure, moving)
            self._view = self._live.widget
        else:
            # An ipympl canvas of our own, live whatever backend pyplot uses; the whole figure
            # is redrawn on every change.
            canvas = Canvas(self.figure)
            with warnings.catch_warnings():
                # ipympl's toolbar passes an argument traitlets deprecates; nothing to act on here.
                warnings.simplefilter("ignore", DeprecationWarning)
                FigureManager(canvas, 0)
            canvas.header_visible = False
            canvas.footer_visible = False
            canvas.toolbar_visible = False
            canvas.resizable = False
            self._view = canvas

    def _draw(self, readout: LoopReadout, outputs: np.ndarray, loop_response: np.ndarray) -> None:
        y, u = outputs[0], outputs[1]
        if readout.stable:
            y_limits = live.steady_limits(self._shown_limits(self.ax_y), y, include=(0.0, self.reference))
            u_limits = live.steady_limits(self._shown_limits(self.ax_u), u, include=(0.0,))
            self.banner.set_visible(False)
        else:
            scale = abs(self.reference) if self.reference else 1.0
            y_limits = (-1.5 * scale, 2.5 * scale)
            # Effort axis: scaled to the part of the run before the output left the window.
            inside = np.isfinite(y) & (y >= y_limits[0]) & (y <= y_limits[1])
            first_out = int(np.argmin(inside)) if not inside.all() else y.size
            u_limits = live.steady_limits(self._shown_limits(self.ax_u), u[:max(first_out, 2)], include=(0.0,), pad=0.3)
            text = readout.message or "UNSTABLE — response clipped"
            self.banner.set_text(text if len(text) < 60 else text[:57] + "…")
            self.banner.set_visible(True)
        self.line_y.set_ydata(np.clip(y, *y_limits))
        self.line_u.set_ydata(np.clip(u, *u_limits))
        self.ax_y.set_ylim(*y_limits)
        self.ax_u.set_ylim(*u_limits)

        magnitude_db, phase_deg = analysis.magnitude_phase(loop_response, phase_window=(-360.0, 0.0))
        self.line_mag.set_ydata(magnitude_db)
        self.line_phase.set_ydata(phase_deg)
        self.ax_mag.set_ylim(*live.steady_limits(self._shown_limits(self.ax_mag), magnitude_db, include=(0.0,)))
        phase_finite = phase_deg[np.isfinite(phase_deg)]
        phase_low = min(-180.0, phase_finite.min()) if phase_finite.size else -180.0
        phase_high = max(-180.0, phase_finite.max()) if phase_finite.size else 0.0
        # Phase limits on a 45° raster: they change only when the curve crosses one.
        self.ax_phase.set_ylim(45.0 * np.floor(phase_low / 45.0) - 10, 45.0 * np.ceil(phase_high / 45.0) + 10)
        margins = readout.margins
        if margins is not None and np.isfinite(margins.gain_crossover) and np.isfinite(margins.phase_margin):
            self.marker_pm.set_data([margins.gain_crossover], [margins.phase_margin - 180.0])
        else:
            self.marker_pm.set_data([], [])
        if margins is not None and np.isfinite(margins.phase_crossover) and np.isfinite(margins.gain_margin):
            self.marker_gm.set_data([margins.phase_crossover], [-margins.gain_margin_db])
        else:
            self.marker_gm.set_data([], [])

    def _readout_table(self, readout: LoopReadout) -> str:
        y_unit = self._labels["y"][1]
        u_unit = self._labels["u"][1]
        if readout.message:
            state = f"<span style='color:#c62828'><b>{html.escape(readout.message)}</b></span>"
        elif readout.stable:
            state = "<span style='color:#2e7d32'><b>stable</b></span>"
        else:
            state = "<span style='color:#c62828'><b>UNSTABLE</b></span>"
        metrics = readout.metrics
        margins = readout.margins
        rows = [("closed loop", state)]
        if metrics is not None:
            rows += [
                ("overshoot", _fmt(metrics.overshoot, "%")),
                ("rise time (10–90 %)", _fmt(metrics.rise_time, "s")),
                ("settling time (2 %)", _fmt(metrics.settling_time, "s") if np.isfinite(metrics.settling_time)
                 else "not settled"),
                ("steady-state error", _fmt(readout.steady_state_error, y_unit)),
            ]
            if self.disturbance:
                rows.append(("… after disturbance", _fmt(readout.error_after_disturbance, y_unit)))
            rows.append(("peak |u|", _fmt(readout.peak_effort, u_unit)))
        if margins is not None:
            rows += [
                ("gain margin", _fmt(margins.gain_margin_db, "dB")),
                ("phase margin", _fmt(margins.phase_margin, "°")),
                ("crossover ω_c", _fmt(margins.gain_crossover, "rad/s")),
            ]
        rows.append(("closed-loop poles", html.escape(analysis.format_poles(readout.poles))))
        return _readout_grid(rows)

    # -- wiring --------------------------------------------------------------------------

    def _render(self) -> None:
        if self.renderer == "image":
            self._live.render()
        else:
            self.figure.canvas.draw_idle()


def loop_explorer(plant, controller: Callable[..., control.LTI], params: Mapping, **options) -> LoopExplorer:
    """Explore a unity-feedback loop live: sliders for the controller's parameters.

    Parameters
    ----------
    plant : control.StateSpace
        The plant, with named inputs and outputs (see :mod:`course_lib.models`).
    controller : callable
        Builds the controller from the parameters by name, e.g.
        ``lambda Kp, Ki: design.pid(Kp, Ki)``; returns a SISO system from the
        error ``e`` to the plant input ``u``.
    params : dict of str to Param or tuple
        Slider range of each parameter: ``Param(low, high, value, scale=...)`` or
        ``(low, high, value[, "log"])``.
    **options
        ``control_input``, ``disturbance_input``, ``output`` (plant signals by
        name or index); ``reference`` (step height); ``disturbance`` (amplitude,
        switch-on time in s); ``t_final`` (s) and ``n_points``; ``omega``
        (lowest, highest frequency in rad/s); ``output_label``/``output_unit``,
        ``effort_label``/``effort_unit`` for the axes; ``title``; ``renderer``
        (``"image"``, the default: a :class:`~course_lib.live.LiveFigure`;
        ``"canvas"``: an ipympl canvas redrawn whole).

    Returns
    -------
    LoopExplorer
        Displays itself as the last expression of a cell.

    Examples
    --------
    >>> from course_lib import models, design, widgets
    >>> explorer = widgets.loop_explorer(
    ...     models.cruise_car(), lambda Kp, Ki: design.pid(Kp, Ki),
    ...     {"Kp": (0.0, 5000.0, 1200.0), "Ki": (0.0, 2000.0, 800.0)},
    ...     control_input="tau", disturbance_input="R", reference=20.0,
    ...     disturbance=(15000.0, 30.0), t_final=60.0)
    """
    return LoopExplorer(plant, controller, params, **options)
