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

from __future__ import annotations

import html
import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import control
import ipywidgets as ipw
import numpy as np
from ipympl.backend_nbagg import Canvas, FigureManager
from matplotlib import ticker as mpl_ticker
from matplotlib import transforms as mpl_transforms
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from . import analysis, live, loops, plots, sim
from ._validate import finite, one_of, positive

__all__ = [
    "Param", "LoopReadout", "LoopExplorer", "loop_explorer",
    "SystemReadout", "SystemExplorer", "system_explorer",
    "Curve", "Panel", "Frame", "CurveExplorer", "curve_explorer",
]


@dataclass(frozen=True)
class Param:
    """Slider range of one named parameter.

    Parameters
    ----------
    low, high : float
        Ends of the slider (``low < high``; both > 0 for ``scale="log"``).
    value : float
        Initial position, within ``[low, high]``.
    scale : {"linear", "log"}
        Spacing of the slider positions.
    label : str, optional
        Text beside the slider (defaults to the parameter's name).
    unit : str, optional
        Unit shown after the label.
    steps : int, optional
        Number of slider positions between the ends.
    """

    low: float
    high: float
    value: float
    scale: str = "linear"
    label: str | None = None
    unit: str = ""
    steps: int = 200

    def __post_init__(self):
        finite("low", self.low)
        finite("high", self.high)
        finite("value", self.value)
        one_of("scale", self.scale, ("linear", "log"))
        if not self.low < self.high:
            raise ValueError(f"A slider needs low < high, got low={self.low!r}, high={self.high!r}.")
        if not self.low <= self.value <= self.high:
            raise ValueError(f"The initial value {self.value!r} must lie within [{self.low!r}, {self.high!r}].")
        if self.scale == "log" and self.low <= 0:
            raise ValueError(f"A log-scale slider needs low > 0, got low={self.low!r}.")

    @classmethod
    def coerce(cls, spec) -> "Param":
        """A :class:`Param` from itself or a tuple ``(low, high, value[, scale])``."""
        if isinstance(spec, Param):
            return spec
        if isinstance(spec, tuple) and 3 <= len(spec) <= 4:
            return cls(*spec)
        raise ValueError(f"A slider range must be a Param or (low, high, value[, scale]), got {spec!r}.")

    def slider(self, name: str) -> ipw.widgets.widget_float._Float:
        """An ipywidgets slider for this range."""
        description = self.label or name
        if self.unit:
            description = f"{description} [{self.unit}]"
        common = dict(description=description, continuous_update=True, readout=True,
                      style={"description_width": "initial"},
                      layout=ipw.Layout(width="330px"))
        if self.scale == "log":
            lo, hi = math.log10(self.low), math.log10(self.high)
            return ipw.FloatLogSlider(value=self.value, base=10, min=lo, max=hi,
                                      step=(hi - lo) / self.steps, readout_format=".3g", **common)
        return ipw.FloatSlider(value=self.value, min=self.low, max=self.high,
                               step=(self.high - self.low) / self.steps,
                               readout_format=".4g", **common)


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


def _fmt(value: float, unit: str = "", digits: int = 3) -> str:
    if value is None or not np.isfinite(value):
        return "∞" if value is not None and np.isinf(value) else "—"
    text = f"{value:.{digits}g}"
    return f"{text} {unit}".strip()


class LoopExplorer:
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
        if not params:
            raise ValueError("params must name at least one parameter with its slider range.")
        self.params = {name: Param.coerce(spec) for name, spec in params.items()}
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
        self.title = title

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

        self.readout = None
        self.sliders = {name: p.slider(name) for name, p in self.params.items()}
        self._build_figure()
        self._readout_html = ipw.HTML()
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        header = [ipw.HTML(f"<b>{html.escape(title)}</b>")] if title else []
        controls = ipw.VBox(list(self.sliders.values()), layout=ipw.Layout(margin="0 24px 0 0"))
        top = ipw.HBox([controls, self._readout_html], layout=ipw.Layout(flex_flow="row wrap"))
        self.widget = ipw.VBox(header + [top, self._view])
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

    def _shown_limits(self, ax) -> tuple[float, float] | None:
        """The y-limits on screen, or None before the first frame (matplotlib's defaults)."""
        return ax.get_ylim() if getattr(self, "readout", None) is not None else None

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

        with np.errstate(divide="ignore", invalid="ignore"):
            magnitude_db = 20.0 * np.log10(np.abs(loop_response))
            phase_deg = np.degrees(np.unwrap(np.angle(loop_response)))
        if phase_deg.size and np.isfinite(phase_deg[0]):
            # Shift whole turns so the phase starts in (-360, 0] deg at the lowest frequency.
            phase_deg -= 360.0 * np.ceil((phase_deg[0] - 1e-6) / 360.0)
        magnitude_db = np.clip(magnitude_db, -200.0, 200.0)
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
        cells = "".join(f"<span style='color:#555'>{name}</span><b>{value}</b>" for name, value in rows)
        return ("<div style='display:grid;grid-template-columns:repeat(3, max-content max-content);"
                f"column-gap:10px;row-gap:2px;font-size:13px;line-height:1.35'>{cells}</div>")

    # -- wiring --------------------------------------------------------------------------

    @property
    def values(self) -> dict:
        """Current slider values by parameter name."""
        return {name: float(slider.value) for name, slider in self.sliders.items()}

    def update(self) -> None:
        """Recompute for the current slider values and redraw."""
        readout, outputs, loop_response = self.evaluate(self.values)
        self._draw(readout, outputs, loop_response)
        self.readout = readout
        self._readout_html.value = self._readout_table(readout)
        self._render()

    def _render(self) -> None:
        if self.renderer == "image":
            self._live.render()
        else:
            self.figure.canvas.draw_idle()

    def _on_change(self, _change) -> None:
        self.update()

    def set(self, **values) -> None:
        """Move sliders to ``values`` (by parameter name), as a student would."""
        for name, value in values.items():
            if name not in self.sliders:
                raise ValueError(f"No slider named {name!r}; the sliders are {list(self.sliders)}.")
            self.sliders[name].value = value

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)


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



# ======================================================================================
# Explorers of systems and of curves (open loop): one slider panel, one live figure.
# ======================================================================================

def _readout_grid(rows, columns: int = 3) -> str:
    """Readout rows ``(name, html value)`` as the compact grid the explorers show."""
    cells = "".join(f"<span style='color:#555'>{name}</span><b>{value}</b>" for name, value in rows)
    return (f"<div style='display:grid;grid-template-columns:repeat({columns}, max-content max-content);"
            f"column-gap:10px;row-gap:2px;font-size:13px;line-height:1.35'>{cells}</div>")


def _banner(ax):
    """A red banner in the middle of ``ax``, hidden until a frame needs it."""
    return ax.text(0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center",
                   fontsize=11, fontweight="bold", color="white", visible=False, zorder=10,
                   bbox=dict(boxstyle="round", facecolor="#c62828", edgecolor="none", alpha=0.92))


def _fixed_ylabel(ax, inches: float = 0.52) -> None:
    """Put the y-label of ``ax`` a fixed distance left of the axes, whatever its tick labels."""
    offset = mpl_transforms.ScaledTranslation(-inches, 0.0, ax.figure.dpi_scale_trans)
    ax.yaxis.set_label_coords(0.0, 0.5, transform=ax.transAxes + offset)


def _steady_axes(*axes) -> None:
    """Tick labels and axis labels that keep their place while the limits change.

    The live figure keeps the layout of its first draw, so the y-labels sit at
    a fixed distance from the axes (wider tick labels, such as a minus sign,
    do not push them out of the figure), tick labels use a ×10^n offset
    instead of long numbers, and there are at most six ticks per axis.
    """
    for ax in axes:
        _fixed_ylabel(ax)
        if ax.get_yscale() == "linear":
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
            ax.yaxis.set_major_locator(mpl_ticker.MaxNLocator(6))
        if ax.get_xscale() == "linear":
            ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4), useMathText=True)
            ax.xaxis.set_major_locator(mpl_ticker.MaxNLocator(6))


def _short(text: str, length: int = 60) -> str:
    return text if len(text) < length else text[:length - 3] + "…"


class _SliderExplorer:
    """Sliders, a readout panel and a live figure; subclasses compute and draw a frame."""

    def _init_controls(self, params: Mapping, title: str) -> None:
        if not params:
            raise ValueError("params must name at least one parameter with its slider range.")
        self.params = {name: Param.coerce(spec) for name, spec in params.items()}
        self.title = title
        self.readout = None
        self.sliders = {name: p.slider(name) for name, p in self.params.items()}
        self._readout_html = ipw.HTML()

    def _init_layout(self) -> None:
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        header = [ipw.HTML(f"<b>{html.escape(self.title)}</b>")] if self.title else []
        controls = ipw.VBox(list(self.sliders.values()), layout=ipw.Layout(margin="0 24px 0 0"))
        top = ipw.HBox([controls, self._readout_html], layout=ipw.Layout(flex_flow="row wrap"))
        self.widget = ipw.VBox(header + [top, self._live.widget])

    @property
    def values(self) -> dict:
        """Current slider values by parameter name."""
        return {name: float(slider.value) for name, slider in self.sliders.items()}

    def _on_change(self, _change) -> None:
        self.update()

    def update(self) -> None:  # pragma: no cover - defined by subclasses
        raise NotImplementedError

    def set(self, **values) -> None:
        """Move sliders to ``values`` (by parameter name), as a student would."""
        for name, value in values.items():
            if name not in self.sliders:
                raise ValueError(f"No slider named {name!r}; the sliders are {list(self.sliders)}.")
            self.sliders[name].value = value

    def _shown_limits(self, ax, axis: str = "y"):
        """The limits on screen, or None before the first frame (matplotlib's defaults)."""
        if self.readout is None:
            return None
        return ax.get_ylim() if axis == "y" else ax.get_xlim()

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)


@dataclass
class SystemReadout:
    """The numbers a :class:`SystemExplorer` shows for the current parameter values.

    ``stability`` is ``"stable"`` (all poles in the open left half plane),
    ``"marginally stable"`` (none to the right, some on the imaginary axis) or
    ``"unstable"``; ``dc_gain`` is the static gain (``nan`` unless stable);
    ``extra`` holds the lab's own readouts.
    """

    values: dict
    stability: str = ""
    poles: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    zeros: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    dc_gain: float = float("nan")
    metrics: analysis.StepMetrics | None = None
    extra: dict = field(default_factory=dict)
    message: str = ""

    @property
    def stable(self) -> bool:
        """Whether the system is asymptotically stable."""
        return self.stability == "stable"


def _stability(poles) -> str:
    poles = np.asarray(poles)
    if poles.size and np.any(poles.real > analysis.STABILITY_TOL):
        return "unstable"
    return "stable" if analysis.is_stable(poles) else "marginally stable"


def _nice_ceiling(value: float) -> float:
    """The smallest of 1, 2, 5, 10, 20, ... times a power of ten that is >= ``value``."""
    exponent = math.floor(math.log10(value))
    for mantissa in (1.0, 2.0, 5.0, 10.0):
        candidate = mantissa * 10.0**exponent
        if candidate >= value * (1 - 1e-12):
            return candidate
    return 10.0 ** (exponent + 1)


def _bode_lines(response: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Magnitude in dB (clipped to +-200) and unwrapped phase in degrees, starting in (-180, 180]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        magnitude_db = 20.0 * np.log10(np.abs(response))
        phase_deg = np.degrees(np.unwrap(np.angle(response)))
    finite = np.isfinite(phase_deg)
    if finite.any():
        first = phase_deg[np.argmax(finite)]
        phase_deg -= 360.0 * np.round((first - 1e-6) / 360.0)
    return np.clip(magnitude_db, -200.0, 200.0), phase_deg


def _safe_frequency_response(A, B, C, D, omega) -> np.ndarray:
    """:func:`analysis.frequency_response`, with ``nan`` where ``j w`` hits a pole exactly."""
    try:
        return analysis.frequency_response(A, B, C, D, omega)
    except np.linalg.LinAlgError:
        values = np.full(omega.shape, np.nan, dtype=complex)
        for k, w in enumerate(omega):
            try:
                values[k] = analysis.frequency_response(A, B, C, D, [w])[0]
            except np.linalg.LinAlgError:
                pass
        return values


class SystemExplorer(_SliderExplorer):
    """Live explorer of an LTI system given as a function of parameters; see :func:`system_explorer`.

    Attributes
    ----------
    sliders : dict of str to ipywidgets slider
        One slider per parameter, by name.
    figure : matplotlib.figure.Figure
        Step response (upper left), poles and zeros (lower left), Bode plot (right).
    readout : SystemReadout
        The numbers for the current slider positions.
    t : numpy.ndarray
        The time grid of the step response (s); it follows the system's time
        scale when ``t_final`` was not given.
    widget : ipywidgets.VBox
        The whole explorer; displaying the explorer displays it.
    """

    def __init__(self, system_of_params: Callable[..., control.LTI], params: Mapping, *,
                 input=0, output=0, step: float = 1.0, t_final: float | None = None,
                 n_points: int = 801, omega=None, output_label: str = "output y",
                 output_unit: str = "", title: str = "",
                 readouts: Callable[..., Mapping] | None = None, compare: control.LTI | None = None,
                 compare_label: str = "comparison"):
        if not callable(system_of_params):
            raise ValueError("system_of_params must be a function of the parameters that returns a system, "
                             "e.g. lambda zeta, wn: control.tf([wn**2], [1, 2*zeta*wn, wn**2]).")
        if readouts is not None and not callable(readouts):
            raise ValueError("readouts must be a function (system, values) -> {name: value}, or None.")
        self._init_controls(params, title)
        self.system_of_params = system_of_params
        self._signals = (input, output)
        self.step = finite("step", step)
        if self.step == 0.0:
            raise ValueError("step (the height of the input step) must not be 0.")
        self._labels = (output_label, output_unit)
        self._extra = readouts
        self._n_points = int(n_points)
        self._static_scale = 1.0
        self._fixed_t_final = None if t_final is None else positive("t_final", t_final, "in s")

        first, _ = self._channel(self.system_of_params(**{n: p.value for n, p in self.params.items()}))
        if self._fixed_t_final is not None:
            horizon = self._fixed_t_final
        else:
            horizon = self._horizon(np.linalg.eigvals(first.A) if first.nstates else np.zeros(0)) or 1.0
        self.t = sim.time_grid(horizon, self._n_points)
        self.omega = self._default_omega(first) if omega is None else \
            np.logspace(np.log10(omega[0]), np.log10(omega[1]), 400)
        self.compare = None if compare is None else self._channel(compare)[0]
        self._compare_cache = (None, None)
        self._compare_label = compare_label
        self._build_figure()
        self._init_layout()
        self.update()

    # -- computation ---------------------------------------------------------------------

    def _channel(self, system) -> tuple[control.StateSpace, np.ndarray | None]:
        """The SISO channel from the chosen input to the chosen output, as a state-space model.

        Returns the model and, for a transfer function, its zeros (``None``: compute them
        from the state-space model).
        """
        if not isinstance(system, control.LTI):
            raise ValueError(f"system_of_params must return a python-control system, got "
                             f"{type(system).__name__}.")
        if isinstance(system, control.TransferFunction) and system.ninputs == system.noutputs == 1:
            zeros = system.zeros()
            state_space = control.ss(system)
        else:
            state_space = system if isinstance(system, control.StateSpace) else control.ss(system)
            iu = loops._index(state_space, "input", self._signals[0])
            iy = loops._index(state_space, "output", self._signals[1])
            state_space = control.ss(state_space.A, state_space.B[:, iu:iu + 1],
                                     state_space.C[iy:iy + 1, :], state_space.D[iy:iy + 1, iu:iu + 1])
            zeros = None
        return state_space, zeros

    def _horizon(self, poles) -> float | None:
        """A time span that shows the step response settle (rounded to 1-2-5), or None."""
        poles = np.asarray(poles)
        if poles.size == 0 or _stability(poles) != "stable":
            return None
        span = 8.0 / float(np.min(-poles.real))
        oscillating = np.abs(poles.imag) > 1e-9
        if oscillating.any():
            # Not more than 25 periods of the fastest oscillation: keep it visible on the grid.
            span = min(span, 25.0 * 2.0 * np.pi / float(np.max(np.abs(poles.imag))))
        return _nice_ceiling(span)

    @staticmethod
    def _default_omega(system: control.StateSpace) -> np.ndarray:
        magnitudes = np.abs(np.linalg.eigvals(system.A)) if system.nstates else np.zeros(0)
        magnitudes = magnitudes[magnitudes > 1e-9]
        if magnitudes.size == 0:
            return np.logspace(-2, 2, 400)
        return np.logspace(np.floor(np.log10(magnitudes.min())) - 2, np.ceil(np.log10(magnitudes.max())) + 2, 400)

    def _retime(self, poles) -> None:
        """Change the time grid when the system became much faster or slower."""
        if self._fixed_t_final is not None:
            return
        needed = self._horizon(poles)
        current = self.t[-1]
        if needed is not None and not (current / 3.0 <= needed <= current):
            self.t = sim.time_grid(needed, self._n_points)

    def evaluate(self, values: Mapping) -> tuple[SystemReadout, np.ndarray, np.ndarray]:
        """Readout, step response over :attr:`t` and frequency response over :attr:`omega`.

        Retimes :attr:`t` first when the time scale of the system changed a lot.
        """
        readout = SystemReadout(values=dict(values))
        try:
            system, zeros = self._channel(self.system_of_params(**values))
        except (ValueError, np.linalg.LinAlgError) as error:
            readout.message = str(error)
            return readout, np.full(self.t.shape, np.nan), np.full(self.omega.shape, np.nan, dtype=complex)
        A, B, C, D = system.A, system.B, system.C, system.D
        readout.poles = np.linalg.eigvals(A) if system.nstates else np.zeros(0, dtype=complex)
        readout.zeros = np.asarray(system.zeros() if zeros is None else zeros, dtype=complex)
        readout.stability = _stability(readout.poles)
        self._retime(readout.poles)
        y = sim.simulate(A, B, C, D, self.t, np.full(self.t.size, self.step))[0]
        response = _safe_frequency_response(A, B, C, D, self.omega)
        if readout.stable:
            gain = float((D - C @ np.linalg.solve(A, B))[0, 0]) if system.nstates else float(D[0, 0])
            readout.dc_gain = gain
            readout.metrics = analysis.step_metrics(self.t, y, final_value=gain * self.step)
            if abs(gain) > 1e-12:
                self._static_scale = abs(gain)
        if self._extra is not None:
            try:
                readout.extra = dict(self._extra(system, dict(values)))
            except (ValueError, ZeroDivisionError, np.linalg.LinAlgError) as error:
                readout.extra = {"note": str(error)}
        return readout, y, response

    # -- figure --------------------------------------------------------------------------

    def _build_figure(self) -> None:
        self.figure = Figure(figsize=(8.6, 5.0), layout="constrained")
        grid = self.figure.add_gridspec(2, 2, height_ratios=(1.25, 1.0))
        self.ax_y = self.figure.add_subplot(grid[0, 0])
        self.ax_pz = self.figure.add_subplot(grid[1, 0])
        self.ax_mag = self.figure.add_subplot(grid[0, 1])
        self.ax_phase = self.figure.add_subplot(grid[1, 1], sharex=self.ax_mag)
        label, unit = self._labels
        plots.time_axes(self.ax_y, label, unit, title=f"step response (input step {self.step:g})")
        plots.bode_axes(self.ax_mag, self.ax_phase, title="Bode plot")
        self.ax_pz.set_xlabel("real part σ in 1/s")
        self.ax_pz.set_ylabel("imag. part ω in rad/s")
        self.ax_pz.set_title("poles (×) and zeros (○)")
        self.ax_pz.axvline(0.0, color="0.3", linewidth=0.9)
        self.ax_pz.axhline(0.0, color="0.3", linewidth=0.9)
        self.ax_mag.set_xlim(self.omega[0], self.omega[-1])
        _steady_axes(self.ax_y, self.ax_pz, self.ax_mag)
        _fixed_ylabel(self.ax_phase)
        nothing_t = np.zeros_like(self.t)
        nothing_w = np.zeros_like(self.omega)
        moving = []
        if self.compare is not None:
            self.line_compare, = self.ax_y.plot(self.t, nothing_t, "--", color="0.5", linewidth=1.2,
                                                label=self._compare_label)
            self.line_compare_mag, = self.ax_mag.semilogx(self.omega, nothing_w, "--", color="0.5", linewidth=1.2)
            self.line_compare_phase, = self.ax_phase.semilogx(self.omega, nothing_w, "--", color="0.5",
                                                              linewidth=1.2)
            moving += [self.line_compare]
            self._draw_compare_frequency()
        self.line_final, = self.ax_y.plot(self.t, nothing_t, ":", color="0.35", linewidth=1.0,
                                          label="final value")
        self.line_y, = self.ax_y.plot(self.t, nothing_t, color="C0", label="response y")
        self.ax_y.legend(loc="lower right", fontsize=8)
        self.line_mag, = self.ax_mag.semilogx(self.omega, nothing_w, color="C0")
        self.line_phase, = self.ax_phase.semilogx(self.omega, nothing_w, color="C0")
        self.line_poles, = self.ax_pz.plot([], [], "x", color="C1", markersize=9, markeredgewidth=2)
        self.line_zeros, = self.ax_pz.plot([], [], "o", color="C2", markersize=8, markerfacecolor="none",
                                           markeredgewidth=1.8)
        self.banner = _banner(self.ax_y)
        moving += [self.line_final, self.line_y, self.line_mag, self.line_phase, self.line_poles,
                   self.line_zeros, self.banner]
        self._live = live.LiveFigure(self.figure, moving)

    def _draw_compare_frequency(self) -> None:
        c = self.compare
        magnitude, phase = _bode_lines(_safe_frequency_response(c.A, c.B, c.C, c.D, self.omega))
        self.line_compare_mag.set_ydata(magnitude)
        self.line_compare_phase.set_ydata(phase)

    def _compare_step(self) -> np.ndarray:
        """The comparison's step response on the current time grid (recomputed when the grid changes)."""
        span, response = self._compare_cache
        if span != self.t[-1]:
            c = self.compare
            response = sim.simulate(c.A, c.B, c.C, c.D, self.t, np.full(self.t.size, self.step))[0]
            self._compare_cache = (self.t[-1], response)
        return response

    def _draw(self, readout: SystemReadout, y: np.ndarray, response: np.ndarray) -> None:
        t = self.t
        self.ax_y.set_xlim(t[0], t[-1])
        compare = self._compare_step() if self.compare is not None else None
        final = readout.dc_gain * self.step if readout.stable else np.nan
        if readout.stability == "unstable" or readout.message:
            # A window around the step scaled by the last stable static gain; the rest is clipped.
            scale = abs(self.step) * self._static_scale
            limits = (-1.5 * scale, 2.5 * scale) if self.step > 0 else (-2.5 * scale, 1.5 * scale)
            text = readout.message or "UNSTABLE — response clipped"
            self.banner.set_text(_short(text))
            self.banner.set_visible(True)
        else:
            data = y if compare is None else np.concatenate([y, compare])
            include = (0.0,) if not np.isfinite(final) else (0.0, final)
            limits = live.steady_limits(self._shown_limits(self.ax_y), data, include=include)
            if readout.stability == "marginally stable":
                self.banner.set_text("not asymptotically stable: poles on the imaginary axis")
                self.banner.set_visible(True)
            else:
                self.banner.set_visible(False)
        self.ax_y.set_ylim(*limits)
        self.line_y.set_data(t, np.clip(y, *limits))
        self.line_final.set_data(t, np.full(t.size, final))
        if compare is not None:
            self.line_compare.set_data(t, np.clip(compare, *limits))

        magnitude_db, phase_deg = _bode_lines(response)
        self.line_mag.set_ydata(magnitude_db)
        self.line_phase.set_ydata(phase_deg)
        mags = magnitude_db if self.compare is None else np.concatenate(
            [magnitude_db, self.line_compare_mag.get_ydata()])
        self.ax_mag.set_ylim(*live.steady_limits(self._shown_limits(self.ax_mag), mags))
        phases = phase_deg if self.compare is None else np.concatenate(
            [phase_deg, self.line_compare_phase.get_ydata()])
        phases = phases[np.isfinite(phases)]
        low, high = (phases.min(), phases.max()) if phases.size else (-90.0, 0.0)
        self.ax_phase.set_ylim(45.0 * np.floor(low / 45.0) - 10, 45.0 * np.ceil(high / 45.0) + 10)

        points = np.concatenate([readout.poles, readout.zeros])
        points = points[np.isfinite(points)]
        self.line_poles.set_data(readout.poles.real, readout.poles.imag)
        self.line_zeros.set_data(readout.zeros.real, readout.zeros.imag)
        reach = float(np.max(np.abs(points))) if points.size else 1.0
        reach = max(float(np.max(np.abs(points.imag))), 0.25 * reach, 1e-9) if points.size else 1.0
        self.ax_pz.set_xlim(*live.steady_limits(self._shown_limits(self.ax_pz, "x"), points.real,
                                                include=(0.0,), pad=0.15))
        self.ax_pz.set_ylim(*live.steady_limits(self._shown_limits(self.ax_pz), [-reach, reach],
                                                include=(-1e-3, 1e-3), pad=0.15))

    def _readout_table(self, readout: SystemReadout) -> str:
        unit = self._labels[1]
        colours = {"stable": "#2e7d32", "marginally stable": "#ef6c00", "unstable": "#c62828"}
        if readout.message:
            state = f"<span style='color:#c62828'><b>{html.escape(readout.message)}</b></span>"
        else:
            name = readout.stability.upper() if readout.stability == "unstable" else readout.stability
            state = f"<span style='color:{colours[readout.stability]}'><b>{name}</b></span>"
        rows = [("system", state)]
        metrics = readout.metrics
        if metrics is not None:
            rows += [
                ("static gain", _fmt(readout.dc_gain)),
                ("final value", _fmt(metrics.final_value, unit)),
                ("overshoot", _fmt(metrics.overshoot, "%")),
                ("rise time (10–90 %)", _fmt(metrics.rise_time, "s")),
                ("settling time (2 %)", _fmt(metrics.settling_time, "s") if np.isfinite(metrics.settling_time)
                 else "not settled"),
                ("peak", _fmt(metrics.peak, unit)),
            ]
        if readout.poles.size:
            dominant = readout.poles[np.argmax(readout.poles.real)]
            magnitude = abs(dominant)
            zeta = -dominant.real / magnitude if magnitude > 0 else float("nan")
            rows += [("dominant pole ζ", _fmt(zeta)), ("dominant pole ω_n", _fmt(magnitude, "rad/s"))]
        for name, value in readout.extra.items():
            shown = _fmt(value) if isinstance(value, (int, float, np.floating)) else html.escape(str(value))
            rows.append((html.escape(str(name)), shown))
        rows.append(("poles", html.escape(analysis.format_poles(readout.poles))))
        if readout.zeros.size:
            rows.append(("zeros", html.escape(analysis.format_poles(readout.zeros))))
        return _readout_grid(rows)

    def update(self) -> None:
        """Recompute for the current slider values and redraw."""
        readout, y, response = self.evaluate(self.values)
        self._draw(readout, y, response)
        self.readout = readout
        self._readout_html.value = self._readout_table(readout)
        self._live.render()


def system_explorer(system_of_params: Callable[..., control.LTI], params: Mapping,
                    **options) -> SystemExplorer:
    """Explore an LTI system live: its step response, Bode plot and poles as sliders move.

    Parameters
    ----------
    system_of_params : callable
        Builds the system from the parameters by name, e.g.
        ``lambda zeta, wn: control.tf([wn**2], [1, 2*zeta*wn, wn**2])``; returns
        a python-control transfer function or state-space model. A ``ValueError``
        it raises is shown as a message instead of a traceback.
    params : dict of str to Param or tuple
        Slider range of each parameter: ``Param(low, high, value, scale=...)`` or
        ``(low, high, value[, "log"])``.
    **options
        ``input``, ``output`` (the channel of a MIMO model, by name or index);
        ``step`` (height of the input step); ``t_final`` (s; by default the time
        span follows the system's slowest pole, rounded to 1-2-5) and
        ``n_points``; ``omega`` (lowest, highest frequency in rad/s);
        ``output_label`` and ``output_unit``; ``title``; ``readouts``, a function
        ``(system, values) -> {name: number or text}`` for readouts of the lab's
        own; ``compare``, a fixed system drawn dashed for comparison, and
        ``compare_label``.

    Returns
    -------
    SystemExplorer
        Displays itself as the last expression of a cell. Readouts: stable,
        marginally stable or UNSTABLE (with a banner, and the response clipped),
        static gain, overshoot, rise and settling time, peak, damping and natural
        frequency of the dominant pole, poles and zeros.

    Examples
    --------
    >>> import control
    >>> from course_lib import widgets
    >>> explorer = widgets.system_explorer(
    ...     lambda zeta, wn: control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2]),
    ...     {"zeta": (-0.3, 2.0, 0.5), "wn": (0.5, 10.0, 2.0, "log")}, t_final=20.0)
    """
    return SystemExplorer(system_of_params, params, **options)



@dataclass(frozen=True)
class Curve:
    """One line of a :class:`Panel`: which computed curve it shows, and how.

    Parameters
    ----------
    key : str
        The name under which the compute function returns the curve.
    label : str, optional
        Legend entry (none when omitted).
    style : str, optional
        Matplotlib format string, e.g. ``"-"``, ``"--"``, ``"o"``.
    color : str, optional
        Line colour (the course's colour cycle by default).
    """

    key: str
    label: str | None = None
    style: str = "-"
    color: str | None = None

    @classmethod
    def coerce(cls, spec) -> "Curve":
        """A :class:`Curve` from itself or from the key alone."""
        if isinstance(spec, Curve):
            return spec
        if isinstance(spec, str):
            return cls(spec)
        raise ValueError(f"A curve must be a Curve or the name of a computed curve, got {spec!r}.")


@dataclass(frozen=True)
class Panel:
    """One axes of a :class:`CurveExplorer` and the curves drawn in it.

    Parameters
    ----------
    curves : sequence of Curve or str
        The curves, by the keys the compute function uses.
    ylabel, unit : str, optional
        The quantity on the vertical axis and its unit.
    xlabel : str, optional
        Label of the horizontal axis (with its unit).
    xscale : {"linear", "log"}, optional
        Scale of the horizontal axis.
    xlim, ylim : tuple of float, optional
        Fixed limits. Without them the limits follow the data (and change
        rarely, see :func:`course_lib.live.steady_limits`); with ``ylim`` the
        data are clipped into it.
    include : sequence of float, optional
        Values the vertical axis always shows (e.g. 0).
    title : str, optional
        Title of the axes.
    """

    curves: tuple
    ylabel: str = ""
    unit: str = ""
    xlabel: str = "time t in s"
    xscale: str = "linear"
    xlim: tuple | None = None
    ylim: tuple | None = None
    include: tuple = ()
    title: str | None = None

    def __post_init__(self):
        curves = (self.curves,) if isinstance(self.curves, (str, Curve)) else tuple(self.curves)
        if not curves:
            raise ValueError("A panel needs at least one curve.")
        object.__setattr__(self, "curves", tuple(Curve.coerce(c) for c in curves))
        one_of("xscale", self.xscale, ("linear", "log"))
        for name in ("xlim", "ylim"):
            limits = getattr(self, name)
            if limits is not None:
                low, high = (finite(f"{name} low", limits[0]), finite(f"{name} high", limits[1]))
                if not low < high or (name == "xlim" and self.xscale == "log" and low <= 0):
                    raise ValueError(f"{name} must be (low, high) with low < high (and low > 0 on a log "
                                     f"axis), got {limits!r}.")
                object.__setattr__(self, name, (low, high))


@dataclass
class Frame:
    """What a compute function of a :class:`CurveExplorer` returns for one slider setting.

    Parameters
    ----------
    curves : dict of str to (array_like, array_like)
        Each curve's ``(x, y)`` data by key; a key left out hides the curve.
    readouts : dict of str to number or str, optional
        Readouts shown beside the sliders, in this order.
    banner : str, optional
        A warning shown across the first panel (e.g. "UNSTABLE"); empty for none.
    """

    curves: dict
    readouts: dict = field(default_factory=dict)
    banner: str = ""

    @classmethod
    def coerce(cls, result) -> "Frame":
        """A :class:`Frame` from itself, a dict of curves, or a tuple ``(curves, readouts[, banner])``."""
        if isinstance(result, Frame):
            return result
        if isinstance(result, Mapping):
            return cls(dict(result))
        if isinstance(result, tuple) and 2 <= len(result) <= 3:
            return cls(dict(result[0]), dict(result[1]), *result[2:])
        raise ValueError("The compute function must return a widgets.Frame, a dict of curves "
                         f"{{key: (x, y)}}, or (curves, readouts[, banner]); got {type(result).__name__}.")


class CurveExplorer(_SliderExplorer):
    """Live explorer of curves computed from parameters; build it with :func:`curve_explorer`.

    Attributes
    ----------
    sliders : dict of str to ipywidgets slider
        One slider per parameter, by name.
    figure : matplotlib.figure.Figure
        One axes per panel (:attr:`axes`), built once.
    lines : dict of str to matplotlib line
        The line of each curve, by key.
    readout : Frame
        What the compute function returned for the current slider positions.
    banner : matplotlib.text.Text
        The warning across the first panel.
    widget : ipywidgets.VBox
        The whole explorer; displaying the explorer displays it.
    """

    def __init__(self, compute: Callable[..., Frame], params: Mapping, panels, *, title: str = "",
                 columns: int = 1, figsize: tuple[float, float] | None = None):
        if not callable(compute):
            raise ValueError("compute must be a function of the parameters that returns the curves "
                             "(a widgets.Frame).")
        self._init_controls(params, title)
        panels = [panels] if isinstance(panels, Panel) else list(panels)
        if not panels or not all(isinstance(panel, Panel) for panel in panels):
            raise ValueError("panels must be one widgets.Panel or a list of them.")
        keys = [curve.key for panel in panels for curve in panel.curves]
        if len(set(keys)) != len(keys):
            raise ValueError(f"Each curve key may appear in one panel only; got {keys}.")
        if int(columns) != columns or columns < 1:
            raise ValueError(f"columns must be a whole number >= 1, got {columns!r}.")
        self.compute = compute
        self.panels = panels
        self._columns = int(columns)
        self._build_figure(figsize)
        self._init_layout()
        self.update()

    def _build_figure(self, figsize) -> None:
        rows = -(-len(self.panels) // self._columns)
        if figsize is None:
            figsize = (8.6, min(2.2 + 2.0 * rows, 7.0)) if self._columns > 1 else (8.0, 1.2 + 1.9 * rows)
        self.figure = Figure(figsize=figsize, layout="constrained")
        grid = self.figure.add_gridspec(rows, self._columns)
        self.axes, self.lines = [], {}
        for index, panel in enumerate(self.panels):
            ax = self.figure.add_subplot(grid[index // self._columns, index % self._columns])
            ax.set_xscale(panel.xscale)
            plots.time_axes(ax, panel.ylabel, panel.unit, title=panel.title, xlabel=panel.xlabel)
            if panel.xlim is not None:
                ax.set_xlim(*panel.xlim)
            if panel.ylim is not None:
                ax.set_ylim(*panel.ylim)
            for curve in panel.curves:
                options = {"label": curve.label} if curve.label else {}
                if curve.color:
                    options["color"] = curve.color
                self.lines[curve.key], = ax.plot([], [], curve.style, **options)
            if any(curve.label for curve in panel.curves):
                ax.legend(loc="upper right", fontsize=8)
            _steady_axes(ax)
            self.axes.append(ax)
        self.banner = _banner(self.axes[0])
        self._live = live.LiveFigure(self.figure, list(self.lines.values()) + [self.banner])

    def evaluate(self, values: Mapping) -> Frame:
        """The frame for parameter ``values``; a ``ValueError`` becomes a banner, not a traceback."""
        try:
            return Frame.coerce(self.compute(**values))
        except (ValueError, ZeroDivisionError, np.linalg.LinAlgError) as error:
            return Frame({}, {}, str(error))

    @staticmethod
    def _log_limits(current, x) -> tuple[float, float]:
        x = x[np.isfinite(x) & (x > 0)]
        if x.size == 0:
            return current if current is not None else (1e-1, 1e1)
        low, high = float(x.min()), float(x.max())
        if current is not None and current[0] <= low and high <= current[1]:
            return current
        if high <= low:
            low, high = low / 10.0, high * 10.0
        return low / 1.5, high * 1.5

    def _draw(self, frame: Frame) -> None:
        for panel, ax in zip(self.panels, self.axes):
            xs, ys = [], []
            for curve in panel.curves:
                line = self.lines[curve.key]
                data = frame.curves.get(curve.key)
                if data is None:
                    line.set_data([], [])
                    continue
                x, y = (np.atleast_1d(np.asarray(part, dtype=float)) for part in data)
                if x.shape != y.shape:
                    frame.banner = frame.banner or f"curve {curve.key!r}: x and y differ in length"
                    line.set_data([], [])
                    continue
                if panel.ylim is not None:
                    y = np.clip(y, *panel.ylim)
                line.set_data(x, y)
                xs.append(x)
                ys.append(y)
            x_all = np.concatenate(xs) if xs else np.zeros(0)
            y_all = np.concatenate(ys) if ys else np.zeros(0)
            if panel.xlim is None:
                current = self._shown_limits(ax, "x")
                if panel.xscale == "log":
                    ax.set_xlim(*self._log_limits(current, x_all))
                else:
                    finite_x = x_all[np.isfinite(x_all)]
                    if finite_x.size:
                        # Time axes: the data span, fixed while it stays the same.
                        ax.set_xlim(*live.steady_limits(current, finite_x, pad=0.0, grow=0.0, fill=0.9))
            if panel.ylim is None:
                ax.set_ylim(*live.steady_limits(self._shown_limits(ax), y_all, include=panel.include))
        self.banner.set_text(_short(frame.banner))
        self.banner.set_visible(bool(frame.banner))

    def _readout_table(self, frame: Frame) -> str:
        rows = []
        for name, value in frame.readouts.items():
            if isinstance(value, (int, float, np.integer, np.floating)):
                shown = _fmt(float(value))
            else:
                shown = html.escape(str(value))
            rows.append((html.escape(str(name)), shown))
        if frame.banner:
            rows.append(("note", f"<span style='color:#c62828'>{html.escape(frame.banner)}</span>"))
        return _readout_grid(rows, columns=2)

    def update(self) -> None:
        """Recompute for the current slider values and redraw."""
        frame = self.evaluate(self.values)
        self._draw(frame)
        self.readout = frame
        self._readout_html.value = self._readout_table(frame)
        self._live.render()


def curve_explorer(compute: Callable[..., Frame], params: Mapping, panels, **options) -> CurveExplorer:
    """Explore curves computed from parameters live: e.g. a nonlinear against a linear model.

    Parameters
    ----------
    compute : callable
        Computes one frame from the parameters by name and returns a
        :class:`Frame` (curves ``{key: (x, y)}``, readouts, banner), or just the
        dict of curves, or ``(curves, readouts[, banner])``. A ``ValueError`` it
        raises is shown as a banner instead of a traceback.
    params : dict of str to Param or tuple
        Slider range of each parameter.
    panels : Panel or list of Panel
        The axes, each with the keys of the curves it draws.
    **options
        ``title``; ``columns`` (panels per row, default 1); ``figsize`` (inches).

    Returns
    -------
    CurveExplorer
        Displays itself as the last expression of a cell.

    Examples
    --------
    >>> import numpy as np
    >>> from course_lib import widgets
    >>> t = np.linspace(0.0, 10.0, 201)
    >>> explorer = widgets.curve_explorer(
    ...     lambda a: widgets.Frame({"y": (t, np.exp(-a * t))}, {"y(10 s)": float(np.exp(-10 * a))}),
    ...     {"a": (0.1, 2.0, 0.5)}, widgets.Panel(["y"], ylabel="y"))
    """
    return CurveExplorer(compute, params, panels, **options)
