"""The explorer of curves computed from parameters, drawn in panels of the lab's choosing."""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from matplotlib.figure import Figure

from .. import live, plots
from .._validate import finite, one_of

from .base import SliderExplorer, _banner, _fmt, _readout_grid, _short, _steady_axes

__all__ = ["Curve", "Panel", "Frame", "CurveExplorer", "curve_explorer"]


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


class CurveExplorer(SliderExplorer):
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
        self._init_layout(self._live.widget)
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

    def _evaluate_frame(self, values: Mapping) -> tuple:
        return (self.evaluate(values),)       # the frame is both the readout and what is drawn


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
