"""Reusable panels of an explorer's figure: each draws one kind of data from the frame.

A panel is built once on the axes the explorer gives it (:meth:`Panel.build`
creates its lines and returns those that move) and then, for every frame,
draws the data it finds in the frame under its ``key`` (:meth:`Panel.draw`).
Limits follow the data but change rarely (:func:`~course_lib.widgets.live.steady_limits`),
because redrawing an axes is what costs time.

=====================  ==================================================  ===================
panel                  draws                                               data under its key
=====================  ==================================================  ===================
:class:`TimePanel`     responses over time, optional control effort below  :class:`TimeData`
:class:`BodePanel`     magnitude and phase, margin markers                  :class:`FrequencyData`
:class:`NyquistPanel`  L(jω) with the -1 point and the stability margin     :class:`FrequencyData`
:class:`PoleZeroPanel` poles and zeros, an optional specification region    :class:`PoleZeroData`
:class:`RootLocusPanel` branches of the locus, the poles at the current gain :class:`LocusData`
:class:`CurvesPanel`   any ``(x, y)`` curves                                the curves' own keys
=====================  ==================================================  ===================

Each panel object belongs to one explorer: make a new one for every explorer.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from matplotlib import ticker as mpl_ticker
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath
from matplotlib import transforms as mpl_transforms

from .. import analysis, plots
from .._validate import finite, one_of
from .base import Frame, sequence_of, shown_limits
from .live import steady_limits

__all__ = [
    "Curve", "Panel", "TimeData", "FrequencyData", "PoleZeroData", "SpecRegion", "LocusData",
    "TimePanel", "BodePanel", "NyquistPanel", "PoleZeroPanel", "RootLocusPanel", "CurvesPanel",
    "phase_limits",
]


@dataclass(frozen=True)
class Curve:
    """One line of a panel: which data it shows, and how.

    Parameters
    ----------
    key : str
        The name of the data (a signal of a :class:`TimeData`, a response of a
        :class:`FrequencyData`, a curve of a :class:`CurvesPanel`).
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
        raise ValueError(f"A curve must be a Curve or the name of the data it shows, got {spec!r}.")

    def plot(self, ax, x=(), y=(), **extra):
        """Create this curve's line on ``ax`` (empty until the first frame)."""
        options = dict(extra)
        if self.label:
            options["label"] = self.label
        if self.color:
            options["color"] = self.color
        line, = ax.plot(x, y, self.style, **options)
        return line


# -- axes that keep their place -------------------------------------------------------------

def fixed_ylabel(ax, inches: float = 0.52) -> None:
    """Put the y-label of ``ax`` a fixed distance left of the axes, whatever its tick labels."""
    offset = mpl_transforms.ScaledTranslation(-inches, 0.0, ax.figure.dpi_scale_trans)
    ax.yaxis.set_label_coords(0.0, 0.5, transform=ax.transAxes + offset)


def fixed_title(ax) -> None:
    """Keep the title of ``ax`` where it is: matplotlib otherwise measures every tick label on each draw
    to lift the title above them, a fifth of what redrawing an axes costs."""
    if ax.get_title():
        ax.set_title(ax.get_title(), y=1.0)


class _PlainTicks(mpl_ticker.ScalarFormatter):
    """Tick labels as plain text, the ``×10^n`` offset in mathtext.

    With ``useMathText`` every label is laid out by mathtext, about 2 ms a label: a jump of
    the sliders that rescales all the axes of an explorer redraws some sixty of them. The
    labels look the same in plain text (the font and the minus sign are the same).
    """

    def __call__(self, x, pos=None):
        label = super().__call__(x, pos)
        prefix, suffix = "$\\mathdefault{", "}$"
        if label.startswith(prefix) and label.endswith(suffix):
            return label[len(prefix):-len(suffix)]
        return label


def steady_axes(*axes) -> None:
    """Tick labels and axis labels that keep their place while the limits change.

    The live figure keeps the layout of its first draw, so the y-labels sit at
    a fixed distance from the axes (wider tick labels, such as a minus sign,
    do not push them out of the figure), tick labels use a ×10^n offset
    instead of long numbers, and there are at most six ticks per axis.
    """
    for ax in axes:
        fixed_ylabel(ax)
        fixed_title(ax)
        for name, axis in (("y", ax.yaxis), ("x", ax.xaxis)):
            if axis.get_scale() == "linear":
                axis.set_major_formatter(_PlainTicks(useMathText=True))
                ax.ticklabel_format(axis=name, style="sci", scilimits=(-3, 4))
                axis.set_major_locator(mpl_ticker.MaxNLocator(6))


def phase_limits(phase_deg, include=()) -> tuple[float, float]:
    """Phase-axis limits on a 45-degree raster: they change only when the curve crosses one."""
    phase = np.concatenate([np.asarray(phase_deg, dtype=float).ravel(), np.asarray(include, dtype=float)])
    phase = phase[np.isfinite(phase)]
    low, high = (phase.min(), phase.max()) if phase.size else (-90.0, 0.0)
    return 45.0 * np.floor(low / 45.0) - 10, 45.0 * np.ceil(high / 45.0) + 10


def equal_aspect_limits(ax, current, real, imag_reach, pad: float = 0.15, grow: float = 0.5,
                        fill: float = 0.3):
    """Limits of an s-plane (or Nyquist) axes with equal scales, symmetric about the real axis.

    Keeps ``current`` (``(xlim, ylim)``) while the points fit and fill at
    least ``fill`` of it in one direction; otherwise frames the real parts and
    ``+-imag_reach`` with a margin, widening one direction so that one unit is
    as long on both axes.
    """
    real = np.asarray(real, dtype=float)
    real = real[np.isfinite(real)]
    low, high = (float(real.min()), float(real.max())) if real.size else (-1.0, 1.0)
    reach = float(imag_reach) if np.isfinite(imag_reach) else 0.0
    span = high - low
    if span <= 1e-12 * max(1.0, abs(low), abs(high)) and reach <= 1e-12:
        span = max(1.0, abs(low))
        low, high = low - 0.5 * span, high + 0.5 * span
        span = high - low
    if current is not None:
        (x0, x1), (_y0, y1) = current
        fits = x0 <= low and high <= x1 and reach <= y1
        if fits and (span >= fill * (x1 - x0) or 2 * reach >= fill * 2 * y1):
            return current
    margin = pad if current is None else grow
    size = max(span, 2 * reach)
    low, high, reach = low - margin * size, high + margin * size, reach + margin * size
    box = ax.get_window_extent()
    aspect = box.height / box.width if box.width > 0 else 0.75
    width = max(high - low, 2 * reach / aspect)
    extra = width - (high - low)
    low, high = low - extra / 2, high + extra / 2
    reach = width * aspect / 2
    return (low, high), (-reach, reach)


def _empty(artist) -> None:
    """Show nothing of a moving line or patch."""
    if hasattr(artist, "set_data"):
        artist.set_data([], [])
    else:
        artist.set_path(MplPath(np.zeros((1, 2))))


# -- the panel protocol ---------------------------------------------------------------------

class Panel:
    """One part of an explorer's figure: one or more stacked axes that draw data of a frame.

    Subclasses set :attr:`heights` (relative heights of their axes, top to
    bottom), create their lines in :meth:`build` and return those that move,
    and update them in :meth:`draw`.

    Attributes
    ----------
    key : str
        Where the panel finds its data in the frame.
    axes : list of matplotlib.axes.Axes
        Its axes, after :meth:`build`.
    lines : dict of str to matplotlib artist
        Its moving lines by name (a curve's key, or a role such as ``"poles"``).
    """

    heights: tuple = (1.0,)
    #: Whether the panel needs the final axes size before its first frame (equal aspect).
    needs_geometry = False

    def __init__(self, key: str):
        self.key = key
        self.axes = []
        self.lines = {}
        self._drawn = False

    def build(self, axes) -> list:
        """Create the static parts and the moving lines on ``axes``; return the moving artists."""
        if self.axes:
            raise ValueError(f"This {type(self).__name__} belongs to an explorer already; make a new one.")
        self.axes = list(axes)
        self._build()
        return list(self.lines.values())

    def _build(self) -> None:
        raise NotImplementedError

    def draw(self, frame: Frame) -> str:
        """Draw the frame's data; returns a note for the banner, or ``""``.

        Without data under :attr:`key` (the frame function failed) the lines are emptied.
        """
        data = frame.get(self.key)
        if data is None:
            for line in self.lines.values():
                _empty(line)
            return ""
        note = self._draw(data) or ""
        self._drawn = True
        return note

    def _draw(self, data) -> str | None:
        raise NotImplementedError

    def forget_limits(self) -> None:
        """Choose the next frame's limits afresh, as for the first frame."""
        self._drawn = False

    def _limits(self, ax, axis: str = "y"):
        return shown_limits(ax, axis, self._drawn)

    @staticmethod
    def _legend(ax, location: str = "best") -> None:
        if any(line.get_label() and not line.get_label().startswith("_") for line in ax.get_lines()):
            ax.legend(loc=location, fontsize=8)


# -- time responses -------------------------------------------------------------------------

@dataclass
class TimeData:
    """Data of a :class:`TimePanel`.

    Parameters
    ----------
    t : array_like
        Time grid in s (it may change from frame to frame).
    signals : dict of str to array_like
        The signals over ``t``, by the keys of the panel's curves (upper axes and effort axes).
    include : tuple of float, optional
        Values the upper axes always shows (0 and the reference, say).
    window : tuple of float, optional
        Fixed limits of the upper axes, for a response that leaves every
        sensible range (an unstable loop); the effort axes then follows the
        effort only while the output is inside the window.
    """

    t: np.ndarray
    signals: dict
    include: tuple = (0.0,)
    window: tuple | None = None


class TimePanel(Panel):
    """Responses over time, and optionally the control effort in a second axes below.

    Parameters
    ----------
    curves : sequence of Curve or str
        Lines of the upper axes, by signal key (``"y"``, ``"r"``, ...).
    ylabel, unit : str
        Quantity and unit of the upper axes.
    effort : sequence of Curve or str, optional
        Lines of the effort axes below (``"u"``); none: a single axes.
    effort_label, effort_unit : str, optional
        Quantity and unit of the effort axes.
    events : dict of float to str, optional
        Vertical dotted lines at these times with a legend entry (``{30.0: "disturbance on"}``).
    key : str, optional
        Where the :class:`TimeData` is in the frame (default ``"response"``).
    title : str, optional
        Title of the upper axes.
    heights : tuple of float, optional
        Relative heights of the upper and effort axes (the first alone without effort).
    legend : {"above", "inside"}, optional
        The legend in a row above the axes, or inside (lower right).
    xlabel : str, optional
        Label of the time axis, for a loop fast enough to be shown in ms (the data's ``t`` then in ms too).
    """

    def __init__(self, curves, ylabel: str, unit: str = "", *, effort=None, effort_label: str = "control input u",
                 effort_unit: str = "", events: dict | None = None, key: str = "response",
                 title: str | None = None, heights: tuple = (1.4, 1.0), legend: str = "above",
                 xlabel: str = "time t in s"):
        super().__init__(key)
        self.curves = sequence_of(curves, Curve)
        self.effort = sequence_of(effort, Curve) if effort is not None else ()
        self.labels = (ylabel, unit, effort_label, effort_unit)
        self.events = dict(events or {})
        self.title = title
        self.legend = one_of("legend", legend, ("above", "inside"))
        self.heights = tuple(heights) if self.effort else tuple(heights[:1])
        self.xlabel = xlabel

    def _build(self) -> None:
        ylabel, unit, effort_label, effort_unit = self.labels
        ax_y = self.axes[0]
        plots.time_axes(ax_y, ylabel, unit, title=self.title, xlabel="" if self.effort else self.xlabel)
        for curve in self.curves:
            self.lines[curve.key] = curve.plot(ax_y)
        if self.effort:
            ax_u = self.axes[1]
            ax_u.sharex(ax_y)
            ax_y.tick_params(labelbottom=False)
            plots.time_axes(ax_u, effort_label, effort_unit, xlabel=self.xlabel)
            for curve in self.effort:
                self.lines[curve.key] = curve.plot(ax_u, color=curve.color or "C2")
        for at, label in self.events.items():
            for ax in self.axes:
                ax.axvline(at, color="C3", linewidth=0.9, linestyle=":")
            ax_y.plot([], [], color="C3", linewidth=0.9, linestyle=":", label=label)
        labelled = any(not line.get_label().startswith("_") for line in ax_y.get_lines())
        if self.legend == "above" and labelled:
            ax_y.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=3, frameon=False,
                        fontsize=8, borderaxespad=0.2, handlelength=1.6)
        elif labelled:
            self._legend(ax_y, "lower right")
        steady_axes(*self.axes)

    def _draw(self, data: TimeData) -> None:
        t = np.asarray(data.t, dtype=float)
        self.axes[0].set_xlim(t[0], t[-1])
        upper = self._set_lines(self.curves, data, t)
        if data.window is not None:
            self.axes[0].set_ylim(*data.window)
        else:
            self.axes[0].set_ylim(*steady_limits(self._limits(self.axes[0]), upper, include=data.include))
        if self.effort:
            effort = self._set_lines(self.effort, data, t)
            if data.window is not None and upper.size:
                # Scale the effort to the part of the run before the output left the window.
                y = np.asarray(data.signals[self.curves[0].key], dtype=float)
                inside = np.isfinite(y) & (y >= data.window[0]) & (y <= data.window[1])
                first_out = int(np.argmin(inside)) if not inside.all() else y.size
                effort = effort[:max(first_out, 2)] if effort.ndim == 1 else effort
                limits = steady_limits(self._limits(self.axes[1]), effort, include=(0.0,), pad=0.3)
            else:
                limits = steady_limits(self._limits(self.axes[1]), effort, include=(0.0,))
            self.axes[1].set_ylim(*limits)

    def _set_lines(self, curves, data: TimeData, t) -> np.ndarray:
        shown = []
        for curve in curves:
            values = data.signals.get(curve.key)
            line = self.lines[curve.key]
            if values is None:
                line.set_data([], [])
                continue
            values = np.asarray(values, dtype=float)
            line.set_data(t, values)
            shown.append(values)
        return np.concatenate(shown) if len(shown) > 1 else (shown[0] if shown else np.zeros(0))


# -- frequency responses --------------------------------------------------------------------

@dataclass
class FrequencyData:
    """Data of a :class:`BodePanel` or :class:`NyquistPanel`.

    Parameters
    ----------
    omega : array_like
        Frequencies in rad/s, increasing.
    responses : dict of str to array_like of complex
        Frequency responses over ``omega`` by the keys of the panel's curves.
    margins : course_lib.analysis.Margins, optional
        Margins of the loop transfer, marked on a Bode plot of a loop.
    stability_margin : float, optional
        The radius of a :class:`NyquistPanel`'s circle around -1; by default the
        smallest distance of the drawn curve from -1. ``nan`` hides the circle
        (an unstable closed loop, where the distance means nothing).
    """

    omega: np.ndarray
    responses: dict
    margins: analysis.Margins | None = None
    stability_margin: float | None = None


class BodePanel(Panel):
    """Magnitude (dB) and phase (deg) over a logarithmic frequency axis, margins marked.

    Parameters
    ----------
    curves : sequence of Curve or str
        The responses to draw, by key.
    loop : bool, optional
        A loop transfer: the 0 dB and -180 deg lines are drawn and kept in
        view, the phase starts in (-360, 0] and the margins of the frame's
        :class:`FrequencyData` are marked (gain margin at the phase crossover,
        phase margin at the gain crossover).
    key : str, optional
        Where the :class:`FrequencyData` is (default ``"frequency"``).
    title : str, optional
        Title of the magnitude axes.
    heights : tuple of float, optional
        Relative heights of magnitude and phase axes.
    phase_range : tuple of float, optional
        Fixed limits of the phase axes in degrees, for a system whose phase stays within a known
        range (a second-order system: ``(-190, 10)``); by default they follow the curves on a
        45-degree raster.
    """

    def __init__(self, curves, *, loop: bool = False, key: str = "frequency", title: str | None = None,
                 heights: tuple = (1.4, 1.0), phase_range: tuple | None = None):
        super().__init__(key)
        self.curves = sequence_of(curves, Curve)
        self.loop = bool(loop)
        self.title = title
        self.heights = tuple(heights)
        self._converted = {}
        if phase_range is not None and not (finite("phase_range low", phase_range[0])
                                            < finite("phase_range high", phase_range[1])):
            raise ValueError(f"phase_range must be (low, high) in degrees with low < high, got {phase_range!r}.")
        self.phase_range = None if phase_range is None else (float(phase_range[0]), float(phase_range[1]))

    def _build(self) -> None:
        ax_mag, ax_phase = self.axes
        ax_phase.sharex(ax_mag)
        ax_mag.tick_params(labelbottom=False)
        plots.bode_axes(ax_mag, ax_phase, title=self.title)
        for curve in self.curves:
            self.lines[f"{curve.key}.magnitude"] = curve.plot(ax_mag)
            self.lines[f"{curve.key}.phase"] = curve.plot(ax_phase)
        if self.loop:
            ax_mag.axhline(0.0, color="0.3", linewidth=0.9)
            ax_phase.axhline(-180.0, color="0.3", linewidth=0.9)
            self.lines["phase_margin"], = ax_phase.plot([], [], "o", color="C3", markersize=6)
            self.lines["gain_margin"], = ax_mag.plot([], [], "o", color="C3", markersize=6)
        self._legend(ax_mag, "lower left")
        steady_axes(ax_mag)
        fixed_ylabel(ax_phase)
        # Minor ticks at 2 and 5 of each decade, not at every digit: an axes whose limits change is
        # redrawn while the slider moves, and forty minor ticks and grid lines make that 3 times slower.
        ax_mag.xaxis.set_minor_locator(mpl_ticker.LogLocator(subs=(2.0, 5.0)))
        ax_mag.xaxis.set_minor_formatter(mpl_ticker.NullFormatter())

    def _draw(self, data: FrequencyData) -> None:
        ax_mag, ax_phase = self.axes
        omega = np.asarray(data.omega, dtype=float)
        ax_mag.set_xlim(omega[0], omega[-1])
        window = (-360.0, 0.0) if self.loop else (-180.0, 180.0)
        magnitudes, phases = [], []
        for curve in self.curves:
            response = data.responses.get(curve.key)
            if response is None:
                self.lines[f"{curve.key}.magnitude"].set_data([], [])
                self.lines[f"{curve.key}.phase"].set_data([], [])
                continue
            magnitude, phase = self._bode_data(curve.key, response, window)
            self.lines[f"{curve.key}.magnitude"].set_data(omega, magnitude)
            self.lines[f"{curve.key}.phase"].set_data(omega, phase)
            magnitudes.append(magnitude)
            phases.append(phase)
        magnitude = np.concatenate(magnitudes) if magnitudes else np.zeros(0)
        phase = np.concatenate(phases) if phases else np.zeros(0)
        ax_mag.set_ylim(*steady_limits(self._limits(ax_mag), magnitude, include=(0.0,) if self.loop else ()))
        ax_phase.set_ylim(*(self.phase_range or phase_limits(phase, include=(-180.0,) if self.loop else ())))
        if self.loop:
            self._mark_margins(data.margins)

    def _bode_data(self, key: str, response, window) -> tuple[np.ndarray, np.ndarray]:
        """Magnitude and phase of ``response``; a response the frames hand over unchanged (a fixed
        comparison) is converted once, not on every slider move."""
        cached = self._converted.get(key)
        if cached is not None and cached[0] is response:   # the object itself is kept, so `is` is safe
            return cached[1], cached[2]
        magnitude, phase = analysis.magnitude_phase(response, phase_window=window)
        self._converted[key] = (response, magnitude, phase)
        return magnitude, phase

    def _mark_margins(self, margins) -> None:
        if margins is not None and np.isfinite(margins.gain_crossover) and np.isfinite(margins.phase_margin):
            self.lines["phase_margin"].set_data([margins.gain_crossover], [margins.phase_margin - 180.0])
        else:
            self.lines["phase_margin"].set_data([], [])
        if margins is not None and np.isfinite(margins.phase_crossover) and np.isfinite(margins.gain_margin):
            self.lines["gain_margin"].set_data([margins.phase_crossover], [-margins.gain_margin_db])
        else:
            self.lines["gain_margin"].set_data([], [])


class NyquistPanel(Panel):
    """The Nyquist curve ``L(j w)`` (and its mirror for negative ω), the point -1 and the margin circle.

    The circle around -1 has the radius of the stability margin, the smallest
    distance of the curve from -1 (:func:`course_lib.analysis.stability_margin`,
    the inverse of the peak sensitivity). The view keeps equal scales and
    frames the curve where ``|L| <= reach``; far branches (an integrator's)
    leave the axes.

    Parameters
    ----------
    curve : Curve or str, optional
        The loop transfer's key in the :class:`FrequencyData` (default ``"L"``).
    key : str, optional
        Where the :class:`FrequencyData` is (default ``"frequency"``).
    reach : float, optional
        Largest ``|L|`` that the view is made to show.
    title : str, optional
        Title of the axes.
    """

    needs_geometry = True

    def __init__(self, curve="L", *, key: str = "frequency", reach: float = 4.0,
                 title: str | None = "Nyquist plot of L(jω)"):
        super().__init__(key)
        self.curve = Curve.coerce(curve)
        self.reach = finite("reach", reach)
        self.title = title

    def _build(self) -> None:
        ax = self.axes[0]
        ax.set_xlabel("Re L(jω)")
        ax.set_ylabel("Im L(jω)")
        if self.title:
            ax.set_title(self.title)
        ax.axhline(0.0, color="0.3", linewidth=0.8)
        ax.axvline(0.0, color="0.3", linewidth=0.8)
        circle = np.exp(1j * np.linspace(0.0, 2.0 * np.pi, 181))
        ax.plot(circle.real, circle.imag, ":", color="0.55", linewidth=0.8, label="|L| = 1")
        ax.plot([-1.0], [0.0], "+", color="C3", markersize=11, markeredgewidth=2, label="−1")
        self._circle = circle
        self.lines[self.curve.key] = self.curve.plot(ax, color=self.curve.color or "C0")
        self.lines["mirror"] = ax.plot([], [], "--", color=self.curve.color or "C0", linewidth=1.0,
                                       alpha=0.6)[0]
        self.lines["margin"] = ax.plot([], [], color="C3", linewidth=1.0, label="stability margin")[0]
        self._legend(ax, "lower left")
        steady_axes(ax)

    def _draw(self, data: FrequencyData) -> None:
        ax = self.axes[0]
        response = np.asarray(data.responses.get(self.curve.key, []), dtype=complex)
        self.lines[self.curve.key].set_data(response.real, response.imag)
        self.lines["mirror"].set_data(response.real, -response.imag)
        margin = analysis.stability_margin(response) if data.stability_margin is None else data.stability_margin
        if np.isfinite(margin):
            ring = -1.0 + margin * self._circle
            self.lines["margin"].set_data(ring.real, ring.imag)
        else:
            self.lines["margin"].set_data([], [])
        near = response[np.isfinite(response) & (np.abs(response) <= self.reach)]
        current = (ax.get_xlim(), ax.get_ylim()) if self._drawn else None
        xlim, ylim = equal_aspect_limits(ax, current, np.concatenate([near.real, [-1.0, 0.0]]),
                                         max(float(np.max(np.abs(near.imag))) if near.size else 0.0, 1.0))
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)


# -- the s-plane ----------------------------------------------------------------------------

@dataclass(frozen=True)
class SpecRegion:
    """Where a specification puts the dominant closed-loop poles (lecture vi).

    The parts of the s-plane the specification forbids are shaded: damping
    below ``zeta_min`` (a wedge around the imaginary axis: too much
    overshoot), decay slower than ``sigma_min`` (right of ``Re s = -sigma_min``:
    too slow to settle, ``t_s ≈ 4.6 / sigma``), natural frequency below
    ``omega_n_min`` (inside that circle: too slow to rise).

    Parameters
    ----------
    zeta_min, sigma_min, omega_n_min : float, optional
        The limits; ``None`` leaves one out.
    """

    zeta_min: float | None = None
    sigma_min: float | None = None
    omega_n_min: float | None = None

    def __post_init__(self):
        if self.zeta_min is not None and not 0.0 <= self.zeta_min < 1.0:
            raise ValueError(f"zeta_min must lie in [0, 1), got {self.zeta_min!r}.")
        for name in ("sigma_min", "omega_n_min"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive number in 1/s, got {value!r}.")

    def outlines(self, far: float) -> list[np.ndarray]:
        """Closed outlines (complex points) of the forbidden parts, drawn out to ``far``."""
        shapes = []
        if self.zeta_min is not None:
            z = self.zeta_min
            ray = far * (-z + 1j * np.sqrt(1.0 - z * z))
            shapes.append(np.array([0.0, ray, far + 1j * far, far - 1j * far, np.conj(ray), 0.0]))
        if self.sigma_min is not None:
            s = -self.sigma_min
            shapes.append(np.array([s - 1j * far, s + 1j * far, far + 1j * far, far - 1j * far, s - 1j * far]))
        if self.omega_n_min is not None:
            shapes.append(self.omega_n_min * np.exp(1j * np.linspace(0.0, 2.0 * np.pi, 121)))
        return shapes

    def reach(self) -> list[float]:
        """Real parts the view should include so the region's edges can be seen."""
        marks = [-self.sigma_min] if self.sigma_min else []
        if self.omega_n_min:
            marks.append(-self.omega_n_min)
        return marks


@dataclass
class PoleZeroData:
    """Data of a :class:`PoleZeroPanel`.

    Parameters
    ----------
    poles, zeros : array_like of complex
        Drawn as crosses and circles.
    reference : array_like of complex, optional
        Poles to compare with, drawn grey (the open loop's, say).
    region : SpecRegion, optional
        The specification's forbidden parts, shaded.
    """

    poles: np.ndarray
    zeros: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    reference: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    region: SpecRegion | None = None


def _s_plane_axes(ax, title: str | None) -> None:
    ax.set_xlabel("real part σ in 1/s")
    ax.set_ylabel("imag. part ω in rad/s")
    if title:
        ax.set_title(title)
    ax.axvline(0.0, color="0.3", linewidth=0.9)
    ax.axhline(0.0, color="0.3", linewidth=0.9)


def _union_path(outlines) -> MplPath:
    """One compound path of closed outlines, all turning the same way, so overlaps stay filled."""
    vertices, codes = [], []
    for outline in outlines:
        points = np.column_stack([outline.real, outline.imag])
        x, y = points[:, 0], points[:, 1]
        if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) < 0:     # clockwise: turn it round
            points = points[::-1]
        vertices += [points, points[:1]]
        codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(points) - 1) + [MplPath.CLOSEPOLY]
    return MplPath(np.vstack(vertices), codes)


class PoleZeroPanel(Panel):
    """Poles (×) and zeros (○) in the s-plane, with a specification region shaded.

    Parameters
    ----------
    key : str, optional
        Where the :class:`PoleZeroData` is (default ``"poles"``).
    title : str, optional
        Title of the axes.
    equal : bool, optional
        Keep one unit as long on both axes (the angles of the damping lines
        are then true); otherwise the imaginary axis is scaled to the poles.
    reference_label : str, optional
        Legend entry of the reference poles.
    """

    def __init__(self, *, key: str = "poles", title: str | None = "poles (×) and zeros (○)",
                 equal: bool = False, reference_label: str = "open loop"):
        super().__init__(key)
        self.title = title
        self.equal = bool(equal)
        self.needs_geometry = self.equal
        self.reference_label = reference_label

    def _build(self) -> None:
        ax = self.axes[0]
        _s_plane_axes(ax, self.title)
        self.lines["region"] = ax.add_patch(PathPatch(MplPath(np.zeros((1, 2))), facecolor="#c62828", alpha=0.08,
                                                      linewidth=0))
        self.lines["reference"], = ax.plot([], [], "x", color="0.6", markersize=8, markeredgewidth=1.5)
        self.lines["poles"], = ax.plot([], [], "x", color="C1", markersize=9, markeredgewidth=2)
        self.lines["zeros"], = ax.plot([], [], "o", color="C2", markersize=8, markerfacecolor="none",
                                       markeredgewidth=1.8)
        steady_axes(ax)

    def _draw(self, data: PoleZeroData) -> None:
        ax = self.axes[0]
        poles = np.atleast_1d(np.asarray(data.poles, dtype=complex))
        zeros = np.atleast_1d(np.asarray(data.zeros, dtype=complex))
        reference = np.atleast_1d(np.asarray(data.reference, dtype=complex))
        self.lines["poles"].set_data(poles.real, poles.imag)
        self.lines["zeros"].set_data(zeros.real, zeros.imag)
        self.lines["reference"].set_data(reference.real, reference.imag)
        points = np.concatenate([poles, zeros, reference])
        points = points[np.isfinite(points)]
        marks = data.region.reach() if data.region is not None else []
        if self.equal:
            current = (ax.get_xlim(), ax.get_ylim()) if self._drawn else None
            reach = float(np.max(np.abs(points.imag))) if points.size else 0.0
            xlim, ylim = equal_aspect_limits(ax, current, np.concatenate([points.real, [0.0], marks]), reach)
            ax.set_xlim(*xlim)
            ax.set_ylim(*ylim)
        else:
            reach = float(np.max(np.abs(points))) if points.size else 1.0
            reach = max(float(np.max(np.abs(points.imag))), 0.25 * reach, 1e-9) if points.size else 1.0
            ax.set_xlim(*steady_limits(self._limits(ax, "x"), np.concatenate([points.real, marks]),
                                       include=(0.0,), pad=0.15))
            ax.set_ylim(*steady_limits(self._limits(ax), [-reach, reach], include=(-1e-3, 1e-3), pad=0.15))
        self._shade(data.region)

    def _shade(self, region: SpecRegion | None) -> None:
        if region is None:
            self.lines["region"].set_path(MplPath(np.zeros((1, 2))))
            return
        (x0, x1), (y0, y1) = self.axes[0].get_xlim(), self.axes[0].get_ylim()
        far = 4.0 * max(abs(x0), abs(x1), abs(y0), abs(y1))
        self.lines["region"].set_path(_union_path(region.outlines(far)))


@dataclass
class LocusData:
    """Data of a :class:`RootLocusPanel`.

    Parameters
    ----------
    locus : course_lib.analysis.RootLocus
        The branches (:func:`course_lib.analysis.root_locus`).
    poles : array_like of complex
        The closed-loop poles at the current gain, marked.
    gain : float
        The current gain (shown in the legend).
    """

    locus: analysis.RootLocus
    poles: np.ndarray
    gain: float


class RootLocusPanel(Panel):
    """The root locus: its branches, the open-loop poles and zeros, and the poles at the current gain.

    Parameters
    ----------
    key : str, optional
        Where the :class:`LocusData` is (default ``"locus"``).
    title : str, optional
        Title of the axes.
    max_branches : int, optional
        Most branches drawn (the order of the loop).
    gain : str, optional
        The gain's name in the legend ("poles at k").
    """

    needs_geometry = True

    def __init__(self, *, key: str = "locus", title: str | None = "root locus of 1 + k L(s) = 0",
                 max_branches: int = 12, gain: str = "k"):
        super().__init__(key)
        self.title = title
        self.max_branches = int(max_branches)
        self.gain = gain

    def _build(self) -> None:
        ax = self.axes[0]
        _s_plane_axes(ax, self.title)
        for j in range(self.max_branches):
            self.lines[f"branch{j}"], = ax.plot([], [], color="C0", linewidth=1.4)
        self.lines["open_poles"], = ax.plot([], [], "x", color="0.25", markersize=8, markeredgewidth=1.8)
        self.lines["open_zeros"], = ax.plot([], [], "o", color="0.25", markersize=7, markerfacecolor="none")
        self.lines["poles"], = ax.plot([], [], "s", color="C3", markersize=7, label=f"poles at {self.gain}")
        ax.legend(loc="lower left", fontsize=8)
        steady_axes(ax)

    def _draw(self, data: LocusData) -> str | None:
        ax = self.axes[0]
        locus = data.locus
        branches = locus.branches
        if branches.shape[1] > self.max_branches:
            return f"only {self.max_branches} of {branches.shape[1]} branches are drawn"
        for j in range(self.max_branches):
            line = self.lines[f"branch{j}"]
            if j < branches.shape[1]:
                line.set_data(branches[:, j].real, branches[:, j].imag)
            else:
                line.set_data([], [])
        poles = np.atleast_1d(np.asarray(data.poles, dtype=complex))
        self.lines["open_poles"].set_data(locus.open_loop_poles.real, locus.open_loop_poles.imag)
        self.lines["open_zeros"].set_data(locus.open_loop_zeros.real, locus.open_loop_zeros.imag)
        self.lines["poles"].set_data(poles.real, poles.imag)
        anchors = np.concatenate([locus.open_loop_poles, locus.open_loop_zeros, poles])
        anchors = anchors[np.isfinite(anchors)]
        size = float(np.max(np.abs(anchors))) if anchors.size else 1.0
        # The view shows where the action is: the branches near the poles, zeros and current poles.
        near = branches[np.isfinite(branches) & (np.abs(branches) <= 2.0 * max(size, 1e-9))]
        points = np.concatenate([anchors, near])
        current = (ax.get_xlim(), ax.get_ylim()) if self._drawn else None
        xlim, ylim = equal_aspect_limits(ax, current, np.concatenate([points.real, [0.0]]),
                                         float(np.max(np.abs(points.imag))) if points.size else 0.0)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        return None


# -- any curves -----------------------------------------------------------------------------

class CurvesPanel(Panel):
    """Any ``(x, y)`` curves the frame function computes, each under its own key in the frame.

    Parameters
    ----------
    curves : sequence of Curve or str
        The curves, by the keys the frame function uses; a key the frame leaves
        out hides its curve.
    ylabel, unit : str, optional
        The quantity on the vertical axis and its unit.
    xlabel : str, optional
        Label of the horizontal axis (with its unit).
    xscale : {"linear", "log"}, optional
        Scale of the horizontal axis.
    xlim, ylim : tuple of float, optional
        Fixed limits. Without them the limits follow the data (and change
        rarely); with ``ylim`` the view stays there and curves leave it.
    include : sequence of float, optional
        Values the vertical axis always shows (e.g. 0).
    title : str, optional
        Title of the axes.
    xmargin : float, optional
        Room on each side of the data on a linear horizontal axis, as a fraction of its span: 0 for
        a time axis (the default), some for a phase portrait whose ends should not touch the frame.
    """

    def __init__(self, curves, ylabel: str = "", unit: str = "", xlabel: str = "time t in s",
                 xscale: str = "linear", xlim: tuple | None = None, ylim: tuple | None = None,
                 include: tuple = (), title: str | None = None, xmargin: float = 0.0):
        super().__init__(key="")
        self.curves = sequence_of(curves, Curve)
        if not self.curves:
            raise ValueError("A panel needs at least one curve.")
        self.ylabel, self.unit, self.xlabel, self.title = ylabel, unit, xlabel, title
        self.xscale = one_of("xscale", xscale, ("linear", "log"))
        self.xlim = self._checked_limits("xlim", xlim)
        self.ylim = self._checked_limits("ylim", ylim)
        self.include = tuple(include)
        self.xmargin = float(xmargin)

    def _checked_limits(self, name: str, limits):
        if limits is None:
            return None
        low, high = finite(f"{name} low", limits[0]), finite(f"{name} high", limits[1])
        if not low < high or (name == "xlim" and self.xscale == "log" and low <= 0):
            raise ValueError(f"{name} must be (low, high) with low < high (and low > 0 on a log axis), "
                             f"got {limits!r}.")
        return low, high

    def _build(self) -> None:
        ax = self.axes[0]
        ax.set_xscale(self.xscale)
        plots.time_axes(ax, self.ylabel, self.unit, title=self.title, xlabel=self.xlabel)
        if self.xlim is not None:
            ax.set_xlim(*self.xlim)
        if self.ylim is not None:
            ax.set_ylim(*self.ylim)
        for curve in self.curves:
            self.lines[curve.key] = curve.plot(ax)
        self._legend(ax)                 # "best" for the first frame, then pinned (live.LiveFigure)
        steady_axes(ax)

    def draw(self, frame: Frame) -> str:
        ax = self.axes[0]
        xs, ys, note = [], [], ""
        for curve in self.curves:
            line = self.lines[curve.key]
            data = frame.get(curve.key)
            if data is None:
                line.set_data([], [])
                continue
            x, y = (np.atleast_1d(np.asarray(part, dtype=float)) for part in data)
            if x.shape != y.shape:
                note = note or f"curve {curve.key!r}: x and y differ in length"
                line.set_data([], [])
                continue
            line.set_data(x, y)
            xs.append(x)
            ys.append(y)
        x_all = np.concatenate(xs) if xs else np.zeros(0)
        y_all = np.concatenate(ys) if ys else np.zeros(0)
        if self.xlim is None:
            current = self._limits(ax, "x")
            if self.xscale == "log":
                ax.set_xlim(*_log_limits(current, x_all))
            else:
                finite_x = x_all[np.isfinite(x_all)]
                if finite_x.size and self.xmargin == 0.0:
                    # Time axes: the data span, fixed while it stays the same.
                    ax.set_xlim(*steady_limits(current, finite_x, pad=0.0, grow=0.0, fill=0.9))
                elif finite_x.size:
                    # Other axes (a phase portrait): a margin, headroom when the span must change, and a
                    # fill ratio the new limits meet, so that they stay put while the data move a little.
                    grow = 3.0 * self.xmargin
                    ax.set_xlim(*steady_limits(current, finite_x, pad=self.xmargin, grow=grow,
                                               fill=0.8 / (1.0 + 2.0 * grow)))
        if self.ylim is None:
            ax.set_ylim(*steady_limits(self._limits(ax), y_all, include=self.include))
        self._drawn = True
        return note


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
