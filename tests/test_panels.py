"""The panels of the second half — root locus, Nyquist, pole map with a specification — in explorers of their own.

Each explorer here is the kind a lab builds in a few lines: a frame function
and a list of panels. Every slider is driven to its ends and between; the
panels must draw what the numerics say, keep equal scales where they promise
to, and never raise.
"""

import control
import numpy as np
import pytest

from course_lib import analysis, loops, models, widgets
from course_lib.widgets import testing
from sweeps import plotted, sweep_every_slider

OPEN_LOOP = control.tf([1.0], [1.0, 3.0, 2.0, 0.0])          # 1 / (s (s + 1)(s + 2))
LOCUS = analysis.root_locus(OPEN_LOOP)
OMEGA = np.logspace(-2, 2, 400)
RESPONSE = analysis.system_response(OPEN_LOOP, OMEGA)


def gain_frame(k):
    poles = analysis.closed_loop_poles(OPEN_LOOP, k)
    return widgets.Frame(
        {"locus": widgets.LocusData(LOCUS, poles, k),
         "frequency": widgets.FrequencyData(OMEGA, {"L": k * RESPONSE}),
         "poles": poles},
        {"closed loop": widgets.verdict_of_stability(analysis.stability(poles)),
         "stability margin": analysis.stability_margin(k * RESPONSE)})


def gain_explorer():
    return widgets.Explorer(gain_frame, {"k": widgets.Param(0.05, 12.0, 1.0, scale="log")},
                            [[widgets.RootLocusPanel()], [widgets.NyquistPanel()]], figsize=(8.6, 3.8))


def motor_pole_frame(sigma, omega_d):
    """State feedback placing a pole pair of the DC motor's speed loop (lab 07's explorer in miniature)."""
    motor = models.dc_motor(output="speed")
    desired = [-sigma + 1j * omega_d, -sigma - 1j * omega_d]
    K = control.place(motor.A, motor.B[:, :1], desired)
    loop = loops.state_feedback_loop(motor, K, control_input="u")
    t = np.linspace(0.0, 0.05, 301)
    response = loop.simulate(t, r=1.0)
    region = widgets.SpecRegion(zeta_min=0.5, sigma_min=200.0)
    return widgets.Frame(
        {"poles": widgets.PoleZeroData(loop.poles(), reference=motor.poles(), region=region),
         "response": widgets.TimeData(t, {"y": response.y, "u": response.u}, include=(0.0,))},
        {"K": np.array2string(K, precision=3)})


def pole_explorer():
    return widgets.Explorer(
        motor_pole_frame,
        {"sigma": widgets.Param(50.0, 2000.0, 500.0, scale="log"), "omega_d": widgets.Param(0.0, 2000.0, 300.0)},
        [[widgets.PoleZeroPanel(equal=True)],
         [widgets.TimePanel(["y"], "speed ω", "rad/s", effort=["u"], effort_unit="V")]])


@pytest.mark.parametrize("make", [gain_explorer, pole_explorer])
def test_every_slider_moves_the_panels_without_errors(make, capsys):
    sweep_every_slider(make(), plotted)
    assert capsys.readouterr().out == ""


def test_root_locus_marks_the_closed_loop_poles_of_the_gain():
    explorer = gain_explorer()
    explorer.set(k=6.0)
    marked = explorer.lines["poles"]
    np.testing.assert_allclose(np.sort(marked.get_xdata()), np.sort(analysis.closed_loop_poles(OPEN_LOOP, 6.0).real),
                               atol=1e-9)
    assert explorer.readouts["closed loop"].text == "marginally stable"     # k = 6: poles at ±j√2
    branches = [line for name, line in explorer.lines.items() if name.startswith("branch") and len(line.get_xdata())]
    assert len(branches) == 3


def test_nyquist_margin_circle_touches_the_curve():
    explorer = gain_explorer()
    explorer.set(k=2.0)
    ring = explorer.lines["margin"]
    radius = np.abs(ring.get_xdata() + 1j * ring.get_ydata() + 1.0)
    expected = analysis.stability_margin(2.0 * RESPONSE)
    np.testing.assert_allclose(radius, expected, rtol=1e-9)
    assert explorer.readouts["stability margin"] == pytest.approx(expected)


def test_nyquist_margin_circle_follows_the_frame_and_hides_for_nan():
    def frame(k):
        margin = float("nan") if k > 5.0 else 0.5
        return widgets.Frame({"frequency": widgets.FrequencyData(OMEGA, {"L": k * RESPONSE}, stability_margin=margin)})

    explorer = widgets.Explorer(frame, {"k": widgets.Param(0.05, 12.0, 1.0)}, [[widgets.NyquistPanel()]])
    ring = explorer.lines["margin"]
    np.testing.assert_allclose(np.abs(ring.get_xdata() + 1j * ring.get_ydata() + 1.0), 0.5, rtol=1e-9)
    explorer.set(k=8.0)
    assert len(ring.get_xdata()) == 0


@pytest.mark.parametrize("make, panel", [(gain_explorer, 0), (gain_explorer, 1), (pole_explorer, 0)])
def test_s_plane_panels_keep_equal_scales(make, panel):
    explorer = make()
    for name, _value, _moved in testing.sweep(explorer, count=4):
        ax = explorer.panels[panel].axes[0]
        box = ax.get_window_extent()
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        assert (x1 - x0) / box.width == pytest.approx((y1 - y0) / box.height, rel=1e-6)


def test_spec_region_shades_what_the_specification_forbids():
    explorer = pole_explorer()
    path = explorer.lines["region"].get_path()
    # Shaded: a lightly damped pole (zeta 0.2, also too slow), a slow real one (sigma 100), a fast
    # lightly damped one (zeta 0.3); clear: zeta 0.78 with sigma 500.
    for inside in [(-100.0, 490.0), (-100.0, 0.0), (-600.0, 1900.0)]:
        assert path.contains_point(inside), inside
    assert not path.contains_point((-500.0, 400.0))
    with pytest.raises(ValueError, match="zeta_min"):
        widgets.SpecRegion(zeta_min=1.2)


def test_a_panel_belongs_to_one_explorer():
    panel = widgets.CurvesPanel(["y"])
    widgets.curve_explorer(lambda a: {"y": ([0, 1], [0, a])}, {"a": (0.0, 1.0, 0.5)}, panel)
    with pytest.raises(ValueError, match="once|belongs"):
        widgets.curve_explorer(lambda a: {"y": ([0, 1], [0, a])}, {"a": (0.0, 1.0, 0.5)}, panel)


def test_bode_panel_converts_an_unchanged_response_once_and_a_new_one_again():
    panel = widgets.BodePanel(["G"])
    explorer = widgets.Explorer(
        lambda k: widgets.Frame({"frequency": widgets.FrequencyData(OMEGA, {"G": RESPONSE if k < 1 else k * RESPONSE})}),
        {"k": (0.0, 2.0, 0.5)}, [panel])
    first = panel._converted["G"][1]
    explorer.set(k=0.7)                                   # the same response object: kept
    assert panel._converted["G"][1] is first
    explorer.set(k=1.5)                                   # a new one: converted
    np.testing.assert_allclose(explorer.lines["G.magnitude"].get_ydata(),
                               analysis.magnitude_phase(1.5 * RESPONSE)[0])


def test_time_panel_takes_the_label_of_its_time_axis():
    def frame(k):
        t = np.linspace(0.0, 5.0, 51)
        return widgets.Frame({"response": widgets.TimeData(t, {"y": k * t, "u": -k * t})})

    default = widgets.Explorer(frame, {"k": widgets.Param(0.5, 2.0, 1.0)},
                               [widgets.TimePanel(["y"], "y", effort=["u"])])
    in_ms = widgets.Explorer(frame, {"k": widgets.Param(0.5, 2.0, 1.0)},
                             [widgets.TimePanel(["y"], "y", effort=["u"], xlabel="time t in ms")])
    assert default.panels[0].axes[1].get_xlabel() == "time t in s"
    assert in_ms.panels[0].axes[1].get_xlabel() == "time t in ms"
    assert in_ms.panels[0].axes[0].get_xlabel() == ""                  # the upper axes shares the lower one's
