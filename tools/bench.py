"""Benchmark of the labs: explorer update times and notebook execution times.

Usage: python tools/bench.py [labs/01_introduction.py ...]   (default: every lab)

For every lab it starts a fresh kernel, runs the lab top to bottom (timed), then,
in the same kernel, finds every explorer the lab built and moves each of its
sliders across its range. For each explorer it prints the median and 90th
percentile time of one update — compute and redraw, including the draw that a
live canvas would otherwise defer — next to the naive pattern timed in the same
run: a fresh figure, ``control.step_response``, ``control.bode_plot`` and a PNG
rendered per update. The ipympl canvas renderer (whole figure redrawn) is timed
too, for comparison. Numbers are wall-clock times on this machine; compare the
ratios, which are measured side by side.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import jupytext
import nbclient
import nbformat

ROOT = Path(__file__).resolve().parents[1]
# A sweep of each slider over its whole range in 40 moves (5 slider steps each: a brisk drag);
# the slow patterns are timed on 10 moves of the same sweep.
STEPS_PER_SLIDER, SLOW_STEPS_PER_SLIDER = 40, 10

# Runs inside the lab's kernel after the lab itself; prints one JSON line per explorer.
MEASURE = r'''
import gc, io, json, statistics, time, warnings
import numpy as np
import control
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from course_lib import design, loops, widgets

def _positions(slider, count):
    if hasattr(slider, "base"):
        return list(slider.base ** np.linspace(slider.min, slider.max, count))
    return list(np.linspace(slider.min, slider.max, count))

def _time_updates(explorer, frame, count):
    times = []
    for name, slider in explorer.sliders.items():
        start_value = slider.value
        for value in _positions(slider, count):
            t0 = time.perf_counter()
            frame(name, value)
            times.append(time.perf_counter() - t0)
        explorer.set(**{name: start_value})
    return times

def _png(fig):
    fig.savefig(io.BytesIO(), format="png")
    plt.close(fig)

def _bode_into(fig, system, omega):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        control.bode_plot(system, omega=omega,
                          ax=np.array([[fig.add_subplot(2, 2, 2)], [fig.add_subplot(2, 2, 4)]]))

def _naive_loop(explorer, values):
    """What a first attempt does: new figure, high-level calls, full PNG render."""
    controller = explorer.controller(**values)
    signals = explorer._signals
    loop = loops.close_loop(explorer.plant, controller, disturbance_input=explorer._disturbance_input,
                            **signals)
    fig = plt.figure(figsize=(8.2, 4.8))
    response = control.step_response(loop.to_statespace()[0, 0], timepts=explorer.t)
    fig.add_subplot(2, 2, 1).plot(response.time, np.squeeze(response.outputs))
    _bode_into(fig, loops.loop_transfer(explorer.plant, controller, **signals), explorer.omega)
    _png(fig)

def _naive_system(explorer, values):
    system = explorer._channel(explorer.system_of_params(**values))[0]
    fig = plt.figure(figsize=(8.6, 5.0))
    response = control.step_response(system, timepts=explorer.t)
    fig.add_subplot(2, 2, 1).plot(response.time, np.squeeze(response.outputs))
    poles = system.poles()
    fig.add_subplot(2, 2, 3).plot(poles.real, poles.imag, "x")
    _bode_into(fig, system, explorer.omega)
    _png(fig)

def _naive_curves(explorer, values):
    frame = widgets.Frame.coerce(explorer.compute(**values))
    fig = plt.figure(figsize=explorer.figure.get_size_inches())
    for index, panel in enumerate(explorer.panels):
        ax = fig.add_subplot(len(explorer.panels), 1, index + 1)
        for curve in panel.curves:
            x, y = frame.curves[curve.key]
            ax.plot(x, y)
    _png(fig)

NAIVE = {widgets.LoopExplorer: _naive_loop, widgets.SystemExplorer: _naive_system,
         widgets.CurveExplorer: _naive_curves}
NAIVE_TEXT = {widgets.LoopExplorer: "step_response + bode_plot", widgets.SystemExplorer:
              "step_response + bode_plot + poles", widgets.CurveExplorer: "compute + plot"}

def _same_on_canvas(explorer):
    """The same loop explorer with the ipympl canvas renderer (None for other kinds)."""
    if not isinstance(explorer, widgets.LoopExplorer):
        return None
    (y_label, y_unit), (u_label, u_unit) = explorer._labels["y"], explorer._labels["u"]
    return widgets.loop_explorer(
        explorer.plant, explorer.controller, explorer.params, renderer="canvas",
        disturbance_input=explorer._disturbance_input, reference=explorer.reference,
        disturbance=explorer.disturbance, t_final=explorer.t[-1], n_points=explorer.t.size,
        omega=(explorer.omega[0], explorer.omega[-1]), output_label=y_label, output_unit=y_unit,
        effort_label=u_label, effort_unit=u_unit, **explorer._signals)

def _measure_all():
    explorers = [o for o in gc.get_objects() if isinstance(o, widgets.SliderExplorer)]
    for index, explorer in enumerate(explorers):
        kind = type(explorer)
        title = explorer.title or f"{kind.__name__} {index + 1}"
        fast = _time_updates(explorer, lambda name, value: explorer.set(**{name: value}), STEPS)

        def naive(name, value, explorer=explorer):
            NAIVE[kind](explorer, dict(explorer.values, **{name: value}))
        slow = _time_updates(explorer, naive, SLOW_STEPS)

        canvas = _same_on_canvas(explorer)
        redraw = None
        if canvas is not None:
            def full_redraw(name, value, canvas=canvas):
                canvas.set(**{name: value})
                canvas.figure.canvas.draw()          # the draw ipympl would defer, done now
                canvas.figure.canvas.get_diff_image()
            redraw = statistics.median(_time_updates(canvas, full_redraw, SLOW_STEPS))
        print(json.dumps({"explorer": title, "kind": kind.__name__, "updates": len(fast),
                          "median": statistics.median(fast), "p90": float(np.percentile(fast, 90)),
                          "canvas_median": redraw, "naive": NAIVE_TEXT[kind],
                          "naive_median": statistics.median(slow)}))

STEPS, SLOW_STEPS = {steps}, {slow_steps}
_measure_all()
'''


def run_lab(source: Path) -> tuple[float, list[dict]]:
    """Execute ``source`` in a fresh kernel; return its run time and the explorer measurements."""
    notebook = jupytext.read(source)
    client = nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(source.parent)}})
    with client.setup_kernel():
        start = time.perf_counter()
        for index, cell in enumerate(notebook.cells):
            client.execute_cell(cell, index)
        elapsed = time.perf_counter() - start
        probe = nbformat.v4.new_code_cell(MEASURE.replace("{steps}", str(STEPS_PER_SLIDER))
                                          .replace("{slow_steps}", str(SLOW_STEPS_PER_SLIDER)))
        notebook.cells.append(probe)
        client.execute_cell(probe, len(notebook.cells) - 1)
    lines = "".join(o.get("text", "") for o in probe.outputs if o.output_type == "stream").splitlines()
    return elapsed, [json.loads(line) for line in lines if line.startswith("{")]


def main(paths: list[str]) -> int:
    sources = [Path(p).resolve() for p in paths] or sorted(
        p for p in (ROOT / "labs").rglob("*.py") if ".ipynb_checkpoints" not in p.parts)
    rows, runs = [], []
    for source in sources:
        print(f"running {source.relative_to(ROOT)} ...", file=sys.stderr, flush=True)
        elapsed, measured = run_lab(source)
        runs.append((source.name, elapsed))
        rows += [(source.name, m) for m in measured]

    print("\nExplorer updates (ms per slider move; compute + redraw, PNG included)")
    header = (f"{'lab':<22} {'explorer':<40} {'kind':<15} {'n':>3} {'median':>7} {'p90':>7} "
              f"{'canvas':>7} {'naive':>7} {'ratio':>6}")
    print(header)
    print("-" * len(header))
    for lab, m in rows:
        ratio = m["naive_median"] / m["median"]
        canvas = "—" if m["canvas_median"] is None else f"{1e3 * m['canvas_median']:.1f}"
        print(f"{lab:<22} {m['explorer'][:40]:<40} {m['kind']:<15} {m['updates']:>3} "
              f"{1e3 * m['median']:>7.1f} {1e3 * m['p90']:>7.1f} {canvas:>7} "
              f"{1e3 * m['naive_median']:>7.1f} {ratio:>5.1f}x")
    print("median/p90: the explorers as shipped (cached background, image widget). canvas: the same loop "
          "explorer on an ipympl canvas, whole figure redrawn. naive: a new figure per move with the "
          "high-level calls (loop: step_response + bode_plot; system: + poles; curves: compute + plot) "
          "and a PNG. ratio = naive / median. Targets: median <= 30 ms and ratio >= 8.")
    print("\nLab execution, top to bottom in a fresh kernel")
    for lab, elapsed in runs:
        print(f"{lab:<24} {elapsed:6.1f} s")
    print(f"{'all labs':<24} {sum(e for _, e in runs):6.1f} s   (targets: each < 15 s, all < 60 s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
