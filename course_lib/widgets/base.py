"""What every explorer shares: slider ranges, the slider and readout panel, readout formatting."""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from dataclasses import dataclass

import ipywidgets as ipw
import numpy as np
from matplotlib import ticker as mpl_ticker
from matplotlib import transforms as mpl_transforms

from .._validate import finite, one_of


__all__ = ["Param", "SliderExplorer"]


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


def _fmt(value: float, unit: str = "", digits: int = 3) -> str:
    if value is None or not np.isfinite(value):
        return "∞" if value is not None and np.isinf(value) else "—"
    text = f"{value:.{digits}g}"
    return f"{text} {unit}".strip()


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


class SliderExplorer:
    """Sliders, a readout panel and a live figure; subclasses compute and draw a frame."""

    def _init_controls(self, params: Mapping, title: str) -> None:
        if not params:
            raise ValueError("params must name at least one parameter with its slider range.")
        self.params = {name: Param.coerce(spec) for name, spec in params.items()}
        self.title = title
        self.readout = None
        self.sliders = {name: p.slider(name) for name, p in self.params.items()}
        self._readout_html = ipw.HTML()

    def _init_layout(self, view) -> None:
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        header = [ipw.HTML(f"<b>{html.escape(self.title)}</b>")] if self.title else []
        controls = ipw.VBox(list(self.sliders.values()), layout=ipw.Layout(margin="0 24px 0 0"))
        top = ipw.HBox([controls, self._readout_html], layout=ipw.Layout(flex_flow="row wrap"))
        self.widget = ipw.VBox(header + [top, view])

    @property
    def values(self) -> dict:
        """Current slider values by parameter name."""
        return {name: float(slider.value) for name, slider in self.sliders.items()}

    def _on_change(self, _change) -> None:
        self.update()

    def update(self) -> None:
        """Recompute for the current slider values and redraw: one frame.

        Subclasses provide ``evaluate(values)`` returning ``(readout, *data)``,
        ``_draw(readout, *data)`` and ``_readout_table(readout)``.
        """
        readout, *data = self._evaluate_frame(self.values)
        self._draw(readout, *data)
        self.readout = readout
        self._readout_html.value = self._readout_table(readout)
        self._render()

    def _evaluate_frame(self, values: Mapping) -> tuple:
        return self.evaluate(values)

    def _render(self) -> None:
        self._live.render()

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
