"""The loop explorer, driven the way a student drives it: every slider, to its ends and between."""

import numpy as np
import pytest

from course_lib import design, models, widgets
from sweeps import sweep_every_slider


def cruise_explorer(**overrides):
    options = dict(control_input="tau", disturbance_input="R", reference=20.0,
                   disturbance=(15000.0, 30.0), t_final=60.0,
                   output_label="speed v", output_unit="m/s", effort_label="force τ", effort_unit="N")
    options.update(overrides)
    return widgets.loop_explorer(
        models.cruise_car(), lambda Kp, Ki: design.pid(Kp, Ki),
        {"Kp": widgets.Param(-1000.0, 5000.0, 1200.0), "Ki": widgets.Param(0.0, 2000.0, 800.0)},
        **options)


def motor_explorer():
    return widgets.loop_explorer(
        models.dc_motor(output="position"),
        lambda Kp, Kd: design.pid(Kp, 0.0, Kd, Tf=1e-4),
        {"Kp": (0.01, 100.0, 1.0, "log"), "Kd": (1e-4, 1.0, 1e-2, "log")},
        control_input="u", disturbance_input="M_L", output="phi")


def plotted(explorer):
    return [np.asarray(explorer.lines[name].get_ydata(), dtype=float).copy()
            for name in ("y", "u", "L.magnitude", "L.phase")]


def inside_view_and_matching_readout(explorer, name):
    assert explorer.frame.values[name] == pytest.approx(explorer.sliders[name].value)
    y_low, y_high = explorer.panels[0].axes[0].get_ylim()
    y = explorer.lines["y"].get_ydata()
    if explorer.frame["stability"] == "stable":
        assert np.all((y[np.isfinite(y)] >= y_low) & (y[np.isfinite(y)] <= y_high)), "output outside the view"
    else:
        assert explorer.banner.get_visible(), "a loop that is not stable needs its banner"


@pytest.mark.parametrize("make", [cruise_explorer, motor_explorer])
def test_every_slider_position_updates_the_plots_without_errors(make, capsys):
    sweep_every_slider(make(), plotted, inside_view_and_matching_readout)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_random_slider_positions_never_raise():
    explorer = cruise_explorer()
    rng = np.random.default_rng(1)
    for _ in range(12):
        values = {name: rng.uniform(s.min, s.max) for name, s in explorer.sliders.items()}
        explorer.set(**values)
        assert explorer.frame.values == pytest.approx(explorer.values)


def test_moving_a_slider_changes_the_response():
    explorer = cruise_explorer()
    y_before = explorer.lines["y"].get_ydata().copy()
    mag_before = explorer.lines["L.magnitude"].get_ydata().copy()
    explorer.set(Kp=3000.0)
    assert not np.allclose(explorer.lines["y"].get_ydata(), y_before)
    assert not np.allclose(explorer.lines["L.magnitude"].get_ydata(), mag_before)


def test_unstable_setting_shows_a_banner_and_a_fixed_window():
    explorer = cruise_explorer()
    explorer.set(Kp=-1000.0)               # b + Kp < 0: a pole in the right half plane
    assert explorer.frame["stability"] == "unstable"
    assert explorer.banner.get_visible() and "UNSTABLE" in explorer.banner.get_text()
    # The view stays around the reference (20 m/s); the response leaves it instead of being flattened.
    assert explorer.panels[0].axes[0].get_ylim() == pytest.approx((-30.0, 50.0))
    assert np.nanmax(np.abs(explorer.lines["y"].get_ydata())) > 50.0
    assert "UNSTABLE" in explorer.readout_html
    explorer.set(Kp=1200.0)
    assert explorer.frame["stability"] == "stable" and not explorer.banner.get_visible()


def test_readouts_match_the_loop():
    explorer = cruise_explorer()
    explorer.set(Kp=1200.0, Ki=800.0)
    frame = explorer.frame
    # m s^2 + (b + Kp) s + Ki = 1000 s^2 + 1600 s + 800  ->  s = -0.8 ± 0.4 j
    np.testing.assert_allclose(np.sort_complex(frame["poles"]), [-0.8 - 0.4j, -0.8 + 0.4j])
    assert frame["steady_state_error"] == pytest.approx(0.0, abs=1e-9)
    assert frame["error_after_disturbance"] == pytest.approx(0.0, abs=1e-9)
    explorer.set(Ki=0.0)
    # P control: e = b/Kp v + R/Kp with v = (Kp V - R)/(b + Kp)
    v_after = (1200.0 * 20.0 - 15000.0) / 1600.0
    assert frame is not explorer.frame
    assert explorer.frame["error_after_disturbance"] == pytest.approx(20.0 - v_after)
    assert explorer.frame["steady_state_error"] == pytest.approx(400.0 * 20.0 / 1600.0)
    # L = Kp / (m s + b): |L| = 1 at w_c = sqrt(Kp^2 - b^2) / m, phase margin 180° - atan(m w_c / b)
    w_c = np.sqrt(1200.0**2 - 400.0**2) / 1000.0
    assert explorer.frame["margins"].gain_crossover == pytest.approx(w_c)
    assert explorer.frame["margins"].phase_margin == pytest.approx(180.0 - np.degrees(np.arctan(1000.0 * w_c / 400.0)))


def test_controller_errors_show_as_a_message_not_a_traceback():
    def needs_positive(Kp):
        if Kp < 1.0:
            raise ValueError("Kp below 1 is not allowed in this exercise.")
        return design.pid(Kp)
    explorer = widgets.loop_explorer(models.cruise_car(), needs_positive, {"Kp": (0.0, 10.0, 5.0)},
                                     control_input="tau", t_final=20.0)
    explorer.set(Kp=0.5)
    assert "not allowed" in explorer.banner.get_text()
    assert "not allowed" in explorer.readout_html


@pytest.mark.parametrize("spec, words", [
    ((1.0, 0.0, 0.5), "low < high"),
    ((0.0, 1.0, 2.0), "within"),
    ((0.0, 1.0, 0.5, "log"), "log-scale"),
    ((0.0, 1.0, 0.5, "cubic"), "scale"),
    ("fast", "Param"),
])
def test_bad_slider_ranges_are_explained(spec, words):
    with pytest.raises(ValueError, match=words):
        widgets.loop_explorer(models.cruise_car(), lambda Kp: design.pid(Kp), {"Kp": spec},
                              control_input="tau")


def test_disturbance_needs_an_input():
    with pytest.raises(ValueError, match="disturbance_input"):
        widgets.loop_explorer(models.cruise_car(), lambda Kp: design.pid(Kp), {"Kp": (0.0, 1.0, 0.5)},
                              control_input="tau", disturbance=(1.0, 1.0))


def test_explorer_axes_stay_put_under_the_course_style():
    import matplotlib as mpl
    from matplotlib.layout_engine import ConstrainedLayoutEngine, TightLayoutEngine

    from course_lib import plots

    with mpl.rc_context():
        plots.use_course_style()            # turns on constrained layout for ordinary figures
        explorer = cruise_explorer()
        # Laid out once at the first draw, then fixed: no engine moves the axes any more.
        assert not isinstance(explorer.figure.get_layout_engine(), (ConstrainedLayoutEngine, TightLayoutEngine))
        before = [ax.get_position().bounds for ax in explorer.figure.axes]
        explorer.set(Kp=9000.0, Ki=4000.0)
        explorer.set(Kp=-1000.0)
        assert [ax.get_position().bounds for ax in explorer.figure.axes] == before


def test_a_choice_is_a_row_of_buttons_whose_values_reach_the_frame_function():
    seen = []

    def frames(k, form):
        seen.append(form)
        return widgets.Frame({"y": ([0.0, 1.0], [0.0, k if form == "up" else -k])})

    explorer = widgets.Explorer(frames, {"k": (0.0, 2.0, 1.0), "form": widgets.Choice({"up": "up", "down": "down"}, "up")},
                                widgets.CurvesPanel(["y"]))
    assert type(explorer.sliders["form"]).__name__ == "ToggleButtons"
    explorer.set(form="down")
    assert seen[-1] == "down" and explorer.values == {"k": 1.0, "form": "down"}
    assert explorer.lines["y"].get_ydata()[-1] == -1.0
    from course_lib.widgets.testing import slider_positions
    assert slider_positions(explorer.sliders["form"]) == ["up", "down"]
    with pytest.raises(ValueError, match="one of"):
        widgets.Choice({"a": 1, "b": 2}, 3)
    with pytest.raises(ValueError, match="at least two"):
        widgets.Choice([1], 1)
