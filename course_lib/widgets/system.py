"""The explorer of an LTI system given as a function of parameters: step, Bode, poles and zeros."""

from __future__ import annotations

import html
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import control
import numpy as np
from matplotlib.figure import Figure

from .. import analysis, live, loops, plots, sim
from .._validate import finite, positive

from .base import SliderExplorer, _banner, _fmt, _readout_grid, _short, _steady_axes, _fixed_ylabel

__all__ = ["SystemReadout", "SystemExplorer", "system_explorer"]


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


class SystemExplorer(SliderExplorer):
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
        self._init_layout(self._live.widget)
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
        response = analysis.frequency_response(A, B, C, D, self.omega)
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
        magnitude, phase = analysis.magnitude_phase(analysis.frequency_response(c.A, c.B, c.C, c.D, self.omega))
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
                self.banner.set_text("marginally stable: poles on the imaginary axis")
                self.banner.set_visible(True)
            else:
                self.banner.set_visible(False)
        self.ax_y.set_ylim(*limits)
        self.line_y.set_data(t, np.clip(y, *limits))
        self.line_final.set_data(t, np.full(t.size, final))
        if compare is not None:
            self.line_compare.set_data(t, np.clip(compare, *limits))

        magnitude_db, phase_deg = analysis.magnitude_phase(response)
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
