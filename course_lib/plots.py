"""The course's figure style and the few figures every lab draws.

Call :func:`use_course_style` once in a lab's setup cell. Time plots carry
units on their axes; Bode plots show magnitude in dB and phase in degrees over
a logarithmic frequency axis in rad/s, with a grid, in every lab the same way.
"""

from __future__ import annotations

import control
import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "COURSE_STYLE",
    "use_course_style",
    "time_axes",
    "bode_axes",
    "plot_poles",
]

#: Matplotlib settings shared by every figure of the course.
COURSE_STYLE = {
    "figure.figsize": (8.0, 4.0),
    "figure.dpi": 100,
    "figure.constrained_layout.use": True,
    "axes.grid": True,
    "axes.grid.which": "both",
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "legend.framealpha": 0.85,
    "lines.linewidth": 1.8,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.prop_cycle": mpl.cycler(color=[
        "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf",
    ]),
}


def use_course_style() -> None:
    """Apply the course style to matplotlib and python-control's plots.

    Sets :data:`COURSE_STYLE` and makes ``control.bode_plot`` draw dB, degrees
    and rad/s.
    """
    mpl.rcParams.update(COURSE_STYLE)
    control.config.defaults["freqplot.dB"] = True
    control.config.defaults["freqplot.deg"] = True
    control.config.defaults["freqplot.Hz"] = False


def time_axes(ax, ylabel: str, unit: str, title: str | None = None, xlabel: str = "time t in s"):
    """Label a time-domain axes as ``ylabel in unit`` over time in s; returns ``ax``."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"{ylabel} in {unit}" if unit else ylabel)
    if title:
        ax.set_title(title)
    return ax


def bode_axes(ax_mag, ax_phase, title: str | None = None):
    """Label a magnitude/phase axes pair the course's way (dB, deg, log rad/s)."""
    ax_mag.set_xscale("log")
    ax_phase.set_xscale("log")
    ax_mag.set_ylabel("magnitude in dB")
    ax_phase.set_ylabel("phase in deg")
    ax_phase.set_xlabel("frequency ω in rad/s")
    ax_phase.yaxis.set_major_locator(mpl.ticker.MultipleLocator(90))
    if title:
        ax_mag.set_title(title)
    return ax_mag, ax_phase


def plot_poles(poles, ax=None, label: str | None = None, title: str = "poles in the s-plane"):
    """Mark ``poles`` with crosses in the complex plane, the imaginary axis drawn in.

    Returns the axes.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(4.0, 3.5))
    poles = np.atleast_1d(np.asarray(poles, dtype=complex))
    ax.axvline(0.0, color="0.3", linewidth=0.9)
    ax.axhline(0.0, color="0.3", linewidth=0.9)
    ax.plot(poles.real, poles.imag, "x", markersize=9, markeredgewidth=2, label=label)
    ax.set_xlabel("real part σ in 1/s")
    ax.set_ylabel("imaginary part ω in rad/s")
    ax.set_title(title)
    return ax
