"""The benchmark's measurement inside a lab's kernel (run by tools/bench.py after the lab itself).

For every explorer the lab built it times, in the same kernel and the same run:

- a drag: each slider over its whole range in small steps (median and p90 per move);
- a jump: a click on the slider track, from one end to the other and back;
- the naive pattern: a new figure, python-control's high-level calls and a PNG per move;
- for loop explorers, the same explorer on an ipympl canvas whose whole figure is redrawn;
- for explorers that take the pointer, a drag on the plot: small moves of the first marker (or along
  the locus), each timed, and the naive pattern at the same parameter values.

Prints one JSON line per explorer. ``STEPS`` and ``SLOW_STEPS`` come from the caller.
"""

from __future__ import annotations

import io
import json
import statistics
import time
import warnings

import control
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

from course_lib import loops, widgets  # noqa: E402
from course_lib.widgets.explorers import LoopFrames, SystemFrames  # noqa: E402
from course_lib.widgets.testing import find_explorers, pointer_targets, slider_positions, time_moves  # noqa: E402


def _png(fig) -> None:
    fig.savefig(io.BytesIO(), format="png")
    plt.close(fig)


def _bode_into(fig, system, omega) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        control.bode_plot(system, omega=omega,
                          ax=np.array([[fig.add_subplot(2, 2, 2)], [fig.add_subplot(2, 2, 4)]]))


def naive_loop(frames: LoopFrames, values: dict) -> None:
    """What a first attempt does: a new figure, step_response and bode_plot, a full PNG render."""
    controller, loop = frames.loop(**values)
    fig = plt.figure(figsize=(8.2, 4.8))
    response = control.step_response(loop.channel("y", "r"), timepts=frames.t)
    fig.add_subplot(2, 2, 1).plot(response.time, np.squeeze(response.outputs))
    _bode_into(fig, loops.loop_transfer(frames.plant, controller, frames.signals["control_input"],
                                        frames.signals["output"]), frames.omega)
    _png(fig)


def naive_system(frames: SystemFrames, values: dict) -> None:
    """The same for a system: step_response, bode_plot and the poles, a full PNG render."""
    system = frames.channel(**values)[0]
    fig = plt.figure(figsize=(8.6, 5.0))
    response = control.step_response(system, timepts=frames.t)
    fig.add_subplot(2, 2, 1).plot(response.time, np.squeeze(response.outputs))
    poles = system.poles()
    fig.add_subplot(2, 2, 3).plot(poles.real, poles.imag, "x")
    _bode_into(fig, system, frames.omega)
    _png(fig)


def _plain_plot(ax, data) -> None:
    """Whatever a panel's data is, drawn with plain matplotlib calls (as a first attempt would)."""
    if isinstance(data, widgets.TimeData):
        for values in data.signals.values():
            ax.plot(data.t, values)
    elif isinstance(data, widgets.FrequencyData):
        for response in data.responses.values():
            ax.semilogx(data.omega, 20 * np.log10(np.abs(response)))
    elif isinstance(data, widgets.PoleZeroData):
        ax.plot(np.real(data.poles), np.imag(data.poles), "x")
        ax.plot(np.real(data.zeros), np.imag(data.zeros), "o")
    elif isinstance(data, widgets.LocusData):
        ax.plot(data.locus.branches.real, data.locus.branches.imag)
    else:
        x, y = data
        ax.plot(x, y)


def naive_curves(explorer, values: dict) -> None:
    """Any other explorer: the frame function, then a new figure with plain plot calls and a PNG."""
    frame = widgets.Frame.coerce(explorer.frames(**values))
    fig = plt.figure(figsize=explorer.figure.get_size_inches())
    for index, panel in enumerate(explorer.panels):
        ax = fig.add_subplot(len(explorer.panels), 1, index + 1)
        if isinstance(panel, widgets.CurvesPanel):
            for curve in panel.curves:
                if curve.key in frame.data:
                    _plain_plot(ax, frame.data[curve.key])
        elif panel.key in frame.data:
            _plain_plot(ax, frame.data[panel.key])
    _png(fig)


def naive_pattern(explorer):
    """The kind of the explorer, a description of its naive counterpart, and that counterpart."""
    frames = explorer.frames
    if isinstance(frames, LoopFrames):
        return "loop", "step_response + bode_plot", lambda values: naive_loop(frames, values)
    if isinstance(frames, SystemFrames):
        return "system", "step_response + bode_plot + poles", lambda values: naive_system(frames, values)
    return "other", "compute + plot", lambda values: naive_curves(explorer, values)


class CanvasRenderer:
    """The comparison renderer: an ipympl canvas whose whole figure is redrawn on every move."""

    def __init__(self, figure, moving):
        from ipympl.backend_nbagg import Canvas, FigureManager

        self.figure = figure
        self.canvas = Canvas(figure)
        with warnings.catch_warnings():
            # ipympl's toolbar passes an argument traitlets deprecates; nothing to act on here.
            warnings.simplefilter("ignore", DeprecationWarning)
            FigureManager(self.canvas, 0)
        self.widget = self.canvas

    def render(self) -> None:
        self.canvas.draw()
        self.figure.set_layout_engine("none")     # laid out once, as the live figure does
        self.canvas.get_diff_image()


def on_canvas(explorer):
    """The same loop explorer drawn on an ipympl canvas (None for other kinds)."""
    frames = explorer.frames
    if not isinstance(frames, LoopFrames):
        return None
    return widgets.loop_explorer(
        frames.plant, frames.controller, explorer.params, renderer=CanvasRenderer,
        reference=frames.reference, disturbance=frames.disturbance, t_final=frames.t[-1],
        n_points=frames.t.size, omega=(frames.omega[0], frames.omega[-1]), **frames.signals)


def jumps(explorer) -> list[float]:
    """Seconds per click on a slider's track: end to end and back, for every slider."""
    times = []
    for name, slider in explorer.sliders.items():
        start = slider.value
        positions = slider_positions(slider, 2)
        ends = (positions[0], positions[-1])
        for value in (ends[0], ends[1], ends[0], ends[1], start):
            t0 = time.perf_counter()
            explorer.set(**{name: value})
            times.append(time.perf_counter() - t0)
    return times


def _locus_path(tool, x: float, y: float, count: int, spacing: float = 2.0) -> list[tuple[float, float]]:
    """``count`` pixels ``spacing`` apart along the locus branch through ``(x, y)``, toward higher gains.

    A student picking a gain follows the branch; moves off it mostly land on the same gain or jump to
    the ends of the slider, which is neither a drag nor the jump measured elsewhere.
    """
    from course_lib.widgets.pointer import data_to_pixel

    branches = tool.locus.branches
    pixels = np.array([[data_to_pixel(tool.ax, s.real, s.imag) if np.isfinite(s) else (np.nan, np.nan)
                        for s in column] for column in branches.T])            # branch, gain, (x, y)
    distance = np.hypot(pixels[..., 0] - x, pixels[..., 1] - y)
    branch, start = np.unravel_index(int(np.nanargmin(distance)), distance.shape)
    polyline = pixels[branch, start:]
    polyline = polyline[np.all(np.isfinite(polyline), axis=1)]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(polyline, axis=0).T))])
    at = np.minimum(spacing * np.arange(1, count + 1), arc[-1])
    return list(zip(np.interp(at, arc, polyline[:, 0]), np.interp(at, arc, polyline[:, 1])))


def pointer_drag(explorer, naive, steps: int, slow_steps: int) -> dict | None:
    """Seconds per pointer move of a drag on the first target (there and back), and of the naive pattern.

    A marker is moved 2 pixels at a time; on a root locus the pointer follows the branch, 2 pixels a move.
    """
    if explorer.pointer is None or not pointer_targets(explorer):
        return None
    start = explorer.values
    x, y = pointer_targets(explorer)[0]
    tool = explorer.pointer.tools[0]
    if isinstance(tool, widgets.PickGain):
        out = _locus_path(tool, x, y, steps // 2)
    else:
        out = [(x - 2.0 * (k + 1), y - 1.0 * (k + 1)) for k in range(steps // 2)]
    path = out + out[::-1][1:] + [(x, y)]
    explorer.pointer.handle({"type": "mousedown", "dataX": x, "dataY": y, "buttons": 1})
    times, seen = [], []
    for px, py in path:
        before = explorer.values
        t0 = time.perf_counter()
        explorer.pointer.handle({"type": "mousemove", "dataX": px, "dataY": py, "buttons": 1})
        elapsed = time.perf_counter() - t0
        if explorer.values != before:          # a move within one slider position draws nothing: not counted
            times.append(elapsed)
            seen.append(explorer.values)
    explorer.pointer.handle({"type": "mouseup"})
    if not times:
        return None
    slow = []
    for values in seen[:: max(1, len(seen) // slow_steps)][:slow_steps]:
        t0 = time.perf_counter()
        naive(values)
        slow.append(time.perf_counter() - t0)
    explorer.set(**start)
    return {"pointer_moves": len(times), "pointer_median": statistics.median(times),
            "pointer_p90": float(np.percentile(times, 90)), "pointer_naive_median": statistics.median(slow)}


def measure_all(steps: int, slow_steps: int) -> None:
    """Print one JSON line of measurements per explorer alive in this kernel."""
    for index, explorer in enumerate(find_explorers()):
        kind, naive_text, naive = naive_pattern(explorer)
        title = explorer.title or f"{kind} explorer {index + 1}"
        fast = time_moves(explorer, lambda name, value: explorer.set(**{name: value}), steps)
        jump = jumps(explorer)
        slow = time_moves(explorer, lambda name, value: naive(dict(explorer.values, **{name: value})), slow_steps)
        canvas = on_canvas(explorer)
        redraw = None
        if canvas is not None:
            redraw = statistics.median(time_moves(canvas, lambda name, value: canvas.set(**{name: value}),
                                                  slow_steps))
        print(json.dumps({"explorer": title, "kind": kind, "updates": len(fast),
                          "median": statistics.median(fast), "p90": float(np.percentile(fast, 90)),
                          "jump": statistics.median(jump), "canvas_median": redraw, "naive": naive_text,
                          "naive_median": statistics.median(slow),
                          "pointer": pointer_drag(explorer, naive, steps, slow_steps)}))


if __name__ == "__main__":
    measure_all(globals().get("STEPS", 40), globals().get("SLOW_STEPS", 10))
